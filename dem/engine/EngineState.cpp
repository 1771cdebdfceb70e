// Checkpoint state of the engine and its phases (dem/README.md, "Checkpoints and restart"): one list of
// members per class serves saving and loading, so the two cannot drift apart.
#include "Dictionary.h"
#include "Engine.h"
#include "EngineWorkspace.h"
#include "NeighborList.h"
#include "NozzleBoundary.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fnz::dem {

namespace {

// Loaded sphere positions beyond this many sphere diameters from the origin are refused (Engine::loadState).
constexpr double farSphereDiameters = 1e8;

} // namespace

// ---------------------------------------------------------------------------------------------
// Neighbour list (the contact candidates and laws keep their own: dem/contact)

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
void NeighborList::loadState(const StateReader& in)
{
    stateFields(*this, StateLoader(in, "neighbors/"));
    if (!domain_.periodic) pairs_.shift = {}; // checkpoints from before 2026-12-21 stored zeros here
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

namespace {

void sameLengthOrFail(const StateReader& in, std::initializer_list<std::size_t> sizes, std::size_t n, const std::string& what)
{
    for (std::size_t size : sizes)
        if (size != n) in.fail(what + " arrays of different lengths");
}

} // namespace

template <class Self, class IO> void Engine::stateFields(Self& self, const IO& io)
{
    SphereArrays::fields(self.store_.spheres, [&](const char* name, auto& v) { io(std::string("sphere/") + name, v); });
    FiberArrays::fields(self.store_.fibers, [&](const char* name, auto& v) { io(std::string("fiber/") + name, v); });
    BondArrays::fields(self.store_.bonds, [&](const char* name, auto& v) { io(std::string("bond/") + name, v); });
    io("bond/truss", self.store_.bonds.truss);
    io("nextFiberId", self.store_.nextFiberId);
    io("time", self.time_);
    io("step", self.step_);
    io("stats/newtonIterations", self.stats_.newtonIterations);
    io("stats/jacobianBuilds", self.stats_.jacobianBuilds);
    io("stats/brokenBonds", self.stats_.brokenBonds);
    io("stats/substeppedFibers", self.stats_.substeppedFibers);
    io("stats/neighborBuilds", self.contactStats_.neighborBuilds);
    io("stats/neighborAdditions", self.contactStats_.neighborAdditions);
    io("stats/largestOverlap", self.contactStats_.largestOverlap);
    io("stats/touchingPairs", self.contactStats_.touchingPairs);
    io("stats/wallContacts", self.contactStats_.wallContacts);
    io("stats/wideRebuilds", self.contactStats_.wideRebuilds);
    io("stats/substeppedSteps", self.contactStats_.substeppedSteps);
    io("stats/largestParts", self.contactStats_.largestParts);
    io("wall/face", self.wallTally_.face);
    io("wall/impulse", self.wallTally_.impulse);
    io("wall/normalImpulse", self.wallTally_.normalImpulse);
    io("wall/tangentialImpulse", self.wallTally_.tangentialImpulse);
    io("wall/wear", self.wallTally_.wear);
    io("wall/contactTime", self.wallTally_.contactTime);
    sphereFields(self, [&](const char* name, auto& v, const auto&, bool) { io(name, v); });
}

void Engine::saveState(StateWriter& out) const
{
    stateFields(*this, StateSaver(out, "engine/"));
    out.putValue("engine/deltaT", plan_.deltaT);
    out.putValue("engine/lastSortStep", lastSortStep_);
    std::vector<Eigen::Vector3d> wallVelocity;
    for (const PlaneWall& w : walls_) wallVelocity.push_back(w.velocity);
    out.put("engine/wallVelocity", wallVelocity);
    // Implicit elastic fibers: the state each valid Jacobian was built at (the factorisation itself is
    // rebuilt from it on loading, which reproduces it exactly).
    std::vector<unsigned char> valid;
    std::vector<double> betaDt, builtSp, builtCr;
    std::vector<Eigen::Vector3d> builtX;
    std::vector<Eigen::Matrix3d> builtR;
    if (!implicitElastic()) {
        // No caches: every fiber's "not valid" (the layout every scheme reads back).
        valid.assign(store_.fibers.size(), 0);
        betaDt.assign(store_.fibers.size(), 0.0);
    }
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
    if (candidates_) {
        candidates_->saveState(out);
        law_->saveState(out);
    }
}

void Engine::loadState(const StateReader& in)
{
    double deltaT = 0.0;
    in.getValue("engine/deltaT", deltaT);
    if (deltaT != plan_.deltaT)
        in.fail("the checkpoint was written with deltaT " + foam::formatNumber(deltaT) + " s, this scene plans " +
                foam::formatNumber(plan_.deltaT) + " s");
    if (in.has("contacts/model") != static_cast<bool>(law_))
        in.fail("the checkpoint and the scene disagree on physics/contacts and physics/walls");
    const std::vector<long> wallFaces = wallTally_.face;
    stateFields(*this, StateLoader(in, "engine/"));
    // External loads exist if the checkpoint holds any (checkpoints from before main bd46af6 hold zeros for every
    // scene); arrays this scene does not use are dropped after the checks (resizeSphereArrays below).
    const auto anyLoad = [](const std::vector<Eigen::Vector3d>& v) {
        return std::any_of(v.begin(), v.end(), [](const Eigen::Vector3d& a) { return !a.isZero(0.0); });
    };
    externalLoads_ = anyLoad(externalForce_) || anyLoad(externalTorque_);
    // Checkpoints from before spatial sorting: never sorted (the first step continued sorts).
    lastSortStep_ = -1;
    if (in.has("engine/lastSortStep")) in.getValue("engine/lastSortStep", lastSortStep_);
    if (lastSortStep_ < -1 || lastSortStep_ > step_)
        in.fail("entry 'engine/lastSortStep' " + std::to_string(lastSortStep_) + " is not a step up to the checkpoint's " +
                std::to_string(step_));
    const WallLoadTally& tally = wallTally_;
    if (tally.face != wallFaces) in.fail("the checkpoint's wall load tally is for other wall faces than this scene's mesh wall");
    sameLengthOrFail(in, {tally.impulse.size(), tally.normalImpulse.size(), tally.tangentialImpulse.size(), tally.wear.size(), tally.contactTime.size()},
                     tally.face.size(), "wall load tally");
    // The checksum catches damage; these catch a checkpoint whose arrays do not fit together.
    const SphereArrays& sp = store_.spheres;
    const FiberArrays& f = store_.fibers;
    const BondArrays& b = store_.bonds;
    const std::size_t ns = sp.size(), nf = f.size(), nb = b.size();
    auto lengthsOf = [](auto& arrays) {
        std::vector<std::size_t> sizes;
        std::decay_t<decltype(arrays)>::fields(arrays, [&](const char*, const auto& v) { sizes.push_back(v.size()); });
        return sizes;
    };
    auto sameLength = [&](const std::vector<std::size_t>& sizes, std::size_t n, const std::string& what) {
        for (std::size_t size : sizes)
            if (size != n) in.fail(what + " arrays of different lengths");
    };
    std::vector<std::size_t> perSphere = lengthsOf(sp);
    sphereFields(*this, [&](const char*, const auto& v, const auto&, bool used) {
        // An array the scene does not use may be absent (empty) or held for every sphere (older checkpoints).
        if (used || !v.empty()) perSphere.push_back(v.size());
    });
    sameLength(perSphere, ns, "per-sphere");
    sameLength(lengthsOf(f), nf, "per-fiber");
    sameLength(lengthsOf(b), nb, "per-bond");
    // Ranges [first, first + count) inside [0, size), summed without int overflow.
    const auto inside = [](int first, int count, std::size_t size) {
        return first >= 0 && count >= 0 && static_cast<std::size_t>(first) + static_cast<std::size_t>(count) <= size;
    };
    for (std::size_t n = 0; n < nf; ++n)
        if (f.sphereCount[n] <= 0 || !inside(f.firstSphere[n], f.sphereCount[n], ns) || !inside(f.firstBond[n], f.bondCount[n], nb))
            in.fail("fiber " + std::to_string(n) + " refers to spheres or bonds beyond those stored");
    // Every fiber is made of the scene's fiber (addFiber); removal and breakage keep the counts.
    const int templateSpheres = static_cast<int>(template_.offsets.size()), templateBonds = static_cast<int>(template_.bonds.size());
    for (std::size_t n = 0; n < nf; ++n)
        if (f.sphereCount[n] != templateSpheres || f.spheresPerRing[n] != template_.spheresPerRing || f.bondCount[n] != templateBonds)
            in.fail("fiber " + std::to_string(n) + " has " + std::to_string(f.sphereCount[n]) + " spheres in rings of " +
                    std::to_string(f.spheresPerRing[n]) + " and " + std::to_string(f.bondCount[n]) + " bonds, the scene's fibers " +
                    std::to_string(templateSpheres) + " in rings of " + std::to_string(template_.spheresPerRing) + " and " +
                    std::to_string(templateBonds));
    if (nf > 0 && b.truss != template_.truss) in.fail("entry 'engine/bond/truss' does not match the scene's bond type");
    for (std::size_t k = 0; k < ns; ++k)
        if (sp.fiber[k] < 0 || static_cast<std::size_t>(sp.fiber[k]) >= nf) in.fail("sphere " + std::to_string(k) + " has no fiber");
    for (std::size_t m = 0; m < nb; ++m)
        if (b.i[m] < 0 || b.j[m] < 0 || static_cast<std::size_t>(std::max(b.i[m], b.j[m])) >= ns)
            in.fail("bond " + std::to_string(m) + " refers to spheres beyond those stored");
    // Values a step reads: every sphere and fiber value finite (the watchdog stops a run before it
    // writes anything else), spheres of the scene's fiber (radius and mass), and positions within
    // farSphereDiameters sphere diameters of the origin (the neighbour grid counts its cells, at least a
    // sphere diameter wide, in int).
    const auto finiteValues = [&](const char* name, const auto& v, const std::string& what) {
        for (std::size_t k = 0; k < v.size(); ++k) {
            bool ok = true;
            if constexpr (std::is_floating_point_v<std::decay_t<decltype(v[k])>>)
                ok = std::isfinite(v[k]);
            else if constexpr (requires { v[k].coeffs(); })
                ok = v[k].coeffs().allFinite();
            else if constexpr (requires { v[k].allFinite(); })
                ok = v[k].allFinite();
            if (!ok) in.fail(what + " " + std::to_string(k) + " has a non-finite " + name);
        }
    };
    SphereArrays::fields(sp, [&](const char* name, const auto& v) { finiteValues(name, v, "sphere"); });
    sphereFields(*this, [&](const char* name, const auto& v, const auto&, bool) { finiteValues(name, v, "sphere"); });
    FiberArrays::fields(f, [&](const char* name, const auto& v) { finiteValues(name, v, "fiber"); });
    const double far = farSphereDiameters * 2.0 * template_.radius;
    for (std::size_t k = 0; k < ns; ++k) {
        if (sp.radius[k] != template_.radius || sp.mass[k] != template_.mass)
            in.fail("sphere " + std::to_string(k) + " has radius " + foam::formatNumber(sp.radius[k]) + " m and mass " +
                    foam::formatNumber(sp.mass[k]) + " kg, the scene's fibers are made of spheres of " +
                    foam::formatNumber(template_.radius) + " m and " + foam::formatNumber(template_.mass) + " kg");
        if (sp.x[k].cwiseAbs().maxCoeff() > far)
            in.fail("sphere " + std::to_string(k) + " is more than " + foam::formatNumber(far) + " m (" +
                    foam::formatNumber(farSphereDiameters) + " sphere diameters) from the origin");
    }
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
    for (std::size_t n = 0; n < nf && implicitElastic(); ++n) {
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
    if (candidates_) {
        candidates_->loadState(in);
        law_->loadState(in, *candidates_);
    }
}

} // namespace fnz::dem
