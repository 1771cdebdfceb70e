#include "CaseRunner.h"

#include "Dictionary.h"
#include "FiberLayout.h"
#include "FoamFlow.h"
#include "InputError.h"
#include "NozzleBoundary.h"
#include "Progress.h"
#include "RunReport.h"
#include "SceneChange.h"
#include "StateArchive.h"
#include "TextFile.h"

#include <chrono>
#include <csignal>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <numbers>
#include <ostream>

namespace fnz::dem {

namespace fs = std::filesystem;
using foam::formatNumber;

io::FiberFrame currentFrame(Engine& engine)
{
    engine.updateVelocities();
    const ParticleStore& s = engine.store();
    io::FiberFrame fr;
    fr.time = engine.time();
    fr.step = engine.stepIndex();
    const FiberArrays& f = s.fibers;
    fr.fiberId = f.id;
    fr.centroid = f.centroid;
    fr.orientation = f.p;
    fr.fiberState = f.state;
    fr.firstSphere.assign(f.firstSphere.begin(), f.firstSphere.end());
    fr.sphereCount.assign(f.sphereCount.begin(), f.sphereCount.end());
    fr.spheresPerRing = f.spheresPerRing;
    fr.position = s.spheres.x;
    fr.velocity = s.spheres.v;
    fr.angularVelocity = s.spheres.omega;
    fr.radius = s.spheres.radius;
    // Sized up front: growing by doubling would leave up to half of each unused at a million spheres.
    fr.sphereFiber.reserve(s.spheres.size());
    fr.bondSpheres.reserve(s.bonds.size());
    fr.bondState.reserve(s.bonds.size());
    for (int n : s.spheres.fiber) fr.sphereFiber.push_back(f.id[n]);
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
        fr.bondSpheres.push_back({s.bonds.i[b], s.bonds.j[b]});
        fr.bondState.push_back(s.bonds.broken[b]);
    }
    FiberContactFields c = engine.fiberContactFields();
    if (!c.contacts.empty()) {
        fr.contacts = std::move(c.contacts);
        fr.maxContactForce = std::move(c.maxContactForce);
        fr.contactForce = std::move(c.contactForce);
        fr.wallForce = std::move(c.wallForce);
        fr.sphereContactForce = engine.contactForce();
    }
    if (const WallLoadTally& w = engine.wallLoads(); !w.empty()) {
        fr.wallFace = w.face;
        fr.wallImpulse = w.impulse;
        fr.wallNormalImpulse = w.normalImpulse;
        fr.wallTangentialImpulse = w.tangentialImpulse;
        fr.wallWear = w.wear;
        fr.wallContactTime = w.contactTime;
    }
    return fr;
}

std::string effectivePropertiesText(const Engine& engine)
{
    const SceneParams& sc = engine.scene();
    const FiberLayout& l = sc.fibers.layout;
    foam::DictWriter w("effectiveProperties", "dem");
    w.comment("derived settings of this run, written by fiberDEM (not read back)");
    w.beginDict("layout").entry("shape", toString(l.shape)).entry("rings", double(l.rings));
    w.entry("spheresPerRing", double(l.spheresPerRing())).entry("spheres", double(l.sphereCount()));
    w.entry("sphereDiameter", l.sphereDiameter).entry("ringRadius", l.ringRadius).entry("ringSpacing", l.ringSpacing);
    w.entry("rotationalDrag", l.rotationalDrag ? "on" : "off");
    w.entry("targetAspectRatio", sc.fibers.targetAspectRatio > 0 ? formatNumber(sc.fibers.targetAspectRatio) : "none");
    w.entry("equivalentAspectRatio", equivalentAspectRatio(l));
    w.entry("geometricAspectRatio", l.length() / l.envelopeDiameter());
    w.entry("length", l.length()).entry("envelopeDiameter", l.envelopeDiameter());
    w.entry("bonds", double(engine.store().bonds.size()));
    if (sc.fibers.model == FiberModel::elastic) {
        // Fiber-level stiffness of the bonded lattice (axial bonds in parallel, each at its distance from
        // the axis) against a solid fiber of the envelope diameter: what the bond radius calibrates.
        const double r = sc.fibers.bondRadius, A = std::numbers::pi * r * r, I = 0.25 * std::numbers::pi * std::pow(r, 4);
        const int m = l.spheresPerRing();
        const double EA = sc.fibers.bondMaterial.youngsModulus * m * A;
        const double EI = sc.fibers.bondMaterial.youngsModulus * (m * I + 0.5 * m * A * l.ringRadius * l.ringRadius);
        const double D = l.envelopeDiameter();
        const double solidA = std::numbers::pi * D * D / 4.0, solidI = std::numbers::pi * std::pow(D, 4) / 64.0;
        w.entry("fiberEA", EA).entry("fiberEI", EI);
        w.entry("fiberEAOverSolid", EA / (sc.fibers.bondMaterial.youngsModulus * solidA));
        w.entry("fiberEIOverSolid", EI / (sc.fibers.bondMaterial.youngsModulus * solidI));
        w.entry("tensileBreakForce", sc.fibers.bondMaterial.tensileStrength * m * A);
    }
    w.endDict();
    w.beginDict("timeStep").entry("deltaT", engine.deltaT()).entry("mode", engine.plan().automatic ? "auto" : "given");
    w.entry("governing", "\"" + engine.plan().governing + "\"").entry("steps", double(engine.plan().steps));
    w.entry("scheme", toString(sc.time.scheme));
    int k = 0;
    for (const TimeStepLimit& lim : engine.plan().limits) {
        w.beginDict("limit" + std::to_string(k++)).entry("term", "\"" + lim.term + "\"");
        w.entry("timeScale", lim.timeScale).entry("maxDeltaT", lim.maxDeltaT).entry("treatment", lim.treatment);
        w.entry("boundsDeltaT", lim.bounds ? "yes" : "no").endDict();
    }
    w.endDict();
    if (sc.fibers.seeding.seeded()) {
        const SeedingResult& seeded = engine.seeding();
        w.beginDict("seeding").entry("seed", double(sc.fibers.seeding.seed)).entry("mode", toString(sc.fibers.seeding.mode));
        w.entry("targetVolumeFraction", sc.fibers.seeding.volumeFraction).entry("volumeFraction", seeded.volumeFraction);
        w.entry("regionVolume", seeded.regionVolume);
        if (const FoamField* foam = sc.flow.foam()) {
            const NozzleRegion r = nozzleRegion(*foam, sc.fibers.seeding);
            w.entry("regionRadius", r.radius).entry("regionZMin", r.zMin).entry("regionZMax", r.zMax);
            w.entry("inletFlowRate", foam->geometry().inletFlowRate);
            if (sc.fibers.seeding.inflow)
                w.entry("inflowRate", sc.fibers.seeding.volumeFraction * foam->geometry().inletFlowRate / fiberEnvelopeVolume(l));
        }
        w.entry("fibers", double(seeded.centre.size())).entry("spheres", double(engine.store().spheres.size()));
        w.entry("attempts", double(seeded.attempts)).entry("fiberVolume", fiberEnvelopeVolume(l)).endDict();
    } else {
        w.comment("fibers were placed: no random seeds are used");
    }
    if (sc.physics.contacts || sc.physics.walls) {
        const ContactScales& c = engine.plan().contacts;
        w.beginDict("contacts").entry("model", toString(sc.contacts.model));
        if (sc.contacts.model == ContactModel::hard) {
            w.entry("tolerance", sc.contacts.tolerance * l.sphereDiameter).entry("maxOverlap", c.maxOverlap).endDict();
        } else {
            w.entry("Estar", c.Estar).entry("Gstar", c.Gstar).entry("beta", c.beta);
            w.entry("maxOverlap", c.maxOverlap).entry("stiffness", c.stiffness);
            w.entry("dragForceScale", c.dragForce).entry("dragOverlap", c.dragOverlap);
            w.entry("dragOverlapOverDiameter", c.dragOverlap / l.sphereDiameter).endDict();
        }
    }
    return w.str();
}

namespace {

volatile std::sig_atomic_t interruptSignal = 0;

extern "C" void onInterrupt(int signal) { interruptSignal = signal; }

// The exits and balance tables of a nozzle run: appended to, cut back to a checkpoint's length on restart.
std::ofstream openTable(const fs::path& file, const std::string& header, std::optional<std::uintmax_t> keepBytes)
{
    if (keepBytes) {
        std::error_code ec;
        const std::uintmax_t size = fs::file_size(file, ec);
        if (ec || size < *keepBytes)
            throw InputError(file.string() + ": shorter than the checkpoint records (" + std::to_string(*keepBytes) +
                             " bytes): rerun with fiberDEM -fresh to start over");
        fs::resize_file(file, *keepBytes);
    }
    std::ofstream out(file, keepBytes ? std::ios::app : std::ios::trunc);
    if (!out) throw InputError("cannot write " + file.string());
    out << std::setprecision(12);
    if (!keepBytes) out << header << std::flush;
    return out;
}

} // namespace

void installInterruptHandlers()
{
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART | SA_RESETHAND; // a second signal takes the default action: ends the process
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

fs::path checkpointFile(const fs::path& caseDir) { return caseDir / "dem" / "checkpoint"; }

RunSummary runCase(const fs::path& caseDir, std::ostream& log, double progressSeconds)
{
    RunOptions options;
    options.progressSeconds = progressSeconds;
    return runCase(caseDir, log, options);
}

namespace {

// Whether a checkpoint is continued, and with which time step (dem/README.md, "Checkpoints and restart"):
// a scene that differs only in the run's extent continues; a physics change starts over, naming the entry.
struct ResumePlan {
    bool resume = false;
    double deltaT = 0.0; // > 0: the step the checkpoint was written with, kept for an auto scene
    std::string note;    // for the banner
};

ResumePlan planResume(const StateReader& checkpoint, const SceneParams& scene)
{
    ResumePlan p;
    const std::string where = checkpoint.file().string();
    const SceneChange change = compareScenes(checkpoint.text("run/scene"), effectiveSceneText(scene));
    if (!change.physics.empty()) {
        p.note = where + " is for a different scene (changed: " + describe(change.physics) + "): starting from t = 0";
        return p;
    }
    p.resume = true;
    double deltaT = 0.0;
    checkpoint.getValue("engine/deltaT", deltaT);
    // An auto step is rounded to a whole number of steps per writeInterval: with the entries that set the
    // step unchanged, the run keeps the step it was made with (frames then fall on the nearest steps).
    if (scene.time.deltaT == 0.0 && change.step.empty()) p.deltaT = deltaT;
    std::vector<EntryChange> changes = change.extent;
    changes.insert(changes.end(), change.step.begin(), change.step.end());
    if (!changes.empty()) p.note = "changed since " + where + ": " + describe(changes);
    return p;
}

} // namespace

RunSummary runCase(const fs::path& caseDir, std::ostream& log, const RunOptions& options)
{
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    // A signal from here on (start-up included: reading the mesh, seeding) ends the run after its first
    // step; one that came before this run (an earlier run in the same process) does not.
    interruptSignal = 0;
    const SceneParams scene = readScene(caseDir);
    const fs::path out = caseDir / "dem";
    const fs::path checkpoint = checkpointFile(caseDir);

    // A checkpoint of this scene (only the run's extent changed): continue from it. Everything is checked
    // before any output is touched.
    std::optional<StateReader> resume;
    ResumePlan resumePlan;
    if (options.fresh) fs::remove(checkpoint);
    if (fs::exists(checkpoint)) {
        resume.emplace(checkpoint);
        resumePlan = planResume(*resume, scene);
        if (!resumePlan.resume) resume.reset();
    }
    SceneParams runScene = scene;
    if (resumePlan.deltaT > 0.0) runScene.time.deltaT = resumePlan.deltaT;
    auto built = std::make_unique<Engine>(runScene);
    std::string note = resumePlan.note;
    if (resume) {
        double deltaT = 0.0, time = 0.0;
        long step = 0;
        resume->getValue("engine/deltaT", deltaT);
        resume->getValue("engine/time", time);
        resume->getValue("engine/step", step);
        if (deltaT != built->deltaT()) {
            note = checkpoint.string() + " was written with deltaT " + formatNumber(deltaT) + " s, the scene now plans " +
                   formatNumber(built->deltaT()) + " s (" + resumePlan.note + "): starting from t = 0";
            resume.reset();
        } else if (step > built->plan().steps) {
            note = checkpoint.string() + " is at t = " + formatNumber(time) + " s, beyond time/endTime " +
                   formatNumber(scene.time.endTime) + " s: starting from t = 0";
            resume.reset();
            // Starting over: the scene's own step, not the one kept for the checkpoint.
            if (resumePlan.deltaT > 0.0) built = std::make_unique<Engine>(scene);
            resumePlan.deltaT = 0.0;
        }
    }
    Engine& engine = *built;
    RunStart how;
    how.checkpointNote = note;
    how.deltaTMode = resumePlan.deltaT > 0.0 ? "auto, kept from the checkpoint" : engine.plan().automatic ? "auto" : "given";
    how.governing = engine.plan().governing;
    long frames = 0, exitsBytes = 0, balanceBytes = 0;
    if (resume) {
        if (resume->has("run/governing")) how.governing = resume->text("run/governing");
        engine.loadState(*resume);
        resume->getValue("run/frames", frames);
        resume->getValue("run/exitsBytes", exitsBytes);
        resume->getValue("run/balanceBytes", balanceBytes);
    }
    const double dt = engine.deltaT();
    const long total = engine.plan().steps, first = engine.stepIndex();
    const long stepsPerWrite = std::max(1L, std::lround(scene.time.writeInterval / dt));
    const long stepsPerCheckpoint = scene.checkpoint.interval > 0.0 ? std::max(1L, std::lround(scene.checkpoint.interval / dt)) : 0;
    how.firstStep = first;
    how.stepsPerWrite = stepsPerWrite;
    RunSummary sum;
    sum.firstStep = first;
    sum.deltaT = dt;
    sum.governing = how.governing;

    if (resume && first == total) {
        // The checkpoint is the end of the finished run: nothing to do (raise time/endTime to extend it).
        const io::FiberFileReader frames0(out / "fibers.h5");
        if (frames0.frameCount() < static_cast<std::size_t>(frames))
            throw InputError((out / "fibers.h5").string() + ": holds " + std::to_string(frames0.frameCount()) +
                             " frames, the finished run wrote " + std::to_string(frames) + ": rerun with fiberDEM -fresh to start over");
        sum.steps = total;
        sum.frames = frames0.frameCount();
        sum.stats = engine.stats();
        log << "fiberDEM: done: the run is complete (" << total << " steps of " << dt << " s to t = " << engine.time() << " s, "
            << sum.frames << " frames in " << (out / "fibers.h5").string() << ", state in " << checkpoint.string()
            << "): nothing to do; raise time/endTime to extend it, or rerun with -fresh to start over\n";
        return sum;
    }

    fs::create_directories(out);
    const std::string sceneText = effectiveSceneText(scene);
    const std::string derived = effectivePropertiesText(engine);
    foam::writeFileAtomic(out / "effectiveProperties", derived);
    log << runBanner(engine, caseDir, how) << std::flush;
    const std::vector<std::pair<std::string, std::string>> attributes = {{"scene", sceneText}, {"effectiveProperties", derived}};
    std::unique_ptr<io::FiberFileWriter> writer =
        resume ? io::resumeFiberFile(out / "fibers.h5", attributes, static_cast<std::size_t>(frames))
               : std::make_unique<io::FiberFileWriter>(out / "fibers.h5", attributes);

    // Nozzle scenes: open boundaries, dem/exits.csv (a row per fiber through the outlet) and
    // dem/balance.csv (the fiber balance at every frame).
    std::optional<NozzleBoundary> boundary;
    std::ofstream exitsFile, balanceFile;
    std::vector<ExitRecord> exits;
    std::ostringstream pendingExits; // whole rows, written at frames and checkpoints (a reader never sees half a row)
    pendingExits << std::setprecision(12);
    if (scene.flow.foam()) {
        boundary.emplace(engine);
        if (resume) boundary->loadState(*resume);
        auto keep = [&](long bytes) { return resume ? std::optional<std::uintmax_t>(bytes) : std::nullopt; };
        exitsFile = openTable(out / "exits.csv", "time,fiber,x,y,z,px,py,pz,bending,contacts,maxContactForce,wallForce,brokenBonds\n",
                              keep(exitsBytes));
        balanceFile = openTable(out / "balance.csv", "time,inserted,inside,exited,lost\n", keep(balanceBytes));
    }
    resume.reset();
    auto flushExits = [&] {
        if (!boundary) return;
        exitsFile << pendingExits.str();
        exitsFile.flush();
        pendingExits.str("");
    };
    auto writeFrame = [&] {
        engine.releaseScratch(); // a million spheres' list scratch (~120 MB) is not held beside the frame's copies
        writer->write(currentFrame(engine));
        if (!boundary) return;
        const FiberBalance& b = boundary->balance();
        balanceFile << engine.time() << ',' << b.inserted << ',' << b.inside << ',' << b.exited << ',' << b.lost << '\n';
        balanceFile.flush();
        flushExits();
    };
    auto lastCheckpoint = Clock::now();
    const std::string key = effectiveSceneText(scene);
    auto writeCheckpoint = [&] {
        flushExits();
        writer->flush(); // the index lists every frame the checkpoint counts
        StateWriter state(checkpoint); // streamed: no copy of the state in memory
        state.putText("run/scene", key);
        state.putText("run/governing", how.governing);
        state.putValue("run/frames", static_cast<long>(writer->frameCount()));
        state.putValue("run/exitsBytes", boundary ? static_cast<long>(exitsFile.tellp()) : 0L);
        state.putValue("run/balanceBytes", boundary ? static_cast<long>(balanceFile.tellp()) : 0L);
        engine.saveState(state);
        if (boundary) boundary->saveState(state);
        state.commit();
        lastCheckpoint = Clock::now();
    };
    if (first == 0) writeFrame();
    auto lastReport = Clock::now();
    ProgressRate rate;
    rate.add(std::chrono::duration<double>(lastReport - start).count(), first);
    for (long n = first + 1; n <= total; ++n) {
        engine.step();
        if (boundary) {
            exits.clear();
            try {
                boundary->update(engine, exits);
            } catch (const NumericalError&) {
                writeFrame();
                writer->finish();
                throw;
            }
            for (const ExitRecord& e : exits)
                pendingExits << e.time << ',' << e.fiber << ',' << e.centroid.x() << ',' << e.centroid.y() << ','
                          << e.centroid.z() << ',' << e.p.x() << ',' << e.p.y() << ',' << e.p.z() << ',' << e.bending << ','
                          << e.contacts << ',' << e.maxContactForce << ',' << e.wallForce << ',' << e.brokenBonds << '\n';
        }
        if (n % stepsPerWrite == 0) writeFrame();
        if (n == total) break; // the final checkpoint follows the loop
        const auto now = Clock::now();
        const int signal = interruptSignal;
        if (signal != 0 || n == options.stopAfterStep) {
            writeCheckpoint();
            const std::size_t written = writer->frameCount();
            writer.reset(); // finishes the .xmf and closes the file
            std::ostringstream what;
            what << (signal == SIGINT ? "interrupted by SIGINT" : signal == SIGTERM ? "interrupted by SIGTERM" : "stopped")
                 << " after step " << n << " (t = " << engine.time() << " s): " << written << " frames in "
                 << (out / "fibers.h5").string() << ", state in " << checkpoint.string()
                 << "; run fiberDEM -case " << caseDir.string() << " again to continue";
            throw Interrupted(what.str(), signal);
        }
        if ((stepsPerCheckpoint > 0 && n % stepsPerCheckpoint == 0) ||
            (scene.checkpoint.wallInterval > 0.0 &&
             std::chrono::duration<double>(now - lastCheckpoint).count() >= scene.checkpoint.wallInterval))
            writeCheckpoint();
        const double elapsed = std::chrono::duration<double>(now - start).count();
        if (std::chrono::duration<double>(now - lastReport).count() >= options.progressSeconds) {
            rate.add(elapsed, n);
            log << progressLine(engine, n, total, rate.rate(), rate.eta(total - n), boundary) << "\n" << std::flush;
            lastReport = now;
        }
    }
    // The run is complete. Its final checkpoint stays (raising time/endTime continues from it); the end
    // frame, when endTime is not on the frame grid, is written after it and so not among the checkpoint's
    // frames: a continued run drops it, as an uninterrupted longer run has no frame there.
    writeCheckpoint();
    if (total % stepsPerWrite != 0) writeFrame();
    writer->finish();
    sum.steps = engine.stepIndex();
    sum.frames = writer->frameCount();
    sum.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    sum.stats = engine.stats();
    log << runSummaryText(engine, sum, how, out, boundary);
    return sum;
}

} // namespace fnz::dem
