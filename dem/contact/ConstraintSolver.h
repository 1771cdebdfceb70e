// Hard contacts between inertialess rigid bodies as constraints. Body k moves with U_k = U0_k + M_k w_k
// (U = (V, Omega) of its reference point, U0 its free velocity, M its 6x6 mobility, w the sum of its contact
// wrenches). Contact c joins side a and side b (a body, or an immobile surface moving with a given velocity):
// the normal force lambda_n >= 0 keeps the gap at the end of the step non-negative, g + dt v_n >= 0, and
// vanishes unless that gap closes (complementarity); the tangential force obeys Coulomb's law
// |lambda_t| <= mu lambda_n with maximal dissipation (sticking: v_t = 0; sliding: lambda_t opposite to v_t);
// the optional rolling torque |tau| <= mu_r R lambda_n does the same for the relative spin.
// Solved by non-smooth Gauss-Seidel over the contacts (Jean & Moreau 1992; the local problem split into its
// normal, tangential and rolling parts as in sequential-impulse solvers), whose fixed point is the exact
// Coulomb law: active sliding contacts keep g + dt v_n = 0, where a convexified (Anitescu) cone lets them
// separate by dt mu |v_t| per step. `FrictionCone::convex` reproduces that relaxation for comparison. In
// frictional jams the split steps can cycle; after 50 sweeps the local problems are solved by projection on
// the cone with De Saxce's modified velocity u_n + mu |u_t| (same fixed point, other path).
// Normal dampers (lubrication between nearby spheres) are solved in the same sweeps: f = -c v_n at the
// final velocities (implicit, so any damping is stable).
// Contacts are coloured so that those of one colour touch disjoint bodies; colours run in a fixed order,
// so the result is the same for any thread count. Ref: dem/README.md, "Hard contacts".
#pragma once

#include "MemoryUse.h"

#include <Eigen/Core>

#include <span>
#include <vector>

namespace fnz::dem {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// One contact constraint at the start of the step.
struct ContactConstraint {
    int a = -1, b = -1;                                       // bodies; -1: an immobile side (a wall)
    Eigen::Vector3d ra = Eigen::Vector3d::Zero();             // contact point minus body a's reference point, m
    Eigen::Vector3d rb = Eigen::Vector3d::Zero();             // the same for body b, m
    Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();      // rows: n (unit, from a towards b), t1, t2
    Eigen::Vector3d surfaceVelocity = Eigen::Vector3d::Zero(); // velocity of the immobile side's contact point, m/s
    double gap = 0.0;                                         // m (> 0 apart, < 0 penetrating)
    double friction = 0.0;                                    // mu
    double rollingFriction = 0.0;                             // mu_r
    double rollingRadius = 0.0;                               // R* of the rolling torque limit mu_r R* lambda_n, m
    // > 0: not a contact but a normal damper (lubrication): force on b = -damping v_n n, either sign, solved
    // implicitly with the contacts; the gap and friction are then unused. N s/m.
    double damping = 0.0;
};

// The load of one contact on side b, world frame (side a receives the opposite): force and rolling torque.
struct ContactLoadPair {
    Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N
    Eigen::Vector3d torque = Eigen::Vector3d::Zero(); // N m, rolling resistance only
};

// The normal velocity of side b relative to side a at the contact point, for body velocities U, m/s.
double normalVelocity(const ContactConstraint& c, std::span<const Vector6d> U);

enum class FrictionCone { exact, convex };

struct ConstraintSettings {
    double dt = 0.0;         // s
    double tolerance = 0.0;  // m: largest admissible residual (penetration, slip, drift over the step)
    int maxIterations = 0;   // Gauss-Seidel sweeps
    FrictionCone cone = FrictionCone::exact;
};

struct ConstraintReport {
    int iterations = 0;
    double residual = 0.0;    // m: the larger of the last sweep's largest correction dt x |W dlambda| and the penetration
    bool converged = false;
    int worst = -1;           // constraint with the largest residual in the last sweep (-1: none)
    double penetration = 0.0; // m: largest -(g + dt v_n) at the final velocities (0 if none)
    long active = 0;          // constraints carrying a normal force
    bool projected = false;   // the split local steps did not converge: projected ones were used
    double updates = 0.0;     // constraint visits of all sweeps (each sweep: its working set)
};

class ConstraintSolver {
public:
    // velocity: in, the free velocities U0 of the bodies; out, U0 + M w. loads: in, a warm start (e.g. the
    // previous step's loads of the same contacts, projected into the cone); out, the solution.
    ConstraintReport solve(std::span<const Matrix6d> mobility, std::span<Vector6d> velocity,
                           std::span<const ContactConstraint> constraints, std::span<ContactLoadPair> loads,
                           const ConstraintSettings& settings);
    // Bytes of the colouring, working set, Delassus blocks and multipliers (kept between solves).
    std::size_t memoryBytes() const
    {
        return capacityBytes(order_, colourStart_, activeOrder_, activeStart_, used_, delassus3_, delassus6_, prepared_, lambda_);
    }

private:
    template <bool Rolling> ConstraintReport run(std::span<const Matrix6d> mobility, std::span<Vector6d> velocity,
                                                 std::span<const ContactConstraint> constraints,
                                                 std::span<ContactLoadPair> loads, const ConstraintSettings& settings);
    void colour(std::span<const ContactConstraint> constraints, std::size_t bodies);

    // Contacts in colour order: order_[colourStart_[c] .. colourStart_[c + 1]).
    std::vector<int> order_, colourStart_;
    // The sweeps' working set in the same colour order: contacts that carry a load, dampers, and those whose
    // gap could close (within activeMargin tolerances at the current velocities); refreshed at every check.
    std::vector<int> activeOrder_, activeStart_;
    std::vector<std::uint64_t> used_; // colour bitmasks of the bodies while colouring
    // Per contact: the Delassus block of the local unknowns, (n, t1, t2) without rolling friction, with it
    // also (rolling x, y, z): only the one a solve uses is allocated (72 instead of 288 bytes per contact).
    std::vector<Eigen::Matrix3d> delassus3_;
    std::vector<Matrix6d> delassus6_;
    template <int D> auto& delassusBlocks()
    {
        if constexpr (D == 3) return (delassus3_);
        else return (delassus6_);
    }
    std::vector<unsigned char> prepared_;
    std::vector<Vector6d> lambda_;
};

} // namespace fnz::dem
