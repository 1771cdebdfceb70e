#include "NeighborList.h"

#include "Parallel.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace fnz::dem {

using Eigen::Vector3d;

namespace {

// More cells than this many per sphere only cost memory (64 B per sphere here); fewer make the cells of a
// sparse scene (a nozzle's barrel and capillary in one box) wider than the cutoff and the search longer.
constexpr double maxCellsPerSphere = 16.0;

} // namespace

NeighborList::NeighborList(const Domain& domain, double skin) : domain_(domain), skin_(skin) {}

void NeighborList::build(std::span<const Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                         std::span<const int> ring)
{
    const bool self = selfGap_ > 0 && ring.size() == x.size();
    const std::size_t n = x.size();
    ++builds_;
    pairs_ = PairList{};
    pairs_.incidentStart.assign(n + 1, 0);
    if (n == 0) return;

    // Cells: periodic axes span the box; the others span the spheres' bounding box.
    const double aMax = *std::max_element(radius.begin(), radius.end());
    const double cutoff = 2.0 * aMax + skin_;
    Vector3d lo, hi;
    for (int a = 0; a < 3; ++a) {
        if (domain_.periodicAxis(a)) {
            lo[a] = domain_.lo[a];
            hi[a] = domain_.hi[a];
        } else {
            lo[a] = hi[a] = x[0][a];
            for (const Vector3d& p : x) {
                lo[a] = std::min(lo[a], p[a]);
                hi[a] = std::max(hi[a], p[a]);
            }
        }
    }
    double cell = cutoff;
    std::array<int, 3> dims{};
    for (;;) {
        double cells = 1.0;
        for (int a = 0; a < 3; ++a) {
            dims[a] = std::max(1, static_cast<int>(std::floor((hi[a] - lo[a]) / cell)));
            cells *= dims[a];
        }
        if (cells <= maxCellsPerSphere * static_cast<double>(n) + 27.0) break;
        cell *= 1.5;
    }
    Vector3d width;
    for (int a = 0; a < 3; ++a) width[a] = std::max((hi[a] - lo[a]) / dims[a], cell);
    auto coordinate = [&](const Vector3d& p, int a) {
        double u = p[a] - lo[a];
        if (domain_.periodicAxis(a)) u -= (hi[a] - lo[a]) * std::floor(u / (hi[a] - lo[a]));
        return std::clamp(static_cast<int>(u / width[a]), 0, dims[a] - 1);
    };
    const int cellCount = dims[0] * dims[1] * dims[2];
    cellOf_.resize(n);
    for (std::size_t k = 0; k < n; ++k)
        cellOf_[k] = coordinate(x[k], 0) + dims[0] * (coordinate(x[k], 1) + dims[1] * coordinate(x[k], 2));
    // Counting sort of the spheres by cell (spheres of a cell in increasing index).
    cellStart_.assign(cellCount + 1, 0);
    for (int c : cellOf_) ++cellStart_[c + 1];
    std::partial_sum(cellStart_.begin(), cellStart_.end(), cellStart_.begin());
    cellSpheres_.resize(n);
    {
        std::vector<int> fill(cellStart_.begin(), cellStart_.end() - 1);
        for (std::size_t k = 0; k < n; ++k) cellSpheres_[fill[cellOf_[k]]++] = static_cast<int>(k);
    }
    // Positions, radii and fibers in cell order, so the search streams through memory.
    cellX_.resize(n);
    cellRadius_.resize(n);
    cellFiber_.resize(n);
    cellRing_.resize(self ? n : 0);
    for (std::size_t c = 0; c < n; ++c) {
        const std::size_t k = static_cast<std::size_t>(cellSpheres_[c]);
        cellX_[c] = x[k];
        cellRadius_[c] = radius[k];
        cellFiber_[c] = fiber[k];
        if (self) cellRing_[c] = ring[k];
    }

    // Pairs i < j of different fibers (or of one fiber, rings selfGap_ apart) within the cutoff. The spheres
    // are visited in cell order (neighbouring spheres after each other: the cells and their spheres stay in
    // cache), blocks of them per thread; the pairs are then put in (i, j) order, the same for any thread
    // count.
    struct Found {
        int i, j;
        Vector3d shift;
    };
    const bool periodic = domain_.periodic;
    const int threads = threadCount();
    std::vector<std::vector<Found>> part(static_cast<std::size_t>(threads));
    parallelBlocks(n, threads, [&](std::size_t begin, std::size_t end, int t) {
        std::vector<Found>& out = part[static_cast<std::size_t>(t)];
        for (std::size_t si = begin; si < end; ++si) {
            const int i = cellSpheres_[si];
            const int c = cellOf_[static_cast<std::size_t>(i)];
            const Vector3d xi = cellX_[si];
            const double ri = cellRadius_[si];
            const int fi = cellFiber_[si];
            const int ringI = self ? cellRing_[si] : 0;
            const std::array<int, 3> at{c % dims[0], (c / dims[0]) % dims[1], c / (dims[0] * dims[1])};
            // Neighbour cells per axis, each once (an axis with fewer than three cells wraps onto itself).
            std::array<std::array<int, 3>, 3> near{};
            std::array<int, 3> count{};
            for (int a = 0; a < 3; ++a)
                for (int o = -1; o <= 1; ++o) {
                    int v = at[a] + o;
                    if (domain_.periodicAxis(a)) v = (v + dims[a]) % dims[a];
                    else if (v < 0 || v >= dims[a]) continue;
                    if (std::find(near[a].begin(), near[a].begin() + count[a], v) == near[a].begin() + count[a])
                        near[a][count[a]++] = v;
                }
            for (int cz = 0; cz < count[2]; ++cz)
                for (int cy = 0; cy < count[1]; ++cy)
                    for (int cx = 0; cx < count[0]; ++cx) {
                        const int cc = near[0][cx] + dims[0] * (near[1][cy] + dims[1] * near[2][cz]);
                        for (int s = cellStart_[cc]; s < cellStart_[cc + 1]; ++s) {
                            const int j = cellSpheres_[s];
                            if (j <= i) continue;
                            if (sameFiberSkipped(fi, cellFiber_[s], self, ringI, self ? cellRing_[s] : 0)) continue;
                            const Vector3d raw = cellX_[s] - xi;
                            const double reach = ri + cellRadius_[s] + skin_;
                            // Without periodic images the raw separation decides at once.
                            if (!periodic && raw.squaredNorm() >= reach * reach) continue;
                            const Vector3d d = domain_.minimumImage(raw);
                            if (d.squaredNorm() < reach * reach) out.push_back({i, j, d - raw});
                        }
                    }
        }
    });
    // (i, j) order: counted by i, placed, each row sorted by j.
    std::vector<int> rowStart(n + 1, 0);
    for (const auto& found : part)
        for (const Found& f : found) ++rowStart[static_cast<std::size_t>(f.i) + 1];
    std::partial_sum(rowStart.begin(), rowStart.end(), rowStart.begin());
    std::vector<Found> rows(static_cast<std::size_t>(rowStart[n]));
    {
        std::vector<int> fill(rowStart.begin(), rowStart.end() - 1);
        for (const auto& found : part)
            for (const Found& f : found) rows[static_cast<std::size_t>(fill[static_cast<std::size_t>(f.i)]++)] = f;
    }
    parallelFor(n, serialSpheres, [&](std::size_t i) {
        std::sort(rows.begin() + rowStart[i], rows.begin() + rowStart[i + 1], [](const Found& a, const Found& b) { return a.j < b.j; });
    });
    pairs_.i.resize(rows.size());
    pairs_.j.resize(rows.size());
    if (periodic) pairs_.shift.resize(rows.size());
    for (std::size_t p = 0; p < rows.size(); ++p) {
        pairs_.i[p] = rows[p].i;
        pairs_.j[p] = rows[p].j;
        if (periodic) pairs_.shift[p] = rows[p].shift;
    }

    index(n);
}

void NeighborList::releaseScratch()
{
    releasedScratch_ = std::max(releasedScratch_, scratchBytes());
    releaseArrays(cellOf_, cellStart_, cellSpheres_, cellX_, cellRadius_, cellFiber_, cellRing_);
}

void NeighborList::index(std::size_t n)
{
    // Incidence: the pairs of each sphere, in pair order.
    pairs_.incidentStart.assign(n + 1, 0);
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
        ++pairs_.incidentStart[pairs_.i[p] + 1];
        ++pairs_.incidentStart[pairs_.j[p] + 1];
    }
    std::partial_sum(pairs_.incidentStart.begin(), pairs_.incidentStart.end(), pairs_.incidentStart.begin());
    pairs_.incident.resize(2 * pairs_.size());
    std::vector<int> fill(pairs_.incidentStart.begin(), pairs_.incidentStart.end() - 1);
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
        pairs_.incident[fill[pairs_.i[p]]++] = static_cast<int>(p);
        pairs_.incident[fill[pairs_.j[p]]++] = static_cast<int>(p);
    }
}

bool NeighborList::candidate(std::span<const Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                             std::span<const int> ring, std::size_t a, std::size_t b, Vector3d& shift) const
{
    const bool self = selfGap_ > 0 && ring.size() == x.size();
    if (sameFiberSkipped(fiber[a], fiber[b], self, self ? ring[a] : 0, self ? ring[b] : 0)) return false;
    const Vector3d raw = x[b] - x[a];
    const double reach = radius[a] + radius[b] + skin_;
    const Vector3d d = domain_.minimumImage(raw);
    if (d.squaredNorm() >= reach * reach) return false;
    shift = d - raw;
    return true;
}

void NeighborList::addSpheres(std::span<const Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                              std::size_t first, std::span<const int> ring)
{
    const std::size_t n = x.size();
    if (first >= n) return;
    // The new spheres in runs of one fiber, each run's bounding box widened by the cutoff (periodic axes:
    // unbounded), and the box of them all: a sphere outside it is no pair of any new one.
    const double aMax = *std::max_element(radius.begin(), radius.end());
    const double cutoff = 2.0 * aMax + skin_;
    struct Run {
        std::size_t begin, end;
        Eigen::AlignedBox3d box;
    };
    std::vector<Run> runs;
    Eigen::AlignedBox3d all;
    for (std::size_t k = first; k < n; ++k) {
        if (runs.empty() || fiber[k] != fiber[runs.back().end - 1]) runs.push_back({k, k, Eigen::AlignedBox3d()});
        runs.back().end = k + 1;
        runs.back().box.extend(x[k]);
    }
    for (Run& r : runs) {
        r.box.min().array() -= cutoff;
        r.box.max().array() += cutoff;
        for (int a = 0; a < 3; ++a)
            if (domain_.periodicAxis(a)) {
                r.box.min()[a] = -std::numeric_limits<double>::infinity();
                r.box.max()[a] = std::numeric_limits<double>::infinity();
            }
        all.extend(r.box);
    }
    // New pairs (j, k), j < k, k a new sphere.
    struct Pair {
        int i, j;
        Vector3d shift;
    };
    std::vector<Pair> added;
    for (std::size_t j = 0; j < n; ++j) {
        if (!all.contains(x[j])) continue;
        for (const Run& r : runs) {
            if (r.end <= j + 1 || !r.box.contains(x[j])) continue;
            for (std::size_t k = std::max(r.begin, j + 1); k < r.end; ++k) {
                Vector3d shift;
                if (candidate(x, radius, fiber, ring, j, k, shift)) added.push_back({static_cast<int>(j), static_cast<int>(k), shift});
            }
        }
    }
    std::sort(added.begin(), added.end(), [](const Pair& a, const Pair& b) { return PairList::key(a.i, a.j) < PairList::key(b.i, b.j); });
    // Merged with the listed pairs (both in key order).
    PairList merged;
    const std::size_t total = pairs_.size() + added.size();
    merged.i.reserve(total);
    merged.j.reserve(total);
    if (domain_.periodic) merged.shift.reserve(total);
    std::size_t p = 0;
    for (const Pair& q : added) {
        for (; p < pairs_.size() && PairList::key(pairs_.i[p], pairs_.j[p]) < PairList::key(q.i, q.j); ++p) {
            merged.i.push_back(pairs_.i[p]);
            merged.j.push_back(pairs_.j[p]);
            if (domain_.periodic) merged.shift.push_back(pairs_.shift[p]);
        }
        merged.i.push_back(q.i);
        merged.j.push_back(q.j);
        if (domain_.periodic) merged.shift.push_back(q.shift);
    }
    merged.i.insert(merged.i.end(), pairs_.i.begin() + static_cast<std::ptrdiff_t>(p), pairs_.i.end());
    merged.j.insert(merged.j.end(), pairs_.j.begin() + static_cast<std::ptrdiff_t>(p), pairs_.j.end());
    if (domain_.periodic)
        merged.shift.insert(merged.shift.end(), pairs_.shift.begin() + static_cast<std::ptrdiff_t>(p), pairs_.shift.end());
    pairs_ = std::move(merged);
    index(n);
}

void NeighborList::removeSpheres(const std::vector<int>& oldToNew, std::size_t count)
{
    std::size_t out = 0;
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
        const int a = oldToNew[static_cast<std::size_t>(pairs_.i[p])], b = oldToNew[static_cast<std::size_t>(pairs_.j[p])];
        if (a < 0 || b < 0) continue;
        pairs_.i[out] = a;
        pairs_.j[out] = b;
        if (domain_.periodic) pairs_.shift[out] = pairs_.shift[p];
        ++out;
    }
    pairs_.i.resize(out);
    pairs_.j.resize(out);
    if (domain_.periodic) pairs_.shift.resize(out);
    index(count);
}

} // namespace fnz::dem
