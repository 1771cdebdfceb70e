#include "Engine.h"

#include "Dictionary.h"
#include "Drag.h"
#include "EngineWorkspace.h"
#include "Exponential.h"
#include "FiberMechanics.h"
#include "Flow.h"
#include "FoamFlow.h"
#include "HardContactLaw.h"
#include "HertzMindlinLaw.h"
#include "Parallel.h"
#include "RigidFiber.h"
#include "SceneBuilder.h"
#include "TrussBond.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

namespace fnz::dem {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

bool finite(const Vector3d& v) { return v.allFinite(); }

// Hard contacts: the most parts a step whose constraints do not converge is split into.
constexpr int maxConstrainedParts = 16;

// Runaway: a sphere that moves this many fiber lengths away from the fluid in one step, or an intact
// bond stretched by more than this strain.
constexpr double runawayLengths = 10.0;
constexpr double runawayBondStrain = 1.0;

} // namespace

Engine::Engine(SceneParams scene) : scene_(std::move(scene)), work_(std::make_unique<Workspace>())
{
    template_ = fiberTemplate(scene_);
    trussSprings_ = trussSprings(template_);
    store_ = buildStore(scene_, &seeding_);
    constantDrag_ = scene_.fluid.rho == 0.0 && !scene_.fluid.melt;
    walls_ = scene_.domain.planeWalls();
    const FoamField* foam = scene_.flow.foam();
    std::vector<TimeStepLimit> contactLimits;
    ContactScales contactScales;
    if (scene_.physics.contacts || scene_.physics.walls) {
        const double d = scene_.fibers.layout.sphereDiameter;
        candidates_ = std::make_unique<ContactCandidates>(scene_.domain, scene_.contacts.skin * d, scene_.physics.contacts,
                                                          walls_.size(), std::holds_alternative<SimpleShear>(scene_.flow.field),
                                                          foam && scene_.physics.walls ? &foam->wall() : nullptr);
        if (scene_.fibers.model == FiberModel::elastic && scene_.physics.contacts) {
            // A bending fiber can meet itself: pairs of its spheres whose rings are far enough apart not to
            // touch when straight (ring gap m with m x ringSpacing beyond the sphere diameter; at least 2,
            // adjacent rings being bonded) are candidates like pairs of two fibers.
            const double spacing = scene_.fibers.layout.ringSpacing;
            selfContactGap_ = 2;
            while (selfContactGap_ * spacing <= 1.01 * d) ++selfContactGap_;
            candidates_->setSelfContact(selfContactGap_);
        }
        if (scene_.contacts.model == ContactModel::hard)
            law_ = std::make_unique<HardContactLaw>(scene_.contacts, d, scene_.interactions, scene_.fluid.mu);
        else law_ = std::make_unique<HertzMindlinLaw>(scene_.contacts);
        contactLimits = law_->timeStepLimits(scene_, store_, contactScales);
    }
    if (foam && scene_.physics.walls) {
        // One tally entry per wall face, in mesh face order; every triangle of a face adds to its entry.
        const std::vector<int>& face = foam->wall().triangles().face;
        std::vector<int> faces(face.begin(), face.end());
        std::sort(faces.begin(), faces.end());
        faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
        wallTally_.face.assign(faces.begin(), faces.end());
        const std::size_t n = faces.size();
        wallTally_.impulse.assign(n, Vector3d::Zero());
        wallTally_.normalImpulse.assign(n, 0.0);
        wallTally_.tangentialImpulse.assign(n, 0.0);
        wallTally_.wear.assign(n, 0.0);
        wallTally_.contactTime.assign(n, 0.0);
        for (int f : face)
            wallTriangleEntry_.push_back(static_cast<int>(std::lower_bound(faces.begin(), faces.end(), f) - faces.begin()));
    }
    plan_ = planTimeStep(scene_, store_, contactLimits, contactScales);
    cacheDragStep();
    resizeSphereArrays();
    xStart_ = store_.spheres.x;
    if (implicitElastic())
        for (std::size_t f = 0; f < store_.fibers.size(); ++f) work_->implicit.push_back(std::make_unique<Workspace::Implicit>());
    const double length = scene_.fibers.layout.length();
    const double runaway = runawayLengths * length + plan_.deltaT * scene_.flow.speedScale(length);
    runawayDistance2_ = runaway * runaway;
    sampleFlowAndDrag(time_);
    if (constantDrag_) dragCoefficients();
    if (scene_.fibers.inertia && scene_.fibers.seeding.seeded()) {
        // Seeded inertial fibers start moving with the flow at their spheres (rigid: at the centroid).
        SphereArrays& s = store_.spheres;
        FiberArrays& f = store_.fibers;
        for (std::size_t n = 0; n < f.size(); ++n) {
            const FlowSample at = sampleFlowAt(scene_.flow, time_, f.centroid[n]);
            f.V[n] = at.u;
            f.Omega[n] = fluidAngularVelocity(at.L);
        }
        for (std::size_t k = 0; k < s.size(); ++k) {
            const bool rigid = scene_.fibers.model == FiberModel::rigid;
            const int n = s.fiber[k];
            s.v[k] = rigid ? Vector3d(f.V[n] + f.Omega[n].cross(s.x[k] - f.centroid[n])) : u_[k];
            s.omega[k] = rigid ? f.Omega[n] : omegaF_[k];
        }
    }
    updateVelocities();
    stepV_ = store_.spheres.v;
    stepOmega_ = store_.spheres.omega;
}

Engine::~Engine() = default;

void Engine::cacheDragStep()
{
    dragStep_.reset();
    if (!constantDrag_) return;
    // The per-sphere expressions of stepElasticExplicit and dragCoefficients for the template's sphere,
    // which every sphere is (addFiber), at zero slip: at Re = 0 the coefficients do not depend on it.
    const double d = 2.0 * template_.radius, m = template_.mass, dt = plan_.deltaT;
    const double I = 0.4 * m * template_.radius * template_.radius;
    DragStep c;
    if (scene_.physics.drag) {
        c.Sp = schillerNaumannDrag(scene_.fluid, d, Vector3d::Zero()).Sp;
        c.Cr = scene_.fibers.layout.rotationalDrag ? rotationalDragCoefficient(scene_.fluid, d) : 0.0;
    }
    const double x = c.Sp * dt / m, xr = c.Cr * dt / I;
    c.decay = std::exp(-x);
    c.gain = dt * phi1(x) / m;
    c.spinDecay = std::exp(-xr);
    c.spinGain = dt * phi1(xr) / I;
    dragStep_ = c;
}

void Engine::resizeSphereArrays(std::size_t firstNewFiber)
{
    // Per-sphere arrays of the engine follow the store (new spheres start with the listed values); the
    // fibers from firstNewFiber on get their contact masses and room in the scratch (an insertion: its
    // fiber only, not a pass over the million spheres already there).
    const std::size_t n = store_.spheres.size();
    sphereFields(*this, [&](const char*, auto& v, const auto& fill, bool used) {
        if (used) growTo(v, n, fill);
        else releaseArrays(v); // kept empty, its memory released
    });
    const FiberArrays& f = store_.fibers;
    std::size_t largest = firstNewFiber > 0 && !work_->scratch.empty() ? work_->scratch.front().r.size() : 0;
    for (std::size_t fiber = firstNewFiber; fiber < f.size(); ++fiber) {
        for (int k = f.firstSphere[fiber]; k < f.firstSphere[fiber] + f.sphereCount[fiber]; ++k)
            contactMass_[k] = scene_.fibers.model == FiberModel::rigid ? template_.mass * f.sphereCount[fiber]
                                                                          : store_.spheres.mass[k];
        largest = std::max(largest, static_cast<std::size_t>(f.sphereCount[fiber]));
    }
    mobility_.resize(f.size(), Matrix6d::Zero());
    fiberVelocity_.resize(f.size(), Vector6d::Zero());
    work_->resize(largest, threadCount());
}

void Engine::fail(int fiber, const std::string& term, const std::string& what) const
{
    std::ostringstream s;
    s << "step " << step_ + 1 << " (t = " << time_ << " s), fiber "
      << (fiber >= 0 ? std::to_string(store_.fibers.id[fiber]) : std::string("-")) << ", term '" << term << "': " << what;
    throw NumericalError(s.str());
}

// ---------------------------------------------------------------------------------------------
// The step: phases in order. A scene without contacts, walls or periodic images skips those phases;
// a scene without bonds skips breakage.

void Engine::step()
{
    using Clock = std::chrono::steady_clock;
    Clock::time_point mark = Clock::now();
    auto lap = [&](double& phase) {
        const Clock::time_point now = Clock::now();
        phase += std::chrono::duration<double>(now - mark).count();
        mark = now;
    };
    updateNeighbors();
    lap(phases_.neighbors);
    if (!explicitElastic()) xStart_ = store_.spheres.x; // the explicit elastic update tests its spheres itself
    sampleFlowAndDrag(time_);
    lap(phases_.flow);
    accumulateLoads();
    lap(phases_.loads);
    const double buildsBefore = buildSeconds_;
    integrate();
    lap(phases_.motion);
    // List builds the motion asked for (a step outrunning the lists) belong to the neighbours' share.
    const double buildsInMotion = buildSeconds_ - buildsBefore;
    phases_.motion -= buildsInMotion;
    phases_.neighbors += buildsInMotion;
    if (!wallTally_.empty()) tallyWallLoads();
    trackAffineMotion();
    time_ = static_cast<double>(step_ + 1) * plan_.deltaT; // no drift from summing dt
    // Bond breakage (broken bonds never re-form; truss springs are checked as their loads are evaluated).
    if (scene_.physics.bonds && !store_.bonds.truss) checkBreakage();
    updateFiberObservables(store_, scene_.fibers.bentTolerance);
    watchdog();
    lap(phases_.bookkeeping);
    ++step_;
}

void Engine::updateNeighbors(bool wrap)
{
    // Periodic images and neighbour lists. Whole fibers are moved back into the box only when the lists
    // are rebuilt, so the pair images stay valid in between; the law carries its histories over.
    if (candidates_) {
        // Spatial order at the first step and every sortInterval steps after (the last sort's step is
        // checkpointed: a restarted run sorts where the uninterrupted one did); the lists are rebuilt for
        // the new indices just below.
        if (const long every = scene_.contacts.sortInterval; every > 0 && (lastSortStep_ < 0 || step_ - lastSortStep_ >= every)) {
            sortFibers();
            lastSortStep_ = step_;
        }
        listInsertedSpheres();
        if (candidates_->stale(store_.spheres.x)) {
            if (wrap) wrapPeriodic();
            rebuildCandidates(0.0, candidates_->staleCause());
        }
    } else if (scene_.domain.periodic && wrap) {
        wrapPeriodic();
    }
}

void Engine::updateRings()
{
    // Each sphere's ring along its fiber, for the self-contacts of bending fibers.
    if (selfContactGap_ <= 0) return;
    const FiberArrays& f = store_.fibers;
    ring_.resize(store_.spheres.size());
    for (std::size_t n = 0; n < f.size(); ++n)
        for (int k = 0; k < f.sphereCount[n]; ++k)
            ring_[static_cast<std::size_t>(f.firstSphere[n] + k)] = k / std::max(1, f.spheresPerRing[n]);
}

void Engine::rebuildCandidates(double skin, StaleCause cause)
{
    const auto start = std::chrono::steady_clock::now();
    law_->beforeRebuild(*candidates_);
    updateRings();
    candidates_->rebuild(store_.spheres.x, store_.spheres.radius, store_.spheres.fiber, walls_, skin, ring_);
    law_->afterRebuild(*candidates_);
    ++contactStats_.neighborBuilds;
    ++listBuildCauses_[static_cast<std::size_t>(cause)];
    buildSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Engine::listInsertedSpheres()
{
    // Fibers inserted since the lists were built join them without a rebuild; the law keeps its histories.
    if (!candidates_ || !candidates_->built() || candidates_->listedSpheres() >= store_.spheres.size()) return;
    law_->beforeRebuild(*candidates_);
    updateRings();
    candidates_->addSpheres(store_.spheres.x, store_.spheres.radius, store_.spheres.fiber, walls_, ring_);
    law_->afterRebuild(*candidates_);
    ++contactStats_.neighborAdditions;
}

void Engine::sampleFlowAndDrag(double t)
{
    // Flow at the sphere centres, drag coefficients (Schiller-Naumann on the last step's slip, at the local
    // viscosity) and the plane walls, which move with the flow at their plane.
    if (scene_.fluid.melt) shearRate_.resize(store_.spheres.size());
    sampleFlow(scene_.flow, t, store_.spheres.x, u_, omegaF_, hint_, outside_, shearRate_);
    if (!constantDrag_) dragCoefficients();
    for (PlaneWall& w : walls_) w.velocity = sampleFlowAt(scene_.flow, t, w.point).u;
}

void Engine::accumulateLoads()
{
    // The loads every integrator reads: external plus contact loads at the start of the step (frozen over it).
    if (!candidates_ || law_->needsMobility()) {
        // No contacts, or constraints (solved with the motion, stepRigidConstrained): the external loads, if any.
        if (externalLoads_) {
            loadF_ = externalForce_;
            loadT_ = externalTorque_;
        }
    } else {
        contactLoads();
        parallelFor(store_.spheres.size(), serialSpheres, [&](std::size_t k) {
            loadF_[k] = externalLoads_ ? Vector3d(externalForce_[k] + contactF_[k]) : contactF_[k];
            loadT_[k] = externalLoads_ ? Vector3d(externalTorque_[k] + contactT_[k]) : contactT_[k];
        });
    }
}

void Engine::trackAffineMotion()
{
    // The flow's own (affine) motion over the step just taken does not age the neighbour lists. A sampled
    // field moves the spheres affinely with a gradient bounded by its largest |L| (every scheme but `cell`,
    // whose velocity jumps between cells: no affine tracking).
    if (!candidates_) return;
    const FoamField* foam = scene_.flow.foam();
    const bool jumps = foam && foam->settings().scheme == mesh::Scheme::cell;
    if (!jumps) candidates_->advanceAffine(u_, flowStrain(time_, plan_.deltaT), plan_.deltaT);
}

FlowStrain Engine::flowStrain(double t, double dt) const
{
    const double f = scene_.flow.rateFactor(t) * dt;
    return {scene_.flow.gradientBound() * f, scene_.flow.shrinkBound() * f};
}

ContactInputs Engine::contactInputs() const
{
    // Velocities of the last step (stepVelocities, stepSpins).
    const SphereArrays& s = store_.spheres;
    ContactInputs in;
    in.x = s.x;
    in.radius = s.radius;
    in.fiber = s.fiber;
    in.fiberId = store_.fibers.id;
    in.v = stepVelocities();
    in.omega = stepSpins();
    in.mass = contactMass_;
    if (scene_.fibers.model == FiberModel::rigid && scene_.fibers.inertia) {
        // The fibers' inverse inertia about their centroids, for the effective mass at each contact point.
        const FiberArrays& f = store_.fibers;
        work_->inverseInertia.resize(f.size());
        parallelFor(f.size(), serialFibers, [&](std::size_t n) {
            Workspace::Scratch& w = work_->local();
            const int first = f.firstSphere[n], count = f.sphereCount[n];
            for (int k = 0; k < count; ++k) w.r[k] = s.x[first + k] - f.centroid[n];
            const Matrix6d M = rigidMassMatrix(std::span<const Vector3d>(w.r.data(), count), std::span(&s.mass[first], count),
                                               std::span(&s.radius[first], count));
            work_->inverseInertia[n] = M.bottomRightCorner<3, 3>().inverse();
        });
        in.centroid = f.centroid;
        in.inverseInertia = work_->inverseInertia;
    }
    in.walls = walls_;
    in.dt = plan_.deltaT;
    return in;
}

void Engine::recordContactStatistics()
{
    FiberArrays& f = store_.fibers;
    const std::vector<int>& fresh = law_->sphereNewContacts();
    const std::vector<double>& biggest = law_->sphereMaxForce();
    parallelFor(f.size(), serialFibers, [&](std::size_t n) {
        for (int k = f.firstSphere[n]; k < f.firstSphere[n] + f.sphereCount[n]; ++k) {
            f.contactEvents[n] += fresh[k];
            f.maxContactForce[n] = std::max(f.maxContactForce[n], biggest[k]);
        }
    });
    contactStats_.largestOverlap = std::max(contactStats_.largestOverlap, law_->largestOverlap().overlap);
    contactStats_.touchingPairs = law_->touchingPairs();
    contactStats_.wallContacts = law_->wallContacts();
}

void Engine::tallyWallLoads()
{
    // Every touching mesh-wall candidate of the step's (last) evaluation: the wall receives -F; its normal
    // part presses into the wall, and the contact point (the sphere's surface point towards the wall) slides
    // along it with the tangential part of its velocity over the step: the sphere's motion over the step
    // (rigid inertialess fibers: its mean, stepV_; the spin likewise). The wall is at rest. Serial: a few
    // touching contacts per wall face, in candidate order, so the sums do not depend on the thread count.
    const std::vector<Vector3d>& load = law_->wallCandidateLoad();
    const std::vector<unsigned char>& touching = law_->wallCandidateTouching();
    const std::vector<int>& sphere = candidates_->wallSphere();
    const mesh::WallSurface& wall = scene_.flow.foam()->wall();
    const SphereArrays& s = store_.spheres;
    const std::vector<Vector3d>& velocity = stepVelocities();
    const std::vector<Vector3d>& spin = stepSpins();
    const double dt = plan_.deltaT;
    // The wall's plane where the law evaluated the contact: at the start of the step (the explicit elastic
    // update does not keep those positions: its end positions, a step of motion away).
    const std::vector<Vector3d>& x = explicitElastic() ? s.x : xStart_;
    std::size_t counted = std::numeric_limits<std::size_t>::max(), countedEntry = 0; // contact time once per sphere and face
    for (std::size_t c = 0; c < touching.size(); ++c) {
        if (!touching[c] || !candidates_->isMeshWall(c)) continue;
        const auto k = static_cast<std::size_t>(sphere[c]);
        double distance = 0.0;
        const Vector3d n = candidates_->wallPlane(c, x[k], walls_, distance).normal; // into the fluid
        const Vector3d point = x[k] - s.radius[k] * n;
        const mesh::WallSurface::Hit hit = wall.closest(point);
        if (hit.triangle < 0) continue;
        const auto e = static_cast<std::size_t>(wallTriangleEntry_[static_cast<std::size_t>(hit.triangle)]);
        const Vector3d v = velocity[k] + spin[k].cross(point - x[k]);
        const Vector3d onWall = -load[c];
        const double normal = std::max(-onWall.dot(n), 0.0);
        const Vector3d slip = v - v.dot(n) * n;
        wallTally_.impulse[e] += dt * onWall;
        wallTally_.normalImpulse[e] += dt * normal;
        wallTally_.tangentialImpulse[e] += dt * (onWall - onWall.dot(n) * n).norm();
        wallTally_.wear[e] += dt * normal * slip.norm();
        if (normal > 0.0 && (k != counted || e != countedEntry)) {
            wallTally_.contactTime[e] += dt;
            counted = k;
            countedEntry = e;
        }
    }
}

void Engine::integrate()
{
    // Motion over dt with the scene's fiber model and scheme (bond loads are evaluated inside, at the
    // states the scheme needs; every integrator reads loadF_, loadT_ where summedLoads(), zero otherwise).
    const bool elastic = scene_.fibers.model == FiberModel::elastic;
    switch (scene_.time.scheme) {
    case TimeScheme::euler:
    case TimeScheme::midpoint:
    case TimeScheme::rk4:
        if (elastic) stepElasticExplicit(false);
        else if (law_ && law_->needsMobility()) stepRigidConstrained();
        else stepRigidRungeKutta();
        break;
    case TimeScheme::implicitEuler:
    case TimeScheme::bdf2: stepElasticImplicit(); break;
    case TimeScheme::exponential:
        if (elastic) stepElasticExplicit(true);
        else stepRigidInertial(false);
        break;
    case TimeScheme::exponentialMidpoint: stepRigidInertial(true); break;
    }
}

bool Engine::explicitElastic() const
{
    return scene_.fibers.model == FiberModel::elastic &&
           (scene_.time.scheme == TimeScheme::euler || scene_.time.scheme == TimeScheme::exponential);
}

void Engine::releaseScratch()
{
    if (candidates_) candidates_->releaseScratch();
}

bool Engine::implicitElastic() const
{
    return scene_.fibers.model == FiberModel::elastic &&
           (scene_.time.scheme == TimeScheme::implicitEuler || scene_.time.scheme == TimeScheme::bdf2);
}

bool Engine::summedLoads() const { return externalLoads_ || (law_ && !law_->needsMobility()); }

std::vector<Vector3d>& Engine::externalForce()
{
    if (!externalLoads_) {
        externalLoads_ = true;
        resizeSphereArrays();
    }
    return externalForce_;
}

std::vector<Vector3d>& Engine::externalTorque()
{
    externalForce();
    return externalTorque_;
}

bool Engine::meanMotion() const
{
    // Rigid inertialess fibers keep the store's velocities for output only; the step's mean motion is stepV_.
    return scene_.fibers.model == FiberModel::rigid && !scene_.fibers.inertia;
}

const std::vector<Vector3d>& Engine::stepVelocities() const { return meanMotion() ? stepV_ : store_.spheres.v; }

const std::vector<Vector3d>& Engine::stepSpins() const { return meanMotion() ? stepOmega_ : store_.spheres.omega; }

void Engine::sphereDrag(std::size_t k, const Vector3d& slip)
{
    const SphereArrays& s = store_.spheres;
    const FluidParams fluid = scene_.fluid.melt ? localFluid(scene_.fluid, shearRate_[k]) : scene_.fluid;
    const double d = 2.0 * s.radius[k];
    Sp_[k] = schillerNaumannDrag(fluid, d, slip).Sp;
    Cr_[k] = scene_.fibers.layout.rotationalDrag ? rotationalDragCoefficient(fluid, d) : 0.0;
    if (!std::isfinite(Sp_[k]) || !(Sp_[k] > 0.0))
        fail(s.fiber[k], "drag", "drag coefficient " + std::to_string(Sp_[k]) + " kg/s (viscosity " +
                                     std::to_string(fluid.mu) + " Pa s): expected positive and finite");
}

void Engine::dragCoefficients()
{
    if (!scene_.physics.drag) return;
    const std::vector<Vector3d>& v = stepVelocities();
    parallelFor(store_.spheres.size(), serialSpheres, [&](std::size_t k) { sphereDrag(k, u_[k] - v[k]); });
}

void Engine::wrapPeriodic()
{
    // A fiber whose centroid left the box along x or y moves back by whole box lengths, all its spheres
    // together (fibers stay whole; the flow of a shear cell does not depend on x and y).
    if (!scene_.domain.periodic) return;
    SphereArrays& s = store_.spheres;
    FiberArrays& f = store_.fibers;
    parallelFor(f.size(), serialFibers, [&](std::size_t n) {
        const Vector3d shift = scene_.domain.wrapShift(f.centroid[n]);
        if (shift.isZero()) return;
        f.centroid[n] += shift;
        for (int k = f.firstSphere[n]; k < f.firstSphere[n] + f.sphereCount[n]; ++k) s.x[k] += shift;
    });
}

RigidResistance Engine::currentResistance(std::size_t n, Vector6d& load)
{
    // The drag resistance of the fiber at its pose, from the flow sampled at its spheres (u_, omegaF_), and the
    // loads on it (loadF_, loadT_) about its centroid.
    const SphereArrays& s = store_.spheres;
    const FiberArrays& f = store_.fibers;
    Workspace::Scratch& w = work_->local();
    const int first = f.firstSphere[n], count = f.sphereCount[n];
    for (int k = 0; k < count; ++k) w.r[k] = s.x[first + k] - f.centroid[n];
    load = externalLoad(first, count, w.r);
    return rigidResistance(std::span<const Vector3d>(w.r.data(), count), std::span<const Vector3d>(&u_[first], count),
                           std::span<const Vector3d>(&omegaF_[first], count), std::span(&Sp_[first], count),
                           std::span(&Cr_[first], count));
}

void Engine::fiberMobility()
{
    // Per fiber: A (V, Omega) = b + loads at the start of the step; mobility A^-1, free velocity.
    const FiberArrays& f = store_.fibers;
    mobility_.resize(f.size());
    fiberVelocity_.resize(f.size());
    parallelFor(f.size(), serialFibers, [&](std::size_t n) {
        Vector6d load;
        const RigidResistance res = currentResistance(n, load);
        mobility_[n] = rigidMobility(res);
        fiberVelocity_[n] = mobility_[n] * (res.b + load);
        if (!mobility_[n].allFinite() || !fiberVelocity_[n].allFinite())
            fail(static_cast<int>(n), "drag (rigid force/torque balance)", "non-finite mobility");
    });
}

void Engine::contactLoads()
{
    const ContactInputs in = contactInputs();
    try {
        law_->evaluate(*candidates_, in, nullptr, contactF_, contactT_);
    } catch (const ContactFailure& e) {
        fail(e.fiber, e.term, e.what);
    }
    recordContactStatistics();
}

bool Engine::constrainedMotion(double t0, double dt, bool last)
{
    // 1. Every fiber's free motion over the step by the scheme (drag and external loads), and its mobility
    //    and free velocity at the start. The constraints correct the free motion by dt times the velocity
    //    change the contact loads cause (a first-order contact treatment on top of the scheme's free motion),
    //    and the constraint law is told the free motion, so that the gaps it keeps are those of the actual
    //    end positions.
    const SphereArrays& s = store_.spheres;
    const FiberArrays& f = store_.fibers;
    const std::size_t nf = f.size();
    std::vector<RigidPose>& freePose = work_->freePose;
    std::vector<RigidPose>& endPose = work_->endPose;
    freePose.resize(nf);
    endPose.resize(nf);
    work_->freeDisplacement.resize(nf);
    work_->freeRotation.resize(nf);
    fiberMobility();
    const std::vector<Vector6d> free = fiberVelocity_;
    parallelFor(nf, serialFibers, [&](std::size_t n) {
        freePose[n] = rigidRungeKutta(n, t0, dt, free[n]);
        work_->freeDisplacement[n] = freePose[n].X - f.centroid[n];
        work_->freeRotation[n] = (freePose[n].q * f.attitude[n].conjugate()).toRotationMatrix();
    });
    FiberMobility bodies;
    bodies.centroid = f.centroid;
    bodies.mobility = mobility_;
    bodies.velocity = fiberVelocity_;
    bodies.freeDisplacement = work_->freeDisplacement;
    bodies.freeRotation = work_->freeRotation;
    ContactInputs in = contactInputs();
    in.dt = dt;

    // 2. The constraints. A step that would carry a sphere farther than the candidate lists cover (a fast
    //    fiber, a large step) could skip a contact it should stop at: the end positions are checked against
    //    the lists, which are rebuilt with a skin that covers the step (and the step solved again) if not.
    std::vector<Vector3d>& move = work_->stepMove;
    std::vector<Vector3d>& flowMove = work_->flowMove;
    move.resize(s.size());
    flowMove.resize(s.size());
    const FlowStrain strain = flowStrain(t0, dt);
    // The end positions of the free motion: lists they outrun are rebuilt before the solve (the constrained
    // motion is close to it), so that a rebuild rarely costs a second solve below.
    const auto stepMotion = [&](const std::vector<RigidPose>& pose) {
        return parallelMax(s.size(), serialSpheres, 0.0, [&](std::size_t k) {
            const RigidPose& p = pose[static_cast<std::size_t>(s.fiber[k])];
            move[k] = p.X + p.q * s.bodyOffset[k] - s.x[k];
            flowMove[k] = dt * u_[k];
            return (move[k] - flowMove[k]).norm();
        });
    };
    if (const double nonAffine = stepMotion(freePose); candidates_->staleAfter(s.x, move, flowMove, strain))
        rebuildCandidates(candidates_->skinFor(nonAffine, strain), candidates_->staleCause());
    try {
        for (int attempt = 0;; ++attempt) {
            law_->evaluate(*candidates_, in, &bodies, contactF_, contactT_);
            parallelFor(nf, serialFibers, [&](std::size_t n) {
                const Vector6d change = fiberVelocity_[n] - free[n];
                endPose[n] = {freePose[n].X + dt * change.head<3>(), rotated(dt * change.tail<3>(), freePose[n].q)};
            });
            const double nonAffine = stepMotion(endPose);
            if (!candidates_->staleAfter(s.x, move, flowMove, strain)) break;
            const double skin = candidates_->skinFor(nonAffine, strain);
            if (attempt >= 3 || skin > candidates_->largestSkin())
                throw ContactFailure{-1, "contacts (hard constraints)",
                                     "a sphere would move " + foam::formatNumber(nonAffine) +
                                         " m relative to the flow in one step, farther than contact lists can cover (skin " +
                                         foam::formatNumber(candidates_->largestSkin()) + " m): lower time/maxStrainPerStep"};
            rebuildCandidates(skin, candidates_->staleCause());
            ++contactStats_.wideRebuilds;
            fiberVelocity_ = free;
        }
    } catch (const ContactFailure& e) {
        if (e.unconverged && !last) return false;
        fail(e.fiber, e.term, e.what);
    }
    recordContactStatistics();

    // 3. The corrected motion.
    parallelFor(nf, serialFibers, [&](std::size_t n) { placeRigidFiber(n, endPose[n], dt); });
    return true;
}

void Engine::stepRigidConstrained()
{
    // The step in one part; if the constraints do not converge (frictional jams), again in 2, 4, ...
    // maxConstrainedParts parts: the solver's tolerance is a length over a part, so a velocity it cannot
    // resolve better moves the fibers by less. Parts after the first sample the flow where the fibers are.
    const double dt = plan_.deltaT;
    if (constrainedMotion(time_, dt, false)) return;
    for (int parts = 2;; parts *= 2) {
        const std::vector<Vector3d> x0 = store_.spheres.x;
        const std::vector<Eigen::Quaterniond> q0 = store_.spheres.q;
        const std::vector<Vector3d> c0 = store_.fibers.centroid;
        const std::vector<Eigen::Quaterniond> a0 = store_.fibers.attitude;
        const long builds = contactStats_.neighborBuilds;
        bool ok = true;
        for (int part = 0; part < parts && ok; ++part) {
            const double t = time_ + part * dt / parts;
            if (part > 0) {
                sampleFlowAndDrag(t);
                updateNeighbors(false);
            }
            ok = constrainedMotion(t, dt / parts, parts >= maxConstrainedParts);
        }
        if (ok) {
            ++contactStats_.substeppedSteps;
            contactStats_.largestParts = std::max<long>(contactStats_.largestParts, parts);
            return;
        }
        // Back to the start of the step for more parts.
        store_.spheres.x = x0;
        store_.spheres.q = q0;
        store_.fibers.centroid = c0;
        store_.fibers.attitude = a0;
        if (contactStats_.neighborBuilds != builds) rebuildCandidates(); // lists of the positions restored
        sampleFlowAndDrag(time_);
    }
}



FiberContactFields Engine::fiberContactFields() const
{
    FiberContactFields out;
    if (!law_) return out;
    const FiberArrays& f = store_.fibers;
    const std::size_t nf = f.size();
    out.contacts.assign(nf, 0);
    out.maxContactForce.assign(nf, 0.0);
    out.contactForce.assign(nf, 0.0);
    out.wallForce.assign(nf, 0.0);
    const std::vector<int>& count = law_->sphereContacts();
    const std::vector<double>& biggest = law_->sphereMaxForce();
    const std::vector<Vector3d>& wall = law_->sphereWallForce();
    // Spheres inserted since the last step (appended at the end) have no contacts yet.
    const int known = static_cast<int>(std::min({count.size(), biggest.size(), wall.size()}));
    for (std::size_t n = 0; n < nf; ++n) {
        Vector3d pair = Vector3d::Zero(), onWall = Vector3d::Zero();
        for (int k = f.firstSphere[n]; k < std::min(known, f.firstSphere[n] + f.sphereCount[n]); ++k) {
            out.contacts[n] += count[k];
            out.maxContactForce[n] = std::max(out.maxContactForce[n], biggest[k]);
            pair += contactF_[k] - wall[k];
            onWall += wall[k];
        }
        out.contactForce[n] = pair.norm();
        out.wallForce[n] = onWall.norm();
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Fibers entering and leaving

int Engine::insertFiber(const Vector3d& centre, const Quaterniond& attitude)
{
    const int n = addFiber(store_, template_, centre, attitude.normalized());
    if (implicitElastic()) work_->implicit.push_back(std::make_unique<Workspace::Implicit>());
    resizeSphereArrays(static_cast<std::size_t>(n));
    const FiberArrays& f = store_.fibers;
    SphereArrays& s = store_.spheres;
    const int first = f.firstSphere[n], count = f.sphereCount[n];
    const std::span<const Vector3d> x(&s.x[first], count);
    if (scene_.fluid.melt) shearRate_.resize(s.size());
    sampleFlow(scene_.flow, time_, x, std::span(&u_[first], count), std::span(&omegaF_[first], count),
               std::span(&hint_[first], count), std::span(&outside_[first], count),
               scene_.fluid.melt ? std::span(&shearRate_[first], count) : std::span<double>());
    for (int k = first; k < first + count; ++k) {
        s.v[k] = stepV_[k] = u_[k];
        s.omega[k] = stepOmega_[k] = omegaF_[k];
        // The previous step's increments of a fiber that moved with the flow: BDF2's history (zero would
        // make the first step of an inserted elastic fiber 2/3 of the flow's motion).
        if (implicitElastic()) {
            lastDx_[k] = plan_.deltaT * u_[k];
            lastTheta_[k] = plan_.deltaT * omegaF_[k];
        }
        xStart_[k] = s.x[k];
        if (scene_.physics.drag) sphereDrag(k, Vector3d::Zero());
    }
    return n;
}

void Engine::removeFibers(const std::vector<int>& fibers)
{
    std::vector<unsigned char> gone(store_.fibers.size(), 0);
    for (int n : fibers) gone[n] = 1;
    const std::vector<int> map = dem::removeFibers(store_, fibers);
    if (implicitElastic()) {
        std::size_t out = 0;
        for (std::size_t n = 0; n < gone.size(); ++n)
            if (!gone[n]) work_->implicit[out++] = std::move(work_->implicit[n]);
        work_->implicit.resize(out);
    }
    renumberSpheres(map);
}

bool Engine::sortFibers()
{
    const auto start = std::chrono::steady_clock::now();
    const std::vector<int> order = spatialOrder(store_.fibers.centroid);
    if (std::is_sorted(order.begin(), order.end())) return false; // the identity: already in order
    const std::vector<int> map = reorderFibers(store_, order);
    if (implicitElastic()) {
        std::vector<std::unique_ptr<Workspace::Implicit>> implicit(order.size());
        for (std::size_t n = 0; n < order.size(); ++n) implicit[n] = std::move(work_->implicit[static_cast<std::size_t>(order[n])]);
        work_->implicit.swap(implicit);
    }
    renumberSpheres(map);
    ++sortStats_.sorts;
    sortStats_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return true;
}

void Engine::renumberSpheres(const std::vector<int>& map)
{
    const std::size_t ns = store_.spheres.size();
    sphereFields(*this, [&](const char*, auto& v, const auto& fill, bool used) {
        if (used) remapArray(v, map, ns, fill);
    });
    if (law_) law_->remap(map, *candidates_);
    if (candidates_) {
        candidates_->remap(map);
        if (candidates_->built()) law_->afterRebuild(*candidates_); // lists kept: the histories go back on them
    }
    mobility_.resize(store_.fibers.size());
    fiberVelocity_.resize(store_.fibers.size());
}

// ---------------------------------------------------------------------------------------------
// Rigid fibers

namespace {

struct RigidState {
    Vector3d X;
    Eigen::Vector4d q; // quaternion coefficients (x, y, z, w), normalised on use
};

// Rotation vector of the rotation from a to b (world frame), rad.
Vector3d rotationBetween(const Quaterniond& a, const Quaterniond& b)
{
    const Eigen::AngleAxisd turn(b * a.conjugate());
    return turn.angle() * turn.axis();
}

} // namespace

Vector6d Engine::externalLoad(int first, int count, const std::vector<Vector3d>& r) const
{
    // Sum of the external and contact forces and their torques about the centroid (r: sphere minus
    // centroid).
    const std::vector<Vector3d>& F = loadF_;
    const std::vector<Vector3d>& T = loadT_;
    Vector6d load = Vector6d::Zero();
    if (F.empty()) return load; // no loads in this scene (summedLoads()), as loadForce() reads it
    for (int k = 0; k < count; ++k) {
        load.head<3>() += F[first + k];
        load.tail<3>() += r[k].cross(F[first + k]) + T[first + k];
    }
    return load;
}

RigidPose Engine::rigidRungeKutta(std::size_t n, double t0, double dt, const Vector6d& start)
{
    // The scheme's Runge-Kutta step of the force/torque balance under drag and the loads loadF_, loadT_
    // (frozen over the step), from the fiber's current pose, where its motion is `start` (the flow there is
    // sampled already: the first stage samples nothing).
    const SphereArrays& s = store_.spheres;
    const FiberArrays& f = store_.fibers;
    Workspace::Scratch& w = work_->local();
    const int first = f.firstSphere[n], count = f.sphereCount[n];
    const std::span<const double> sp(&Sp_[first], count), cr(&Cr_[first], count);
    // The rate of the pose (centroid, attitude) of a fiber moving with m = (V, Omega) at attitude q.
    auto rate = [](const Vector6d& m, const Quaterniond& q) {
        RigidState dy;
        dy.X = m.head<3>();
        dy.q = 0.5 * (Quaterniond(0.0, m[3], m[4], m[5]) * q).coeffs();
        return dy;
    };
    auto rhs = [&](const RigidState& y, double t) {
        const Quaterniond q = Quaterniond(y.q).normalized();
        const Matrix3d R = q.toRotationMatrix();
        for (int k = 0; k < count; ++k) {
            w.r[k] = R * s.bodyOffset[first + k];
            w.x[k] = y.X + w.r[k];
        }
        const Vector6d external = externalLoad(first, count, w.r);
        sampleFlow(scene_.flow, t, std::span(w.x.data(), count), std::span(w.u.data(), count), std::span(w.w.data(), count),
                   std::span(&hint_[first], count));
        const Vector6d m = inertialessMotion(
            rigidResistance(std::span(w.r.data(), count), std::span(w.u.data(), count), std::span(w.w.data(), count), sp, cr),
            external);
        if (!m.allFinite()) fail(static_cast<int>(n), "drag (rigid force/torque balance)", "non-finite motion");
        return rate(m, q);
    };
    auto axpy = [](const RigidState& y, double h, const RigidState& k) { return RigidState{y.X + h * k.X, y.q + h * k.q}; };
    const RigidState y0{f.centroid[n], f.attitude[n].coeffs()};
    const RigidState k1 = rate(start, f.attitude[n]);
    RigidState y1;
    switch (scene_.time.scheme) {
    case TimeScheme::euler: y1 = axpy(y0, dt, k1); break;
    case TimeScheme::midpoint: y1 = axpy(y0, dt, rhs(axpy(y0, 0.5 * dt, k1), t0 + 0.5 * dt)); break;
    default: {
        const RigidState k2 = rhs(axpy(y0, 0.5 * dt, k1), t0 + 0.5 * dt);
        const RigidState k3 = rhs(axpy(y0, 0.5 * dt, k2), t0 + 0.5 * dt);
        const RigidState k4 = rhs(axpy(y0, dt, k3), t0 + dt);
        y1 = RigidState{y0.X + dt / 6.0 * (k1.X + 2.0 * k2.X + 2.0 * k3.X + k4.X),
                        y0.q + dt / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q)};
    }
    }
    return {y1.X, Quaterniond(y1.q).normalized()};
}

void Engine::placeRigidFiber(std::size_t n, const RigidPose& pose, double dt)
{
    // Moves the fiber and its spheres to the pose; the mean velocities over dt are what contacts read next.
    SphereArrays& s = store_.spheres;
    FiberArrays& f = store_.fibers;
    const Quaterniond q0 = f.attitude[n];
    f.centroid[n] = pose.X;
    f.attitude[n] = pose.q;
    const Matrix3d R = pose.q.toRotationMatrix();
    const Vector3d spin = rotationBetween(q0, pose.q) / dt;
    for (int k = f.firstSphere[n]; k < f.firstSphere[n] + f.sphereCount[n]; ++k) {
        const Vector3d x1 = pose.X + R * s.bodyOffset[k];
        stepV_[k] = (x1 - s.x[k]) / dt;
        stepOmega_[k] = spin;
        s.x[k] = x1;
        s.q[k] = pose.q;
    }
}

void Engine::stepRigidRungeKutta()
{
    const double dt = plan_.deltaT;
    parallelFor(store_.fibers.size(), serialFibers, [&](std::size_t n) {
        Vector6d load;
        const Vector6d start = inertialessMotion(currentResistance(n, load), load);
        if (!start.allFinite()) fail(static_cast<int>(n), "drag (rigid force/torque balance)", "non-finite motion");
        placeRigidFiber(n, rigidRungeKutta(n, time_, dt, start), dt);
    });
}

void Engine::stepRigidInertial(bool midpoint)
{
    // M dy/dt = b + f - A y solved exactly with A, b, M frozen at the start of the step (exponential
    // Euler, first order) or at the state predicted for the middle of the step (exponential midpoint,
    // second order: one predictor half step, then the full step from the start with those coefficients).
    SphereArrays& s = store_.spheres;
    FiberArrays& f = store_.fibers;
    const double dt = plan_.deltaT;
    parallelFor(f.size(), serialFibers, [&](std::size_t n) {
        Workspace::Scratch& w = work_->local();
        const int first = f.firstSphere[n], count = f.sphereCount[n];
        const std::span<const Vector3d> r(w.r.data(), count);
        Vector6d y0;
        y0 << f.V[n], f.Omega[n];
        // Coefficients at attitude q and velocity y, flow sampled at the spheres at time t.
        auto step = [&](const Vector3d& X, const Quaterniond& q, const Vector6d& y, double t, double h) {
            const Matrix3d R = q.toRotationMatrix();
            for (int k = 0; k < count; ++k) {
                w.r[k] = R * s.bodyOffset[first + k];
                w.x[k] = X + w.r[k];
            }
            sampleFlow(scene_.flow, t, std::span(w.x.data(), count), std::span(w.u.data(), count),
                       std::span(w.w.data(), count), std::span(&hint_[first], count));
            const RigidResistance res = rigidResistance(r, std::span<const Vector3d>(w.u.data(), count),
                                                        std::span<const Vector3d>(w.w.data(), count),
                                                        std::span(&Sp_[first], count), std::span(&Cr_[first], count));
            const Matrix6d M = rigidMassMatrix(r, std::span(&s.mass[first], count), std::span(&s.radius[first], count));
            Vector6d external = externalLoad(first, count, w.r);
            // Gyroscopic torque -Omega x (J Omega) of the world-frame inertia, explicit (not stiff).
            external.tail<3>() -= y.tail<3>().cross(M.bottomRightCorner<3, 3>() * y.tail<3>());
            return rigidInertialStep(M, res, external, y0, h);
        };
        RigidInertialStep st = step(f.centroid[n], f.attitude[n], y0, time_, midpoint ? 0.5 * dt : dt);
        if (midpoint)
            st = step(f.centroid[n] + st.displacement.head<3>(), rotated(st.displacement.tail<3>(), f.attitude[n]),
                      st.velocity, time_ + 0.5 * dt, dt);
        if (!st.velocity.allFinite() || !st.displacement.allFinite())
            fail(static_cast<int>(n), "drag (exact inertial rigid update)", "non-finite motion");
        f.V[n] = st.velocity.head<3>();
        f.Omega[n] = st.velocity.tail<3>();
        f.centroid[n] += st.displacement.head<3>();
        f.attitude[n] = rotated(st.displacement.tail<3>(), f.attitude[n]);
        const Matrix3d R1 = f.attitude[n].toRotationMatrix();
        for (int k = first; k < first + count; ++k) {
            const Vector3d rk = R1 * s.bodyOffset[k];
            s.x[k] = f.centroid[n] + rk;
            s.q[k] = f.attitude[n];
            s.v[k] = f.V[n] + f.Omega[n].cross(rk);
            s.omega[k] = f.Omega[n];
        }
    });
}

void Engine::updateVelocities()
{
    if (!meanMotion()) return;
    SphereArrays& s = store_.spheres;
    FiberArrays& f = store_.fibers;
    sampleFlow(scene_.flow, time_, s.x, u_, omegaF_, hint_);
    if (step_ == 0) dragCoefficients();
    parallelFor(f.size(), serialFibers, [&](std::size_t n) {
        Vector6d load;
        const Vector6d m = inertialessMotion(currentResistance(n, load), load);
        f.V[n] = m.head<3>();
        f.Omega[n] = m.tail<3>();
        for (int k = f.firstSphere[n]; k < f.firstSphere[n] + f.sphereCount[n]; ++k) {
            s.v[k] = f.V[n] + f.Omega[n].cross(s.x[k] - f.centroid[n]);
            s.omega[k] = f.Omega[n];
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Elastic fibers

void Engine::stepElasticExplicit(bool inertial)
{
    // Bond loads at the start of the step, then per sphere either the overdamped velocity
    // v = u + F/Sp (omega = omega_f + T/c_r) or, with inertia, m dv/dt = Sp (u - v) + F integrated
    // exactly for frozen F: v <- v e^{-Sp dt/m} + (Sp u + F) dt phi1(Sp dt/m)/m (same for the spin).
    // Truss bonds exert no torques, so sphere orientations (read by beam bonds only) are not advanced.
    SphereArrays& s = store_.spheres;
    const FiberArrays& f = store_.fibers;
    const bool truss = store_.bonds.truss;
    const double dt = plan_.deltaT;
    // One sphere under total force F and torque T.
    auto move = [&](int g, const Vector3d& F, const Vector3d& T) {
        if (inertial && dragStep_) {
            const DragStep& c = *dragStep_;
            s.v[g] = s.v[g] * c.decay + (c.Sp * u_[g] + F) * c.gain;
            s.omega[g] = s.omega[g] * c.spinDecay + (c.Cr * omegaF_[g] + T) * c.spinGain;
        } else if (inertial) {
            const double m = s.mass[g], I = 0.4 * m * s.radius[g] * s.radius[g];
            const double x = Sp_[g] * dt / m, xr = Cr_[g] * dt / I;
            s.v[g] = s.v[g] * std::exp(-x) + (Sp_[g] * u_[g] + F) * (dt * phi1(x) / m);
            s.omega[g] = s.omega[g] * std::exp(-xr) + (Cr_[g] * omegaF_[g] + T) * (dt * phi1(xr) / I);
        } else {
            s.v[g] = u_[g] + F / Sp_[g];
            s.omega[g] = omegaF_[g] + T / Cr_[g];
        }
        s.x[g] += dt * s.v[g];
        if (!truss) s.q[g] = rotated(dt * s.omega[g], s.q[g]);
    };
    std::atomic<long> broken{0};
    std::mutex runaway;
    runaway_ = {store_.spheres.size(), 0.0};
    parallelFor(f.size(), serialFibers, [&](std::size_t n) {
        Workspace::Scratch& w = work_->local();
        const int first = f.firstSphere[n], count = f.sphereCount[n];
        if (truss) {
            // Every fiber is the template's, bond firstBond + t being spring t (the table cannot serve another).
            if (f.bondCount[n] != static_cast<int>(trussSprings_.size()))
                fail(static_cast<int>(n), "bonds", std::to_string(f.bondCount[n]) + " bonds, the truss layout has " +
                                                       std::to_string(trussSprings_.size()));
            const std::span<const Vector3d> x(&s.x[first], count);
            const TrussCheck check = fiberTrussLoads(trussSprings_, x, std::span(&store_.bonds.broken[f.firstBond[n]], f.bondCount[n]),
                                                     std::span(w.F.data(), count), w.truss);
            if (check.broken > 0) broken += check.broken;
            if (check.largestStrain > runawayBondStrain) failRunawaySpring(static_cast<int>(n), x);
        } else {
            for (int k = 0; k < count; ++k) {
                w.cfg.x[k] = s.x[first + k];
                w.cfg.R[k] = s.q[first + k].toRotationMatrix();
            }
            fiberBondLoads(store_, static_cast<int>(n), w.cfg, std::span(w.F.data(), count), std::span(w.T.data(), count));
        }
        for (int k = 0; k < count; ++k) {
            const int g = first + k;
            const Vector3d bondTorque = truss ? Vector3d::Zero() : w.T[k];
            if (!finite(w.F[k]) || !finite(bondTorque)) fail(static_cast<int>(n), "bonds", "non-finite bond load");
            const Vector3d x0 = s.x[g];
            if (fixed_[g]) {
                s.v[g].setZero();
                s.omega[g].setZero();
            } else {
                move(g, w.F[k] + loadForce(g), bondTorque + loadTorque(g));
            }
            // The watchdog's test, made here while the start position is at hand (watchdog() reports the
            // first sphere that fails it). A non-finite position fails the distance test; truss spheres
            // keep their orientations.
            const double away2 = (s.x[g] - x0 - dt * u_[g]).squaredNorm();
            if (!(away2 <= runawayDistance2_) || (!truss && !s.q[g].coeffs().allFinite())) {
                const std::lock_guard<std::mutex> lock(runaway);
                if (static_cast<std::size_t>(g) < runaway_.sphere) runaway_ = {static_cast<std::size_t>(g), std::sqrt(away2)};
            }
        }
    });
    stats_.brokenBonds += broken.load();
}

void Engine::failRunawaySpring(int fiber, std::span<const Vector3d> x) const
{
    // The first intact spring of the fiber strained beyond the runaway limit.
    const int firstBond = store_.fibers.firstBond[fiber];
    for (std::size_t m = 0; m < trussSprings_.size(); ++m) {
        if (store_.bonds.broken[firstBond + m]) continue;
        // The strain as the truss pass measured it.
        const TrussLoad load = trussBondLoad(trussSprings_.stiffness[m], trussSprings_.restLength[m],
                                             x[trussSprings_.i[m]], x[trussSprings_.j[m]]);
        const double strain = load.stretch * trussSprings_.inverseRestLength[m];
        if (std::abs(strain) > runawayBondStrain)
            fail(fiber, "bonds (runaway)",
                 "intact bond " + std::to_string(firstBond + static_cast<int>(m)) + " strained by " + std::to_string(strain));
    }
}

void Engine::checkBreakage()
{
    // Stresses of the last load evaluation of the step: the state of step n for explicit schemes,
    // the converged iterate for implicit ones. Per fiber (its bonds are contiguous).
    const SphereArrays& s = store_.spheres;
    BondArrays& b = store_.bonds;
    const FiberArrays& f = store_.fibers;
    std::atomic<long> broken{0};
    parallelFor(f.size(), serialFibers, [&](std::size_t n) {
        for (int m = f.firstBond[n]; m < f.firstBond[n] + f.bondCount[n]; ++m) {
            if (b.broken[m]) continue;
            const BondStress& stress = b.stress[m];
            if (!std::isfinite(stress.tensile) || !std::isfinite(stress.shear))
                fail(static_cast<int>(n), "bonds", "non-finite load in bond " + std::to_string(m));
            if (bondBreaks(scene_.fibers.bondMaterial, stress)) {
                b.broken[m] = 1;
                ++broken;
                if (implicitElastic()) work_->implicit[n]->valid = false;
                continue;
            }
            // A truss bond's stress is its axial force over the section: the strain follows from it.
            const double strain = b.truss ? stress.tensile * b.stiffness[m].area / (b.stiffness[m].kn * b.ref[m].L0)
                                          : (s.x[b.j[m]] - s.x[b.i[m]]).norm() / b.ref[m].L0 - 1.0;
            if (std::abs(strain) > runawayBondStrain)
                fail(static_cast<int>(n), "bonds (runaway)",
                     "intact bond " + std::to_string(m) + " strained by " + std::to_string(strain));
        }
    });
    stats_.brokenBonds += broken.load();
}

void Engine::watchdog()
{
    // The first sphere (lowest index) in trouble, found by a reduction, then reported.
    const SphereArrays& s = store_.spheres;
    const FiberArrays& f = store_.fibers;
    const double dt = plan_.deltaT;
    const std::size_t n = s.size();
    std::size_t bad = n;
    if (explicitElastic()) {
        bad = runaway_.sphere; // tested by the integrator
    } else {
        bad = parallelMin(n, serialSpheres, n, [&](std::size_t k) {
            const bool ok = finite(s.x[k]) && s.q[k].coeffs().allFinite() &&
                            (s.x[k] - xStart_[k] - dt * u_[k]).squaredNorm() <= runawayDistance2_;
            return ok ? n : k;
        });
    }
    if (bad < n) {
        if (!finite(s.x[bad]) || !s.q[bad].coeffs().allFinite())
            fail(s.fiber[bad], toString(scene_.time.scheme) + " integrator", "non-finite sphere state");
        const double away = explicitElastic() ? runaway_.away : (s.x[bad] - xStart_[bad] - dt * u_[bad]).norm();
        fail(s.fiber[bad], "runaway motion",
             "sphere " + std::to_string(bad) + " moved " + std::to_string(away) +
                 " m away from the fluid's motion in one step (limit " + std::to_string(std::sqrt(runawayDistance2_)) +
                 " m, " + std::to_string(runawayLengths) + " fiber lengths)");
    }
    for (std::size_t k = 0; k < f.size(); ++k)
        if (!finite(f.p[k])) fail(static_cast<int>(k), "fiber orientation", "non-finite orientation");
}

MemoryUse Engine::memoryUse() const
{
    MemoryUse m;
    const auto add = [](std::size_t& to) { return [&to](const auto&, const auto& v, auto&&...) { to += capacityBytes(v); }; };
    SphereArrays::fields(store_.spheres, add(m.store));
    FiberArrays::fields(store_.fibers, add(m.store));
    BondArrays::fields(store_.bonds, add(m.store));
    // The per-sphere arrays as sphereFields lists them (the checkpoint's), then the others.
    sphereFields(*this, add(m.engine));
    m.engine += capacityBytes(shearRate_, walls_, ring_, wallTriangleEntry_, mobility_, fiberVelocity_) +
                capacityBytes(wallTally_.face, wallTally_.impulse, wallTally_.normalImpulse, wallTally_.tangentialImpulse,
                              wallTally_.wear, wallTally_.contactTime);
    if (work_) {
        const Workspace& w = *work_;
        m.engine += capacityBytes(w.scratch, w.implicit, w.stepMove, w.flowMove, w.freePose, w.endPose, w.inverseInertia,
                                  w.freeDisplacement, w.freeRotation);
        for (const Workspace::Scratch& s : w.scratch)
            m.engine += capacityBytes(s.r, s.x, s.u, s.w, s.F, s.T, s.dx, s.th, s.hx, s.hth, s.R0);
        for (const auto& im : w.implicit)
            if (im) m.engine += sizeof(*im) + capacityBytes(im->builtX, im->builtR, im->builtSp, im->builtCr);
    }
    if (candidates_) m.candidates = candidates_->memoryBytes();
    if (law_) m.law = law_->memoryBytes();
    return m;
}

} // namespace fnz::dem
