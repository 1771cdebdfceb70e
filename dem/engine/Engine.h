// The fiberDEM engine: owns the particle store of a scene and advances it by one step at a time, in named
// phases (step()): neighbour lists and periodic images, flow sampling and drag, loads (external and the
// contact law's), the fiber integrator of the scene's scheme, breakage, observables and watchdog; in
// parallel over fibers and spheres, with the same results for any thread count.
#pragma once

#include "ContactCandidates.h"
#include "ContactLaw.h"
#include "FiberMechanics.h"
#include "MemoryUse.h"
#include "ParticleStore.h"
#include "PlaneWall.h"
#include "RigidFiber.h"
#include "SceneParams.h"
#include "Seeding.h"
#include "StateArchive.h"
#include "TimeStepPlan.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace fnz::dem {

// Numerical trouble during a run: the message names the step, the fiber and the term.
class NumericalError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ImplicitStats {
    long newtonIterations = 0; // summed over fibers and steps
    long jacobianBuilds = 0;
    long brokenBonds = 0;
    long substeppedFibers = 0; // implicit fiber steps redone in sub-steps
};

struct ContactStats {
    long neighborBuilds = 0;
    long neighborAdditions = 0; // lists extended by the spheres of entering fibers instead of rebuilt
    double largestOverlap = 0.0; // m, over the run so far
    long touchingPairs = 0;      // sphere pairs in contact at the last step
    long wallContacts = 0;
    long wideRebuilds = 0; // hard contacts: lists rebuilt with a wider skin because a step outran them
    long substeppedSteps = 0; // hard contacts: steps redone in parts because the constraints did not converge
    long largestParts = 0;    // the most parts one step needed
};

// Wall time of step()'s phases over the run so far (s, this process: not checkpointed): the profile the run
// summary prints.
struct PhaseTimes {
    double neighbors = 0.0;    // periodic wrap and candidate lists (every list build, also those of the motion)
    double flow = 0.0;         // flow sampling at every sphere, drag coefficients
    double loads = 0.0;        // explicit contact laws' loads (constraint laws solve inside motion)
    double motion = 0.0;       // the scheme's update (with the constraint solve and bond loads; its list builds
                               // are counted in neighbors)
    double bookkeeping = 0.0;  // wall tally, affine tracking, breakage, fiber observables, watchdog
    double boundary = 0.0;     // fibers leaving and entering the nozzle between steps (NozzleBoundary)
    double total() const { return neighbors + flow + loads + motion + bookkeeping + boundary; }
};

// Per-fiber contact fields of the current state (one entry per fiber; empty without contacts and walls).
// A rigid fiber's centroid and attitude.
struct RigidPose {
    Eigen::Vector3d X = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

struct FiberContactFields {
    std::vector<long> contacts;            // touching sphere pairs with other fibers
    std::vector<double> maxContactForce;   // N, largest such pair force
    std::vector<double> contactForce;      // N, |sum of the fiber-fiber contact forces|
    std::vector<double> wallForce;         // N, |sum of the wall contact forces|
};

// Fiber-wall loads on the nozzle's mesh wall (flow foam with physics/walls), summed over the run per wall
// face: what fiberPost averages over a time window into the wall patch's fiberWallLoad and fiberWallWear.
// Each touching sphere-wall contact adds its load times the step to the face under its contact point.
struct WallLoadTally {
    std::vector<long> face;                  // mesh face of each entry (the wall patches' faces, in mesh order)
    std::vector<Eigen::Vector3d> impulse;    // N s: integral of the force the fibers exert on the face
    std::vector<double> normalImpulse;       // N s: integral of its normal part (pressing into the wall)
    std::vector<double> tangentialImpulse;   // N s: integral of the magnitude of its tangential part
    std::vector<double> wear;                // J: integral of F_n |v_slip| dt, Archard's wear volume x H / k
    std::vector<double> contactTime;         // s: integral of the number of spheres pressing on the face
    bool empty() const { return face.empty(); }
};

class Engine {
public:
    explicit Engine(SceneParams scene);
    ~Engine();
    Engine(const Engine&) = delete;
    Engine& operator=(const Engine&) = delete;

    void step();
    // Sphere velocities of the current state (rigid fibers compute them on demand for output).
    void updateVelocities();

    double time() const { return time_; }
    long stepIndex() const { return step_; }
    double deltaT() const { return plan_.deltaT; }
    const SceneParams& scene() const { return scene_; }
    const TimeStepPlan& plan() const { return plan_; }
    const ParticleStore& store() const { return store_; }
    const ImplicitStats& stats() const { return stats_; }
    const ContactStats& contactStats() const { return contactStats_; }
    const PhaseTimes& phaseTimes() const { return phases_; }
    // Neighbour-list builds of this process by what made the lists stale, indexed by StaleCause (not
    // checkpointed: a continued run counts from its restart).
    const std::array<long, staleCauseCount>& listBuildCauses() const { return listBuildCauses_; }
    // Spatial sorts of this process that changed the order (sortFibers), and their wall time, s.
    struct SortStats {
        long sorts = 0;
        double seconds = 0.0;
    };
    const SortStats& sortStats() const { return sortStats_; }
    void addBoundaryTime(double seconds) { phases_.boundary += seconds; }
    const SeedingResult& seeding() const { return seeding_; }
    const std::vector<PlaneWall>& walls() const { return walls_; }
    // Flow foam: spheres whose centre was outside the mesh (not below the outlet) at the start of the last
    // step (zero otherwise).
    const std::vector<unsigned char>& outsideSpheres() const { return outside_; }
    FiberContactFields fiberContactFields() const;
    // The run's fiber-wall loads per mesh-wall face (empty without a mesh wall).
    const WallLoadTally& wallLoads() const { return wallTally_; }
    // The contact law of the scene (nullptr without contacts and walls) and its candidates.
    const ContactLaw* contactLaw() const { return law_.get(); }
    const ContactCandidates* contactCandidates() const { return candidates_.get(); }
    // Bytes of the DEM's arrays (capacities) by owner; the flow's mesh and sampler are not counted.
    MemoryUse memoryUse() const;
    // Constraint laws: each fiber's (V, Omega) about its centroid under the loads of the last solve.
    const std::vector<Vector6d>& constrainedVelocity() const { return fiberVelocity_; }
    // Translational drag coefficient Sp (kg/s) of every sphere at the start of the last step.
    const std::vector<double>& dragCoefficient() const { return Sp_; }
    // Contact force and torque on every sphere at the start of the last step (zero without contacts).
    const std::vector<Eigen::Vector3d>& contactForce() const { return contactF_; }
    const std::vector<Eigen::Vector3d>& contactTorque() const { return contactT_; }

    // Per-sphere external loads (zero unless set; added to the contact loads) and fixed spheres
    // (clamped in position and orientation), for tests and later modules. The load arrays exist only once
    // asked for (a scene without external loads keeps none: 48 bytes per sphere).
    std::vector<Eigen::Vector3d>& externalForce();
    std::vector<Eigen::Vector3d>& externalTorque();
    std::vector<unsigned char>& fixedSpheres() { return fixed_; }

    // Fibers entering and leaving (issue 6: inflow at the inlet, removal at the outlet). A new fiber of
    // the scene's layout gets the next persistent id and starts with the local flow velocity; removal
    // keeps the order and ids of the others, their contact histories and integrator state. Returns the
    // new fiber's index.
    int insertFiber(const Eigen::Vector3d& centre, const Eigen::Quaterniond& attitude);
    // The contact lists take in the spheres of fibers inserted since they were built (no rebuild; the
    // next step does it otherwise). After a batch of insertions, before a checkpoint.
    void listInsertedSpheres();
    // Frees scratch that only a neighbour-list build uses (the next build allocates it again): before output
    // copies the state (frames), so that those copies do not add to the run's peak memory.
    void releaseScratch();
    void removeFibers(const std::vector<int>& fibers);
    // Puts the fibers in Morton order of their centroids (ParticleStore spatialOrder), carrying every
    // per-sphere and per-fiber state and the contact histories over; the lists are rebuilt by the next step.
    // Returns false (nothing changed) when they were in that order. Scenes with contacts call it at the
    // start of their first step and then every contacts/sortInterval steps (counted across restarts).
    bool sortFibers();

    // Checkpoints (dem/README.md, "Checkpoints and restart"): every array of the state that later steps
    // read (store, time, integrator history, flow hints, neighbour lists and contact histories, the
    // implicit solver's Jacobian states), saved as exact bytes. An engine built from the same scene and
    // loaded continues bit for bit like the saved one. loadState throws InputError naming the file if the
    // checkpoint does not fit the scene.
    void saveState(StateWriter& out) const;
    void loadState(const StateReader& in);

private:
    struct Workspace;
    // The checkpointed members, for saveState (Self const) and loadState.
    template <class Self, class IO> static void stateFields(Self& self, const IO& io);

    // The phases of step(), in order.
    // wrap: move fibers that left a periodic box back at a rebuild (only between steps: within a step the
    // watchdog and the step's start positions see the unwrapped motion).
    void updateNeighbors(bool wrap = true);
    // New sphere indices (old -> new, -1: removed) into every per-sphere array, the law and the candidates.
    void renumberSpheres(const std::vector<int>& oldToNew);
    void rebuildCandidates(double skin = 0.0, StaleCause cause = StaleCause::unbuilt);
    // The flow's strain bounds over [t, t + dt] (ContactCandidates' staleness bounds).
    FlowStrain flowStrain(double t, double dt) const;
    // Each sphere's ring index along its fiber (ring_), for self-contact.
    void updateRings();
    // Flow at every sphere at time t, the drag coefficients there and the plane walls' velocities.
    void sampleFlowAndDrag(double t);
    void accumulateLoads();
    void integrate();
    void trackAffineMotion();

    void dragCoefficients();
    // Sp_ and Cr_ of sphere k for slip velocity `slip`, at the local viscosity (fluid/viscosity transportModel:
    // at shearRate_[k]).
    void sphereDrag(std::size_t k, const Eigen::Vector3d& slip);
    // The velocities and spins the spheres moved with over the last step: the store's, or for rigid
    // inertialess fibers (meanMotion: their store velocities are refreshed for output only) the step's mean.
    bool meanMotion() const;
    const std::vector<Eigen::Vector3d>& stepVelocities() const;
    const std::vector<Eigen::Vector3d>& stepSpins() const;
    void wrapPeriodic();
    void contactLoads();
    ContactInputs contactInputs() const;
    // Per-fiber contact events and largest forces, and the run's contact statistics, after an evaluation.
    void recordContactStatistics();
    // After the step: adds the last evaluation's mesh-wall loads over dt, sliding with the step's motion, to
    // wallTally_.
    void tallyWallLoads();
    // Inertialess rigid fibers: mobility (inverse drag resistance about the centroid) and free velocity
    // under drag and external loads, at the start of the step (for constraint contact laws).
    void fiberMobility();
    Vector6d externalLoad(int first, int count, const std::vector<Eigen::Vector3d>& r) const;
    // A rigid fiber's drag resistance at its pose from the flow sampled at its spheres, and its loads.
    RigidResistance currentResistance(std::size_t fiber, Vector6d& load);
    // Rigid inertialess fibers: a fiber's pose after the scheme's Runge-Kutta step under drag and loadF_,
    // loadT_ (not applied) from its motion `start` at the current pose, and the placing of a fiber and its
    // spheres at a pose.
    RigidPose rigidRungeKutta(std::size_t fiber, double t0, double dt, const Vector6d& start);
    void placeRigidFiber(std::size_t fiber, const RigidPose& pose, double dt);
    void stepRigidRungeKutta();
    // Rigid inertialess fibers with constraint contacts: the scheme's free motion, corrected by the velocity
    // change the constraints solve for (dem/README.md, "Hard contacts").
    void stepRigidConstrained();
    // One part [t0, t0 + dt] of a constrained step; false (nothing moved) if the constraints did not converge
    // and this is not the last resort.
    bool constrainedMotion(double t0, double dt, bool last);
    void stepRigidInertial(bool midpoint);
    void stepElasticExplicit(bool inertial);
    // Elastic fibers with the euler or exponential scheme (stepElasticExplicit).
    bool explicitElastic() const;
    // Elastic fibers with the implicitEuler or bdf2 scheme (stepElasticImplicit): the only ones that keep the
    // previous step's increments and a cached factorisation per fiber.
    bool implicitElastic() const;
    // Whether the integrators read the per-sphere loads loadF_, loadT_: external loads were set, or a penalty
    // law's contact loads (a constraint law solves its loads with the motion).
    bool summedLoads() const;
    void stepElasticImplicit();
    // Newton iterations used, or -1 if the iteration failed (the fiber's state is then untouched).
    int solveImplicitFiber(int fiber, double t0, double dt, double beta, bool bdf2);
    // Factorises the Jacobian of the fiber at the state recorded in its cache; false if that fails.
    bool factorizeImplicitFiber(int fiber);
    void solveNewtonCorrection(int fiber, int count);
    void checkBreakage();
    // Reports the first intact spring of a truss fiber (sphere positions x) strained beyond the runaway limit.
    void failRunawaySpring(int fiber, std::span<const Eigen::Vector3d> x) const;
    void watchdog();
    void resizeSphereArrays(std::size_t firstNewFiber = 0);
    void cacheDragStep();
    // Every per-sphere array of the engine, once (name, array, value of a new sphere, whether this scene uses
    // it): resizing, removal, checkpoints and their length checks iterate this list. An array the scene does
    // not use is kept empty.
    template <class Self, class Visit> static void sphereFields(Self& self, Visit&& visit);
    // The load of sphere k that the integrators add (zero unless summedLoads()).
    const Eigen::Vector3d& loadForce(std::size_t k) const { return loadF_.empty() ? noLoad : loadF_[k]; }
    const Eigen::Vector3d& loadTorque(std::size_t k) const { return loadT_.empty() ? noLoad : loadT_[k]; }
    static inline const Eigen::Vector3d noLoad = Eigen::Vector3d::Zero();
    [[noreturn]] void fail(int fiber, const std::string& term, const std::string& what) const;

    SceneParams scene_;
    FiberTemplate template_;
    TrussSprings trussSprings_; // the template's springs (truss layouts; derived from template_)
    ParticleStore store_;
    SeedingResult seeding_;
    TimeStepPlan plan_;
    double time_ = 0.0;
    long step_ = 0;
    ImplicitStats stats_;
    ContactStats contactStats_;
    PhaseTimes phases_;
    std::array<long, staleCauseCount> listBuildCauses_{};
    double buildSeconds_ = 0.0; // wall time of rebuildCandidates in this process (s)
    SortStats sortStats_;
    long lastSortStep_ = -1; // the step whose start last sorted the fibers (-1: never); checkpointed

    std::vector<double> Sp_, Cr_;                   // drag coefficients per sphere
    bool constantDrag_ = false;                     // Re = 0 (fluid rho 0), constant mu: Sp and Cr never change
    // fluid/viscosity transportModel: the effective shear rate at each sphere at the last full sampling (not
    // part of the state: every drag evaluation samples it first).
    std::vector<double> shearRate_;
    // With constant drag, the exact drag over one step of the inertial explicit scheme for the template's
    // sphere (every sphere is one): v <- decay v + gain (Sp u + F), omega <- spinDecay omega + spinGain
    // (Cr omega_f + T). Derived from scene_, template_, constantDrag_ and plan_.deltaT alone: cacheDragStep()
    // (called by the constructor) must run again whenever one of those is replaced.
    struct DragStep {
        double Sp = 0.0, decay = 1.0, gain = 0.0, Cr = 0.0, spinDecay = 1.0, spinGain = 0.0;
    };
    std::optional<DragStep> dragStep_;
    std::vector<Eigen::Vector3d> u_, omegaF_;       // fluid velocity and spin at sphere centres
    std::vector<Eigen::Vector3d> lastDx_, lastTheta_; // increments of the previous step (BDF2, guesses)
    std::vector<Eigen::Vector3d> xStart_;           // positions at the start of the step (watchdog)
    // The explicit elastic update's watchdog test: the first sphere that failed it (size(): none) and how
    // far it moved from the fluid's motion, m.
    struct Runaway {
        std::size_t sphere = 0;
        double away = 0.0;
    } runaway_;
    std::vector<Eigen::Vector3d> externalForce_, externalTorque_;
    bool externalLoads_ = false; // externalForce() or externalTorque() was called, or a checkpoint held loads
    std::vector<unsigned char> fixed_;
    std::vector<int> hint_;                         // flow foam: per-sphere tet hint of the locator
    std::vector<unsigned char> outside_;            // flow foam: outside the mesh at the last sampling
    // Contacts: candidates and law, loads of the step, the velocities the last step moved the spheres with
    // (rigid inertialess fibers; the other schemes keep them in the store), the mass each sphere brings into
    // the reduced mass (its fiber's for rigid fibers, its own for elastic ones), and the loads every
    // integrator reads: external + contact.
    std::unique_ptr<ContactCandidates> candidates_;
    std::unique_ptr<ContactLaw> law_;
    std::vector<PlaneWall> walls_;
    WallLoadTally wallTally_;
    // Elastic fibers with contacts: the smallest ring gap of one fiber's sphere pairs that are contact
    // candidates (0: none), and each sphere's ring (scratch of the rebuilds).
    int selfContactGap_ = 0;
    std::vector<int> ring_;
    std::vector<int> wallTriangleEntry_; // per mesh-wall triangle: its face's entry in wallTally_
    std::vector<Eigen::Vector3d> contactF_, contactT_, stepV_, stepOmega_, loadF_, loadT_;
    std::vector<double> contactMass_;
    // Per fiber, for constraint laws: mobility and velocity (free on input to the law).
    std::vector<Matrix6d> mobility_;
    std::vector<Vector6d> fiberVelocity_;
    double runawayDistance2_ = 0.0; // squared distance from the fluid motion that counts as runaway
    std::unique_ptr<Workspace> work_;
};

template <class Self, class Visit> void Engine::sphereFields(Self& self, Visit&& visit)
{
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const bool implicit = self.implicitElastic(), loads = self.summedLoads();
    visit("Sp", self.Sp_, 0.0, true);
    visit("Cr", self.Cr_, 0.0, true);
    visit("u", self.u_, zero, true);
    visit("omegaF", self.omegaF_, zero, true);
    visit("lastDx", self.lastDx_, zero, implicit);
    visit("lastTheta", self.lastTheta_, zero, implicit);
    visit("xStart", self.xStart_, zero, true);
    visit("externalForce", self.externalForce_, zero, self.externalLoads_);
    visit("externalTorque", self.externalTorque_, zero, self.externalLoads_);
    visit("fixed", self.fixed_, static_cast<unsigned char>(0), true);
    visit("hint", self.hint_, -1, true);
    visit("outside", self.outside_, static_cast<unsigned char>(0), true);
    visit("contactF", self.contactF_, zero, true);
    visit("contactT", self.contactT_, zero, true);
    visit("stepV", self.stepV_, zero, true);
    visit("stepOmega", self.stepOmega_, zero, true);
    visit("loadF", self.loadF_, zero, loads);
    visit("loadT", self.loadT_, zero, loads);
    visit("contactMass", self.contactMass_, 0.0, true);
}

} // namespace fnz::dem
