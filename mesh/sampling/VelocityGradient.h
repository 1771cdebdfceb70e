// Kinematics of a velocity gradient L_ij = du_i/dx_j (the gradU of FlowSampler; README.md, Architecture): strain rate
// D = (L + L^T)/2, effective shear rate sqrt(2 D:D), rotation rate sqrt(2 W:W) of W = (L - L^T)/2, the
// shrink rate -lambda_min(D) and the fluid's angular velocity curl(u)/2. The one definition the DEM (dem/physics/Flow.h) and the streamline
// Folgar-Tucker model (postproc/lib/FolgarTucker.h) both use. Header-only (target fnz_kinematics).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace fnz::mesh {

// |gammaDot| = sqrt(2 D:D) (equals gammaDot in simple shear, sqrt(3) times the rate in uniaxial extension).
inline double effectiveShearRate(const Eigen::Matrix3d& l)
{
    const Eigen::Matrix3d d = 0.5 * (l + l.transpose());
    return std::sqrt(2.0 * (d.array() * d.array()).sum());
}

// sqrt(2 W:W) (also gammaDot in simple shear, 0 in any pure strain).
inline double rotationRate(const Eigen::Matrix3d& l)
{
    const Eigen::Matrix3d w = 0.5 * (l - l.transpose());
    return std::sqrt(2.0 * (w.array() * w.array()).sum());
}

// -lambda_min(D), at least 0: the fastest relative rate at which the flow shortens a line element,
// |d|r|/dt| / |r| <= it for r shrinking (gammaDot/2 in simple shear, the rate/2 in uniaxial extension; at
// most |L|, and below sqrt(2/3) |D| when trace D = 0).
inline double shrinkRate(const Eigen::Matrix3d& l)
{
    const Eigen::Matrix3d d = 0.5 * (l + l.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(d, Eigen::EigenvaluesOnly);
    return std::max(0.0, -eigen.eigenvalues().minCoeff());
}

// omega_f = curl(u)/2: (L_32 - L_23, L_13 - L_31, L_21 - L_12)/2 (v_x = gammaDot z gives +gammaDot/2 along y).
inline Eigen::Vector3d fluidAngularVelocity(const Eigen::Matrix3d& l)
{
    return 0.5 * Eigen::Vector3d(l(2, 1) - l(1, 2), l(0, 2) - l(2, 0), l(1, 0) - l(0, 1));
}

} // namespace fnz::mesh
