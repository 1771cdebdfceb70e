// Ambient flows seen by the fibers: analytic simple shear (v_x = gammaDot z), uniaxial extension along z
// and a converged OpenFOAM field (FoamFlow.h), with an optional linear start-up ramp. Conventions of
// README.md, Architecture (L_ij = du_i/dx_j).
#pragma once

#include "VelocityGradient.h"

#include <Eigen/Core>

#include <memory>
#include <span>
#include <variant>

namespace fnz::dem {

// Fluid velocity u and velocity gradient L = grad u (L_ij = du_i/dx_j) at one point.
struct FlowSample {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
};

// v_x = shearRate * z (shear plane x-z; vorticity curl u = (0, shearRate, 0), along +y).
struct SimpleShear {
    double shearRate = 0.0; // 1/s
    FlowSample at(const Eigen::Vector3d& x, double rateFactor) const;
};

// v = rate * (-x/2, -y/2, z): stretching along the z axis, incompressible.
struct UniaxialExtension {
    double extensionRate = 0.0; // 1/s
    FlowSample at(const Eigen::Vector3d& x, double rateFactor) const;
};

class FoamField;

// The velocity field of an OpenFOAM case (read once, shared by every copy of the scene).
struct FoamFlow {
    std::shared_ptr<const FoamField> field;
    FlowSample at(const Eigen::Vector3d& x, double rateFactor) const;
};

// The closed set of flows.
using FlowField = std::variant<SimpleShear, UniaxialExtension, FoamFlow>;

struct Flow {
    FlowField field;
    double rampTime = 0.0; // s; the rate grows linearly from 0 to its full value over rampTime

    double rateFactor(double t) const { return rampTime > 0.0 && t < rampTime ? t / rampTime : 1.0; }
    // Effective shear rate sqrt(2 D:D) of the full-rate flow (README.md, Architecture; a foam field: its largest), 1/s.
    double effectiveShearRate() const;
    // Bounds over the domain of the full-rate flow's |L| (Frobenius) and of its shrink rate -lambda_min(D)
    // (mesh::shrinkRate), 1/s: a foam field's largest (FoamField::maxGradient, maxShrinkRate), an analytic
    // flow's (uniform L).
    double gradientBound() const;
    double shrinkBound() const;
    // Largest fluid speed over points within `radius` of the origin (a foam field: anywhere; for runaway
    // checks), m/s.
    double speedScale(double radius) const;
    const FoamField* foam() const;
};

// Fluid velocity u(x) and fluid angular velocity omega_f = curl(u)/2 at every point: the only way
// the step loop reads the flow (std::visit once per call, not per point).
// With a foam field, `hints` (one per point, -1 initially, or empty) are the points' tet hints and
// `outside` (one per point, or empty) flags points that left the mesh other than through the outlet.
// `shearRate` (one per point, or empty) receives the effective shear rate sqrt(2 D:D), 1/s.
void sampleFlow(const Flow& flow, double t, std::span<const Eigen::Vector3d> x, std::span<Eigen::Vector3d> u,
                std::span<Eigen::Vector3d> omegaF, std::span<int> hints = {}, std::span<unsigned char> outside = {},
                std::span<double> shearRate = {});

FlowSample sampleFlowAt(const Flow& flow, double t, const Eigen::Vector3d& x);

// omega_f = curl(u)/2 and the effective shear rate sqrt(2 D:D) of a velocity gradient: the definitions the
// postprocessor's Folgar-Tucker uses too (mesh/sampling/VelocityGradient.h).
using mesh::effectiveShearRate;
using mesh::shrinkRate;
using mesh::fluidAngularVelocity;

} // namespace fnz::dem
