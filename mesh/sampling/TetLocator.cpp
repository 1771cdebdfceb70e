#include "TetLocator.h"

#include "ExactTetTest.h"
#include "TetFilter.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/property_map/property_map.hpp>

#include <Eigen/Geometry>

#include <algorithm>

namespace fnz::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// CGAL AABB primitive for a cell: only the cell index is stored; its box lives in a shared array.
struct CellPrimitive {
    using Id = int;
    using Point = K::Point_3;
    using Datum = K::Iso_cuboid_3;
    using Shared_data = const std::vector<CGAL::Bbox_3>*;

    template <class Iterator> CellPrimitive(Iterator it, const std::vector<CGAL::Bbox_3>&) : id_(*it) {}
    Id id() const { return id_; }
    Datum datum(Shared_data boxes) const { return Datum((*boxes)[id_]); }
    Point reference_point(Shared_data boxes) const
    {
        const CGAL::Bbox_3& b = (*boxes)[id_];
        return Point(0.5 * (b.xmin() + b.xmax()), 0.5 * (b.ymin() + b.ymax()), 0.5 * (b.zmin() + b.zmax()));
    }
    static Shared_data construct_shared_data(const std::vector<CGAL::Bbox_3>& boxes) { return &boxes; }

private:
    int id_;
};

// Box of a primitive straight from the shared array (no Iso_cuboid_3 constructed).
struct BoxMap {
    using key_type = int;
    using value_type = CGAL::Bbox_3;
    using reference = const CGAL::Bbox_3&;
    using category = boost::readable_property_map_tag;
    const std::vector<CGAL::Bbox_3>* boxes = nullptr;
    friend reference get(const BoxMap& m, key_type id) { return (*m.boxes)[id]; }
};

using AabbTraits = CGAL::AABB_traits<K, CellPrimitive, BoxMap>;
using AabbTree = CGAL::AABB_tree<AabbTraits>;

// Walks longer than this many facet crossings (a particle that jumped far, or a cycle in a
// non-Delaunay tetrahedralisation) give way to the global search.
constexpr int maxWalkSteps = 200;

} // namespace

struct TetLocator::Tree {
    std::vector<CGAL::Bbox_3> boxes;
    AabbTree tree;
    explicit Tree(std::vector<CGAL::Bbox_3> b) : boxes(std::move(b)), tree(AabbTraits(BoxMap{&boxes})) {}
};

namespace {

// Whether tet t holds x: the filter decides most points from the tet's cache line; uncertain
// ones go to the exact test on the geometry. Returns -1 (inside) or the facet to cross.
int decide(const TetFilter& filter, const ExactTetTest& exact, int t, const Eigen::Vector3d& x)
{
    const int k = filter.classify(t, x);
    return k == TetFilter::uncertain ? exact.test(t, x).worst : k;
}

// CGAL traversal: visit cells whose box holds x, test their tets, stop at the first hit.
struct PointInCellTraversal {
    const TetFilter& filter;
    const ExactTetTest exact;
    const TetDecomposition& d;
    Eigen::Vector3d x;
    int tet = -1;

    bool go_further() const { return tet < 0; }
    void intersection(const Eigen::Vector3d&, const CellPrimitive& cell)
    {
        for (int t = d.cellTetStart(cell.id()); t < d.cellTetStart(cell.id() + 1); ++t)
            if (decide(filter, exact, t, x) < 0) {
                tet = t;
                return;
            }
    }
    template <class Node> bool do_intersect(const Eigen::Vector3d& q, const Node& node) const
    {
        const CGAL::Bbox_3& b = node.bbox();
        return q.x() >= b.xmin() && q.x() <= b.xmax() && q.y() >= b.ymin() && q.y() <= b.ymax() &&
               q.z() >= b.zmin() && q.z() <= b.zmax();
    }
};

} // namespace

TetLocator::TetLocator(const PolyMesh& mesh) : tets_(mesh), filter_(std::make_unique<TetFilter>(tets_))
{
    tets_.releaseNeighbours(); // the walk reads them from its filter records
    std::vector<CGAL::Bbox_3> boxes(static_cast<std::size_t>(mesh.nCells()));
    const auto& x = mesh.points();
    for (int c = 0; c < mesh.nCells(); ++c) {
        const Eigen::Vector3d& cc = mesh.cellCentres()[c];
        double lo[3] = {cc.x(), cc.y(), cc.z()}, hi[3] = {cc.x(), cc.y(), cc.z()};
        for (int f : mesh.cellFaces(c))
            for (int p : mesh.face(f))
                for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], x[p][k]), hi[k] = std::max(hi[k], x[p][k]);
        boxes[c] = CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    }
    tree_ = std::make_unique<Tree>(std::move(boxes));
    tree_->tree.insert(boost::counting_iterator<int>(0), boost::counting_iterator<int>(mesh.nCells()), tree_->boxes);
    tree_->tree.build();
}

TetLocator::~TetLocator() = default;

int TetLocator::globalTet(const Eigen::Vector3d& x) const
{
    PointInCellTraversal traversal{*filter_, ExactTetTest(tets_), tets_, x};
    if (tree_->tree.size() > 0) tree_->tree.traversal(x, traversal);
    return traversal.tet;
}

// Walk from tet t to the tet holding x; -1 when it reaches a boundary facet (the domain is not
// convex, x may still be inside) or takes too long. `steps` (optional) counts the crossings.
int TetLocator::walk(int t, const Eigen::Vector3d& x, int* steps) const
{
    const ExactTetTest exact(tets_);
    for (int n = 0; t >= 0 && n < maxWalkSteps; ++n) {
        __builtin_prefetch(&tets_.tets()[t]); // the vertices location() reads if x is in t
        const int k = decide(*filter_, exact, t, x);
        if (k < 0) {
            if (steps) *steps = n;
            return t;
        }
        t = filter_->neighbour(t, k); // negative: a boundary facet or an open cell surface
    }
    return -1;
}

TetLocation TetLocator::location(int tet, const Eigen::Vector3d& x) const
{
    // Barycentric weights as ratios of sub-volumes to the tet volume (the numerators of
    // ExactTetTest), gradients = facet normals over the volume (x 6).
    const Tet& t = tets_.tets()[tet];
    const Eigen::Vector3d& c = tets_.cellCentres()[t.cell];
    const auto& p = tets_.points();
    const Eigen::Vector3d e1 = p[t.p[0]] - c, e2 = p[t.p[1]] - c, e3 = p[t.p[2]] - c, dx = x - c;
    const Eigen::Vector3d n1 = e2.cross(e3), n2 = e3.cross(e1), n3 = e1.cross(e2);
    const double inv = 1.0 / e1.dot(n1);
    TetLocation r{tet, t.cell, {0.0, dx.dot(n1) * inv, dx.dot(n2) * inv, dx.dot(n3) * inv}, {n1 * inv, n2 * inv, n3 * inv}};
    r.weights[0] = 1.0 - r.weights[1] - r.weights[2] - r.weights[3];
    return r;
}

TetLocation TetLocator::locate(const Eigen::Vector3d& x) const
{
    if (!x.allFinite() || !filter_->inBox(x)) return {};
    const int t = globalTet(x);
    return t >= 0 ? location(t, x) : TetLocation{};
}

int TetLocator::locateTet(const Eigen::Vector3d& x, int& hint) const
{
    if (!x.allFinite() || !filter_->inBox(x)) return -1;
    const int nTets = static_cast<int>(tets_.tets().size());
    int t = hint >= 0 && hint < nTets ? walk(hint, x, nullptr) : -1;
    if (t < 0) t = globalTet(x);
    if (t >= 0) hint = t;
    return t;
}

TetLocation TetLocator::locate(const Eigen::Vector3d& x, int& hint) const
{
    const int t = locateTet(x, hint);
    return t >= 0 ? location(t, x) : TetLocation{};
}

namespace {

// Points walked together per sweep (stack arrays), and the queries between a prefetch and its
// use: about the memory latency (~200 ns on the benchmark machine) over the time of one test.
constexpr std::size_t batchChunk = 256;
constexpr std::size_t prefetchAhead = 8;

} // namespace

void TetLocator::locateTets(std::span<const Eigen::Vector3d> x, std::span<int> hints, std::span<int> tets) const
{
    enum State : unsigned char { walking, found, global, nowhere };
    const std::size_t n = std::min({x.size(), hints.size(), tets.size()});
    const int nTets = static_cast<int>(tets_.tets().size());
    const ExactTetTest exact(tets_);
    std::array<int, batchChunk> tet;
    std::array<State, batchChunk> state;
    std::array<unsigned short, batchChunk> active;
    for (std::size_t first = 0; first < n; first += batchChunk) {
        const std::size_t m = std::min(batchChunk, n - first);
        std::size_t nActive = 0;
        for (std::size_t j = 0; j < m; ++j) {
            const int h = hints[first + j];
            tet[j] = h;
            const bool candidate = x[first + j].allFinite() && filter_->inBox(x[first + j]);
            state[j] = !candidate ? nowhere : (h >= 0 && h < nTets ? walking : global);
            if (state[j] == walking) active[nActive++] = static_cast<unsigned short>(j);
        }
        // Sweeps: every walking point tests its current tet and crosses at most one facet, the
        // same decisions as walk() in the same order per point.
        for (int sweep = 0; nActive > 0 && sweep < maxWalkSteps; ++sweep) {
            for (std::size_t a = 0; a < std::min(prefetchAhead, nActive); ++a) prefetchWalk(tet[active[a]]);
            std::size_t kept = 0;
            for (std::size_t a = 0; a < nActive; ++a) {
                if (a + prefetchAhead < nActive) prefetchWalk(tet[active[a + prefetchAhead]]);
                const std::size_t j = active[a];
                const int k = decide(*filter_, exact, tet[j], x[first + j]);
                if (k < 0) {
                    state[j] = found;
                } else if (filter_->neighbour(tet[j], k) < 0) {
                    state[j] = global;
                } else {
                    tet[j] = filter_->neighbour(tet[j], k);
                    active[kept++] = static_cast<unsigned short>(j);
                }
            }
            nActive = kept;
        }
        for (std::size_t a = 0; a < nActive; ++a) state[active[a]] = global;
        for (std::size_t j = 0; j < m; ++j) {
            const std::size_t i = first + j;
            if (state[j] == global) tet[j] = globalTet(x[i]), state[j] = tet[j] >= 0 ? found : nowhere;
            tets[i] = state[j] == found ? tet[j] : -1;
            if (state[j] == found) hints[i] = tet[j];
        }
    }
}

void TetLocator::locate(std::span<const Eigen::Vector3d> x, std::span<int> hints, std::span<TetLocation> out) const
{
    const std::size_t n = std::min({x.size(), hints.size(), out.size()});
    std::array<int, batchChunk> tet;
    for (std::size_t first = 0; first < n; first += batchChunk) {
        const std::size_t m = std::min(batchChunk, n - first);
        locateTets(x.subspan(first, m), hints.subspan(first, m), std::span<int>(tet.data(), m));
        // Weights, with the topology and then (having arrived) the geometry of points ahead prefetched.
        for (std::size_t j = 0; j < m; ++j) {
            if (j + prefetchAhead < m && tet[j + prefetchAhead] >= 0) prefetchTet(tet[j + prefetchAhead]);
            if (j + prefetchAhead / 2 < m && tet[j + prefetchAhead / 2] >= 0) prefetchGeometry(tet[j + prefetchAhead / 2]);
            out[first + j] = tet[j] >= 0 ? location(tet[j], x[first + j]) : TetLocation{};
        }
    }
}

void TetLocator::prefetchWalk(int t) const
{
    filter_->prefetch(t);
    prefetchTet(t);
}

void TetLocator::prefetchTet(int t) const { __builtin_prefetch(&tets_.tets()[t]); }

void TetLocator::prefetchGeometry(int t) const
{
    const Tet& tet = tets_.tets()[t];
    __builtin_prefetch(&tets_.cellCentres()[tet.cell]);
    for (int p : tet.p) __builtin_prefetch(&tets_.points()[p]);
}

int TetLocator::walkSteps(const Eigen::Vector3d& x, int hint) const
{
    int steps = -1;
    if (x.allFinite() && filter_->inBox(x) && hint >= 0 && hint < static_cast<int>(tets_.tets().size()))
        walk(hint, x, &steps);
    return steps;
}

int TetLocator::nUnfilteredTets() const { return filter_->nUnfiltered(); }

std::size_t TetLocator::memoryBytes() const
{
    // CGAL stores one primitive per cell and one node (box + two child pointers) per inner node.
    const std::size_t n = tree_->boxes.size();
    return tets_.memoryBytes() + filter_->memoryBytes() + n * sizeof(CGAL::Bbox_3) + n * sizeof(CellPrimitive) +
           n * (sizeof(CGAL::Bbox_3) + 2 * sizeof(void*));
}

} // namespace fnz::mesh
