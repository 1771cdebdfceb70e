// The run summary's memory line: Engine::memoryUse() against the heap the engine really allocates, and the
// growth of the per-sphere arrays under inflow.
#include "DemTestSupport.h"
#include "Engine.h"

#include <catch2/catch.hpp>

#include <malloc.h>

#include <algorithm>
#include <memory>
#include <random>
#include <vector>

using Eigen::Quaterniond;
using Eigen::Vector3d;
using fnz::test::sceneFromText;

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
