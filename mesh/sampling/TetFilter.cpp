#include "TetFilter.h"

#include <Eigen/Geometry>

#include <cfloat>
#include <cmath>
#include <limits>

namespace fnz::mesh {

namespace {

// Tets whose edge-length product exceeds this multiple of their volume (x 6) are left to the
// exact test: below it the double inverse is accurate to ~1e-9 relative, far inside the
// float bound of 2^-24 = 6e-8 that TetFilter::classify allows for.
constexpr double maxConditioning = 1e6;

// A float that carries `v` to 2^-24 relative: zero, or a normal, finite float.
bool representable(double v)
{
    const double a = std::abs(v);
    return a == 0.0 || (a >= static_cast<double>(FLT_MIN) && a <= static_cast<double>(FLT_MAX));
}

// Largest box half-size the float evaluation handles (products of coordinates and inverse
// lengths stay far below FLT_MAX = 3.4e38).
constexpr double maxFilterReach = 1e15;

} // namespace

TetFilter::TetFilter(const TetDecomposition& d)
{
    const auto& x = d.points();
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    if (!x.empty()) lo = hi = x[0];
    for (const auto& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    for (const auto& c : d.cellCentres()) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
    origin_ = 0.5 * (lo + hi);
    // Meshes beyond float range keep an empty filter box: every query is deferred (never in practice).
    halfSize_ = (0.5 * (hi - lo)).maxCoeff();
    const bool usable = std::isfinite(halfSize_) && halfSize_ < maxFilterReach;
    reach_ = usable ? std::nextafter(static_cast<float>(halfSize_), FLT_MAX) : 0.0f;

    // Weight k = 1..3 is g_k . (x - c) (the centre c is vertex 0), so at the origin
    // c_k[3] = -g_k . (c - origin) and |c_k[3]| <= |g_k|_1 reach <= 3 |g_k|_1 reach.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    tets_.resize(d.tets().size());
    for (std::size_t t = 0; t < tets_.size(); ++t) {
        const Tet& tet = d.tets()[t];
        FilterTet& r = tets_[t];
        const Eigen::Vector3d& c = d.cellCentres()[tet.cell];
        const Eigen::Vector3d e1 = x[tet.p[0]] - c, e2 = x[tet.p[1]] - c, e3 = x[tet.p[2]] - c;
        const double det = e1.dot(e2.cross(e3));
        const double edges = e1.norm() * e2.norm() * e3.norm();
        bool ok = usable && det > 0.0 && std::isfinite(det) && edges <= maxConditioning * det;
        Eigen::Vector3d g[4];
        g[1] = e2.cross(e3) / det, g[2] = e3.cross(e1) / det, g[3] = e1.cross(e2) / det;
        for (int k = 1; k < 4 && ok; ++k) {
            const double offset = -g[k].dot(c - origin_);
            for (int j = 0; j < 4; ++j) {
                const double v = j < 3 ? g[k][j] : offset;
                ok = ok && representable(v);
                if (ok) r.c[j][k - 1] = static_cast<float>(v);
            }
        }
        if (!ok) {
            for (auto& row : r.c)
                for (float& v : row) v = nan;
            ++nUnfiltered_;
        }
        r.nb = d.neighbours()[t];
    }
}

} // namespace fnz::mesh
