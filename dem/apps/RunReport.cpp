#include "RunReport.h"

#include "CaseRunner.h"
#include "CommandLine.h"
#include "FoamFlow.h"
#include "Parallel.h"
#include "Progress.h"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

namespace fnz::dem {

namespace fs = std::filesystem;

namespace {

std::string hostName()
{
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0) return "unknown host";
    return name;
}

std::string now()
{
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm local{};
    localtime_r(&t, &local);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &local);
    return buf;
}

std::string flowText(const SceneParams& sc)
{
    std::ostringstream s;
    if (const auto* sh = std::get_if<SimpleShear>(&sc.flow.field)) s << "simple shear " << sh->shearRate << " 1/s";
    else if (const auto* ex = std::get_if<UniaxialExtension>(&sc.flow.field)) s << "uniaxial extension " << ex->extensionRate << " 1/s";
    else if (const FoamField* foam = sc.flow.foam())
        s << "OpenFOAM field " << (foam->settings().caseDir / foam->timeName() / "U").string() << " (" << foam->mesh().nCells()
          << " cells, " << mesh::schemeName(foam->settings().scheme) << ", largest shear rate " << foam->maxShearRate() << " 1/s)";
    if (sc.flow.rampTime > 0.0) s << ", ramped over " << sc.flow.rampTime << " s";
    return s.str();
}

} // namespace

std::string limitTable(const TimeStepPlan& plan)
{
    std::ostringstream s;
    for (const TimeStepLimit& l : plan.limits)
        s << "    " << std::left << std::setw(28) << l.term << " time scale " << std::setw(12) << l.timeScale << " s, max step "
          << std::setw(12) << l.maxDeltaT << " s, " << l.treatment << (l.bounds ? " (bounds dt)" : "") << "\n";
    return s.str();
}

std::string runBanner(const Engine& engine, const fs::path& caseDir, const RunStart& start)
{
    const SceneParams& sc = engine.scene();
    const ParticleStore& st = engine.store();
    const FiberLayout& l = sc.fibers.layout;
    const TimeStepPlan& plan = engine.plan();
    std::ostringstream s;
    const std::string version = cli::versionText("fiberDEM");
    const char* wait = std::getenv("OMP_WAIT_POLICY");
    s << version.substr(0, version.size() - 1) << " on " << hostName() << ", " << threadCount() << " thread"
      << (threadCount() > 1 ? "s" : "") << (wait ? std::string(" (OMP_WAIT_POLICY ") + wait + ")" : std::string()) << ", pid "
      << getpid() << ", " << now() << "\n";
    fs::path dir = fs::absolute(caseDir).lexically_normal();
    if (dir.filename().empty()) dir = dir.parent_path();
    s << "fiberDEM: case " << dir.string() << ", scene " << sc.file.string() << "\n";
    // "scene:" lines (not "fibers:": scripts grep the summary's "fiberDEM: fibers: inserted ...").
    s << "fiberDEM: scene: flow " << flowText(sc) << "; fluid mu " << sc.fluid.mu << " Pa s, rho " << sc.fluid.rho << " kg/m3\n";
    s << "fiberDEM: scene: " << st.fibers.size() << " " << toString(sc.fibers.model) << " fibers (" << toString(l.shape) << ", "
      << l.rings << " rings x " << l.spheresPerRing() << " = " << l.sphereCount() << " spheres, equivalent aspect ratio "
      << equivalentAspectRatio(l) << ", length " << l.length() << " m"
      << (sc.fibers.seeding.seeded() ? ", seeded " + toString(sc.fibers.seeding.mode) : std::string(", placed"))
      << (sc.fibers.seeding.inflow ? ", inflow" : "") << "), " << st.spheres.size() << " spheres, " << st.bonds.size()
      << " bonds\n";
    s << "fiberDEM: scene: physics";
    for (const auto& [on, name] : {std::pair{sc.physics.drag, "drag"}, {sc.physics.bonds, "bonds"}, {sc.physics.contacts, "contacts"},
                                   {sc.physics.walls, "walls"}, {sc.physics.periodic, "periodic"}, {sc.fibers.inertia, "inertia"}})
        if (on) s << " " << name;
    s << "\n";
    const long total = plan.steps;
    s << "fiberDEM: time-step plan (scheme " << toString(sc.time.scheme) << "): deltaT " << plan.deltaT << " s ("
      << start.deltaTMode << "), governed by '" << start.governing << "'; " << total << " steps to endTime "
      << sc.time.endTime << " s, a frame every " << start.stepsPerWrite << " steps (writeInterval " << sc.time.writeInterval
      << " s)\n"
      << limitTable(plan);
    s << "fiberDEM: checkpoints in " << checkpointFile(caseDir).string() << ":";
    if (sc.checkpoint.interval > 0.0) s << " every " << sc.checkpoint.interval << " s of simulated time,";
    if (sc.checkpoint.wallInterval > 0.0) s << " every " << sc.checkpoint.wallInterval << " s of wall time,";
    s << " on SIGINT/SIGTERM and at the end\n";
    if (!start.checkpointNote.empty()) s << "fiberDEM: " << start.checkpointNote << "\n";
    if (start.firstStep > 0)
        s << "fiberDEM: continuing from " << checkpointFile(caseDir).string() << " after step " << start.firstStep << " (t = "
          << engine.time() << " s), " << total - start.firstStep << " steps to go\n";
    else
        s << "fiberDEM: starting at t = 0\n";
    return s.str();
}

std::string progressLine(const Engine& engine, long step, long total, double rate, double eta,
                         const std::optional<NozzleBoundary>& boundary)
{
    std::ostringstream s;
    s << "fiberDEM: t = " << engine.time() << " s (" << std::fixed << std::setprecision(1)
      << 100.0 * static_cast<double>(step) / static_cast<double>(total) << " %), " << std::setprecision(0) << rate
      << " steps/s, ETA " << clockText(eta) << std::defaultfloat << std::setprecision(6);
    if (boundary) {
        const FiberBalance& b = boundary->balance();
        s << ", fibers: inserted " << b.inserted << " = inside " << b.inside << " + exited " << b.exited << " + lost " << b.lost;
    }
    return s.str();
}

std::string runSummaryText(const Engine& engine, const RunSummary& sum, const RunStart& start, const fs::path& outDir,
                           const std::optional<NozzleBoundary>& boundary)
{
    const SceneParams& scene = engine.scene();
    std::ostringstream s;
    s << "fiberDEM: done: " << sum.steps << " steps of " << sum.deltaT << " s to t = " << engine.time() << " s";
    if (sum.firstStep > 0) s << " (" << sum.steps - sum.firstStep << " of them after the checkpoint at step " << sum.firstStep << ")";
    s << ", " << sum.frames << " frames in " << (outDir / "fibers.h5").string() << ", wall time " << sum.wallSeconds << " s\n";
    s << "fiberDEM: time-step limits (scheme " << toString(scene.time.scheme) << "):\n" << limitTable(engine.plan());
    s << "fiberDEM: deltaT " << sum.deltaT << " s (" << start.deltaTMode << "), governed by '" << sum.governing << "'";
    if (sum.stats.newtonIterations > 0)
        s << "; Newton iterations per fiber-step "
          << double(sum.stats.newtonIterations) / double(std::max(1L, sum.steps * long(engine.store().fibers.size())))
          << ", Jacobians " << sum.stats.jacobianBuilds << ", fiber steps redone in sub-steps " << sum.stats.substeppedFibers;
    s << "; broken bonds " << sum.stats.brokenBonds << "\n";
    const PhaseTimes& ph = engine.phaseTimes();
    if (ph.total() > 0.0) {
        const double spheres = static_cast<double>(engine.store().spheres.size());
        auto share = [&](const char* name, double t) {
            s << " " << name << " " << std::setprecision(3) << t << " s (" << std::setprecision(2) << 100.0 * t / ph.total() << " %)";
        };
        s << "fiberDEM: profile of the steps (" << std::setprecision(4) << ph.total() << " s):";
        share("neighbours", ph.neighbors);
        share("flow+drag", ph.flow);
        share("contact loads", ph.loads);
        share("motion", ph.motion);
        share("bookkeeping", ph.bookkeeping);
        if (ph.boundary > 0.0) share("inflow+outflow", ph.boundary);
        const long steps = sum.steps - sum.firstStep;
        if (steps > 0 && spheres > 0.0)
            s << "; " << std::setprecision(3) << 1e9 * ph.total() / (static_cast<double>(steps) * spheres)
              << " ns per sphere-step (" << engine.store().spheres.size() << " spheres at the end)";
        s << std::setprecision(6) << "\n";
    }
    {
        // Memory: the DEM's arrays by owner (capacities at the end) against the process's peak resident set,
        // which also holds the flow's mesh and sampler, the nozzle boundary and the output buffers.
        const MemoryUse m = engine.memoryUse();
        const double spheres = static_cast<double>(std::max<std::size_t>(1, engine.store().spheres.size()));
        const auto perSphere = [&](std::size_t bytes) { return static_cast<double>(bytes) / spheres; };
        rusage u{};
        getrusage(RUSAGE_SELF, &u);
        s << std::setprecision(4) << "fiberDEM: memory: peak resident " << static_cast<double>(u.ru_maxrss) / 1024.0
          << " MB; the DEM's arrays " << static_cast<double>(m.total()) / 1048576.0 << " MB = " << std::setprecision(3)
          << perSphere(m.total()) << " B per sphere at the end (store " << perSphere(m.store) << ", engine "
          << perSphere(m.engine) << ", contact candidates " << perSphere(m.candidates) << ", contact law " << perSphere(m.law)
          << ")" << std::setprecision(6) << "\n";
    }
    if (boundary) {
        const FiberBalance& b = boundary->balance();
        s << "fiberDEM: fibers: inserted " << b.inserted << " = inside " << b.inside << " + exited " << b.exited << " + lost "
          << b.lost << (b.inserted == b.inside + b.exited + b.lost ? " (balanced)" : " (UNBALANCED)");
        if (boundary->inflowRate() > 0.0) s << "; inflow " << boundary->inflowRate() << " fibers/s";
        s << "; exits in " << (outDir / "exits.csv").string() << ", balance in " << (outDir / "balance.csv").string() << "\n";
    }
    if (scene.physics.contacts || scene.physics.walls) {
        const ContactStats& c = engine.contactStats();
        s << "fiberDEM: contacts: " << c.neighborBuilds << " neighbour-list builds";
        if (c.neighborAdditions > 0) s << " (and " << c.neighborAdditions << " additions of entering fibers)";
        s << ", " << c.touchingPairs
          << " touching sphere pairs and " << c.wallContacts << " wall contacts at the end, largest overlap "
          << c.largestOverlap / scene.fibers.layout.sphereDiameter << " sphere diameters (limit contacts/maxOverlap "
          << scene.contacts.maxOverlap << ")\n";
        const auto& why = engine.listBuildCauses();
        const auto by = [&](StaleCause cause) { return why[static_cast<std::size_t>(cause)]; };
        s << "fiberDEM: list builds of this process by cause: " << by(StaleCause::strain) << " the flow's strain, "
          << by(StaleCause::motion) << " motion relative to the flow, " << by(StaleCause::meshWall) << " near the mesh wall, "
          << by(StaleCause::unbuilt) << " no lists (first build, reordering)\n";
        if (const Engine::SortStats& sorted = engine.sortStats(); scene.contacts.sortInterval > 0)
            s << "fiberDEM: spatial sorts of this process (every " << scene.contacts.sortInterval
              << " steps, contacts/sortInterval): " << sorted.sorts << " changed the order, "
              << sorted.seconds << " s\n";
        s << "fiberDEM: " << engine.contactLaw()->summary(scene.fibers.layout.sphereDiameter);
        if (c.wideRebuilds > 0) s << "; " << c.wideRebuilds << " lists rebuilt with a wider skin for a step that outran them";
        if (c.substeppedSteps > 0)
            s << "; " << c.substeppedSteps << " steps redone in parts (constraints not converged in one; at most "
              << c.largestParts << " parts)";
        s << "\n";
    }
    return s.str();
}

} // namespace fnz::dem
