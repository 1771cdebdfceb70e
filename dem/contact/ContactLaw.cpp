#include "ContactLaw.h"

#include "Parallel.h"

#include <algorithm>

namespace fnz::dem {

using Eigen::Vector3d;

OverlapTracker::OverlapTracker() : perThread_(static_cast<std::size_t>(threadCount())) {}

void OverlapTracker::record(double overlap, int sphere, bool wall)
{
    OverlapRecord& r = perThread_[static_cast<std::size_t>(threadIndex())];
    if (overlap > r.overlap || (overlap == r.overlap && r.sphere >= 0 && sphere < r.sphere)) r = {overlap, sphere, wall};
}

OverlapRecord OverlapTracker::result() const
{
    OverlapRecord out;
    for (const OverlapRecord& r : perThread_)
        if (r.overlap > out.overlap || (r.overlap == out.overlap && r.sphere >= 0 && r.sphere < out.sphere)) out = r;
    return out;
}

void ContactLaw::resizeLoads(const ContactCandidates& c)
{
    const std::size_t P = c.pairCount(), W = c.wallSphere().size();
    for (auto* v : {&force_, &torqueI_, &torqueJ_}) v->assign(P, Vector3d::Zero());
    fresh_.assign(P, 0);
    touching_.resize(P, 0);
    for (auto* v : {&wallLoad_, &wallTorque_}) v->assign(W, Vector3d::Zero());
    wallTouching_.resize(W, 0);
}

void ContactLaw::evaluate(const ContactCandidates& c, const ContactInputs& in, FiberMobility* bodies, std::span<Vector3d> F,
                          std::span<Vector3d> T)
{
    computeLoads(c, in, bodies);
    gather(c, in.fiber, F, T);
}

void ContactLaw::gather(const ContactCandidates& c, std::span<const int> fiber, std::span<Vector3d> F, std::span<Vector3d> T)
{
    const std::size_t n = fiber.size();
    const PairList& pl = c.pairs();
    const std::size_t P = c.pairCount();
    const std::vector<int>& wallStart = c.wallStart();
    const bool self = c.selfContact(); // without it no pair is of one fiber: no lookup of fiber ids
    growTo(contacts_, n, 0);
    growTo(newContacts_, n, 0);
    growTo(maxForce_, n, 0.0);
    growTo(wallForce_, n, Vector3d::Zero().eval());
    // Per sphere, in a fixed order: its pairs (increasing pair index), then its walls.
    forEach(n, serialSpheres, [&](std::size_t kk) {
        const int k = static_cast<int>(kk);
        Vector3d f = Vector3d::Zero(), t = Vector3d::Zero();
        int touching = 0, fresh = 0;
        double biggest = 0.0;
        if (P > 0)
            for (int e = pl.incidentStart[kk]; e < pl.incidentStart[kk + 1]; ++e) {
                const int p = pl.incident[e];
                const bool lubricated = !lubricated_.empty() && lubricated_[p];
                if (!touching_[p] && !lubricated) continue;
                if (touching_[p] && (!self || fiber[static_cast<std::size_t>(pl.i[p])] != fiber[static_cast<std::size_t>(pl.j[p])])) {
                    ++touching; // contacts with other fibers (a bent fiber's self-contacts load it, not counted)
                    fresh += fresh_[p];
                    biggest = std::max(biggest, force_[p].norm());
                }
                if (pl.i[p] == k) {
                    f += force_[p];
                    t += torqueI_[p];
                } else {
                    f -= force_[p];
                    t += torqueJ_[p];
                }
            }
        Vector3d fw = Vector3d::Zero();
        for (int w = wallStart[kk]; w < wallStart[kk + 1]; ++w) {
            if (!wallTouching_[w]) continue;
            fw += wallLoad_[w];
            t += wallTorque_[w];
        }
        F[kk] = f + fw;
        T[kk] = t;
        contacts_[kk] = touching;
        newContacts_[kk] = fresh;
        maxForce_[kk] = biggest;
        wallForce_[kk] = fw;
    });
    touchingPairs_ = 0;
    for (std::size_t p = 0; p < P; ++p) touchingPairs_ += touching_[p];
    touchingWalls_ = 0;
    for (unsigned char t : wallTouching_) touchingWalls_ += t;
}

std::size_t ContactLaw::memoryBytes() const
{
    return capacityBytes(force_, torqueI_, torqueJ_, touching_, fresh_, lubricated_, wallLoad_, wallTorque_, wallTouching_,
                         contacts_, newContacts_, maxForce_, wallForce_);
}

void ContactLaw::remap(const std::vector<int>& oldToNew, const ContactCandidates& c)
{
    remapHistories(oldToNew, c);
    // Per-sphere results of the last evaluation follow their spheres (new spheres get none).
    const std::size_t n = remappedCount(oldToNew);
    remapArray(contacts_, oldToNew, n, 0);
    remapArray(newContacts_, oldToNew, n, 0);
    remapArray(maxForce_, oldToNew, n, 0.0);
    remapArray(wallForce_, oldToNew, n, Vector3d(Vector3d::Zero()));
}

template <class Self, class IO> void ContactLaw::stateFields(Self& self, const IO& io)
{
    io("force", self.force_);
    io("torqueI", self.torqueI_);
    io("torqueJ", self.torqueJ_);
    io("touching", self.touching_);
    io("fresh", self.fresh_);
    io("wallLoad", self.wallLoad_);
    io("wallTorque", self.wallTorque_);
    io("wallTouching", self.wallTouching_);
    io("contacts", self.contacts_);
    io("newContacts", self.newContacts_);
    io("maxForce", self.maxForce_);
    io("wallForce", self.wallForce_);
    io("largestOverlap", self.largest_.overlap);
    io("largestSphere", self.largest_.sphere);
    io("largestWall", self.largest_.wall);
    io("touchingPairs", self.touchingPairs_);
    io("touchingWalls", self.touchingWalls_);
}

void ContactLaw::saveState(StateWriter& out) const
{
    out.putText("contacts/model", name());
    stateFields(*this, StateSaver(out, "contacts/"));
    saveLaw(out);
}

void ContactLaw::loadState(const StateReader& in, const ContactCandidates& c)
{
    if (in.text("contacts/model") != name())
        in.fail("the checkpoint was written with contacts/model " + in.text("contacts/model") + ", this scene has " + name());
    stateFields(*this, StateLoader(in, "contacts/"));
    if (c.built()) {
        const std::size_t P = c.pairCount(), W = c.wallSphere().size();
        bool ok = true;
        for (std::size_t size : {force_.size(), torqueI_.size(), torqueJ_.size(), touching_.size(), fresh_.size()})
            ok = ok && size == P;
        for (std::size_t size : {wallLoad_.size(), wallTorque_.size(), wallTouching_.size()}) ok = ok && size == W;
        if (!ok) in.fail("the contact loads do not fit the candidate lists");
    }
    loadLaw(in, c);
}

} // namespace fnz::dem
