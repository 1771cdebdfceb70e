// Replays every saved fuzz input (tests/fuzz/corpus/<target>/*) through its target: inputs
// that once crashed or hung stay fixed. A target may only throw fnz::InputError, which it
// catches itself, so any escaping exception or crash fails here.
#include "FuzzTargets.h"
#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <map>

namespace fs = std::filesystem;

TEST_CASE("saved fuzz inputs are handled without crashing", "[fuzz][regression]")
{
    const std::map<std::string, std::function<int(const std::uint8_t*, std::size_t)>> targets = {
        {"dictionary", fnz::fuzz::dictionary},
        {"foamHeader", fnz::fuzz::foamHeader},
        {"polyMeshFile", fnz::fuzz::polyMeshFile},
        {"volField", fnz::fuzz::volField},
        {"scene", fnz::fuzz::scene},
        {"checkpoint", fnz::fuzz::checkpoint},
    };
    for (const auto& [name, target] : targets) {
        const fs::path dir = fnz::test::sourceDir() / "tests/fuzz/corpus" / name;
        REQUIRE(fs::is_directory(dir));
        int n = 0;
        for (const auto& entry : fs::directory_iterator(dir)) {
            const std::string bytes = fnz::test::readText(entry.path());
            INFO(entry.path().string());
            CHECK_NOTHROW(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
            ++n;
        }
        CHECK(n > 0);
    }
}

TEST_CASE("the checkpoint harness's seeds load and step", "[fuzz]")
{
    // Seeds of another checkpoint layout would be refused at once and leave the harness fuzzing only
    // the refusal (regenerate them with makeCheckpointSeed when the layout changes on purpose).
    // seed-step5-all-arrays is seed-step5 as main 1bb6dcd wrote it, with every per-sphere array of the engine
    // held whether the scene uses it or not: older checkpoints still load and step.
    for (const char* name : {"seed-step0", "seed-step5", "seed-step5-all-arrays"}) {
        INFO(name);
        const std::string bytes = fnz::test::readText(fnz::test::sourceDir() / "tests/fuzz/corpus/checkpoint" / name);
        int steps = -1;
        REQUIRE_NOTHROW(steps = fnz::fuzz::checkpointSteps(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
        CHECK(steps == 3);
    }
}
