// Central-force (truss) bond between two spheres: a linear spring along the line of centres,
// F_j = -K_n (l - L0) e (e from i to j), F_i = -F_j, no torques; K_n = E A / L0 as the beam bond's.
// Ref: LAMMPS bond_style harmonic (E = K (r - r0)^2 with K = K_n/2), the peer of shared/bench.
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace fnz::dem {

struct TrussLoad {
    Eigen::Vector3d Fi = Eigen::Vector3d::Zero(); // force on sphere i (Fj = -Fi)
    double normalForce = 0.0;                     // N, tension positive
    double stretch = 0.0;                         // l - L0, m
};

inline TrussLoad trussBondLoad(double kn, double L0, const Eigen::Vector3d& xi, const Eigen::Vector3d& xj)
{
    const Eigen::Vector3d d = xj - xi;
    const double l = d.norm();
    TrussLoad out;
    out.stretch = l - L0;
    out.normalForce = kn * out.stretch;
    out.Fi = (out.normalForce / l) * d;
    return out;
}

} // namespace fnz::dem
