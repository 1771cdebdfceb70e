// The contact interface of the engine: a law turns the candidates (ContactCandidates) into loads on every
// sphere. Two laws implement it: Hertz-Mindlin springs (HertzMindlinLaw, explicit, `contacts/model
// hertzMindlin`) and rigid constraints (HardContactLaw, `contacts/model hard`). Each law declares its own
// time-step limits and checkpoint fields; the pair and wall loads it computes are gathered into per-sphere
// loads here, in a fixed order (a sphere's pairs by increasing index, then its walls), so results do not
// depend on the thread count. Ref: dem/README.md, "Contacts and walls".
#pragma once

#include "ConstraintSolver.h"
#include "ContactCandidates.h"
#include "ParticleStore.h"
#include "PlaneWall.h"
#include "SceneParams.h"
#include "StateArchive.h"
#include "TimeStepPlan.h"

#include <Eigen/Core>

#include <span>
#include <string>
#include <vector>

namespace fnz::dem {

// The state one evaluation reads (start of the step).
struct ContactInputs {
    std::span<const Eigen::Vector3d> x;
    std::span<const double> radius;
    std::span<const int> fiber;                      // owning fiber of each sphere
    std::span<const long> fiberId;                   // persistent id of each fiber (messages)
    std::span<const Eigen::Vector3d> v, omega;       // the velocities the spheres moved with in the last step
    std::span<const double> mass;                    // the mass each sphere brings into m* (its rigid fiber's)
    // Inertial rigid fibers: per fiber, its centroid and the inverse of its inertia about it (world frame),
    // so that m* is the effective mass at the contact point, 1/m = 1/M + (r x n) . J^-1 (r x n). Empty: each
    // sphere's `mass` is a point mass (elastic and inertialess fibers).
    std::span<const Eigen::Vector3d> centroid;
    std::span<const Eigen::Matrix3d> inverseInertia;
    std::span<const PlaneWall> walls;
    double dt = 0.0;
};

// The fibers as rigid bodies (inertialess rigid fibers), for laws that solve for the contact loads: the
// reference point of each fiber (its centroid), its 6x6 mobility and its free velocity (V, Omega) under drag
// and external loads; the law leaves the velocity with its contact loads in `velocity`.
struct FiberMobility {
    std::span<const Eigen::Vector3d> centroid;
    std::span<const Matrix6d> mobility;
    std::span<Vector6d> velocity;
    // The scheme's free motion over the step (drag and external loads), which the contacts correct by dt times
    // the velocity change they cause: each fiber's centroid displacement and rotation. Empty: the free motion
    // is dt times the free velocity.
    std::span<const Eigen::Vector3d> freeDisplacement;
    std::span<const Eigen::Matrix3d> freeRotation;
};

// A law that cannot produce its loads: the fiber (index) and term to report, and what happened.
struct ContactFailure {
    int fiber = -1;
    std::string term;
    std::string what;
    bool unconverged = false; // a constraint solve that did not converge (a smaller step may)
};

// Largest overlap (penetration) of the last evaluation and where it was (sphere index, -1 without contact).
struct OverlapRecord {
    double overlap = 0.0; // m
    int sphere = -1;
    bool wall = false;
};

class ContactLaw {
public:
    virtual ~ContactLaw() = default;
    virtual std::string name() const = 0;
    // True when evaluate() needs the fibers' mobilities (constraint laws).
    virtual bool needsMobility() const = 0;
    // The law's entries of the time-step plan (term, scale, bound, treatment, whether it bounds dt) and
    // the scales it reports in effectiveProperties.
    virtual std::vector<TimeStepLimit> timeStepLimits(const SceneParams& scene, const ParticleStore& store,
                                                      ContactScales& scales) const = 0;

    // Loads F, T (overwritten) on every sphere at the inputs' state; throws ContactFailure when the law
    // cannot produce them (a constraint solve that does not converge).
    void evaluate(const ContactCandidates& c, const ContactInputs& in, FiberMobility* bodies, std::span<Eigen::Vector3d> F,
                  std::span<Eigen::Vector3d> T);

    // Histories across list rebuilds (keep before, restore after) and sphere removals.
    virtual void beforeRebuild(const ContactCandidates& c) = 0;
    virtual void afterRebuild(const ContactCandidates& c) = 0;
    // oldToNew[k]: new index of old sphere k (-1: gone); c still holds the old lists.
    void remap(const std::vector<int>& oldToNew, const ContactCandidates& c);

    void saveState(StateWriter& out) const;
    void loadState(const StateReader& in, const ContactCandidates& c);

    // Per-sphere results of the last evaluation: contacts with other fibers (touching: carrying a load),
    // those new in this evaluation, the largest such pair force (N) and the summed wall force. Self-contacts
    // of a bent fiber are in the loads, not in these counts.
    const std::vector<int>& sphereContacts() const { return contacts_; }
    const std::vector<int>& sphereNewContacts() const { return newContacts_; }
    const std::vector<double>& sphereMaxForce() const { return maxForce_; }
    const std::vector<Eigen::Vector3d>& sphereWallForce() const { return wallForce_; }
    // Per sphere-wall candidate of the last evaluation: the load on the sphere (N) and whether it touched.
    const std::vector<Eigen::Vector3d>& wallCandidateLoad() const { return wallLoad_; }
    const std::vector<unsigned char>& wallCandidateTouching() const { return wallTouching_; }
    OverlapRecord largestOverlap() const { return largest_; }
    long touchingPairs() const { return touchingPairs_; }
    long wallContacts() const { return touchingWalls_; }
    // One line for the run summary (statistics of the law over the run).
    virtual std::string summary(double sphereDiameter) const = 0;
    // Bytes of the per-candidate and per-sphere arrays and the carried histories.
    virtual std::size_t memoryBytes() const;

protected:
    // Fills the per-pair and per-wall-candidate loads below (and touching_/wallTouching_, largest_).
    virtual void computeLoads(const ContactCandidates& c, const ContactInputs& in, FiberMobility* bodies) = 0;
    virtual void remapHistories(const std::vector<int>& oldToNew, const ContactCandidates& c) = 0;
    virtual void saveLaw(StateWriter& out) const = 0;
    virtual void loadLaw(const StateReader& in, const ContactCandidates& c) = 0;
    // Sizes the per-candidate load arrays to the lists (zero loads).
    void resizeLoads(const ContactCandidates& c);

    // Per pair (parallel to the candidates' pairs): load on sphere i (j receives -force), torques about the
    // two sphere centres, touching flag (carrying a load), new this evaluation.
    std::vector<Eigen::Vector3d> force_, torqueI_, torqueJ_;
    std::vector<unsigned char> touching_, fresh_;
    // Per pair, laws with lubrication: the pair's load includes a lubrication force (summed even when the
    // spheres do not touch; empty: none).
    std::vector<unsigned char> lubricated_;
    // Per sphere-wall candidate: load on the sphere, torque about its centre, touching flag.
    std::vector<Eigen::Vector3d> wallLoad_, wallTorque_;
    std::vector<unsigned char> wallTouching_;
    OverlapRecord largest_;

private:
    template <class Self, class IO> static void stateFields(Self& self, const IO& io);
    void gather(const ContactCandidates& c, std::span<const int> fiber, std::span<Eigen::Vector3d> F, std::span<Eigen::Vector3d> T);
    std::vector<int> contacts_, newContacts_;
    std::vector<double> maxForce_;
    std::vector<Eigen::Vector3d> wallForce_;
    long touchingPairs_ = 0, touchingWalls_ = 0;
};

// Keeps the deepest overlap per thread (ties: the lowest sphere) and merges them in thread order.
class OverlapTracker {
public:
    OverlapTracker();
    void record(double overlap, int sphere, bool wall);
    OverlapRecord result() const;

private:
    std::vector<OverlapRecord> perThread_;
};

} // namespace fnz::dem
