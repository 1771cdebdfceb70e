// meshBench: reader, locator build and query throughput on an OpenFOAM mesh (not a test).
//   meshBench -case DIR [-particles N] [-steps K] [-order random|cell] [-repeat R] [-scheme NAME|all]
// Every timed line is the median of R repetitions; -scheme limits the query lines to one scheme
// (default all four); the two-thread lines use the scheme given, else the default scheme.
// The velocity is an in-memory field (U = (0 0 -1) m/s in every cell, no-slip walls, the same
// on other patches): query cost does not depend on the values, and no solver run is needed.
#include "FlowSampler.h"
#include "InputError.h"
#include "PolyMesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <time.h>
#include <unistd.h>
#include <vector>

namespace {

using namespace fnz::mesh;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the calling thread: on a shared machine the wall-clock rate is the CPU share times
// the speed, the rate per CPU-second is the speed alone (what a core does when it is ours).
double threadSeconds()
{
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Queries per second of wall-clock time and per second of the thread's CPU time.
struct Rate {
    double wall = 0.0, cpu = 0.0;
};

double residentMB()
{
    long pages = 0, resident = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
        std::fclose(f);
    }
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

VolVectorField benchField(const PolyMesh& mesh)
{
    VolVectorField U;
    U.name = "U";
    U.internal.assign(static_cast<std::size_t>(mesh.nCells()), Eigen::Vector3d(0, 0, -1));
    for (const Patch& p : mesh.patches()) {
        const bool wall = p.type == "wall" || p.inGroup("wall");
        U.boundary.push_back({p.name, wall ? "noSlip" : "fixedValue", true,
                              std::vector<Eigen::Vector3d>(static_cast<std::size_t>(p.size),
                                                           wall ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 0, -1))});
    }
    return U;
}

struct Particles {
    std::vector<Eigen::Vector3d> seed, x;
    std::vector<int> seedHint, hint;
    void reset()
    {
        x = seed;
        hint = seedHint;
    }
};

// One step of a particle: advected by the sampled velocity (|u| <= 1 m/s) over a quarter of its
// local cell size; a particle leaving the mesh restarts at its seed.
void advance(const FlowSampler::Sample& r, const std::vector<double>& quarterCell, Particles& p, std::size_t i)
{
    if (r.inside) {
        p.x[i] += quarterCell[r.cell] * r.u;
    } else {
        p.x[i] = p.seed[i];
        p.hint[i] = p.seedHint[i];
    }
}

// Particles [first, size) with stride `stride`, one query each per step.
Rate streamlines(const FlowSampler& s, const std::vector<double>& quarterCell, Particles& p, std::size_t first,
                 std::size_t stride, int steps)
{
    const auto t0 = Clock::now();
    const double c0 = threadSeconds();
    std::size_t queries = 0;
    for (int k = 0; k < steps; ++k)
        for (std::size_t i = first; i < p.x.size(); i += stride) {
            advance(s.sample(p.x[i], p.hint[i]), quarterCell, p, i);
            ++queries;
        }
    const double wall = seconds(t0), cpu = threadSeconds() - c0;
    return {static_cast<double>(queries) / wall, static_cast<double>(queries) / cpu};
}

// The same particles and steps through the batch call (all particles of [lo, hi) per step).
Rate streamlinesBatch(const FlowSampler& s, const std::vector<double>& quarterCell, Particles& p, std::size_t lo,
                      std::size_t hi, int steps)
{
    std::vector<FlowSampler::Sample> out(hi - lo);
    const std::span<const Eigen::Vector3d> x(p.x.data() + lo, hi - lo);
    const std::span<int> hint(p.hint.data() + lo, hi - lo);
    const auto t0 = Clock::now();
    const double c0 = threadSeconds();
    for (int k = 0; k < steps; ++k) {
        s.sample(x, hint, out);
        for (std::size_t i = lo; i < hi; ++i) advance(out[i - lo], quarterCell, p, i);
    }
    const double queries = static_cast<double>((hi - lo) * static_cast<std::size_t>(steps));
    const double wall = seconds(t0), cpu = threadSeconds() - c0;
    return {queries / wall, queries / cpu};
}

// Medians of the wall-clock and of the CPU-time rates (of the sums over threads: `together`).
struct Rates {
    std::vector<double> wall, cpu;
    void add(Rate r) { wall.push_back(r.wall), cpu.push_back(r.cpu); }
};

// The machine's memory latency: random dependent loads through a 256 MiB array (a cyclic
// permutation of its 64-byte lines), one chain and 8 independent chains at once. A query whose
// records are not cached waits at least one such latency per dependent step (the hint's walk
// record, then the vertex and field records it names).
void memoryLatency()
{
    constexpr std::size_t lines = (std::size_t{256} << 20) / 64, loads = 2000000;
    struct alignas(64) Line {
        std::size_t next;
    };
    std::vector<Line> a(lines);
    std::vector<std::size_t> order(lines);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
    for (std::size_t i = 0; i < lines; ++i) a[order[i]].next = order[(i + 1) % lines];
    double ns[2] = {0, 0};
    std::size_t sink = 0;
    for (int variant = 0; variant < 2; ++variant) {
        const int chains = variant == 0 ? 1 : 8;
        std::size_t at[8];
        for (int c = 0; c < chains; ++c) at[c] = order[static_cast<std::size_t>(c) * (lines / 8)];
        const double c0 = threadSeconds();
        for (std::size_t k = 0; k < loads / static_cast<std::size_t>(chains); ++k)
            for (int c = 0; c < chains; ++c) at[c] = a[at[c]].next;
        ns[variant] = 1e9 * (threadSeconds() - c0) / static_cast<double>(loads);
        for (int c = 0; c < chains; ++c) sink += at[c];
    }
    std::printf("memory latency (random lines of 256 MiB, CPU time): %.0f ns per dependent load; %.0f ns per load "
                "with 8 chains at once (%zu)\n",
                ns[0], ns[1], sink % 2);
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

void report(const char* kind, Scheme s, const Rates& r, const std::string& what)
{
    std::printf("hinted %-11s + %-21s: %.3g queries/s (%s); %.3g per CPU-second\n", kind, schemeName(s),
                median(r.wall), what.c_str(), median(r.cpu));
}

} // namespace

int main(int argc, char** argv)
{
    try {
        std::string caseDir, order = "random", schemeArg = "all";
        int nParticles = 100000, steps = 20, repeat = 1;
        for (int i = 1; i + 1 < argc; i += 2) {
            const std::string a = argv[i];
            if (a == "-case") caseDir = argv[i + 1];
            else if (a == "-particles") nParticles = std::stoi(argv[i + 1]);
            else if (a == "-steps") steps = std::stoi(argv[i + 1]);
            else if (a == "-order") order = argv[i + 1];
            else if (a == "-repeat") repeat = std::max(1, std::stoi(argv[i + 1]));
            else if (a == "-scheme") schemeArg = argv[i + 1];
            else throw fnz::InputError("unknown option '" + a +
                                       "' (expected -case, -particles, -steps, -order, -repeat, -scheme)");
        }
        if (caseDir.empty() || (order != "random" && order != "cell"))
            throw fnz::InputError(
                "usage: meshBench -case DIR [-particles N] [-steps K] [-order random|cell] [-repeat R] [-scheme NAME|all]");
        std::vector<Scheme> schemes = {Scheme::cell, Scheme::cellPoint, Scheme::cellLinear, Scheme::leastSquaresCellPoint};
        if (schemeArg != "all") schemes = {schemeFromName(schemeArg, "-scheme")};
        const Scheme threadScheme = schemeArg == "all" ? defaultScheme : schemes[0];

        const double rss0 = residentMB();
        auto t0 = Clock::now();
        const PolyMesh mesh = readPolyMesh(caseDir);
        const double tRead = seconds(t0);
        const double rss1 = residentMB();
        t0 = Clock::now();
        auto locator = std::make_shared<const TetLocator>(mesh);
        const double tLocator = seconds(t0);
        const double rss2 = residentMB();
        const VolVectorField U = benchField(mesh);
        t0 = Clock::now();
        const FlowSampler sampler(locator, mesh, U, Scheme::cellPoint);
        const double tSampler = seconds(t0);

        Eigen::Vector3d lo = mesh.points()[0], hi = lo;
        for (const auto& q : mesh.points()) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
        double volume = 0.0;
        for (double v : mesh.cellVolumes()) volume += v;
        const double h = std::cbrt(volume / mesh.nCells());
        std::vector<double> quarterCell;
        for (double v : mesh.cellVolumes()) quarterCell.push_back(0.25 * std::cbrt(v));

        Particles p;
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> u01(0.0, 1.0);
        while (static_cast<int>(p.seed.size()) < nParticles) {
            const Eigen::Vector3d x = lo + Eigen::Vector3d(u01(rng), u01(rng), u01(rng)).cwiseProduct(hi - lo);
            const TetLocation at = locator->locate(x);
            if (!at.inside()) continue;
            p.seed.push_back(x);
            p.seedHint.push_back(at.tet);
        }
        if (order == "cell") { // particles numbered by the cell they start in (spatially sorted)
            std::vector<std::size_t> idx(p.seed.size());
            std::iota(idx.begin(), idx.end(), 0);
            std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p.seedHint[a] < p.seedHint[b]; });
            Particles sorted;
            for (std::size_t i : idx) sorted.seed.push_back(p.seed[i]), sorted.seedHint.push_back(p.seedHint[i]);
            p = sorted;
        }

        // Unhinted: global search for every seed point.
        t0 = Clock::now();
        double sink = 0.0;
        for (const auto& x : p.seed) sink += sampler.sample(x).u.z();
        const double globalRate = static_cast<double>(p.seed.size()) / seconds(t0);

        std::printf("case %s: %d cells, %d points, %d faces; mean cell size %.3g m; particle order %s\n",
                    caseDir.c_str(), mesh.nCells(), mesh.nPoints(), mesh.nFaces(), h, order.c_str());
        std::printf("read polyMesh          %8.3f s  (+%.0f MB resident)\n", tRead, rss1 - rss0);
        std::printf("locator build          %8.3f s  (+%.0f MB resident, %.0f MB counted, %zu tets, %d inverted, "
                    "%d unfiltered)\n",
                    tLocator, rss2 - rss1, static_cast<double>(locator->memoryBytes()) / 1048576.0,
                    locator->decomposition().tets().size(), locator->decomposition().nInvertedTets(),
                    locator->nUnfilteredTets());
        std::printf("sampler build (U)      %8.3f s  (point values, least-squares gradients)\n", tSampler);
        std::printf("global search + cellPoint: %.3g queries/s (1 thread, %zu points)\n", globalRate, p.seed.size());
        memoryLatency();

        // Walk statistics of the same workload (untimed).
        p.reset();
        long walks = 0, stay = 0, totalSteps = 0, gaveUp = 0, outside = 0;
        for (int k = 0; k < steps; ++k)
            for (std::size_t i = 0; i < p.x.size(); ++i) {
                const int n = locator->walkSteps(p.x[i], p.hint[i]);
                ++walks;
                stay += n == 0;
                gaveUp += n < 0;
                totalSteps += std::max(n, 0);
                const FlowSampler::Sample r = sampler.sample(p.x[i], p.hint[i]);
                outside += !r.inside;
                advance(r, quarterCell, p, i);
            }
        std::printf("walks: %.2f facet crossings per query, %.1f %% still in the hint tet, %.2f %% global searches "
                    "(%.2f %% outside)\n",
                    double(totalSteps) / double(walks), 100.0 * double(stay) / double(walks),
                    100.0 * double(gaveUp) / double(walks), 100.0 * double(outside) / double(walks));

        for (Scheme s : schemes) {
            const double rssBefore = residentMB();
            t0 = Clock::now();
            const FlowSampler fs(locator, mesh, U, s);
            std::printf("sampler build (%s) %8.3f s  (+%.0f MB resident)\n", schemeName(s), seconds(t0),
                        residentMB() - rssBefore);
            Rates single, batch;
            for (int r = 0; r < repeat; ++r) {
                p.reset();
                single.add(streamlines(fs, quarterCell, p, 0, 1, steps));
                p.reset();
                batch.add(streamlinesBatch(fs, quarterCell, p, 0, p.x.size(), steps));
            }
            report("streamlines", s, single,
                   "1 thread, " + std::to_string(nParticles) + " particles x " + std::to_string(steps) + " steps");
            report("batch", s, batch, "1 thread");
        }
        // Two threads on the two halves (interleaved for the single queries, contiguous for the
        // batch); the CPU-time rate is the sum of the two threads' rates.
        const FlowSampler threaded(locator, mesh, U, threadScheme);
        Rates single2, batch2;
        for (int r = 0; r < repeat; ++r) {
            p.reset();
            Rate rates[2];
            std::thread a([&] { rates[0] = streamlines(threaded, quarterCell, p, 0, 2, steps); });
            std::thread b([&] { rates[1] = streamlines(threaded, quarterCell, p, 1, 2, steps); });
            a.join();
            b.join();
            single2.add({rates[0].wall + rates[1].wall, rates[0].cpu + rates[1].cpu});
            p.reset();
            const std::size_t half = p.x.size() / 2;
            std::thread c([&] { rates[0] = streamlinesBatch(threaded, quarterCell, p, 0, half, steps); });
            std::thread d([&] { rates[1] = streamlinesBatch(threaded, quarterCell, p, half, p.x.size(), steps); });
            c.join();
            d.join();
            batch2.add({rates[0].wall + rates[1].wall, rates[0].cpu + rates[1].cpu});
        }
        report("streamlines", threadScheme, single2, "2 threads together");
        report("batch", threadScheme, batch2, "2 threads together");
        std::printf("(checksum %.6g)\n", sink);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "meshBench: error: " << e.what() << "\n";
        return 1;
    }
}
