#include "VertexRecords.h"

#include <Eigen/Geometry>

#include <array>

namespace fnz::mesh {

namespace {
Eigen::Matrix3d outer(const Eigen::Vector3d& du, const Eigen::Vector3d& g) { return du * g.transpose(); } // as FieldInterpolator's
}

VertexRecords::VertexRecords(const TetDecomposition& tets, const FieldInterpolator<Eigen::Vector3d>& field, Scheme scheme)
{
    if (scheme != Scheme::cellPoint && scheme != Scheme::leastSquaresCellPoint) return;
    const bool gradients = scheme == Scheme::leastSquaresCellPoint; // cellPoint's L needs none
    auto fill = [&](std::vector<VertexRecord>& out, const std::vector<Eigen::Vector3d>& x,
                    const std::vector<Eigen::Vector3d>& value, const std::vector<Eigen::Matrix3d>& gradient) {
        out.resize(x.size());
        for (std::size_t i = 0; i < x.size(); ++i)
            out[i] = {x[i], value[i], gradients ? gradient[i] : Eigen::Matrix3d::Zero()};
    };
    fill(cells_, tets.cellCentres(), field.cellValues(), field.cellGradients());
    fill(points_, tets.points(), field.pointValues(), field.pointGradients());
}

void VertexRecords::prefetch(const Tet& t) const
{
    for (const VertexRecord* r : {&cells_[t.cell], &points_[t.p[0]], &points_[t.p[1]], &points_[t.p[2]]}) {
        __builtin_prefetch(r);
        __builtin_prefetch(reinterpret_cast<const char*>(r) + 64);
    }
}

void VertexRecords::interpolate(Scheme s, const Tet& t, const Eigen::Vector3d& x, Eigen::Vector3d& u,
                                Eigen::Matrix3d& gradU) const
{
    const VertexRecord& C = cells_[t.cell];
    const VertexRecord& P0 = points_[t.p[0]];
    const VertexRecord& P1 = points_[t.p[1]];
    const VertexRecord& P2 = points_[t.p[2]];
    // TetLocator::location's weights and weight gradients, expression for expression.
    const Eigen::Vector3d& c = C.x;
    const Eigen::Vector3d e1 = P0.x - c, e2 = P1.x - c, e3 = P2.x - c, dx = x - c;
    const Eigen::Vector3d n1 = e2.cross(e3), n2 = e3.cross(e1), n3 = e1.cross(e2);
    const double inv = 1.0 / e1.dot(n1);
    std::array<double, 4> w = {0.0, dx.dot(n1) * inv, dx.dot(n2) * inv, dx.dot(n3) * inv};
    w[0] = 1.0 - w[1] - w[2] - w[3];
    // FieldInterpolator::value and ::gradient of the two tet schemes.
    u = Eigen::Vector3d(w[0] * C.value + w[1] * P0.value + w[2] * P1.value + w[3] * P2.value);
    if (s == Scheme::leastSquaresCellPoint) {
        gradU = Eigen::Matrix3d(w[0] * C.gradient + w[1] * P0.gradient + w[2] * P1.gradient + w[3] * P2.gradient);
        return;
    }
    const std::array<Eigen::Vector3d, 3> g = {n1 * inv, n2 * inv, n3 * inv};
    const Eigen::Vector3d& uc = C.value;
    gradU = Eigen::Matrix3d(outer(P0.value - uc, g[0]) + outer(P1.value - uc, g[1]) + outer(P2.value - uc, g[2]));
}

} // namespace fnz::mesh
