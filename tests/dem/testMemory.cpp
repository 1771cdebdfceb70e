// The run summary's memory line: Engine::memoryUse() against the heap the engine really allocates, the
// growth of the per-sphere arrays under inflow, and a checkpoint read without holding it in memory.
#include "DemTestSupport.h"
#include "Engine.h"
#include "StateArchive.h"
#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <malloc.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <vector>

using Eigen::Quaterniond;
using Eigen::Vector3d;
using fnz::test::sceneFromText;
using fnz::test::TempDir;
namespace fs = std::filesystem;

namespace {

std::size_t heapInUse()
{
    const struct mallinfo2 m = mallinfo2();
    return m.uordblks + m.hblkhd; // allocated from the heap + mmapped blocks
}

const char* shearedSuspension = "flow { type simpleShear; shearRate 10; }\n"
                                "fluid { mu 1000; rho 0; }\n"
                                "fibers { model rigid; aspectRatio 5.67; volumeFraction 0.15; seed 3; }\n"
                                "domain { min (0 0 -1e-04); max (2e-04 2e-04 1e-04); }\n"
                                "contacts { model hard; friction 0.5; }\n"
                                "time { endTime 1; writeInterval 1; deltaT auto; }\n"
                                "physics { contacts on; walls on; periodic on; }\n";

} // namespace

TEST_CASE("the memory count covers the heap an engine allocates", "[dem][memory]")
{
    // Everything the engine allocates for a scene without a mesh is its arrays: the count must be most of
    // the heap it took (malloc's own bookkeeping, the scene's strings and small objects are not counted)
    // and never more.
    const std::size_t before = heapInUse();
    auto engine = std::make_unique<fnz::dem::Engine>(sceneFromText(shearedSuspension));
    for (int n = 0; n < 5; ++n) engine->step();
    const std::size_t heap = heapInUse() - before;
    const fnz::dem::MemoryUse m = engine->memoryUse();
    INFO("heap " << heap << " B, counted " << m.total() << " B (store " << m.store << ", engine " << m.engine
                 << ", candidates " << m.candidates << ", law " << m.law << ") for " << engine->store().spheres.size()
                 << " spheres, " << engine->contactCandidates()->pairCount() << " candidate pairs");
    REQUIRE(engine->store().spheres.size() > 2000);
    REQUIRE(engine->contactCandidates()->pairCount() > 0);
    CHECK(m.store > 0);
    CHECK(m.engine > 0);
    CHECK(m.candidates > 0);
    CHECK(m.law > 0);
    CHECK(m.total() <= heap);
    CHECK(static_cast<double>(m.total()) >= 0.85 * static_cast<double>(heap));
}

TEST_CASE("per-sphere arrays grow by an eighth, not by doubling, as fibers enter", "[dem][memory]")
{
    // Fibers inserted one by one (as the nozzle's inflow does) up to twice the seeded count: after every
    // insertion the store's and the engine's arrays hold at most 1/8 more than their size (plus a few),
    // where doubling left up to half unused.
    fnz::dem::Engine engine(sceneFromText(shearedSuspension));
    const std::size_t seeded = engine.store().fibers.size();
    const auto sizeBytes = [&] {
        std::size_t bytes = 0;
        const auto add = [&](const char*, const auto& v) { bytes += v.size() * sizeof(v[0]); };
        fnz::dem::SphereArrays::fields(engine.store().spheres, add);
        fnz::dem::FiberArrays::fields(engine.store().fibers, add);
        fnz::dem::BondArrays::fields(engine.store().bonds, add);
        return bytes;
    };
    double worstStore = 0.0;
    for (std::size_t k = 0; k < seeded; ++k) {
        engine.insertFiber(Vector3d(1e-4, 1e-4, 0.0), Quaterniond::Identity());
        worstStore = std::max(worstStore, static_cast<double>(engine.memoryUse().store) / static_cast<double>(sizeBytes()));
    }
    INFO("largest capacity / size of the store over " << seeded << " insertions: " << worstStore);
    CHECK(worstStore >= 1.0);
    CHECK(worstStore <= 1.126);
}

TEST_CASE("remapArray moves the kept elements in place for removals and copies for other maps", "[dem][memory]")
{
    // Against the definition: out[oldToNew[k]] = v[k], every other element of the n the fill value. Maps of
    // removals (order kept) must also keep the array's memory; maps that reorder must give the same result.
    std::mt19937 rng(5);
    for (int trial = 0; trial < 200; ++trial) {
        const std::size_t size = 1 + rng() % 60;
        std::vector<double> v(size);
        for (std::size_t k = 0; k < size; ++k) v[k] = static_cast<double>(k) + 0.5;
        std::vector<int> map(size, -1);
        const bool reorder = trial % 4 == 3;
        int next = 0;
        for (std::size_t k = 0; k < size; ++k)
            if (rng() % 3 != 0) map[k] = next++;
        if (reorder) std::shuffle(map.begin(), map.end(), rng); // an arbitrary injective map
        const std::size_t n = fnz::dem::remappedCount(map) + (trial % 5 == 0 ? 4 : 0); // sometimes room for new ones
        std::vector<double> expected(n, -1.0);
        for (std::size_t k = 0; k < size; ++k)
            if (map[k] >= 0) expected[static_cast<std::size_t>(map[k])] = v[k];
        const double* before = v.data();
        const bool fits = n <= v.capacity();
        fnz::dem::remapArray(v, map, n, -1.0);
        INFO("trial " << trial << ", " << size << " -> " << n << (reorder ? " (reordering map)" : " (removal)"));
        CHECK(v == expected);
        if (!reorder && fits) CHECK(v.data() == before);
    }
}

TEST_CASE("a checkpoint is read entry by entry, not held in memory", "[dem][memory][restart]")
{
    // A 32 MB entry: opening the checkpoint (which checks its checksum over the whole file) takes a read
    // buffer, not the file; the entry then arrives intact, and a flipped byte is still caught.
    TempDir dir("dem-reader-memory");
    const fs::path file = dir / "checkpoint";
    std::vector<double> big(std::size_t(4) << 20);
    for (std::size_t k = 0; k < big.size(); ++k) big[k] = static_cast<double>(k) * 0.25;
    {
        fnz::dem::StateWriter out(file);
        out.put("big", big);
        out.putValue("one", 7L);
        out.commit();
    }
    const std::size_t before = heapInUse();
    const fnz::dem::StateReader in(file);
    const std::size_t opened = heapInUse() - before;
    INFO("heap taken by an open reader of a " << fs::file_size(file) << " B checkpoint: " << opened << " B");
    CHECK(opened < (std::size_t(4) << 20) / 2); // a 1 MB read buffer at most, freed again, and the index
    std::vector<double> back;
    in.get("big", back);
    CHECK(back == big);
    long one = 0;
    in.getValue("one", one);
    CHECK(one == 7);
    {
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(fs::file_size(file) / 2));
        f.put('\x5a');
    }
    CHECK_THROWS_WITH(fnz::dem::StateReader(file), Catch::Contains("checksum mismatch") && Catch::Contains(file.string()));
}
