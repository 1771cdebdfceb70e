// Interrupted runs (issue 7, "no corrupt output"; issue 14, item 4): fiberDEM is killed with SIGKILL, SIGTERM
// or SIGINT at random moments of a run that writes a frame every step; every HDF5 file it leaves must then
// be read by h5dump, and every frame the index lists by the project's reader (FiberFileReader).
#include "FiberFile.h"
#include "FrameComparison.h"
#include "InputError.h"
#include "ReliabilityCases.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <functional>
#include <filesystem>
#include <random>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace fnz::test;

// Starts fiberDEM -case dir (output to dir/log) with default signal dispositions, waits until `ready`
// returns true (polled every 10 ms, at most 120 s), sends `signal`, and returns the wait status.
int runAndKillWhen(const fs::path& dir, int signal, const std::function<bool()>& ready)
{
    const std::string exe = (binDir() / "fiberDEM").string(), caseDir = dir.string(), log = (dir / "log").string();
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            ::dup2(fd, 1);
            ::dup2(fd, 2);
        }
        ::signal(SIGINT, SIG_DFL);
        ::signal(SIGTERM, SIG_DFL);
        ::execl(exe.c_str(), exe.c_str(), "-case", caseDir.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    const auto start = std::chrono::steady_clock::now();
    while (!ready() && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::kill(pid, signal);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
}

// The same after a fixed delay.
int runAndKill(const fs::path& dir, int signal, std::chrono::milliseconds delay)
{
    const auto at = std::chrono::steady_clock::now() + delay;
    return runAndKillWhen(dir, signal, [at] { return std::chrono::steady_clock::now() >= at; });
}

// A frame per step (the automatic step is 1e-3 s) of a run far longer than any kill delay.
std::string longScene() { return shortFiberScene(100.0, 1e-3); }

struct KillOutcome {
    int status = 0;
    std::size_t frames = 0;  // frames the index lists, 0 when there is none
    std::size_t dumped = 0;  // HDF5 files read by h5dump
};

// The number of a frame file "frames/000123.h5", or -1 for other files.
long frameNumber(const fs::path& p)
{
    const std::string n = p.filename().string();
    if (p.parent_path().filename() != "frames" || n.size() != 9 || n.substr(6) != ".h5") return -1;
    return std::stol(n.substr(0, 6));
}

// A killed run's output: every frame the index lists reads back through the project's reader, complete and
// consistent; and HDF5's own tool, h5dump, reads every HDF5 file the kill could have been writing: the index
// fibers.h5, any "*.part<pid>" copy of a publish cut short, and every frame file from the last two the index
// lists on (those written around the kill; the frames before them were published whole long before and are
// read by the reader).
KillOutcome check(const fs::path& c, int status)
{
    KillOutcome o;
    o.status = status;
    const fs::path dem = c / "dem", h5 = dem / "fibers.h5";
    if (fs::exists(h5)) {
        const fnz::io::FiberFileReader reader(h5); // throws (fails the test) if the index does not read
        o.frames = reader.frameCount();
        double previous = -1.0;
        for (std::size_t k = 0; k < reader.frameCount(); ++k) {
            const fnz::io::FiberFrame f = reader.frame(k, true);
            CHECK(f.time > previous);
            previous = f.time;
            REQUIRE(f.fiberId.size() == 1);
            // The fiber's spheres, their velocities and radii are all there and finite.
            CHECK(f.position.size() == static_cast<std::size_t>(f.sphereCount[0]));
            CHECK(f.velocity.size() == f.position.size());
            CHECK(f.radius.size() == f.position.size());
            bool finite = true;
            for (const Eigen::Vector3d& x : f.position) finite = finite && x.allFinite();
            CHECK(finite);
            CHECK(std::abs(f.orientation[0].norm() - 1.0) < 1e-9); // unit vector, written as such
        }
    }
    if (!fs::exists(dem)) return o;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(dem)) {
        const std::string name = e.path().filename().string();
        if (!e.is_regular_file() || name.find(".h5") == std::string::npos) continue;
        const long number = frameNumber(e.path());
        if (number >= 0 && number + 2 < static_cast<long>(o.frames)) continue;
        ++o.dumped;
        const CommandResult dump = run("h5dump '" + e.path().string() + "' > /dev/null");
        INFO("h5dump " << e.path().string() << ": " << dump.output.substr(0, 300));
        CHECK(dump.status == 0);
    }
    return o;
}

} // namespace

TEST_CASE("fiberDEM killed at random moments leaves a readable fibers.h5", "[reliability][kill]")
{
    // A different moment every run, printed for reproduction; 0.05 to 2 s covers start-up (file not
    // yet created or without frames) and the frame loop.
    const unsigned seed = std::random_device{}();
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> ms(50, 2000);
    INFO("random seed " << seed);
    int killedWithFrames = 0;
    for (int signal : {SIGKILL, SIGKILL, SIGKILL, SIGTERM, SIGINT}) {
        for (int attempt = 0; attempt < 2; ++attempt) {
            TempDir dir("reliability-kill");
            writeScene(dir.path(), longScene());
            const auto delay = std::chrono::milliseconds(ms(rng));
            INFO("signal " << signal << " after " << delay.count() << " ms");
            const KillOutcome o = check(dir.path(), runAndKill(dir.path(), signal, delay));
            INFO("status " << o.status << ", frames " << o.frames << ", h5dump of " << o.dumped << " files\nlog:\n"
                           << readText(dir / "log"));
            CHECK((WIFSIGNALED(o.status) || WIFEXITED(o.status)));
            if (o.frames > 0) ++killedWithFrames;
        }
    }
    // Most kills land in the frame loop (start-up takes well under 50 ms of the 50 to 2000 ms).
    CHECK(killedWithFrames >= 6);
}

// SIGINT/SIGTERM end the run like its end: a checkpoint, the frames so far written and closed (h5dump
// reads the file), the .xmf companion listing them, a message and the exit status 128 + signal.
TEST_CASE("SIGTERM and SIGINT close the output cleanly", "[reliability][kill]")
{
    for (int signal : {SIGTERM, SIGINT}) {
        TempDir dir("reliability-term");
        writeScene(dir.path(), longScene());
        const int status = runAndKill(dir.path(), signal, std::chrono::milliseconds(1500));
        INFO("signal " << signal << ": wait status " << status << "\nlog:\n" << readText(dir / "log"));
        REQUIRE(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == 128 + signal);
        CHECK_THAT(readText(dir / "log"), Catch::Contains("interrupted by SIG") && Catch::Contains("again to continue"));
        CHECK(fs::exists(dir / "dem/checkpoint"));
        const KillOutcome o = check(dir.path(), status);
        REQUIRE(o.frames > 0);
        const std::string xmf = readText(dir / "dem/fibers.xmf");
        // Once the writer is finished the companion lists every visible frame, in its sphere and its
        // fiber collection.
        std::size_t times = 0;
        for (std::size_t at = xmf.find("<Time "); at != std::string::npos; at = xmf.find("<Time ", at + 1)) ++times;
        CHECK(times == 2 * o.frames);
    }
}

namespace {

// A small sheared suspension (seeded fibers, contacts with friction, walls, periodic x and y) that runs
// for a few seconds, with a frame every 20 steps and a checkpoint every 7 steps.
std::string restartScene()
{
    return "flow { type simpleShear; shearRate 10; }\n"
           "fluid { mu 1000; rho 0; }\n"
           "fibers { model rigid; aspectRatio 5.67; volumeFraction 0.15; seed 11; }\n"
           "domain { min (0 0 -5e-05); max (1.2e-04 1.2e-04 5e-05); }\n"
           "contacts { youngsModulus 1e9; maxOverlap 0.3; friction 0.5; }\n"
           "time { endTime 0.06; writeInterval 0.003; deltaT auto; }\n"
           "physics { contacts on; walls on; periodic on; }\n"
           "checkpoint { interval 0.001; wallInterval 0; }\n";
}

} // namespace

// Restart (issue 7): after SIGKILL, SIGTERM or SIGINT at a random moment the next `fiberDEM -case DIR`
// continues from the last checkpoint, and the finished run's frames equal an uninterrupted run's, bit for bit.
TEST_CASE("fiberDEM killed at random moments and rerun gives the uninterrupted result", "[reliability][kill][restart]")
{
    TempDir whole("reliability-whole");
    writeScene(whole.path(), restartScene());
    const auto start = std::chrono::steady_clock::now();
    const CommandResult ref = runLimited("fiberDEM -case " + whole.path().string(), 300);
    const auto runTime = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start);
    REQUIRE(ref.status == 0);
    const std::vector<fnz::io::FiberFrame> expected = allFrames(whole.path());
    REQUIRE(expected.size() == 21);

    const unsigned seed = std::random_device{}();
    std::mt19937 rng(seed);
    // Kills within the first 80 % of an uninterrupted run's duration (most of them land in the step loop).
    std::uniform_int_distribution<long> ms(50, std::max(100L, static_cast<long>(0.8 * double(runTime.count()))));
    INFO("random seed " << seed << ", uninterrupted run " << runTime.count() << " ms");
    int continued = 0;
    for (int signal : {SIGKILL, SIGKILL, SIGTERM, SIGINT}) {
        TempDir dir("reliability-restart");
        writeScene(dir.path(), restartScene());
        const auto delay = std::chrono::milliseconds(ms(rng));
        INFO("signal " << signal << " after " << delay.count() << " ms");
        runAndKill(dir.path(), signal, delay);
        // Checkpoints are renamed into place whole: one is there exactly when the run got that far.
        const bool checkpointed = fs::exists(dir / "dem/checkpoint");
        const CommandResult rerun = runLimited("fiberDEM -case " + dir.path().string(), 300);
        INFO("checkpoint after the kill: " << checkpointed << "\nrerun:\n" << rerun.output);
        REQUIRE(rerun.status == 0);
        const bool continuing = rerun.output.find("continuing from") != std::string::npos;
        CHECK(continuing == checkpointed);
        continued += continuing;
        requireSameFrames(allFrames(dir.path()), expected);
        CHECK(fs::exists(dir / "dem/checkpoint")); // the finished run's final state
    }
    // A kill before the first checkpoint starts over. How many kills land after it depends on the machine's
    // load (start-up takes longer on a busy one), so it is reported, not required: the continuation after a
    // checkpoint is required by the next test case at a fixed moment.
    if (continued < 2) WARN("only " << continued << " of 4 random kills came after the first checkpoint");
}

// The same without a random moment (run by the sanitizer build too, whose speed differs): SIGTERM, and
// SIGKILL, as soon as the first interval checkpoint exists (the frame index must then already list every
// frame the checkpoint counts), then the rerun must give the uninterrupted frames.
TEST_CASE("a run stopped by SIGTERM or SIGKILL after its first checkpoint continues to the uninterrupted result",
          "[reliability][restart]")
{
    TempDir whole("reliability-whole");
    writeScene(whole.path(), restartScene());
    REQUIRE(runLimited("fiberDEM -case " + whole.path().string(), 600).status == 0);
    for (int signal : {SIGTERM, SIGKILL}) {
        INFO("signal " << signal);
        TempDir dir("reliability-stopped");
        writeScene(dir.path(), restartScene());
        const fs::path checkpoint = dir / "dem/checkpoint";
        const int status = runAndKillWhen(dir.path(), signal, [&] { return fs::exists(checkpoint); });
        INFO("log:\n" << readText(dir / "log"));
        if (signal == SIGTERM) {
            REQUIRE(WIFEXITED(status));
            CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
        } else {
            CHECK(WIFSIGNALED(status));
        }
        const CommandResult rerun = runLimited("fiberDEM -case " + dir.path().string(), 600);
        INFO("rerun:\n" << rerun.output);
        REQUIRE(rerun.status == 0);
        CHECK_THAT(rerun.output, Catch::Contains("continuing from"));
        requireSameFrames(allFrames(dir.path()), allFrames(whole.path()));
    }
}

TEST_CASE("a case step killed with its Allrun runs again on rerun, one that finished does not", "[reliability][kill]")
{
    // runApplication (foam-cases/RunFunctions) skips a step whose log exists, as OpenFOAM's does; a
    // SIGKILL of the whole script (a lost session or node) leaves the log of the step it was running,
    // which must not pass for a finished step.
    TempDir tmp("killstep");
    writeText(tmp / "app.sh", "#!/bin/bash\necho \"run $1\" >> count\nif [ \"$1\" = hold ]; then touch started; sleep 60; fi\necho done\n");
    fs::permissions(tmp / "app.sh", fs::perms::owner_all, fs::perm_options::add);
    writeText(tmp / "Allrun", "#!/bin/bash\ncd \"${0%/*}\" || exit 1\n. \"$FNZ_ROOT/foam-cases/RunFunctions\"\n"
                              "runApplication \"$PWD/app.sh\" \"$1\"\n");
    fs::permissions(tmp / "Allrun", fs::perms::owner_all, fs::perm_options::add);
    const std::string dir = "'" + tmp.path().string() + "'";
    const auto killed = run("cd " + dir + " && { setsid ./Allrun hold > out1 2>&1 & pid=$!; "
                            "for i in $(seq 400); do [ -e started ] && break; sleep 0.05; done; "
                            "kill -9 -$pid; wait $pid; echo \"status $?\"; }");
    INFO(killed.output);
    CHECK_THAT(killed.output, Catch::Contains("status 137"));
    REQUIRE(fs::exists(tmp / "log.app.sh"));
    CHECK(fs::exists(tmp / "log.app.sh.running"));

    const auto again = run("cd " + dir + " && ./Allrun go");
    INFO(again.output);
    CHECK(again.status == 0);
    CHECK_THAT(again.output, Catch::Contains("was killed before it ended") && Catch::Contains("log.app.sh.interrupted"));
    CHECK(readText(tmp / "count") == "run hold\nrun go\n");
    CHECK(readText(tmp / "log.app.sh") == "done\n");
    CHECK_FALSE(fs::exists(tmp / "log.app.sh.running"));

    const auto third = run("cd " + dir + " && ./Allrun go");
    CHECK_THAT(third.output, Catch::Contains("already run"));
    CHECK(readText(tmp / "count") == "run hold\nrun go\n");
}
