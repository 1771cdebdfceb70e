// Checkpoints and restart (issue 7): an engine saved mid-run and loaded into a new engine of the same
// scene continues bit for bit like the uninterrupted one (rigid and elastic suspensions with contact
// histories, walls and periodic images, implicit fibers with their Jacobians, inertial fibers); runCase
// interrupted and rerun writes the same frames, exits and balance as one uninterrupted run; a finished run
// extended by raising endTime (or with another writeInterval) continues from its final checkpoint
// (issue 13, item 1); checkpoints of another scene, corrupt checkpoints and -fresh.
#include "CaseRunner.h"
#include "DemTestSupport.h"
#include "Dictionary.h"
#include "FiberFile.h"
#include "FrameComparison.h"
#include "InputError.h"
#include "NozzleTestSupport.h"
#include "Parallel.h"
#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using Catch::Contains;
using namespace fnz::test;
using Eigen::Vector3d;
namespace fs = std::filesystem;
namespace dem = fnz::dem;

namespace {

// A sheared suspension between walls, periodic in x and y (the shear cell of foam-cases/shearCell, small).
std::string cell(const std::string& fibers, const std::string& time, double endTime, double fraction = 0.15,
                 double shearRate = 10.0, const std::string& contacts = "")
{
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate " << shearRate << "; }\nfluid { mu 1000; rho 0; }\n"
      << "fibers { " << fibers << " volumeFraction " << fraction << "; seed 7; }\n"
      << "domain { min (0 0 -4e-05); max (1e-04 1e-04 4e-05); }\n"
      << "contacts { youngsModulus 1e9; maxOverlap 0.3; friction 0.5; " << contacts << " }\n"
      << "time { endTime " << endTime << "; writeInterval " << endTime / 4 << "; deltaT auto; " << time << " }\n"
      << "physics { contacts on; walls on; periodic on; }\n";
    return s.str();
}

// Every array of the store, compared exactly.
void requireSameState(const dem::Engine& a, const dem::Engine& b)
{
    const dem::ParticleStore &x = a.store(), &y = b.store();
    CHECK(a.stepIndex() == b.stepIndex());
    CHECK(a.time() == b.time());
    CHECK(x.spheres.x == y.spheres.x);
    CHECK(x.spheres.v == y.spheres.v);
    CHECK(x.spheres.omega == y.spheres.omega);
    bool sameQ = x.spheres.q.size() == y.spheres.q.size();
    for (std::size_t k = 0; sameQ && k < x.spheres.q.size(); ++k) sameQ = x.spheres.q[k].coeffs() == y.spheres.q[k].coeffs();
    CHECK(sameQ);
    CHECK(x.fibers.id == y.fibers.id);
    CHECK(x.fibers.centroid == y.fibers.centroid);
    CHECK(x.fibers.p == y.fibers.p);
    CHECK(x.fibers.V == y.fibers.V);
    CHECK(x.fibers.Omega == y.fibers.Omega);
    CHECK(x.fibers.contactEvents == y.fibers.contactEvents);
    CHECK(x.fibers.maxContactForce == y.fibers.maxContactForce);
    CHECK(x.bonds.broken == y.bonds.broken);
    CHECK(a.contactForce() == b.contactForce());
    CHECK(a.contactStats().neighborBuilds == b.contactStats().neighborBuilds);
    CHECK(a.stats().jacobianBuilds == b.stats().jacobianBuilds);
    CHECK(a.stats().newtonIterations == b.stats().newtonIterations);
}

// Runs the scene uninterrupted, and again saved after `stop` steps into a file and continued in a new
// engine; both must agree exactly at the end. The run must really exercise what the checkpoint carries.
// Returns the resumed engine's spatial sorts that changed the order.
long requireBitForBitRestart(const std::string& text, double stopFraction, int threadsAfter = 1)
{
    TempDir dir("dem-restart");
    const dem::SceneParams scene = sceneFromText(text);
    dem::Engine whole(scene);
    const long total = whole.plan().steps, stop = std::lround(stopFraction * static_cast<double>(total));
    INFO("steps " << total << ", saved after " << stop);
    REQUIRE(total >= 20);
    dem::Engine first(scene);
    for (long n = 0; n < stop; ++n) first.step();
    // Touching pairs with tangential history at the checkpoint, and neighbour lists rebuilt after it.
    CHECK(first.contactStats().touchingPairs > 0);
    const long buildsAtStop = first.contactStats().neighborBuilds;
    dem::StateWriter state;
    first.saveState(state);
    state.save(dir / "checkpoint");

    for (long n = 0; n < total; ++n) whole.step();
    CHECK(whole.contactStats().neighborBuilds > buildsAtStop);

    dem::setThreadCount(threadsAfter);
    dem::Engine resumed(scene);
    resumed.loadState(dem::StateReader(dir / "checkpoint"));
    CHECK(resumed.stepIndex() == stop);
    for (long n = stop; n < total; ++n) resumed.step();
    dem::setThreadCount(1);
    requireSameState(whole, resumed);
    return resumed.sortStats().sorts;
}

// The inflow test's scene (testNozzleCase), shorter: fibers are inserted (random numbers of the inflow),
// leave through the outlet (exits.csv) and touch the wall; seeded in the z range `region` of the pipe.
std::string inflowScene(const std::string& endTime, const std::string& region)
{
    return "flow { type foam; }\n"
           "fibers { model rigid; layout chain; aspectRatio 5.67; diameter 20e-6; volumeFraction 0.05; seed 3; inflow on;\n"
           "         region " + region + "; }\n"
           "time { endTime " + endTime + "; writeInterval 0.003; deltaT auto; scheme midpoint; maxStrainPerStep 0.05; }\n"
           "fluid { mu 1000; rho 0; }\nphysics { contacts on; walls on; }\ncontacts { youngsModulus 1e8; maxOverlap 0.5; }\n";
}

// runCase stopped after each of `stops` (as a signal would stop it) and rerun until it completes.
void runInterrupted(const fs::path& c, const std::vector<long>& stops, std::ostringstream& log)
{
    for (long stop : stops) {
        dem::RunOptions o;
        o.stopAfterStep = stop;
        CHECK_THROWS_AS(dem::runCase(c, log, o), dem::Interrupted);
        CHECK(fs::exists(dem::checkpointFile(c)));
    }
    dem::runCase(c, log, dem::RunOptions{});
}

// A saved checkpoint with value `index` (counted in values of type T) of entry `name` replaced, its
// checksum recomputed: the layout of dem/engine/StateArchive.cpp (magic; blocks of u32 name length, name,
// u64 element size, u64 count, bytes; FNV-1a 64 of everything before it), decoded here independently.
template <class T> std::string patchedCheckpoint(const std::string& file, const std::string& name, std::size_t index, T value)
{
    std::string bytes = readText(file);
    const std::size_t end = bytes.size() - 8;
    for (std::size_t at = 8; at < end;) {
        std::uint32_t length = 0;
        std::uint64_t elementSize = 0, count = 0;
        std::memcpy(&length, bytes.data() + at, 4);
        const std::string blockName = bytes.substr(at + 4, length);
        std::memcpy(&elementSize, bytes.data() + at + 4 + length, 8);
        std::memcpy(&count, bytes.data() + at + 12 + length, 8);
        at += 20 + length;
        if (blockName == name) {
            REQUIRE((index + 1) * sizeof(T) <= elementSize * count);
            std::memcpy(bytes.data() + at + index * sizeof(T), &value, sizeof value);
            std::uint64_t h = 0xcbf29ce484222325ull;
            for (std::size_t k = 0; k < end; ++k) h = (h ^ static_cast<unsigned char>(bytes[k])) * 0x100000001b3ull;
            std::memcpy(bytes.data() + end, &h, 8);
            return bytes;
        }
        at += elementSize * count;
    }
    FAIL("no entry " << name << " in the checkpoint");
    return {};
}

} // namespace

TEST_CASE("a rigid suspension continues bit for bit from a checkpoint", "[dem][restart]")
{
    // rk4 rigid fibers, contacts with friction (tangential histories), walls and periodic images.
    requireBitForBitRestart(cell("model rigid; aspectRatio 5.67;", "", 0.02), 0.37);
}

TEST_CASE("elastic and inertial suspensions continue bit for bit from a checkpoint", "[dem][restart]")
{
    SECTION("implicit elastic fibers (bdf2): integrator history and cached Jacobians")
    {
        // Sheared faster than the others (strain 0.4), so that fibers touch within the few steps this
        // costlier scheme can afford.
        requireBitForBitRestart(cell("model elastic; aspectRatio 5.67;", "scheme bdf2;", 0.004, 0.15, 100.0), 0.6);
    }
    SECTION("inertial rigid fibers (exponentialMidpoint): rigid-body velocities")
    {
        requireBitForBitRestart(cell("model rigid; aspectRatio 5.67; inertia on; density 1800;", "scheme exponentialMidpoint;", 0.02),
                                0.5);
    }
    SECTION("saved at one thread, continued at two")
    {
        requireBitForBitRestart(cell("model rigid; aspectRatio 5.67;", "", 0.02), 0.37, 2);
    }
    SECTION("spatial sorts every 3 steps, before and after the checkpoint")
    {
        CHECK(requireBitForBitRestart(cell("model rigid; aspectRatio 5.67;", "", 0.02, 0.15, 10.0, "sortInterval 3;"), 0.37) > 0);
    }
}

TEST_CASE("an interrupted fiberDEM run rerun writes the frames of an uninterrupted one", "[dem][restart][output]")
{
    TempDir dir("dem-restart-case");
    const std::string text = cell("model rigid; aspectRatio 5.67;", "", 0.02);
    const fs::path whole = dir / "whole", cut = dir / "cut";
    writeText(whole / "constant/fiberCloudProperties", text);
    writeText(cut / "constant/fiberCloudProperties", text);
    std::ostringstream log;
    const dem::RunSummary sum = dem::runCase(whole, log, dem::RunOptions{});
    CHECK(fs::exists(dem::checkpointFile(whole))); // a complete run keeps its final state
    // Stops between frames and on a frame, as SIGINT/SIGTERM would stop the run.
    const long perFrame = sum.steps / 4;
    std::ostringstream cutLog;
    runInterrupted(cut, {perFrame / 2 + 1, 2 * perFrame}, cutLog);
    CHECK_THAT(cutLog.str(), Contains("continuing from"));
    CHECK(fs::exists(dem::checkpointFile(cut)));
    requireSameFrames(allFrames(cut), allFrames(whole));
    // The frame files of the frames after each checkpoint were replaced, none is left over.
    std::size_t frameFiles = 0;
    for (const auto& e : fs::directory_iterator(cut / "dem/frames")) frameFiles += e.is_regular_file() ? 1 : 0;
    CHECK(frameFiles == allFrames(cut).size());
    // The ParaView companion lists every frame twice (spheres and fiber axes).
    const std::string xmf = readText(cut / "dem/fibers.xmf");
    std::size_t times = 0;
    for (std::size_t at = xmf.find("<Time "); at != std::string::npos; at = xmf.find("<Time ", at + 1)) ++times;
    CHECK(times == 2 * allFrames(cut).size());
}

TEST_CASE("checkpoints of another scene, corrupt checkpoints and -fresh", "[dem][restart][errors]")
{
    TempDir dir("dem-restart-errors");
    const fs::path c = dir / "case";
    const std::string text = cell("model rigid; aspectRatio 5.67;", "", 0.01);
    writeText(c / "constant/fiberCloudProperties", text);
    std::ostringstream log;
    dem::RunOptions stop;
    stop.stopAfterStep = 10;

    SECTION("a changed scene starts over, saying why")
    {
        CHECK_THROWS_AS(dem::runCase(c, log, stop), dem::Interrupted);
        std::string changed = text;
        changed.replace(changed.find("mu 1000"), 7, "mu 2000");
        writeText(c / "constant/fiberCloudProperties", changed);
        std::ostringstream again;
        const dem::RunSummary sum = dem::runCase(c, again, dem::RunOptions{});
        CHECK_THAT(again.str(), Contains("is for a different scene (changed: fluid/mu 2000 (was 1000)): starting from t = 0"));
        CHECK(sum.firstStep == 0);
    }
    SECTION("an added entry that alters the physics starts over, naming it")
    {
        CHECK_THROWS_AS(dem::runCase(c, log, stop), dem::Interrupted);
        std::string changed = text;
        changed.replace(changed.find("friction 0.5;"), 13, "friction 0.5; rollingFriction 0.1;");
        writeText(c / "constant/fiberCloudProperties", changed);
        std::ostringstream again;
        CHECK(dem::runCase(c, again, dem::RunOptions{}).firstStep == 0);
        CHECK_THAT(again.str(), Contains("changed: contacts/rollingFriction 0.1 (was 0)"));
    }
    SECTION("a step entry that changes the step starts over, naming it and both steps")
    {
        CHECK_THROWS_AS(dem::runCase(c, log, stop), dem::Interrupted);
        const double autoStep = dem::Engine(sceneFromText(text)).deltaT();
        const std::string half = fnz::foam::formatNumber(autoStep / 2);
        std::string changed = text;
        changed.replace(changed.find("deltaT auto;"), 12, "deltaT " + half + ";");
        writeText(c / "constant/fiberCloudProperties", changed);
        std::ostringstream again;
        CHECK(dem::runCase(c, again, dem::RunOptions{}).firstStep == 0);
        CHECK_THAT(again.str(), Contains("was written with deltaT " + fnz::foam::formatNumber(autoStep) + " s, the scene now plans " +
                                         half + " s") &&
                                    Contains("time/deltaT " + half + " (was auto)") && Contains("starting from t = 0"));
    }
    SECTION("endTime lowered below the checkpoint starts over")
    {
        dem::RunOptions later;
        later.stopAfterStep = 100;
        CHECK_THROWS_AS(dem::runCase(c, log, later), dem::Interrupted);
        // With another writeInterval too, so that the fresh run's auto step differs from the checkpoint's.
        std::string changed = text;
        changed.replace(changed.find("endTime 0.01;"), 13, "endTime 0.005;");
        const std::size_t wi = changed.find("writeInterval ") + 14;
        changed.replace(wi, changed.find(';', wi) - wi, "0.0007");
        writeText(c / "constant/fiberCloudProperties", changed);
        std::ostringstream again;
        const dem::Engine planned(sceneFromText(changed));
        REQUIRE(planned.plan().steps < 100);
        REQUIRE(planned.deltaT() != dem::Engine(sceneFromText(text)).deltaT());
        const dem::RunSummary sum = dem::runCase(c, again, dem::RunOptions{});
        CHECK(sum.firstStep == 0);
        CHECK(sum.deltaT == planned.deltaT());
        CHECK_THAT(again.str(), Contains("beyond time/endTime 0.005 s: starting from t = 0") && Contains(" s (auto), governed by"));
    }
    SECTION("changed checkpoint settings do not invalidate the checkpoint")
    {
        CHECK_THROWS_AS(dem::runCase(c, log, stop), dem::Interrupted);
        writeText(c / "constant/fiberCloudProperties", text + "checkpoint { interval 0.002; wallInterval 0; }\n");
        const dem::RunSummary sum = dem::runCase(c, log, dem::RunOptions{});
        CHECK(sum.firstStep == 10);
    }
    SECTION("a truncated checkpoint is refused naming the file, and nothing is overwritten")
    {
        CHECK_THROWS_AS(dem::runCase(c, log, stop), dem::Interrupted);
        const fs::path ck = dem::checkpointFile(c);
        fs::resize_file(ck, fs::file_size(ck) / 2);
        const std::string before = readText(c / "dem/fibers.h5");
        try {
            dem::runCase(c, log, dem::RunOptions{});
            FAIL("a truncated checkpoint was accepted");
        } catch (const fnz::InputError& e) {
            CHECK_THAT(e.what(), Contains(ck.string()) && Contains("truncated or corrupt"));
        }
        CHECK(readText(c / "dem/fibers.h5") == before);
    }
    SECTION("-fresh removes the checkpoint and starts at t = 0")
    {
        CHECK_THROWS_AS(dem::runCase(c, log, stop), dem::Interrupted);
        dem::RunOptions fresh;
        fresh.fresh = true;
        const dem::RunSummary sum = dem::runCase(c, log, fresh);
        CHECK(sum.firstStep == 0);
        CHECK(sum.steps > 10);
    }
    SECTION("a finished run rerun unchanged does nothing; -fresh runs it again")
    {
        const dem::RunSummary whole = dem::runCase(c, log, dem::RunOptions{});
        const std::string frames = readText(c / "dem/fibers.h5");
        std::ostringstream again;
        const dem::RunSummary none = dem::runCase(c, again, dem::RunOptions{});
        CHECK(none.firstStep == whole.steps);
        CHECK(none.steps == whole.steps);
        CHECK(none.frames == whole.frames);
        CHECK_THAT(again.str(), Contains("fiberDEM: done: the run is complete") && Contains("nothing to do"));
        CHECK(readText(c / "dem/fibers.h5") == frames);
        dem::RunOptions fresh;
        fresh.fresh = true;
        std::ostringstream freshLog;
        CHECK(dem::runCase(c, freshLog, fresh).firstStep == 0);
        CHECK_THAT(freshLog.str(), Contains("starting at t = 0"));
    }
}

TEST_CASE("checkpoints with values a step cannot use are refused naming the sphere and the value", "[dem][restart][errors]")
{
    // Found by the checkpoint fuzz harness (tests/fuzz/RESULTS.md): a sphere loaded 1e230 m away made the
    // first step's neighbour grid convert its cell count to int (undefined behaviour).
    TempDir dir("dem-restart-values");
    const std::string text = cell("model rigid; aspectRatio 5.67;", "", 0.004);
    const dem::SceneParams scene = sceneFromText(text);
    const fs::path ck = dir / "checkpoint";
    {
        dem::Engine first(scene);
        for (int n = 0; n < 3; ++n) first.step();
        dem::StateWriter out;
        first.saveState(out);
        out.save(ck);
    }
    const double radius = dem::Engine(scene).store().spheres.radius[0];
    REQUIRE(radius > 0.0);
    const auto load = [&](dem::Engine& engine, const std::string& name, std::size_t index, double value) {
        engine.loadState(dem::StateReader(ck, patchedCheckpoint(ck, name, index, value)));
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto refused = [&](const std::string& name, std::size_t index, double value, const std::string& what) {
        INFO(name << "[" << index << "] = " << value);
        dem::Engine resumed(scene);
        try {
            load(resumed, name, index, value);
            FAIL_CHECK("accepted");
        } catch (const fnz::InputError& e) {
            CHECK_THAT(e.what(), Contains(ck.string()) && Contains(what));
        }
    };
    std::vector<Vector3d> x;
    dem::StateReader(ck).get("engine/sphere/x", x);
    {
        // Sphere 4's z replaced by its own value (the patch itself): loads and steps.
        dem::Engine resumed(scene);
        load(resumed, "engine/sphere/x", 14, x[4].z());
        CHECK_NOTHROW(resumed.step());
        CHECK(resumed.stepIndex() == 4);
    }
    {
        // Far from its fiber but within 1e8 sphere diameters: loaded (the step's watchdog judges it).
        dem::Engine resumed(scene);
        CHECK_NOTHROW(load(resumed, "engine/sphere/x", 14, 2.0 * radius * 1e8 * 0.99));
    }
    // Sphere 4's z (value 14 of the positions): 1e230 m, just beyond 1e8 sphere diameters on either side, NaN.
    refused("engine/sphere/x", 14, 1e230, "sphere 4 is more than");
    refused("engine/sphere/x", 14, 2.0 * radius * 1e8 * 1.01, "sphere 4 is more than");
    refused("engine/sphere/x", 14, -2.0 * radius * 1e8 * 1.01, "(1e+08 sphere diameters) from the origin");
    refused("engine/sphere/x", 14, nan, "sphere 4 has a non-finite x");
    refused("engine/sphere/v", 3, std::numeric_limits<double>::infinity(), "sphere 1 has a non-finite v");
    refused("engine/Sp", 7, nan, "sphere 7 has a non-finite Sp");
    refused("engine/fiber/centroid", 2, nan, "fiber 0 has a non-finite centroid");
    refused("engine/sphere/radius", 2, 1.5 * radius, "sphere 2 has radius");
    refused("engine/sphere/mass", 0, 0.0, "the scene's fibers are made of spheres of");
    // The last spatial sort's step after the checkpoint's own step 3, or before "never" (-1).
    for (const long step : {4L, -2L}) {
        dem::Engine sorted(scene);
        CHECK_THROWS_WITH(sorted.loadState(dem::StateReader(ck, patchedCheckpoint(ck, "engine/lastSortStep", 0, step))),
                          Contains(ck.string()) && Contains("entry 'engine/lastSortStep' " + std::to_string(step) +
                                                            " is not a step up to the checkpoint's 3"));
    }
    // A fiber's first sphere near INT_MAX: its range's end is not summed in int (signed overflow).
    dem::Engine resumed(scene);
    CHECK_THROWS_WITH(resumed.loadState(dem::StateReader(ck, patchedCheckpoint(ck, "engine/fiber/firstSphere", 0,
                                                                                std::numeric_limits<int>::max() - 10))),
                      Contains("fiber 0 refers to spheres or bonds beyond those stored"));
    // Fibers other than the scene's (found by the fuzz harness: rings of 0 spheres divided by zero in the
    // fiber observables of the first step).
    const auto refusedFiber = [&](const std::string& name, int value) {
        INFO(name << "[1] = " << value);
        dem::Engine other(scene);
        CHECK_THROWS_WITH(other.loadState(dem::StateReader(ck, patchedCheckpoint(ck, name, 1, value))),
                          Contains(ck.string()) && Contains("fiber 1 has ") && Contains(", the scene's fibers "));
    };
    const dem::Engine fresh(scene);
    const dem::FiberArrays& fibers = fresh.store().fibers;
    REQUIRE(fibers.size() >= 2);
    refusedFiber("engine/fiber/spheresPerRing", 0);
    refusedFiber("engine/fiber/spheresPerRing", fibers.spheresPerRing[1] + 1);
    refusedFiber("engine/fiber/sphereCount", fibers.sphereCount[1] - 1);
    REQUIRE_FALSE(fresh.store().bonds.truss);
    dem::Engine truss(scene);
    CHECK_THROWS_WITH(truss.loadState(dem::StateReader(ck, patchedCheckpoint(ck, "engine/bond/truss", 0, true))),
                      Contains("entry 'engine/bond/truss' does not match the scene's bond type"));
    // A flag's byte other than 0 or 1 (reading it as a bool would be undefined).
    dem::Engine flag(scene);
    CHECK_THROWS_WITH(flag.loadState(dem::StateReader(ck, patchedCheckpoint(ck, "engine/bond/truss", 0, static_cast<unsigned char>(2)))),
                      Contains(ck.string()) && Contains("entry 'engine/bond/truss' holds the byte 2, expected 0 or 1"));
}

TEST_CASE("an interrupted nozzle run with inflow continues with the same exits and balance", "[dem][foam][restart]")
{
    TempDir tmp("dem-restart-nozzle");
    const fs::path whole = pipeCase(tmp), cut = tmp / "cut";
    fs::copy(whole, cut, fs::copy_options::recursive);
    const std::string scene = inflowScene("0.03", "(1e-3 2e-3)");
    writeScene(whole, scene);
    writeScene(cut, scene);
    std::ostringstream log;
    const dem::RunSummary sum = dem::runCase(whole, log, dem::RunOptions{});
    const std::string exits = readText(whole / "dem/exits.csv");
    REQUIRE(std::count(exits.begin(), exits.end(), '\n') > 1); // fibers did leave
    // Stopped at a third and in the step of the first exit (fibers just removed: the contact lists are
    // due for a rebuild and carry their histories).
    const std::string firstExit = exits.substr(exits.find('\n') + 1);
    const long exitStep = std::lround(std::stod(firstExit.substr(0, firstExit.find(','))) / sum.deltaT);
    INFO("first exit in step " << exitStep << " of " << sum.steps);
    REQUIRE(exitStep > sum.steps / 3);
    runInterrupted(cut, {sum.steps / 3, exitStep}, log);
    CHECK(readText(cut / "dem/exits.csv") == exits);
    CHECK(readText(cut / "dem/balance.csv") == readText(whole / "dem/balance.csv"));
    requireSameFrames(allFrames(cut), allFrames(whole));
}

TEST_CASE("a finished nozzle run extended to twice its endTime equals one run to twice the endTime",
          "[dem][foam][restart][extend]")
{
    TempDir tmp("dem-extend-nozzle");
    const fs::path whole = pipeCase(tmp), cut = tmp / "cut";
    fs::copy(whole, cut, fs::copy_options::recursive);
    // The inflow scene, seeded nearer the outlet. T = 0.0155 s is off the frame grid (writeInterval 0.003 s),
    // so the run to T ends with an extra frame that a run to 2T does not have.
    auto scene = [](const std::string& endTime) { return inflowScene(endTime, "(0.5e-3 1.5e-3)"); };
    writeScene(whole, scene("0.031"));
    writeScene(cut, scene("0.0155"));
    std::ostringstream log;
    const dem::RunSummary longRun = dem::runCase(whole, log, dem::RunOptions{});
    const dem::RunSummary half = dem::runCase(cut, log, dem::RunOptions{});
    INFO("steps " << half.steps << " and " << longRun.steps << " of " << half.deltaT << " s");
    REQUIRE(half.deltaT == longRun.deltaT);
    REQUIRE(half.steps % std::lround(0.003 / half.deltaT) != 0); // the end frame is off the grid
    // Fibers left before and after T (exits.csv: a header and a row per exit).
    const std::string exits = readText(whole / "dem/exits.csv"), halfExits = readText(cut / "dem/exits.csv");
    const auto rows = [](const std::string& t) { return std::count(t.begin(), t.end(), '\n') - 1; };
    INFO("exits " << rows(halfExits) << " by T, " << rows(exits) << " by 2T");
    REQUIRE(rows(halfExits) > 0);
    REQUIRE(rows(exits) > rows(halfExits));

    writeScene(cut, scene("0.031"));
    std::ostringstream extendLog;
    // The case spelled another way (as `-case .` and `-case /its/path` are): the same scene, whose flow is
    // the case's own.
    const fs::path spelled = cut / ".";
    const dem::RunSummary extended = dem::runCase(spelled, extendLog, dem::RunOptions{});
    INFO(extendLog.str());
    CHECK_THAT(extendLog.str(), Contains("changed since " + dem::checkpointFile(spelled).string() + ": time/endTime 0.031 (was 0.0155)") &&
                                    Contains("continuing from " + dem::checkpointFile(spelled).string() + " after step " +
                                             std::to_string(half.steps)));
    CHECK(extended.firstStep == half.steps);
    CHECK(extended.steps == longRun.steps);
    CHECK(readText(cut / "dem/exits.csv") == exits);
    CHECK(readText(cut / "dem/balance.csv") == readText(whole / "dem/balance.csv"));
    requireSameFrames(allFrames(cut), allFrames(whole));
}

TEST_CASE("a finished run continued with another writeInterval keeps its step and writes the new frames",
          "[dem][restart][extend]")
{
    TempDir tmp("dem-extend-write");
    const fs::path cut = tmp / "cut", ref = tmp / "ref";
    // Auto step, rounded to whole steps per writeInterval: 0.005 s in the first part, 0.0075 s after it.
    auto scene = [](const std::string& endTime, const std::string& writeInterval) {
        return "flow { type simpleShear; shearRate 10; }\nfluid { mu 1000; rho 0; }\n"
               "fibers { model rigid; aspectRatio 5.67; volumeFraction 0.15; seed 7; }\n"
               "domain { min (0 0 -4e-05); max (1e-04 1e-04 4e-05); }\n"
               "contacts { youngsModulus 1e9; maxOverlap 0.3; friction 0.5; }\n"
               "time { endTime " + endTime + "; writeInterval " + writeInterval + "; deltaT auto; }\n"
               "physics { contacts on; walls on; periodic on; }\n";
    };
    writeText(cut / "constant/fiberCloudProperties", scene("0.02", "0.005"));
    std::ostringstream log;
    const dem::RunSummary part = dem::runCase(cut, log, dem::RunOptions{});
    const std::vector<fnz::io::FiberFrame> before = allFrames(cut);
    const std::string second = scene("0.04", "0.0075");
    writeText(cut / "constant/fiberCloudProperties", second);
    std::ostringstream extendLog;
    const dem::RunSummary extended = dem::runCase(cut, extendLog, dem::RunOptions{});
    INFO(extendLog.str());
    CHECK(extended.firstStep == part.steps);
    CHECK(extended.deltaT == part.deltaT);
    CHECK_THAT(extendLog.str(), Contains("auto, kept from the checkpoint") && Contains("time/writeInterval 0.0075 (was 0.005)"));
    // The reference: one run with that step given and the new writeInterval from t = 0.
    std::string given = second;
    given.replace(given.find("deltaT auto;"), 12, "deltaT " + fnz::foam::formatNumber(part.deltaT) + ";");
    writeText(ref / "constant/fiberCloudProperties", given);
    dem::runCase(ref, log, dem::RunOptions{});
    const std::vector<fnz::io::FiberFrame> got = allFrames(cut), reference = allFrames(ref);
    // Frames up to T are the first part's, the later ones the reference's frames after T.
    std::vector<fnz::io::FiberFrame> expected(before.begin(), before.end());
    for (const fnz::io::FiberFrame& f : reference)
        if (f.step > part.steps) expected.push_back(f);
    REQUIRE(expected.size() > before.size() + 1);
    requireSameFrames(got, expected);
}

TEST_CASE("a streamed checkpoint is the in-memory one byte for byte, and an abandoned one leaves nothing", "[dem][restart]")
{
    // Blocks larger than the 1 MiB write buffer, small ones around them, and text.
    TempDir dir("demStreamedCheckpoint");
    std::vector<Vector3d> big(100000);
    for (std::size_t k = 0; k < big.size(); ++k) big[k] = Vector3d(double(k), -0.5 * double(k), 1e-3 * double(k));
    const std::vector<int> small{1, 2, 3};
    auto fill = [&](dem::StateWriter& out) {
        out.putText("run/scene", "a scene");
        out.put("small", small);
        out.put("big", big);
        out.putValue("time", 0.25);
        out.put("empty", std::vector<double>{});
    };
    dem::StateWriter memory;
    fill(memory);
    memory.save(dir / "memory");
    {
        dem::StateWriter streamed(dir / "streamed");
        fill(streamed);
        CHECK(streamed.bytes() == memory.bytes());
        streamed.commit();
    }
    CHECK(readText(dir / "streamed") == readText(dir / "memory"));
    const dem::StateReader in(dir / "streamed");
    std::vector<Vector3d> back;
    in.get("big", back);
    CHECK(back == big);
    {
        dem::StateWriter abandoned(dir / "abandoned"); // e.g. an exception while the engine saved its state
        fill(abandoned);
    }
    CHECK(!fs::exists(dir / "abandoned"));
    CHECK(!fs::exists(dir / "abandoned.tmp"));
    dem::StateWriter twice(dir / "twice");
    twice.commit();
    CHECK_THROWS_WITH(twice.commit(), Contains("not streamed"));
}
