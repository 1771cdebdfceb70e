// `contacts/model hertzMindlin`: soft contacts, Hertz-Mindlin springs (physics/HertzMindlin.h) between
// spheres of different fibers and between spheres and walls, explicit in every scheme. The tangential
// springs live in flat arrays parallel to the candidates and are carried over rebuilds and removals. The
// step is bounded by the contact time scales c/k (inertialess) or sqrt(m/k) (inertial) at the stiffness of
// `contacts/maxOverlap`. Ref: dem/README.md, "Contacts and walls" and "Time-step limits".
#pragma once

#include "CarriedHistory.h"
#include "ContactLaw.h"
#include "HertzMindlin.h"

namespace fnz::dem {

class HertzMindlinLaw : public ContactLaw {
public:
    explicit HertzMindlinLaw(const ContactSettings& settings);

    std::string name() const override { return "hertzMindlin"; }
    bool needsMobility() const override { return false; }
    std::vector<TimeStepLimit> timeStepLimits(const SceneParams& scene, const ParticleStore& store,
                                              ContactScales& scales) const override;
    void beforeRebuild(const ContactCandidates& c) override;
    void afterRebuild(const ContactCandidates& c) override;
    std::string summary(double sphereDiameter) const override;
    std::size_t memoryBytes() const override
    {
        return ContactLaw::memoryBytes() + keptPairs_.memoryBytes() + keptWalls_.memoryBytes() + capacityBytes(shear_, wallShear_);
    }
    const ContactParams& pairParams() const { return pair_; }
    const ContactParams& wallParams() const { return wall_; }

protected:
    void computeLoads(const ContactCandidates& c, const ContactInputs& in, FiberMobility* bodies) override;
    void remapHistories(const std::vector<int>& oldToNew, const ContactCandidates& c) override;
    void saveLaw(StateWriter& out) const override;
    void loadLaw(const StateReader& in, const ContactCandidates& c) override;

private:
    template <class Self, class IO> static void lawFields(Self& self, const IO& io);
    ContactParams pair_, wall_;
    double maxOverlap_ = 0.0; // fraction of the sphere diameter
    std::vector<Eigen::Vector3d> shear_, wallShear_; // tangential spring displacements, m
    CarriedHistory<Eigen::Vector3d> keptPairs_, keptWalls_;
    double runLargestOverlap_ = 0.0; // m, over the run
};

} // namespace fnz::dem
