// The locator's walk records (float weights and neighbours in one cache line per tet, the vertex
// records beside them) against a brute-force search over every tet with an independent test:
// the tets found by the global search, by walks from random hints and by the batch calls, and the
// values and gradients interpolated there, for random points inside and outside a skewed graded
// mesh and for points on faces, edges and vertices of a uniform one.
#include "MeshCases.h"

#include "FlowSampler.h"
#include "PolyMesh.h"
#include "VolField.h"

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <random>

using namespace fnz::mesh;
using fnz::test::BoxSpec;
using fnz::test::TempDir;
namespace fs = std::filesystem;

namespace {

// The four vertices of tet t: cell centre, then its three points.
std::array<Eigen::Vector3d, 4> vertices(const TetDecomposition& d, int t)
{
    const Tet& tet = d.tets()[t];
    return {d.cellCentres()[tet.cell], d.points()[tet.p[0]], d.points()[tet.p[1]], d.points()[tet.p[2]]};
}

// Six times the signed volume of (a, b, c, e).
double volume6(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& e)
{
    return (b - a).dot((c - a).cross(e - a));
}

// Volume of the tet with vertex k replaced by x: the numerator of barycentric weight k.
double numerator(const std::array<Eigen::Vector3d, 4>& v, int k, const Eigen::Vector3d& x)
{
    std::array<Eigen::Vector3d, 4> w = v;
    w[k] = x;
    return volume6(w[0], w[1], w[2], w[3]);
}

// Brute force over every tet for points where double arithmetic decides every sign with a wide
// margin: the tet whose four numerators are all clearly positive (-1: none), or -2 when some
// tet has a numerator too close to 0 to call (the caller draws another point).
int bruteForceGeneric(const TetDecomposition& d, const Eigen::Vector3d& x, double scale3)
{
    int found = -1;
    for (int t = 0; t < static_cast<int>(d.tets().size()); ++t) {
        const auto v = vertices(d, t);
        bool in = true;
        for (int k = 0; k < 4; ++k) {
            const double n = numerator(v, k, x);
            if (std::abs(n) < 1e-9 * scale3) return -2;
            in = in && n > 0.0;
        }
        if (in) {
            if (found >= 0) return -3; // two tets hold x: the tets overlap
            found = t;
        }
    }
    return found;
}

// Brute force with the perturbation rule x + eps (1, eps, eps^2), for meshes and points whose
// coordinates are small dyadic rationals (every numerator below is exact in double): weight k is
// positive when its numerator is, or, when that is 0, when the first non-zero component of its
// gradient in x is. Returns the tet (-1: none, -3: several).
int bruteForcePerturbed(const TetDecomposition& d, const Eigen::Vector3d& x)
{
    int found = -1;
    for (int t = 0; t < static_cast<int>(d.tets().size()); ++t) {
        const auto v = vertices(d, t);
        bool in = true;
        for (int k = 0; k < 4 && in; ++k) {
            const double n = numerator(v, k, x);
            if (n != 0.0) {
                in = n > 0.0;
                continue;
            }
            int s = 0; // the numerator is linear in x: its gradient by exact differences
            for (int j = 0; j < 3 && s == 0; ++j) {
                const double g = numerator(v, k, x + Eigen::Vector3d::Unit(j)) - n;
                s = g > 0.0 ? 1 : (g < 0.0 ? -1 : 0);
            }
            in = s > 0;
        }
        if (in) {
            if (found >= 0) return -3;
            found = t;
        }
    }
    return found;
}

// Barycentric weights of x in tet t by a 3x3 solve (not the locator's cross products).
std::array<double, 4> solvedWeights(const TetDecomposition& d, int t, const Eigen::Vector3d& x)
{
    const auto v = vertices(d, t);
    Eigen::Matrix3d m;
    m << v[1] - v[0], v[2] - v[0], v[3] - v[0];
    const Eigen::Vector3d l = m.partialPivLu().solve(x - v[0]);
    return {1.0 - l.sum(), l[0], l[1], l[2]};
}

// A skewed graded box with U = u(cell centre) in the cells, no-slip walls, zeroGradient elsewhere.
// Any cell values will do for these tests (the references interpolate the interpolator's own
// cell and point data): a smooth, non-linear field.
void writeSmoothCase(const fs::path& dir, int nx, int ny, int nz, const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& u)
{
    BoxSpec spec;
    spec.nx = nx, spec.ny = ny, spec.nz = nz, spec.skewed = true;
    fnz::test::makeBoxCase(dir, spec);
    std::vector<Eigen::Vector3d> internal;
    const PolyMesh mesh = readPolyMesh(dir);
    for (const auto& c : mesh.cellCentres()) internal.push_back(u(c));
    fnz::test::writeVectorField(dir / "0/U", "U", internal,
                                {{"walls", "noSlip", {}}, {"inlet", "zeroGradient", {}}, {"outlet", "zeroGradient", {}}});
}

} // namespace

TEST_CASE("walk records: tets and interpolated values equal a brute-force search", "[mesh][locator][sampler]")
{
    TempDir tmp("walk-records");
    writeSmoothCase(tmp.path(), 5, 4, 6, [](const Eigen::Vector3d& c) {
        return Eigen::Vector3d(std::sin(c.x()) + c.z(), c.x() * c.y(), std::cos(c.y() - 0.3 * c.z()));
    });
    const PolyMesh mesh = readPolyMesh(tmp.path());
    const VolVectorField U = readVolVectorField(tmp.path(), "0", "U", mesh);
    auto locator = std::make_shared<const TetLocator>(mesh);
    const TetDecomposition& d = locator->decomposition();
    const FlowSampler sampler(locator, mesh, U, Scheme::leastSquaresCellPoint);
    const FlowSampler cellPoint(locator, mesh, U, Scheme::cellPoint);
    const auto& f = sampler.interpolator();
    const int nTets = static_cast<int>(d.tets().size());

    Eigen::Vector3d lo = mesh.points()[0], hi = lo;
    for (const auto& p : mesh.points()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double scale3 = std::pow((hi - lo).maxCoeff(), 3);
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(-0.1, 1.1); // 10 % beyond the box on each side
    std::uniform_int_distribution<int> anyTet(0, nTets - 1);
    std::vector<Eigen::Vector3d> x;
    std::vector<int> expected;
    int skipped = 0;
    while (x.size() < 1500) {
        const Eigen::Vector3d p = lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
        const int t = bruteForceGeneric(d, p, scale3);
        REQUIRE(t != -3); // the tets never overlap
        if (t == -2) {
            ++skipped;
            continue;
        }
        x.push_back(p);
        expected.push_back(t);
    }
    const long inside = std::count_if(expected.begin(), expected.end(), [](int t) { return t >= 0; });
    CHECK(inside > 400); // the skewed block fills ~60 % of its box, the points overfill it
    CHECK(inside < 1100);
    CHECK(skipped < 15);

    // Global search, walks from random (mostly distant) hints, and the batch calls.
    std::vector<int> hints(x.size()), batchHints(x.size());
    for (auto& h : hints) h = anyTet(rng);
    batchHints = hints;
    std::vector<int> sampleHints = hints, batchSampleHints = hints;
    std::vector<TetLocation> batch(x.size());
    locator->locate(x, batchHints, batch);
    std::vector<FlowSampler::Sample> batchSamples(x.size());
    sampler.sample(x, batchSampleHints, batchSamples);
    double worstU = 0.0, worstL = 0.0, worstCellPointU = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        INFO("point " << i << " (" << x[i].transpose() << "), brute-force tet " << expected[i]);
        CHECK(locator->locate(x[i]).tet == expected[i]);
        int h = hints[i];
        CHECK(locator->locate(x[i], h).tet == expected[i]);
        CHECK(batch[i].tet == expected[i]);
        const FlowSampler::Sample s = sampler.sample(x[i], sampleHints[i]);
        CHECK(s.inside == (expected[i] >= 0));
        CHECK(batchSamples[i].inside == s.inside);
        if (expected[i] < 0) {
            CHECK(s.cell == -1);
            CHECK(std::isnan(s.u.x()));
            continue;
        }
        CHECK(h == expected[i]);
        CHECK(sampleHints[i] == expected[i]);
        CHECK(batchHints[i] == expected[i]);
        const int t = expected[i];
        const Tet& tet = d.tets()[t];
        CHECK(s.cell == tet.cell);
        const auto w = solvedWeights(d, t, x[i]);
        const Eigen::Vector3d uRef = w[0] * f.cellValues()[tet.cell] + w[1] * f.pointValues()[tet.p[0]] +
                                     w[2] * f.pointValues()[tet.p[1]] + w[3] * f.pointValues()[tet.p[2]];
        const Eigen::Matrix3d lRef = w[0] * f.cellGradients()[tet.cell] + w[1] * f.pointGradients()[tet.p[0]] +
                                     w[2] * f.pointGradients()[tet.p[1]] + w[3] * f.pointGradients()[tet.p[2]];
        worstU = std::max(worstU, (s.u - uRef).norm() / std::max(1.0, uRef.norm()));
        worstL = std::max(worstL, (s.gradU - lRef).norm() / std::max(1.0, lRef.norm()));
        CHECK(batchSamples[i].u == s.u);
        CHECK(batchSamples[i].gradU == s.gradU);
        worstCellPointU = std::max(worstCellPointU, (cellPoint.sample(x[i]).u - uRef).norm() / std::max(1.0, uRef.norm()));
    }
    // Two roundings of weights near 1 (cross products against a solve) on values O(1): 1e-12 is
    // 3 decades above the difference and far below any other tet's interpolant (O(h |grad u|)).
    INFO("worst relative |u - reference| " << worstU << ", |L - reference| " << worstL);
    CHECK(worstU < 1e-12);
    CHECK(worstL < 1e-12);
    CHECK(worstCellPointU < 1e-12);
}

TEST_CASE("walk records: points on and next to faces, edges and vertices land in the brute-force tet",
          "[mesh][locator]")
{
    TempDir tmp("walk-records-faces");
    BoxSpec spec;
    spec.nx = 4, spec.ny = 4, spec.nz = 4; // unit cells on [0, 4]^3
    fnz::test::makeBoxCase(tmp.path(), spec);
    const PolyMesh mesh = readPolyMesh(tmp.path());
    const TetLocator locator(mesh);
    const TetDecomposition& d = locator.decomposition();
    // The brute force is exact only for dyadic coordinates: points at integers, centres at halves.
    for (const auto& p : d.points()) REQUIRE((p - p.array().round().matrix()).norm() == 0.0);
    for (const auto& c : d.cellCentres()) REQUIRE((2.0 * c - (2.0 * c).array().round().matrix()).norm() == 0.0);
    std::mt19937 rng(43);
    std::uniform_int_distribution<int> anyTet(0, static_cast<int>(d.tets().size()) - 1);
    // Quarter-integer grid from -0.25 to 4.25: mesh points, edge and face midpoints, centres, and
    // points on the diagonals of the fan triangles and on the internal facets through the centres.
    std::vector<Eigen::Vector3d> x;
    for (int i = -1; i <= 17; ++i)
        for (int j = -1; j <= 17; ++j)
            for (int k = -1; k <= 17; ++k) x.push_back(0.25 * Eigen::Vector3d(i, j, k));
    const std::size_t onGrid = x.size();
    // Near them: offsets of 2^-8 to 2^-40 along the eight diagonals, from points whose weights
    // the float walk records call certain (2^-8) to ones only the exact test decides; still
    // dyadic, so the brute force stays exact (at most ~45 significant bits in any numerator).
    std::uniform_int_distribution<std::size_t> anyGridPoint(0, onGrid - 1);
    for (int n = 0; n < 300; ++n) {
        const Eigen::Vector3d base = x[anyGridPoint(rng)];
        for (int e : {8, 12, 16, 20, 24, 30, 40})
            for (int signs = 0; signs < 8; ++signs) {
                const Eigen::Vector3d dir(signs & 1 ? 1 : -1, signs & 2 ? 1 : -1, signs & 4 ? 1 : -1);
                x.push_back(base + std::ldexp(1.0, -e) * dir);
            }
    }
    std::vector<int> hints(x.size()), batchHints;
    for (auto& h : hints) h = anyTet(rng);
    batchHints = hints;
    std::vector<TetLocation> batch(x.size());
    locator.locate(x, batchHints, batch);
    int inside = 0, several = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const int expected = bruteForcePerturbed(d, x[i]);
        several += expected == -3;
        if (i < onGrid) inside += expected >= 0;
        INFO("point (" << x[i].transpose() << ")");
        CHECK(locator.locate(x[i]).tet == expected);
        int h = hints[i];
        CHECK(locator.locate(x[i], h).tet == expected);
        CHECK(batch[i].tet == expected);
    }
    CHECK(several == 0);
    // The grid in the half-open box [0, 4)^3: 16^3 points inside, the rest (on the +x/+y/+z faces
    // and beyond) outside.
    CHECK(inside == 16 * 16 * 16);
}

TEST_CASE("vertex records: hinted and batch samples equal the interpolator at location(), bit for bit", "[mesh][sampler]")
{
    TempDir tmp("vertex-records");
    writeSmoothCase(tmp.path(), 6, 5, 4, [](const Eigen::Vector3d& c) {
        return Eigen::Vector3d(c.x() * c.z() - 1.0, std::exp(0.2 * c.y()), c.x() - 2.0 * c.y() * c.y());
    });
    const PolyMesh mesh = readPolyMesh(tmp.path());
    const VolVectorField U = readVolVectorField(tmp.path(), "0", "U", mesh);
    auto locator = std::make_shared<const TetLocator>(mesh);
    Eigen::Vector3d lo = mesh.points()[0], hi = lo;
    for (const auto& p : mesh.points()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    std::mt19937 rng(47);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Eigen::Vector3d> x;
    for (int i = 0; i < 1000; ++i) x.push_back(lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo));
    for (Scheme s : {Scheme::cellPoint, Scheme::leastSquaresCellPoint}) {
        const FlowSampler sampler(locator, mesh, U, s);
        std::vector<int> hints(x.size(), 0), batchHints(x.size(), 0);
        std::vector<FlowSampler::Sample> batch(x.size());
        sampler.sample(x, batchHints, batch);
        int inside = 0, differs = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const TetLocation at = locator->locate(x[i]);
            // The interpolator's own functions at the locator's weights (the path of evaluate()).
            const FlowSampler::Sample reference = sampler.evaluate(at, x[i]);
            const FlowSampler::Sample hinted = sampler.sample(x[i], hints[i]);
            REQUIRE(hinted.inside == at.inside());
            REQUIRE(batch[i].inside == at.inside());
            if (!at.inside()) continue;
            ++inside;
            CHECK(hinted.cell == at.cell);
            CHECK(batch[i].cell == at.cell);
            CHECK(hinted.u == reference.u);
            CHECK(hinted.gradU == reference.gradU);
            CHECK(batch[i].u == reference.u);
            CHECK(batch[i].gradU == reference.gradU);
            // The field is not linear: neighbouring tets interpolate differently, so equality
            // above is not a coincidence of a trivial field.
            int other = locator->decomposition().cellTetStart(at.cell) == at.tet ? at.tet + 1 : at.tet - 1;
            const TetLocation elsewhere = locator->location(other, x[i]);
            const Eigen::Vector3d uOther = sampler.interpolator().value(s, elsewhere, x[i]);
            differs += (uOther - reference.u).norm() > 1e-9;
        }
        INFO(schemeName(s));
        CHECK(inside > 400);
        CHECK(differs > inside / 2);
    }
}
