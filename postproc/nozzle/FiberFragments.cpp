#include "FiberFragments.h"

#include "InputError.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fnz::postproc {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Union-find over 0..n-1 with path halving and union by size.
class DisjointSets {
public:
    explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) { std::iota(parent_.begin(), parent_.end(), 0); }
    std::size_t find(std::size_t i)
    {
        while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
        return i;
    }
    void unite(std::size_t a, std::size_t b)
    {
        a = find(a), b = find(b);
        if (a == b) return;
        if (size_[a] < size_[b]) std::swap(a, b);
        parent_[b] = a;
        size_[a] += size_[b];
    }

private:
    std::vector<std::size_t> parent_, size_;
};

} // namespace

ChainShape chainShape(const std::vector<Vector3d>& x)
{
    ChainShape s;
    s.points = x.size();
    if (x.size() < 2) return s;
    for (std::size_t k = 0; k + 1 < x.size(); ++k) {
        s.contour += (x[k + 1] - x[k]).norm();
        if (k + 2 < x.size()) {
            const Vector3d ab = x[k + 1] - x[k], bc = x[k + 2] - x[k + 1], ca = x[k] - x[k + 2];
            const double denom = ab.norm() * bc.norm() * ca.norm();
            // 4 area = 2 |ab x bc|; coincident points give no curvature.
            if (denom > 0.0) s.maxCurvature = std::max(s.maxCurvature, 2.0 * ab.cross(bc).norm() / denom);
        }
    }
    s.endToEnd = (x.back() - x.front()).norm();
    s.straightness = s.contour > 0.0 ? s.endToEnd / s.contour : 1.0;
    return s;
}

double principalLength(const std::vector<Vector3d>& x, double diameter)
{
    if (x.size() < 2) return diameter;
    Vector3d mean = Vector3d::Zero();
    for (const Vector3d& p : x) mean += p;
    mean /= static_cast<double>(x.size());
    Matrix3d c = Matrix3d::Zero();
    for (const Vector3d& p : x) c += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(c);
    const Vector3d axis = eig.eigenvectors().col(2); // eigenvalues ascending: the largest
    double lo = 0.0, hi = 0.0;
    for (const Vector3d& p : x) {
        const double t = (p - mean).dot(axis);
        lo = std::min(lo, t), hi = std::max(hi, t);
    }
    return hi - lo + diameter;
}

std::vector<std::vector<std::size_t>> bondsByFiber(const io::FiberFrame& fr, const std::string& where)
{
    const std::size_t nf = fr.fiberId.size(), ns = fr.position.size();
    const auto fail = [&](const std::string& what) {
        throw InputError(where + " (t = " + std::to_string(fr.time) + " s): " + what);
    };
    if (fr.firstSphere.size() != nf || fr.sphereCount.size() != nf || fr.spheresPerRing.size() != nf)
        fail("fiber/firstSphere, sphereCount and spheresPerRing need one entry per fiber (" + std::to_string(nf) + ")");
    if (fr.bondSpheres.size() != fr.bondState.size())
        fail("bond/spheres has " + std::to_string(fr.bondSpheres.size()) + " rows but bond/state " +
             std::to_string(fr.bondState.size()) + " entries; expected one state per bond");
    std::vector<long> owner(ns, -1);
    for (std::size_t f = 0; f < nf; ++f) {
        const long first = fr.firstSphere[f], count = fr.sphereCount[f];
        if (first < 0 || count < 1 || static_cast<std::size_t>(first) + static_cast<std::size_t>(count) > ns)
            fail("fiber " + std::to_string(fr.fiberId[f]) + ": spheres [" + std::to_string(first) + ", " +
                 std::to_string(first + count) + ") do not fit the frame's " + std::to_string(ns) + " spheres");
        for (long k = first; k < first + count; ++k) owner[static_cast<std::size_t>(k)] = static_cast<long>(f);
    }
    std::vector<std::vector<std::size_t>> out(nf);
    for (std::size_t b = 0; b < fr.bondSpheres.size(); ++b) {
        const auto [i, j] = fr.bondSpheres[b];
        const std::string name = "bond " + std::to_string(b) + " (spheres " + std::to_string(i) + ", " +
                                 std::to_string(j) + ")";
        if (fr.bondState[b] != 0 && fr.bondState[b] != 1)
            fail(name + ": bond/state " + std::to_string(fr.bondState[b]) + "; expected 0 (intact) or 1 (broken)");
        if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= ns || static_cast<std::size_t>(j) >= ns || i == j)
            fail(name + ": expected two different sphere indices from 0 to " + std::to_string(ns) + " - 1");
        const long fi = owner[static_cast<std::size_t>(i)], fj = owner[static_cast<std::size_t>(j)];
        if (fi < 0 || fi != fj)
            fail(name + ": joins spheres of " + (fi < 0 ? std::string("no fiber") : "fiber " + std::to_string(fr.fiberId[fi])) +
                 " and " + (fj < 0 ? std::string("no fiber") : "fiber " + std::to_string(fr.fiberId[fj])) +
                 "; expected a bond within one fiber");
        out[static_cast<std::size_t>(fi)].push_back(b);
    }
    return out;
}

std::vector<Fragment> fiberFragments(const io::FiberFrame& fr, std::size_t f, const std::vector<std::size_t>& bonds)
{
    const long first = fr.firstSphere[f];
    const auto n = static_cast<std::size_t>(fr.sphereCount[f]);
    DisjointSets sets(n);
    for (std::size_t b : bonds)
        if (fr.bondState[b] == 0)
            sets.unite(static_cast<std::size_t>(fr.bondSpheres[b][0] - first),
                       static_cast<std::size_t>(fr.bondSpheres[b][1] - first));
    // Components in order of their first sphere (spheres visited in ascending order).
    std::vector<long> slot(n, -1);
    std::vector<Fragment> out;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t root = sets.find(k);
        if (slot[root] < 0) slot[root] = static_cast<long>(out.size()), out.emplace_back();
        out[static_cast<std::size_t>(slot[root])].spheres.push_back(first + static_cast<long>(k));
    }
    std::vector<Vector3d> x;
    for (Fragment& frag : out) {
        x.clear();
        double radiusSum = 0.0;
        for (long s : frag.spheres) {
            x.push_back(fr.position[static_cast<std::size_t>(s)]);
            frag.centroid += x.back();
            radiusSum += fr.radius[static_cast<std::size_t>(s)];
        }
        const auto m = static_cast<double>(frag.spheres.size());
        frag.centroid /= m;
        frag.length = principalLength(x, 2.0 * radiusSum / m);
    }
    return out;
}

std::vector<Vector3d> fragmentAxis(const io::FiberFrame& fr, std::size_t f, const Fragment& frag)
{
    const long first = fr.firstSphere[f], m = std::max(1, fr.spheresPerRing[f]);
    const long rings = fr.sphereCount[f] / m;
    std::vector<long> inRing(static_cast<std::size_t>(rings), 0);
    for (long s : frag.spheres)
        if ((s - first) / m < rings) ++inRing[static_cast<std::size_t>((s - first) / m)];
    // The longest run of whole rings.
    long bestStart = 0, bestLength = 0;
    for (long r = 0; r < rings;) {
        if (inRing[static_cast<std::size_t>(r)] != m) {
            ++r;
            continue;
        }
        long e = r;
        while (e < rings && inRing[static_cast<std::size_t>(e)] == m) ++e;
        if (e - r > bestLength) bestStart = r, bestLength = e - r;
        r = e;
    }
    std::vector<Vector3d> axis;
    for (long r = bestStart; r < bestStart + bestLength; ++r) {
        Vector3d c = Vector3d::Zero();
        for (long k = 0; k < m; ++k) c += fr.position[static_cast<std::size_t>(first + r * m + k)];
        axis.push_back(c / static_cast<double>(m));
    }
    return axis;
}

} // namespace fnz::postproc
