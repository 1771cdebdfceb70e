// Free-draining rigid fiber: the force/torque balance of its sphere drags (6x6 resistance problem),
// inertialess or with inertia integrated exactly for frozen flow. Ref: dem/README.md, "Rigid fibers".
#pragma once

#include <Eigen/Core>

#include <span>

namespace fnz::dem {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Drag on the fiber moving with (V, Omega): F = b - A (V, Omega). A is symmetric positive
// (semi-)definite; b collects the drags towards the fluid velocity u_k and spin omega_f,k.
struct RigidResistance {
    Matrix6d A = Matrix6d::Zero();
    Vector6d b = Vector6d::Zero();
};

// r_k: sphere centre minus fiber centroid (world frame); Sp_k: translational drag coefficient;
// Cr_k: rotational drag coefficient (0 without per-sphere rotational drag).
RigidResistance rigidResistance(std::span<const Eigen::Vector3d> r, std::span<const Eigen::Vector3d> u,
                                std::span<const Eigen::Vector3d> omegaF, std::span<const double> Sp,
                                std::span<const double> Cr);

// Inertialess motion: A (V, Omega) = b + (F_ext, T_ext), by rigidMobility. Returns (V, Omega).
Vector6d inertialessMotion(const RigidResistance& res, const Vector6d& external);

// The mobility A^-1 of a resistance of rigidResistance's form, A = [[C I, -[m]x], [[m]x, D]] (C > 0, D and its
// Schur complement D + [m]x [m]x / C positive definite), by its 3x3 blocks: with P the inverse of that Schur
// complement, A^-1 = [[I/C + [m]x P [m]x^T / C^2, [m]x P / C], [-P [m]x / C, P]] (symmetric).
Matrix6d rigidMobility(const RigidResistance& res);

// Mass matrix diag(m I, J) of a rigid sphere cluster (world frame): m = sum m_k,
// J = sum m_k (|r_k|^2 I - r_k r_k^T) + 2/5 m_k a_k^2 I.
Matrix6d rigidMassMatrix(std::span<const Eigen::Vector3d> r, std::span<const double> mass,
                         std::span<const double> radius);

// M dy/dt = b + f - A y with b, f, A frozen over dt, solved exactly: returns y(dt) and the integral of
// y over the step (displacement and rotation vector). Uses the generalised eigenproblem A v = l M v.
struct RigidInertialStep {
    Vector6d velocity;
    Vector6d displacement;
};
RigidInertialStep rigidInertialStep(const Matrix6d& M, const RigidResistance& res, const Vector6d& external,
                                    const Vector6d& y0, double dt);

} // namespace fnz::dem
