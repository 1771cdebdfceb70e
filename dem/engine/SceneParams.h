// The scene of a fiberDEM case (constant/fiberCloudProperties) validated once into small parameter
// structs; every entry is documented in dem/README.md. Unknown entries are errors.
#pragma once

#include "BeamBond.h"
#include "ConstraintSolver.h"
#include "Domain.h"
#include "Drag.h"
#include "FiberLayout.h"
#include "Flow.h"
#include "HertzMindlin.h"

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace fnz::foam {
class Dictionary;
}

namespace fnz::dem {

enum class FiberModel { rigid, elastic };

// Time schemes: rigid inertialess fibers use euler | midpoint | rk4 (explicit Runge-Kutta of the
// force/torque balance); elastic inertialess fibers euler (explicit overdamped) | implicitEuler | bdf2;
// inertial fibers (finite Stokes number) exponential (drag integrated exactly, first order), rigid
// inertial fibers also exponentialMidpoint (second order).
enum class TimeScheme { euler, midpoint, rk4, implicitEuler, bdf2, exponential, exponentialMidpoint };

struct PhysicsSwitches {
    bool drag = true;
    bool bonds = false;
    bool contacts = false;
    bool walls = false;    // shear cell: the box's z planes; flow foam: the mesh's wall patch
    bool periodic = false;
    double lostTolerance = 0.0; // flow foam: the run stops once more than this fraction of the inserted fibers is lost
};

struct FiberPlacement {
    std::string name;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX(); // unit
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();   // m/s, initial (inertial fibers only)
};

// Bonds between the spheres of an elastic fiber: beam bonds (ring edges and axial neighbours; forces and
// torques) or a central-force truss (ring edges, short ring diagonals, axial and helical springs; the
// LAMMPS peer's harmonic bond network, explicit schemes only).
enum class BondType { beam, truss };

// Seeded fibers (fibers/volumeFraction or fibers/count): `random` positions and orientations without
// overlaps, reproducible from the seed, or `aligned` (a regular lattice of fibers along z), in the box
// domain or, with flow foam, in the nozzle's barrel above the convergence (fibers/region narrows it in z).
// inflow (flow foam): fibers enter a slab at the top of the region at the rate that keeps the fraction.
enum class SeedingMode { random, aligned };
struct SeedingParams {
    double volumeFraction = 0.0; // target; 0 with count > 0: derived from the count
    long count = 0;              // fibers; 0: from the volume fraction
    SeedingMode mode = SeedingMode::random;
    unsigned long seed = 0;
    bool inflow = false;
    bool hasRegion = false;      // fibers/region (zMin zMax) given
    double zMin = 0.0, zMax = 0.0;

    bool seeded() const { return volumeFraction > 0.0 || count > 0; }
};

// Contact laws: soft Hertz-Mindlin springs, or rigid constraints (inertialess rigid fibers only).
enum class ContactModel { hertzMindlin, hard };

// Contact law and its numerics (scene sub-dictionary `contacts`).
struct ContactSettings {
    ContactModel model = ContactModel::hertzMindlin;
    ContactMaterial fiber;   // fiber-fiber contacts (hard: friction and rollingFriction only)
    ContactMaterial wall;    // sphere-wall contacts (defaults to the fiber material)
    double maxOverlap = 0.0; // largest admissible overlap, fraction of the sphere diameter (beyond: the run stops)
    double skin = 0.0;       // Verlet skin, fraction of the sphere diameter
    // Steps between spatial sorts of the fibers (Morton order of the centroids, for memory locality; 0: never).
    int sortInterval = 0;
    // hard: the largest admissible residual of the constraint solve (penetration, slip or drift over a
    // step), fraction of the sphere diameter; its sweep limit; the friction cone (exact Coulomb, or the
    // convexified cone of Anitescu-type solvers, for comparison).
    double tolerance = 0.0;
    int maxIterations = 0;
    FrictionCone cone = FrictionCone::exact;
};

// Short-range hydrodynamics the free-draining drag leaves out (scene sub-dictionary `interactions`): the
// normal squeeze film between nearby spheres of different fibers, F = 6 pi mu a*^2 v_n (1/h - 1/h_c) for
// gaps h below the cutoff h_c (h regularised to at least minGap). Hard contacts only (solved with them).
struct InteractionParams {
    bool lubrication = false;
    double cutoff = 0.0; // h_c, fraction of the sphere diameter (at most contacts/skin)
    double minGap = 0.0; // fraction of the sphere diameter
};

struct FiberParams {
    FiberModel model = FiberModel::rigid;
    FiberLayout layout;
    double targetAspectRatio = 0.0; // 0 when the layout was given explicitly
    double diameter = 0.0;          // m (fiber diameter the layout derives from)
    double density = 0.0;           // kg/m3 of the sphere material
    bool inertia = false;
    BondMaterial bondMaterial;
    BondType bondType = BondType::beam;
    double bondRadius = 0.0;        // m
    double bentTolerance = 0.0;     // bent when a ring centroid is this fraction of the length off axis
    std::vector<FiberPlacement> placements; // empty when seeded
    SeedingParams seeding;
};

struct TimeParams {
    double endTime = 0.0;
    double writeInterval = 0.0;
    double deltaT = 0.0; // 0: auto
    TimeScheme scheme = TimeScheme::rk4;
    double maxStrainPerStep = 0.0; // auto: dt <= maxStrainPerStep / effective shear rate
    double maxCourant = 0.0;       // flow foam, auto: dt <= maxCourant x the smallest cell crossing time
    double safety = 0.0;           // auto: dt <= safety * stability bound of every explicit term
    double maxSteps = 0.0;         // refuse runs needing more steps
};

// Checkpoints of a run (dem/checkpoint, dem/README.md "Checkpoints and restart"); a checkpoint is also
// written when the run is interrupted by SIGINT or SIGTERM.
struct CheckpointParams {
    double interval = 0.0;       // s of simulated time between checkpoints (0: none by simulated time)
    double wallInterval = 300.0; // s of wall time between checkpoints (0: none by wall time)
};

struct SceneParams {
    std::filesystem::path file; // for messages
    Flow flow;
    FluidParams fluid;
    FiberParams fibers;
    TimeParams time;
    PhysicsSwitches physics;
    Domain domain;
    ContactSettings contacts; // used when physics/contacts or physics/walls is on
    InteractionParams interactions;
    CheckpointParams checkpoint;
};

// Validates the whole dictionary; throws fnz::InputError naming file, line, entry, value and expectation.
SceneParams parseScene(const foam::Dictionary& dict);
SceneParams readScene(const std::filesystem::path& caseDir);

// The effective scene (every entry, defaults filled in) as an OpenFOAM dictionary body.
std::string effectiveSceneText(const SceneParams& scene);

std::string toString(FiberModel model);
std::string toString(BondType type);
std::string toString(TimeScheme scheme);
std::string toString(SeedingMode mode);
std::string toString(ContactModel model);

} // namespace fnz::dem
