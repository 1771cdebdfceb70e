#include "RigidFiber.h"

#include "Exponential.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>

namespace fnz::dem {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

Matrix3d cross(const Vector3d& r)
{
    Matrix3d c;
    c << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
    return c;
}

} // namespace

RigidResistance rigidResistance(std::span<const Vector3d> r, std::span<const Vector3d> u,
                                std::span<const Vector3d> omegaF, std::span<const double> Sp,
                                std::span<const double> Cr)
{
    // Sphere k moves with V + Omega x r_k and spins with Omega: f_k = Sp_k (u_k - V - Omega x r_k),
    // torque about the centroid r_k x f_k + Cr_k (omega_f,k - Omega). Moments of the drag
    // coefficients: C = sum c, m = sum c r, S = sum c r r^T.
    double C = 0.0, spin = 0.0;
    Vector3d m = Vector3d::Zero();
    Matrix3d S = Matrix3d::Zero();
    RigidResistance res;
    for (std::size_t k = 0; k < r.size(); ++k) {
        const double c = Sp[k];
        C += c;
        spin += Cr[k];
        m += c * r[k];
        S.noalias() += c * r[k] * r[k].transpose();
        res.b.head<3>() += c * u[k];
        res.b.tail<3>() += c * r[k].cross(u[k]) + Cr[k] * omegaF[k];
    }
    res.A.topLeftCorner<3, 3>().diagonal().setConstant(C);
    res.A.topRightCorner<3, 3>() = -cross(m);
    res.A.bottomLeftCorner<3, 3>() = cross(m);
    res.A.bottomRightCorner<3, 3>() = (S.trace() + spin) * Matrix3d::Identity() - S;
    return res;
}

Vector6d inertialessMotion(const RigidResistance& res, const Vector6d& external)
{
    return rigidMobility(res) * (res.b + external);
}

Matrix6d rigidMobility(const RigidResistance& res)
{
    // B = -[m]x (the top-right block), B^T its transpose (bottom-left): A^-1 = [[I/C + B P B^T / C^2, -B P / C],
    // [-P B^T / C, P]] with P = (D - B^T B / C)^-1.
    const double C = res.A(0, 0);
    const Matrix3d B = res.A.topRightCorner<3, 3>();
    const Matrix3d D = res.A.bottomRightCorner<3, 3>();
    const Matrix3d P = (D - B.transpose() * B / C).inverse();
    const Matrix3d BP = B * P;
    Matrix6d M;
    M.topLeftCorner<3, 3>() = Matrix3d::Identity() / C + BP * B.transpose() / (C * C);
    M.topRightCorner<3, 3>() = -BP / C;
    M.bottomLeftCorner<3, 3>() = -BP.transpose() / C;
    M.bottomRightCorner<3, 3>() = 0.5 * (P + P.transpose());
    M.topLeftCorner<3, 3>() = (0.5 * (M.topLeftCorner<3, 3>() + M.topLeftCorner<3, 3>().transpose())).eval();
    return M;
}

Matrix6d rigidMassMatrix(std::span<const Vector3d> r, std::span<const double> mass, std::span<const double> radius)
{
    Matrix6d M = Matrix6d::Zero();
    for (std::size_t k = 0; k < r.size(); ++k) {
        M.topLeftCorner<3, 3>().diagonal().array() += mass[k];
        M.bottomRightCorner<3, 3>() += mass[k] * (r[k].squaredNorm() * Matrix3d::Identity() - r[k] * r[k].transpose());
        M.bottomRightCorner<3, 3>().diagonal().array() += 0.4 * mass[k] * radius[k] * radius[k];
    }
    return M;
}

RigidInertialStep rigidInertialStep(const Matrix6d& M, const RigidResistance& res, const Vector6d& external,
                                    const Vector6d& y0, double dt)
{
    // With A V = M V diag(l), V^T M V = I: y(t) = V (c e^{-l t} + d t-terms) in modal coordinates.
    // Mode z = V^T M y obeys z' = g - l z with g = V^T (b + f): exact for every l >= 0.
    const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix6d> eig(res.A, M);
    const Matrix6d& V = eig.eigenvectors();
    const Vector6d l = eig.eigenvalues().cwiseMax(0.0);
    const Vector6d g = V.transpose() * (res.b + external);
    const Vector6d z0 = V.transpose() * M * y0;
    Vector6d z, zInt;
    for (int m = 0; m < 6; ++m) {
        const double x = l[m] * dt;
        z[m] = z0[m] * std::exp(-x) + g[m] * dt * phi1(x);
        zInt[m] = z0[m] * dt * phi1(x) + g[m] * dt * dt * phi2(x);
    }
    return {V * z, V * zInt};
}

} // namespace fnz::dem
