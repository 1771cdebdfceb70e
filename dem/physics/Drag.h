// Fluid drag on one sphere: Schiller-Naumann correlation (Stokes drag at melt Reynolds numbers) as an
// explicit part Su and implicit coefficient Sp, F = Su + Sp (u - v), like OpenFOAM's Lagrangian drag.
// Ref: Schiller & Naumann (1933); OpenFOAM SchillerNaumannDragForce; dem/README.md, Physics.
#pragma once

#include "TransportModel.h"

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <optional>

namespace fnz::dem {

struct FluidParams {
    double mu = 0.0;  // dynamic viscosity, Pa s (with `melt`: its zero-shear value, the scale of every other term)
    double rho = 0.0; // density, kg/m3
    // fluid/viscosity transportModel: the flow case's melt, whose viscosity the drag takes at each sphere's
    // sampled shear rate (empty: fluid/viscosity constant, mu everywhere).
    std::optional<foam::MeltViscosity> melt;
};

struct DragSuSp {
    Eigen::Vector3d Su = Eigen::Vector3d::Zero(); // explicit force, N
    double Sp = 0.0;                              // implicit coefficient, kg/s
};

// f(Re) = Cd Re / 24: 1 + 0.15 Re^0.687 below Re = 1000, Newton regime 0.44 Re / 24 above.
// Below Re = 1e-13 the correction is under 2e-10 (below every tolerance of the engine) and pow() is
// skipped: melt Reynolds numbers are ~1e-9, so this is the common case made cheap, not an approximation
// that anything can see.
inline double schillerNaumannFactor(double Re)
{
    constexpr double newtonRegimeRe = 1000.0;
    constexpr double negligibleRe = 1e-13;
    if (Re < negligibleRe) return 1.0;
    return Re <= newtonRegimeRe ? 1.0 + 0.15 * std::pow(Re, 0.687) : 0.44 * Re / 24.0;
}

// Drag on a sphere of diameter d moving with slip velocity (u - v) through the fluid.
inline DragSuSp schillerNaumannDrag(const FluidParams& fluid, double d, const Eigen::Vector3d& slip)
{
    const double Re = fluid.rho * slip.norm() * d / fluid.mu;
    DragSuSp drag;
    drag.Sp = 3.0 * std::numbers::pi * fluid.mu * d * schillerNaumannFactor(Re);
    return drag;
}

// Rotational (Stokes) drag coefficient of a sphere: T = c_r (omega_f - omega), c_r = 8 pi mu a^3.
inline double rotationalDragCoefficient(const FluidParams& fluid, double d)
{
    return std::numbers::pi * fluid.mu * d * d * d;
}

// The fluid at a point of effective shear rate gammaDot: mu from the melt's model when the scene takes the
// viscosity from the flow case, the scene's mu otherwise.
inline FluidParams localFluid(const FluidParams& fluid, double gammaDot)
{
    FluidParams local{fluid.mu, fluid.rho, std::nullopt};
    if (fluid.melt) local.mu = fluid.melt->at(gammaDot);
    return local;
}

} // namespace fnz::dem
