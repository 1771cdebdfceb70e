// `contacts/model hard`: contacts as constraints for inertialess rigid fibers. Every candidate (sphere pairs
// and sphere-wall pairs within the Verlet skin) is a constraint of ConstraintSolver: no gap may end the step
// below zero (a speculative candidate, still apart, may close to contact and no further), with Coulomb
// friction and optional rolling friction, each fiber moving with its free (drag) velocity plus its mobility
// times its contact wrenches. The loads are frozen over the step like every contact load; they do not bound
// the step. Warm-started from the previous step's loads of the same pairs (carried over rebuilds, removals
// and checkpoints). Ref: dem/README.md, "Hard contacts".
#pragma once

#include "CarriedHistory.h"
#include "ConstraintSolver.h"
#include "ContactLaw.h"

namespace fnz::dem {

template <> inline constexpr bool storedAsBytes<ContactLoadPair> = true;

// The arms of a contact's two sphere centres about their fibers' reference points (a wall side: zero).
struct CentreArms {
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
};

// Solver statistics over the run.
struct HardContactStats {
    long solves = 0;
    long iterations = 0;       // summed over solves
    int maxIterations = 0;     // of one solve
    double lastResidual = 0.0; // m, of the last solve
    double largestPredicted = 0.0;   // m, largest -(g + dt v_n) the solutions left (solver residual)
    double largestPenetration = 0.0; // m, largest penetration found at the start of a step (after the motion)
    long largestActive = 0;          // most constraints carrying a load in one step
    // Throughput since this process started (not checkpointed): constraint updates (the constraints the sweeps visit)
    // and the wall time of the solves, s.
    double constraintUpdates = 0.0;
    double solverSeconds = 0.0;
    // Constraints solved and candidates seen, summed over solves (the share that could touch within the step),
    // and candidates left out that the solved motion brought near and that joined a second solve (this process
    // too, not checkpointed).
    double constraints = 0.0, candidates = 0.0;
    long joined = 0;
};

class HardContactLaw : public ContactLaw {
public:
    // viscosity: of the fluid (lubrication), Pa s.
    HardContactLaw(const ContactSettings& settings, double sphereDiameter, const InteractionParams& interactions = {},
                   double viscosity = 0.0);

    std::string name() const override { return "hard"; }
    bool needsMobility() const override { return true; }
    std::vector<TimeStepLimit> timeStepLimits(const SceneParams& scene, const ParticleStore& store,
                                              ContactScales& scales) const override;
    void beforeRebuild(const ContactCandidates& c) override;
    void afterRebuild(const ContactCandidates& c) override;
    std::string summary(double sphereDiameter) const override;
    std::size_t memoryBytes() const override
    {
        return ContactLaw::memoryBytes() + solver_.memoryBytes() + keptLub_.memoryBytes() + keptPairs_.memoryBytes() +
               keptWalls_.memoryBytes() +
               capacityBytes(constraints_, baseGap_, startGap_, slot_, kept_, centreArm_, pairLoad_, wallPairLoad_, lubLoad_, lubPair_,
                             loads_);
    }
    const HardContactStats& stats() const { return stats_; }
    const ConstraintReport& lastReport() const { return report_; }
    // The constraints and their loads (on side b) of the last solve: the candidates that could touch within the
    // step, pairs first (candidate order), then walls, then lubrication dampers.
    const std::vector<ContactConstraint>& constraints() const { return constraints_; }
    const std::vector<ContactLoadPair>& loads() const { return loads_; }

protected:
    void computeLoads(const ContactCandidates& c, const ContactInputs& in, FiberMobility* bodies) override;
    void remapHistories(const std::vector<int>& oldToNew, const ContactCandidates& c) override;
    void saveLaw(StateWriter& out) const override;
    void loadLaw(const StateReader& in, const ContactCandidates& c) override;

private:
    template <class Self, class IO> static void lawFields(Self& self, const IO& io);
    ContactMaterial fiber_, wall_;
    ConstraintSettings solverSettings_;
    double tolerance_ = 0.0, maxOverlap_ = 0.0; // fractions of the sphere diameter
    double sphereDiameter_ = 0.0;
    ConstraintSolver solver_;
    std::vector<ContactConstraint> constraints_;
    std::vector<double> baseGap_;  // the constraints' gaps before the rotation shifts
    std::vector<double> startGap_; // per candidate: the gap at the start of the step (the penetration record)
    // Per candidate its constraint (-1: none, it cannot touch within the step); per constraint its candidate.
    std::vector<int> slot_, kept_;
    std::vector<CentreArms> centreArm_; // per constraint
    std::vector<ContactLoadPair> pairLoad_, wallPairLoad_; // the last solution per candidate (warm start)
    // Lubrication: on, cutoff and smallest gap (m), 6 pi mu; per pair the last squeeze-film force (warm start)
    // and the pairs lubricated in this step (their dampers follow the contacts in constraints_).
    bool lubrication_ = false;
    double cutoff_ = 0.0, minGap_ = 0.0, sixPiMu_ = 0.0;
    std::vector<ContactLoadPair> lubLoad_;
    std::vector<int> lubPair_;
    CarriedHistory<ContactLoadPair> keptLub_;
    std::vector<ContactLoadPair> loads_;                   // solver scratch (pairs, then walls)
    CarriedHistory<ContactLoadPair> keptPairs_, keptWalls_;
    ConstraintReport report_;
    HardContactStats stats_;
};

} // namespace fnz::dem
