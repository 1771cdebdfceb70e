#include "FiberMechanics.h"

#include <Eigen/Geometry>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fnz::dem {

using Eigen::Matrix3d;
using Eigen::Vector3d;

void fiberBondLoads(ParticleStore& store, int fiber, const FiberConfiguration& c, std::span<Vector3d> F,
                    std::span<Vector3d> T)
{
    const FiberArrays& f = store.fibers;
    BondArrays& b = store.bonds;
    const int first = f.firstSphere[fiber];
    for (std::size_t k = 0; k < F.size(); ++k) {
        F[k].setZero();
        T[k].setZero();
    }
    const int end = f.firstBond[fiber] + f.bondCount[fiber];
    for (int m = f.firstBond[fiber]; m < end; ++m) {
        if (b.broken[m]) continue;
        const int i = b.i[m] - first, j = b.j[m] - first;
        const BondLoad load = beamBondLoad(b.stiffness[m], b.ref[m], c.x[i], c.R[i], c.x[j], c.R[j]);
        b.stress[m] = bondStress(b.stiffness[m], load);
        F[i] += load.Fi;
        T[i] += load.Ti;
        F[j] += load.Fj;
        T[j] += load.Tj;
    }
}

TrussSprings trussSprings(const FiberTemplate& t)
{
    TrussSprings s;
    if (!t.truss) return s;
    for (const auto& [li, lj] : t.bonds) {
        const double L0 = (t.offsets[lj] - t.offsets[li]).norm();
        const BondStiffness k = bondStiffness(t.material, t.bondRadius, L0);
        s.i.push_back(li);
        s.j.push_back(lj);
        s.restLength.push_back(L0);
        s.inverseRestLength.push_back(1.0 / L0);
        s.stiffness.push_back(k.kn);
        s.breakTension.push_back(t.material.tensileStrength > 0.0 ? t.material.tensileStrength * k.area
                                                                  : std::numeric_limits<double>::infinity());
    }
    const std::size_t spheres = t.offsets.size();
    s.incidentStart.assign(spheres + 1, 0);
    for (std::size_t m = 0; m < s.size(); ++m) {
        ++s.incidentStart[s.i[m] + 1];
        ++s.incidentStart[s.j[m] + 1];
    }
    for (std::size_t k = 0; k < spheres; ++k) s.incidentStart[k + 1] += s.incidentStart[k];
    s.incident.resize(2 * s.size());
    s.incidentSign.resize(2 * s.size());
    std::vector<int> fill(s.incidentStart.begin(), s.incidentStart.end() - 1);
    for (std::size_t m = 0; m < s.size(); ++m)
        for (const auto& [k, sign] : {std::pair{s.i[m], 1.0}, std::pair{s.j[m], -1.0}}) {
            s.incident[fill[k]] = static_cast<int>(m);
            s.incidentSign[fill[k]++] = sign;
        }
    return s;
}

TrussCheck fiberTrussLoads(const TrussSprings& springs, std::span<const Vector3d> x, std::span<unsigned char> broken,
                           std::span<Vector3d> F, TrussScratch& scratch)
{
    const std::size_t n = springs.size();
    scratch.d.resize(n);
    for (auto* v : {&scratch.length, &scratch.factor, &scratch.stretch}) v->resize(n);
    // 1. Separations and their squared lengths (broken springs too: their results are not used).
    for (std::size_t m = 0; m < n; ++m) {
        scratch.d[m] = x[springs.j[m]] - x[springs.i[m]];
        scratch.length[m] = scratch.d[m].squaredNorm();
    }
    // 2. l = |d|, stretch l - L0, tension kn (l - L0) and tension / l, as packets (IEEE sqrt and division:
    //    the same values as trussBondLoad's scalar ones).
    using Array = Eigen::Map<Eigen::ArrayXd>;
    using ConstArray = Eigen::Map<const Eigen::ArrayXd>;
    Array length(scratch.length.data(), Eigen::Index(n));
    length = length.sqrt();
    Array stretch(scratch.stretch.data(), Eigen::Index(n));
    stretch = length - ConstArray(springs.restLength.data(), Eigen::Index(n));
    const ConstArray kn(springs.stiffness.data(), Eigen::Index(n));
    Array(scratch.factor.data(), Eigen::Index(n)) = kn * stretch / length;
    // 3. Springs broken before this step exert nothing; breakage, the largest strain of the intact springs.
    //    Usually no spring is broken or breaks (a comparison false for NaN): then one vector pass.
    TrussCheck check;
    unsigned char anyBroken = 0;
    for (std::size_t m = 0; m < n; ++m) anyBroken |= broken[m];
    if (n > 0 && !anyBroken && (kn * stretch <= ConstArray(springs.breakTension.data(), Eigen::Index(n))).all()) {
        check.largestStrain = (stretch.abs() * ConstArray(springs.inverseRestLength.data(), Eigen::Index(n))).maxCoeff();
    } else {
        for (std::size_t m = 0; m < n; ++m) {
            if (broken[m]) {
                scratch.factor[m] = 0.0;
            } else if (springs.stiffness[m] * scratch.stretch[m] > springs.breakTension[m]) {
                broken[m] = 1;
                ++check.broken;
            } else {
                check.largestStrain = std::max(check.largestStrain, std::abs(scratch.stretch[m]) * springs.inverseRestLength[m]);
            }
        }
    }
    // 4. Per sphere, +-factor d of its springs (force on i, minus it on j) in spring order.
    for (std::size_t k = 0; k < F.size(); ++k) {
        Vector3d sum = Vector3d::Zero();
        for (int e = springs.incidentStart[k]; e < springs.incidentStart[k + 1]; ++e) {
            const int m = springs.incident[e];
            sum += (springs.incidentSign[e] * scratch.factor[m]) * scratch.d[m];
        }
        F[k] = sum;
    }
    return check;
}

namespace {

// The 12 generalised forces (F_i, T_i, F_j, T_j) of one bond at perturbed sphere states.
Eigen::Matrix<double, 12, 1> bondVector(const BondStiffness& k, const BondReference& r, const Vector3d& xi,
                                        const Matrix3d& Ri, const Vector3d& xj, const Matrix3d& Rj)
{
    const BondLoad l = beamBondLoad(k, r, xi, Ri, xj, Rj);
    Eigen::Matrix<double, 12, 1> g;
    g << l.Fi, l.Ti, l.Fj, l.Tj;
    return g;
}

using Matrix12d = Eigen::Matrix<double, 12, 12>;

// Removes from a bond's tangent whatever it does to the bond's six rigid motions (translations and
// rotations of both spheres together). The exact tangent annihilates translations and, up to the
// load rotating with the bond (relative size: strain), rotations; the forward differences do not, and
// their error (~1e-7 of K) would otherwise swamp the drag of rigid fiber motion when dt K/c ~ 1e9.
// Projection in coordinates (x_i, L0 theta_i, x_j, L0 theta_j), where all columns share units.
Matrix12d withoutRigidModes(const Matrix12d& K, const Vector3d& xi, const Vector3d& xj, double L0)
{
    Eigen::Matrix<double, 12, 6> G = Eigen::Matrix<double, 12, 6>::Zero();
    const Vector3d c = 0.5 * (xi + xj);
    for (int a = 0; a < 3; ++a) {
        const Vector3d e = Vector3d::Unit(a);
        G.block<3, 1>(0, a) = e;
        G.block<3, 1>(6, a) = e;
        G.block<3, 1>(0, 3 + a) = e.cross(xi - c);
        G.block<3, 1>(3, 3 + a) = L0 * e;
        G.block<3, 1>(6, 3 + a) = e.cross(xj - c);
        G.block<3, 1>(9, 3 + a) = L0 * e;
    }
    const Eigen::Matrix<double, 12, 6> Q = Eigen::HouseholderQR<Eigen::Matrix<double, 12, 6>>(G).householderQ() *
                                           Eigen::Matrix<double, 12, 6>::Identity();
    Eigen::Matrix<double, 12, 1> scale;
    scale << 1, 1, 1, L0, L0, L0, 1, 1, 1, L0, L0, L0;
    const Matrix12d P = Matrix12d::Identity() - Q * Q.transpose();
    const Matrix12d Ks = scale.cwiseInverse().asDiagonal() * K * scale.cwiseInverse().asDiagonal();
    return scale.asDiagonal() * (P * Ks * P) * scale.asDiagonal();
}

} // namespace

Eigen::SparseMatrix<double> fiberStiffness(const ParticleStore& store, int fiber, const FiberConfiguration& c)
{
    const FiberArrays& f = store.fibers;
    const BondArrays& b = store.bonds;
    const int first = f.firstSphere[fiber];
    const int n = 6 * f.sphereCount[fiber];
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(static_cast<std::size_t>(f.bondCount[fiber]) * 144);
    // Relative perturbations: small against the bond length and 1 rad, large against round-off.
    constexpr double relativeStep = 1e-7;
    const int end = f.firstBond[fiber] + f.bondCount[fiber];
    for (int m = f.firstBond[fiber]; m < end; ++m) {
        if (b.broken[m]) continue;
        const int i = b.i[m] - first, j = b.j[m] - first;
        const BondStiffness& k = b.stiffness[m];
        const BondReference& r = b.ref[m];
        const Eigen::Matrix<double, 12, 1> g0 = bondVector(k, r, c.x[i], c.R[i], c.x[j], c.R[j]);
        const double hx = relativeStep * r.L0, hr = relativeStep;
        Eigen::Matrix<double, 12, 12> J;
        for (int col = 0; col < 12; ++col) {
            Vector3d xi = c.x[i], xj = c.x[j];
            Matrix3d Ri = c.R[i], Rj = c.R[j];
            const int axis = col % 3;
            const double h = (col / 3) % 2 == 0 ? hx : hr;
            const Matrix3d turn = Eigen::AngleAxisd(hr, Vector3d::Unit(axis)).toRotationMatrix();
            switch (col / 3) {
            case 0: xi[axis] += hx; break;
            case 1: Ri = turn * Ri; break;
            case 2: xj[axis] += hx; break;
            default: Rj = turn * Rj; break;
            }
            J.col(col) = -(bondVector(k, r, xi, Ri, xj, Rj) - g0) / h;
        }
        const Matrix12d Js = withoutRigidModes(0.5 * (J + J.transpose()), c.x[i], c.x[j], r.L0);
        const int dof[2] = {6 * i, 6 * j};
        for (int a = 0; a < 12; ++a)
            for (int bcol = 0; bcol < 12; ++bcol)
                triplets.emplace_back(dof[a / 6] + a % 6, dof[bcol / 6] + bcol % 6, Js(a, bcol));
    }
    Eigen::SparseMatrix<double> K(n, n);
    K.setFromTriplets(triplets.begin(), triplets.end());
    return K;
}

double stiffestRateBound(const Eigen::SparseMatrix<double>& K, std::span<const double> translational,
                         std::span<const double> rotational)
{
    auto scale = [&](Eigen::Index dof) {
        const std::size_t sphere = static_cast<std::size_t>(dof / 6);
        return dof % 6 < 3 ? translational[sphere] : rotational[sphere];
    };
    Eigen::VectorXd rowSum = Eigen::VectorXd::Zero(K.rows());
    for (int col = 0; col < K.outerSize(); ++col)
        for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it)
            rowSum[it.row()] += std::abs(it.value()) / std::sqrt(scale(it.row()) * scale(it.col()));
    return rowSum.size() ? rowSum.maxCoeff() : 0.0;
}

} // namespace fnz::dem
