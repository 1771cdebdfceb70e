// Checkpoint state of the engine and its phases (dem/README.md, "Checkpoints and restart"): one list of
// members per class serves saving and loading, so the two cannot drift apart.
#include "ContactPhase.h"
#include "Dictionary.h"
#include "Engine.h"
#include "EngineWorkspace.h"
#include "NeighborList.h"
#include "NozzleBoundary.h"

#include <algorithm>
#include <sstream>

namespace fnz::dem {

// ---------------------------------------------------------------------------------------------
// Neighbour list and contact phase

template <class Self, class IO> void NeighborList::stateFields(Self& self, const IO& io)
{
    io("i", self.pairs_.i);
    io("j", self.pairs_.j);
    io("shift", self.pairs_.shift);
    io("incidentStart", self.pairs_.incidentStart);
    io("incident", self.pairs_.incident);
    io("builds", self.builds_);
}

void NeighborList::saveState(StateWriter& out) const { stateFields(*this, StateSaver(out, "neighbors/")); }
void NeighborList::loadState(const StateReader& in) { stateFields(*this, StateLoader(in, "neighbors/")); }

template <class Self, class IO> void ContactPhase::stateFields(Self& self, const IO& io)
{
    io("shear", self.shear_);
    io("force", self.force_);
    io("torqueI", self.torqueI_);
    io("torqueJ", self.torqueJ_);
    io("touching", self.touching_);
    io("fresh", self.fresh_);
    io("wallSphere", self.wallSphere_);
    io("wallIndex", self.wallIndex_);
    io("wallStart", self.wallStart_);
    io("wallShear", self.wallShear_);
    io("wallLoad", self.wallLoad_);
    io("wallTorque", self.wallTorque_);
    io("wallTouching", self.wallTouching_);
    io("wallQueryX", self.wallQueryX_);
    io("wallQueryD", self.wallQueryD_);
    io("keptKeys", self.keptKeys_);
    io("keptWallKeys", self.keptWallKeys_);
    io("keptShear", self.keptShear_);
    io("keptWallShear", self.keptWallShear_);
    io("contacts", self.contacts_);
    io("newContacts", self.newContacts_);
    io("maxForce", self.maxForce_);
    io("wallForce", self.wallForce_);
    io("largestOverlap", self.largest_.overlap);
    io("largestSphere", self.largest_.sphere);
    io("largestWall", self.largest_.wall);
    io("touchingPairs", self.touchingPairs_);
    io("touchingWalls", self.touchingWalls_);
    io("xBuild", self.xBuild_);
    io("affine", self.affine_);
    io("strain", self.strain_);
    io("aMax", self.aMax_);
    io("carried", self.carried_);
}

void ContactPhase::saveState(StateWriter& out) const
{
    stateFields(*this, StateSaver(out, "contacts/"));
    list_.saveState(out);
}

void ContactPhase::loadState(const StateReader& in)
{
    stateFields(*this, StateLoader(in, "contacts/"));
    list_.loadState(in);
    // Arrays that must fit together (the checksum catches damage, this a checkpoint of another layout).
    // With the lists due for a rebuild (xBuild_ empty, e.g. after fibers left), only the carried histories count.
    bool ok = keptKeys_.size() == keptShear_.size() && keptWallKeys_.size() == keptWallShear_.size();
    if (!ok) in.fail("the carried contact histories do not fit together");
    const std::size_t n = xBuild_.size();
    if (n == 0) return;
    const PairList& p = list_.pairs();
    const std::size_t pairs = contactsOn_ ? p.size() : 0, walls = wallSphere_.size();
    ok = affine_.size() == n && p.j.size() == p.i.size() && p.shift.size() == p.i.size();
    for (std::size_t size : {shear_.size(), force_.size(), torqueI_.size(), torqueJ_.size(), touching_.size(), fresh_.size()})
        ok = ok && size == pairs;
    for (std::size_t size : {wallIndex_.size(), wallShear_.size(), wallLoad_.size(), wallTorque_.size(), wallTouching_.size()})
        ok = ok && size == walls;
    for (std::size_t k = 0; ok && k < p.size(); ++k)
        ok = p.i[k] >= 0 && p.j[k] >= 0 && static_cast<std::size_t>(std::max(p.i[k], p.j[k])) < n;
    for (std::size_t w = 0; ok && w < walls; ++w)
        ok = wallSphere_[w] >= 0 && static_cast<std::size_t>(wallSphere_[w]) < n && wallIndex_[w] >= 0 &&
             static_cast<std::size_t>(wallIndex_[w]) <= wallCount_;
    ok = ok && wallStart_.size() == n + 1;
    if (!ok) in.fail("the contact lists and histories do not fit together");
}

// ---------------------------------------------------------------------------------------------
// Nozzle boundary

template <class Self, class IO> void NozzleBoundary::stateFields(Self& self, const IO& io)
{
    io("inserted", self.balance_.inserted);
    io("inside", self.balance_.inside);
    io("exited", self.balance_.exited);
    io("lost", self.balance_.lost);
    io("due", self.due_);
    io("inflowInserted", self.inflowInserted_);
}

void NozzleBoundary::saveState(StateWriter& out) const
{
    stateFields(*this, StateSaver(out, "boundary/"));
    std::ostringstream rng;
    rng << rng_; // the standard's text form of the engine state: exact
    out.putText("boundary/rng", rng.str());
}

void NozzleBoundary::loadState(const StateReader& in)
{
    stateFields(*this, StateLoader(in, "boundary/"));
    std::istringstream rng(in.text("boundary/rng"));
    rng >> rng_;
    if (!rng) in.fail("entry 'boundary/rng' is not a random-number engine state");
}

// ---------------------------------------------------------------------------------------------
// Engine

template <class Self, class IO> void Engine::stateFields(Self& self, const IO& io)
{
    auto& sp = self.store_.spheres;
    io("sphere/x", sp.x);
    io("sphere/v", sp.v);
    io("sphere/omega", sp.omega);
    io("sphere/q", sp.q);
    io("sphere/bodyOffset", sp.bodyOffset);
    io("sphere/radius", sp.radius);
    io("sphere/mass", sp.mass);
    io("sphere/fiber", sp.fiber);
    auto& f = self.store_.fibers;
    io("fiber/id", f.id);
    io("fiber/firstSphere", f.firstSphere);
    io("fiber/sphereCount", f.sphereCount);
    io("fiber/spheresPerRing", f.spheresPerRing);
    io("fiber/firstBond", f.firstBond);
    io("fiber/bondCount", f.bondCount);
    io("fiber/centroid", f.centroid);
    io("fiber/attitude", f.attitude);
    io("fiber/V", f.V);
    io("fiber/Omega", f.Omega);
    io("fiber/p", f.p);
    io("fiber/state", f.state);
    io("fiber/contactEvents", f.contactEvents);
    io("fiber/maxContactForce", f.maxContactForce);
    auto& b = self.store_.bonds;
    io("bond/i", b.i);
    io("bond/j", b.j);
    io("bond/ref", b.ref);
    io("bond/stiffness", b.stiffness);
    io("bond/broken", b.broken);
    io("bond/stress", b.stress);
    io("bond/truss", b.truss);
    io("nextFiberId", self.store_.nextFiberId);
    io("time", self.time_);
    io("step", self.step_);
    io("stats/newtonIterations", self.stats_.newtonIterations);
    io("stats/jacobianBuilds", self.stats_.jacobianBuilds);
    io("stats/brokenBonds", self.stats_.brokenBonds);
    io("stats/substeppedFibers", self.stats_.substeppedFibers);
    io("stats/neighborBuilds", self.contactStats_.neighborBuilds);
    io("stats/largestOverlap", self.contactStats_.largestOverlap);
    io("stats/touchingPairs", self.contactStats_.touchingPairs);
    io("stats/wallContacts", self.contactStats_.wallContacts);
    io("Sp", self.Sp_);
    io("Cr", self.Cr_);
    io("u", self.u_);
    io("omegaF", self.omegaF_);
    io("lastDx", self.lastDx_);
    io("lastTheta", self.lastTheta_);
    io("xStart", self.xStart_);
    io("externalForce", self.externalForce_);
    io("externalTorque", self.externalTorque_);
    io("fixed", self.fixed_);
    io("hint", self.hint_);
    io("outside", self.outside_);
    io("contactF", self.contactF_);
    io("contactT", self.contactT_);
    io("stepV", self.stepV_);
    io("stepOmega", self.stepOmega_);
    io("loadF", self.loadF_);
    io("loadT", self.loadT_);
    io("contactMass", self.contactMass_);
}

void Engine::saveState(StateWriter& out) const
{
    stateFields(*this, StateSaver(out, "engine/"));
    out.putValue("engine/deltaT", plan_.deltaT);
    std::vector<Eigen::Vector3d> wallVelocity;
    for (const PlaneWall& w : walls_) wallVelocity.push_back(w.velocity);
    out.put("engine/wallVelocity", wallVelocity);
    // Implicit elastic fibers: the state each valid Jacobian was built at (the factorisation itself is
    // rebuilt from it on loading, which reproduces it exactly).
    std::vector<unsigned char> valid;
    std::vector<double> betaDt, builtSp, builtCr;
    std::vector<Eigen::Vector3d> builtX;
    std::vector<Eigen::Matrix3d> builtR;
    for (const auto& cache : work_->implicit) {
        valid.push_back(cache->valid ? 1 : 0);
        betaDt.push_back(cache->betaDt);
        if (!cache->valid) continue;
        builtX.insert(builtX.end(), cache->builtX.begin(), cache->builtX.end());
        builtR.insert(builtR.end(), cache->builtR.begin(), cache->builtR.end());
        builtSp.insert(builtSp.end(), cache->builtSp.begin(), cache->builtSp.end());
        builtCr.insert(builtCr.end(), cache->builtCr.begin(), cache->builtCr.end());
    }
    out.put("implicit/valid", valid);
    out.put("implicit/betaDt", betaDt);
    out.put("implicit/builtX", builtX);
    out.put("implicit/builtR", builtR);
    out.put("implicit/builtSp", builtSp);
    out.put("implicit/builtCr", builtCr);
    if (contacts_) contacts_->saveState(out);
}

void Engine::loadState(const StateReader& in)
{
    double deltaT = 0.0;
    in.getValue("engine/deltaT", deltaT);
    if (deltaT != plan_.deltaT)
        in.fail("the checkpoint was written with deltaT " + foam::formatNumber(deltaT) + " s, this scene plans " +
                foam::formatNumber(plan_.deltaT) + " s");
    if (in.has("contacts/shear") != static_cast<bool>(contacts_))
        in.fail("the checkpoint and the scene disagree on physics/contacts and physics/walls");
    stateFields(*this, StateLoader(in, "engine/"));
    // The checksum catches damage; these catch a checkpoint whose arrays do not fit together.
    const SphereArrays& sp = store_.spheres;
    const FiberArrays& f = store_.fibers;
    const BondArrays& b = store_.bonds;
    const std::size_t ns = sp.size(), nf = f.size(), nb = b.size();
    auto sameLength = [&](std::initializer_list<std::size_t> sizes, std::size_t n, const std::string& what) {
        for (std::size_t size : sizes)
            if (size != n) in.fail(what + " arrays of different lengths");
    };
    sameLength({sp.v.size(), sp.omega.size(), sp.q.size(), sp.bodyOffset.size(), sp.radius.size(), sp.mass.size(),
                sp.fiber.size(), Sp_.size(), Cr_.size(), u_.size(), omegaF_.size(), lastDx_.size(), lastTheta_.size(),
                xStart_.size(), externalForce_.size(), externalTorque_.size(), fixed_.size(), hint_.size(), outside_.size(),
                contactF_.size(), contactT_.size(), stepV_.size(), stepOmega_.size(), loadF_.size(), loadT_.size(),
                contactMass_.size()},
               ns, "per-sphere");
    sameLength({f.firstSphere.size(), f.sphereCount.size(), f.spheresPerRing.size(), f.firstBond.size(), f.bondCount.size(),
                f.centroid.size(), f.attitude.size(), f.V.size(), f.Omega.size(), f.p.size(), f.state.size(),
                f.contactEvents.size(), f.maxContactForce.size()},
               nf, "per-fiber");
    sameLength({b.j.size(), b.ref.size(), b.stiffness.size(), b.broken.size(), b.stress.size()}, nb, "per-bond");
    for (std::size_t n = 0; n < nf; ++n)
        if (f.firstSphere[n] < 0 || f.sphereCount[n] <= 0 || static_cast<std::size_t>(f.firstSphere[n] + f.sphereCount[n]) > ns ||
            f.firstBond[n] < 0 || f.bondCount[n] < 0 || static_cast<std::size_t>(f.firstBond[n] + f.bondCount[n]) > nb)
            in.fail("fiber " + std::to_string(n) + " refers to spheres or bonds beyond those stored");
    for (std::size_t k = 0; k < ns; ++k)
        if (sp.fiber[k] < 0 || static_cast<std::size_t>(sp.fiber[k]) >= nf) in.fail("sphere " + std::to_string(k) + " has no fiber");
    for (std::size_t m = 0; m < nb; ++m)
        if (b.i[m] < 0 || b.j[m] < 0 || static_cast<std::size_t>(std::max(b.i[m], b.j[m])) >= ns)
            in.fail("bond " + std::to_string(m) + " refers to spheres beyond those stored");
    std::vector<Eigen::Vector3d> wallVelocity;
    in.get("engine/wallVelocity", wallVelocity);
    if (wallVelocity.size() != walls_.size()) in.fail("the checkpoint and the scene have different plane walls");
    for (std::size_t w = 0; w < walls_.size(); ++w) walls_[w].velocity = wallVelocity[w];

    std::vector<unsigned char> valid;
    std::vector<double> betaDt, builtSp, builtCr;
    std::vector<Eigen::Vector3d> builtX;
    std::vector<Eigen::Matrix3d> builtR;
    in.get("implicit/valid", valid);
    in.get("implicit/betaDt", betaDt);
    in.get("implicit/builtX", builtX);
    in.get("implicit/builtR", builtR);
    in.get("implicit/builtSp", builtSp);
    in.get("implicit/builtCr", builtCr);
    if (valid.size() != nf || betaDt.size() != nf) in.fail("implicit solver state for a different number of fibers");
    work_->implicit.clear();
    std::size_t at = 0;
    resizeSphereArrays();
    for (std::size_t n = 0; n < nf; ++n) {
        work_->implicit.push_back(std::make_unique<Workspace::Implicit>());
        Workspace::Implicit& cache = *work_->implicit.back();
        cache.betaDt = betaDt[n];
        if (!valid[n]) continue;
        const std::size_t count = static_cast<std::size_t>(store_.fibers.sphereCount[n]);
        if (at + count > builtX.size() || builtR.size() != builtX.size() || builtSp.size() != builtX.size() ||
            builtCr.size() != builtX.size())
            in.fail("implicit solver state shorter than its fibers");
        cache.builtX.assign(builtX.begin() + at, builtX.begin() + at + count);
        cache.builtR.assign(builtR.begin() + at, builtR.begin() + at + count);
        cache.builtSp.assign(builtSp.begin() + at, builtSp.begin() + at + count);
        cache.builtCr.assign(builtCr.begin() + at, builtCr.begin() + at + count);
        at += count;
        if (!factorizeImplicitFiber(static_cast<int>(n))) in.fail("the Jacobian of fiber " + std::to_string(n) + " does not factorise");
    }
    if (contacts_) contacts_->loadState(in);
}

} // namespace fnz::dem
