#include "HardContactLaw.h"

#include "Dictionary.h"
#include "Parallel.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <limits>
#include <sstream>

namespace fnz::dem {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Rows n, t1, t2 of a right-handed frame; t1 is normal to n and to the axis along which n is smallest.
Matrix3d contactFrame(const Vector3d& n)
{
    int axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    const Vector3d t1 = n.cross(Vector3d::Unit(axis)).normalized();
    Matrix3d f;
    f.row(0) = n;
    f.row(1) = t1;
    f.row(2) = n.cross(t1);
    return f;
}

std::string diameters(double metres, double d) { return foam::formatNumber(metres / d) + " sphere diameters"; }

// Repeated solves with the rotation shifts of the gaps at most.
constexpr int maxRotationPasses = 3;
// Candidates without load whose gap the step's motion leaves open by more than this many contacts/tolerance are
// no constraints (checked again at the solved motion): the solver's own working-set margin.
constexpr double screenMargin = 50.0;

// (R(theta) - I - [theta]x) r: how far the exact rotation by theta moves the point r beyond theta x r.
Vector3d rotationExcess(const Vector3d& theta, const Vector3d& r)
{
    const double t2 = theta.squaredNorm();
    if (t2 == 0.0) return Vector3d::Zero();
    const double t = std::sqrt(t2);
    // sin t / t - 1 and (1 - cos t)/t^2 by their series below 1e-2 rad (no cancellation).
    const double a = t < 1e-2 ? -t2 / 6.0 * (1.0 - t2 / 20.0) : std::sin(t) / t - 1.0;
    const double b = t < 1e-2 ? 0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0)) : (1.0 - std::cos(t)) / t2;
    const Vector3d c = theta.cross(r);
    return a * c + b * theta.cross(c);
}

// The shift of a contact's gap by the rotation excess of its two sides' sphere centres (the gap is that of
// the centres) over the step: the turn dt (Omega - Omega0) the contacts add (with the free motion given, the
// free turn is exact already), or dt Omega.
double rotationShift(const ContactConstraint& c, const CentreArms& arms, std::span<const Vector6d> U,
                     const std::vector<Vector6d>& U0, double dt)
{
    Vector3d rel = Vector3d::Zero();
    auto turn = [&](int body) {
        const std::size_t b = static_cast<std::size_t>(body);
        return Vector3d(dt * (U0.empty() ? U[b].tail<3>() : Vector3d(U[b].tail<3>() - U0[b].tail<3>())));
    };
    if (c.b >= 0) rel += rotationExcess(turn(c.b), arms.b);
    if (c.a >= 0) rel -= rotationExcess(turn(c.a), arms.a);
    return c.frame.row(0).dot(rel);
}

} // namespace

HardContactLaw::HardContactLaw(const ContactSettings& s, double sphereDiameter, const InteractionParams& interactions,
                               double viscosity)
    : fiber_(s.fiber), wall_(s.wall), tolerance_(s.tolerance), maxOverlap_(s.maxOverlap), sphereDiameter_(sphereDiameter),
      lubrication_(interactions.lubrication), cutoff_(interactions.cutoff * sphereDiameter),
      minGap_(interactions.minGap * sphereDiameter), sixPiMu_(6.0 * std::numbers::pi * viscosity)
{
    solverSettings_.tolerance = s.tolerance * sphereDiameter;
    solverSettings_.maxIterations = s.maxIterations;
    solverSettings_.cone = s.cone;
}

std::vector<TimeStepLimit> HardContactLaw::timeStepLimits(const SceneParams&, const ParticleStore&, ContactScales& cs) const
{
    cs = ContactScales{};
    cs.maxOverlap = maxOverlap_ * sphereDiameter_;
    // Constraints have no time scale: the step comes from the flow.
    return {{"contacts (hard constraints)", std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             "constraints", false}};
}

void HardContactLaw::beforeRebuild(const ContactCandidates& c)
{
    const PairList& pl = c.pairs();
    if (lubrication_)
        keptLub_.keep(std::min(c.pairCount(), lubricated_.size()), [&](std::size_t p) { return PairList::key(pl.i[p], pl.j[p]); },
                      lubricated_, lubLoad_);
    keptPairs_.keep(std::min(c.pairCount(), touching_.size()), [&](std::size_t p) { return PairList::key(pl.i[p], pl.j[p]); },
                    touching_, pairLoad_);
    keptWalls_.keep(std::min(c.wallSphere().size(), wallTouching_.size()),
                    [&](std::size_t w) { return PairList::key(c.wallSphere()[w], c.wallIndex()[w]); }, wallTouching_,
                    wallPairLoad_);
}

void HardContactLaw::afterRebuild(const ContactCandidates& c)
{
    const PairList& pl = c.pairs();
    if (lubrication_)
        keptLub_.restore(c.pairCount(), [&](std::size_t p) { return PairList::key(pl.i[p], pl.j[p]); }, lubLoad_, lubricated_,
                         ContactLoadPair{});
    keptPairs_.restore(c.pairCount(), [&](std::size_t p) { return PairList::key(pl.i[p], pl.j[p]); }, pairLoad_, touching_,
                       ContactLoadPair{});
    keptWalls_.restore(c.wallSphere().size(), [&](std::size_t w) { return PairList::key(c.wallSphere()[w], c.wallIndex()[w]); },
                       wallPairLoad_, wallTouching_, ContactLoadPair{});
    resizeLoads(c);
}

void HardContactLaw::remapHistories(const std::vector<int>& oldToNew, const ContactCandidates& c)
{
    // A pair's load acts on sphere j: seen from the other sphere (the pair's spheres swapped by a reordering)
    // it is the opposite force and rolling torque.
    const PairList& pl = c.pairs();
    const auto pairKey = [&](std::size_t p) { return remappedPairKey(oldToNew, pl.i[p], pl.j[p]); };
    const auto opposite = [](const ContactLoadPair& l) { return ContactLoadPair{-l.force, -l.torque}; };
    if (lubrication_)
        keptLub_.keepRemapped(std::min(c.pairCount(), lubricated_.size()), pairKey, lubricated_, lubLoad_, opposite);
    keptPairs_.keepRemapped(std::min(c.pairCount(), touching_.size()), pairKey, touching_, pairLoad_, opposite);
    keptWalls_.keepRemapped(
        std::min(c.wallSphere().size(), wallTouching_.size()),
        [&](std::size_t w) { return remappedWallKey(oldToNew, c.wallSphere()[w], c.wallIndex()[w]); }, wallTouching_,
        wallPairLoad_, [](const ContactLoadPair& l) { return l; });
}

void HardContactLaw::computeLoads(const ContactCandidates& c, const ContactInputs& in, FiberMobility* bodies)
{
    const PairList& pl = c.pairs();
    const std::size_t P = c.pairCount(), W = c.wallSphere().size(), n = P + W;
    const std::span<const Vector3d> x = in.x;
    const std::span<const double> radius = in.radius;
    startGap_.resize(n);
    slot_.resize(n);
    OverlapTracker deepest;

    // 1. The constraint of a candidate at the current state (side a: sphere i or the wall, side b: sphere j).
    //    With the scheme's free motion given, a side's arm is taken in the free end configuration (R r) and
    //    the gap is shifted by how far the free motion of the contact point, along n, differs from dt times the
    //    free velocity there: the solved gap is then that of the end positions (to first order in the
    //    contacts' velocity change). Returns the gap at the start of the step.
    const bool freeMotion = !bodies->freeDisplacement.empty();
    const std::vector<Vector6d> freeU(bodies->velocity.begin(), bodies->velocity.end()); // the free velocities
    // One side of a contact: the sphere centre and the contact point on its surface. Returns the gap shift of
    // the side's free motion and sets the contact point's arm about the fiber's reference point (in the free
    // end configuration: the centre's arm turned, the point at the same offset along n) and the centre's arm.
    auto side = [&](int body, const Vector3d& centre, const Vector3d& point, const Vector3d& nrm, Vector3d& arm,
                    Vector3d& centreArm) {
        const std::size_t b = static_cast<std::size_t>(body);
        centreArm = centre - bodies->centroid[b];
        double shift = 0.0;
        if (freeMotion) {
            const Vector3d turned = bodies->freeRotation[b] * centreArm;
            const Vector6d& U0 = freeU[b];
            shift = nrm.dot(bodies->freeDisplacement[b] + turned - centreArm - in.dt * (U0.head<3>() + U0.tail<3>().cross(turned)));
            centreArm = turned;
        }
        arm = centreArm + (point - centre);
        return shift;
    };
    auto pairConstraint = [&](std::size_t p, ContactConstraint& k, CentreArms& arms) {
        const int i = pl.i[p], j = pl.j[p];
        const Vector3d d = x[j] - x[i] + pl.shiftOf(p);
        const double r = d.norm();
        k = ContactConstraint{}; // every field anew: the slot may have held a lubrication damper last step
        const Vector3d nrm = d / r;
        k.a = in.fiber[i];
        k.b = in.fiber[j];
        k.frame = contactFrame(nrm);
        k.surfaceVelocity.setZero();
        k.gap = r - radius[i] - radius[j];
        const double start = k.gap;
        // Sphere j's contact point is x_j + shift - a_j n in the image frame, x_j - a_j n relative to its fiber.
        k.gap += side(k.b, x[j], x[j] - radius[j] * nrm, nrm, k.rb, arms.b) - side(k.a, x[i], x[i] + radius[i] * nrm, nrm, k.ra, arms.a);
        k.friction = fiber_.friction;
        k.rollingFriction = fiber_.rollingFriction;
        k.rollingRadius = radius[i] * radius[j] / (radius[i] + radius[j]);
        return start;
    };
    auto wallConstraint = [&](std::size_t w, ContactConstraint& k, CentreArms& arms) {
        const int i = c.wallSphere()[w];
        double distance = 0.0;
        const PlaneWall plane = c.wallPlane(w, x[i], in.walls, distance);
        k = ContactConstraint{}; // every field anew (see above)
        k.a = -1;
        k.b = in.fiber[i];
        k.ra.setZero();
        k.frame = contactFrame(plane.normal);
        k.surfaceVelocity = plane.velocity;
        k.gap = distance - radius[i];
        const double start = k.gap;
        k.gap += side(k.b, x[i], x[i] - radius[i] * plane.normal, plane.normal, k.rb, arms.b);
        arms.a.setZero();
        k.friction = wall_.friction;
        k.rollingFriction = wall_.rollingFriction;
        k.rollingRadius = radius[i];
        return start;
    };
    auto candidateConstraint = [&](std::size_t m, ContactConstraint& k, CentreArms& arms) {
        return m < P ? pairConstraint(m, k, arms) : wallConstraint(m - P, k, arms);
    };
    auto warmStart = [&](std::size_t m) -> ContactLoadPair& { return m < P ? pairLoad_[m] : wallPairLoad_[m - P]; };

    // Only candidates that can touch within the step become constraints (most speculative candidates never
    // do): those with a load last step, a lubrication film, or a gap that the free motion leaves open by less
    //    than screenMargin tolerances at the end of the step. The others are checked at the solved motion
    //    below, and those it brings that close join the solve.
    const double margin = screenMargin * solverSettings_.tolerance;
    // Whether the constraint's gap ends the step within the margin at body velocities U (the screen, and the
    // check at the solved motion: one criterion).
    auto mayTouch = [&](const ContactConstraint& k, std::span<const Vector6d> U) { return k.gap + in.dt * normalVelocity(k, U) < margin; };
    parallelFor(n, serialSpheres, [&](std::size_t m) {
        ContactConstraint k;
        CentreArms arms;
        const double start = candidateConstraint(m, k, arms);
        startGap_[m] = start;
        const ContactLoadPair& warm = warmStart(m);
        const bool lubricated = lubrication_ && m < P && start < cutoff_;
        const bool loaded = !warm.force.isZero() || !warm.torque.isZero();
        slot_[m] = loaded || lubricated || mayTouch(k, freeU) ? 1 : 0;
        if (start < 0.0) deepest.record(-start, m < P ? pl.i[m] : c.wallSphere()[m - P], m >= P);
    });
    largest_ = deepest.result();
    stats_.largestPenetration = std::max(stats_.largestPenetration, largest_.overlap);
    if (largest_.overlap > maxOverlap_ * sphereDiameter_)
        throw ContactFailure{in.fiber[static_cast<std::size_t>(largest_.sphere)], largest_.wall ? "walls (overlap)" : "contacts (overlap)",
                             "penetration " + diameters(largest_.overlap, sphereDiameter_) + " at sphere " +
                                 std::to_string(largest_.sphere) + " exceeds contacts/maxOverlap " +
                                 foam::formatNumber(maxOverlap_) +
                                 " (hard contacts leave only what the step's nonlinear motion adds to contacts/tolerance): "
                                 "lower time/maxStrainPerStep"};
    // The constraints of the kept candidates (slot_[m] = 1) in candidate order, then the lubrication dampers
    // (a normal damper on every pair closer than the cutoff, with the pair's geometry); slot_[m] becomes the
    // candidate's constraint index (-1: not a constraint).
    auto buildConstraints = [&]() {
        kept_.clear();
        for (std::size_t m = 0; m < n; ++m) {
            slot_[m] = slot_[m] ? static_cast<int>(kept_.size()) : -1;
            if (slot_[m] >= 0) kept_.push_back(static_cast<int>(m));
        }
        const std::size_t K = kept_.size();
        constraints_.resize(K);
        loads_.resize(K);
        centreArm_.resize(K);
        parallelFor(K, serialSpheres, [&](std::size_t e) {
            const std::size_t m = static_cast<std::size_t>(kept_[e]);
            candidateConstraint(m, constraints_[e], centreArm_[e]);
            loads_[e] = warmStart(m);
        });
        lubPair_.clear();
        if (!lubrication_) return;
        lubLoad_.resize(P);
        lubricated_.assign(P, 0);
        for (std::size_t e = 0; e < K && static_cast<std::size_t>(kept_[e]) < P; ++e)
            if (startGap_[static_cast<std::size_t>(kept_[e])] < cutoff_) lubPair_.push_back(kept_[e]);
        constraints_.resize(K + lubPair_.size());
        loads_.resize(K + lubPair_.size());
        for (std::size_t l = 0; l < lubPair_.size(); ++l) {
            const std::size_t p = static_cast<std::size_t>(lubPair_[l]);
            const int i = pl.i[p], j = pl.j[p];
            const double aStar = radius[i] * radius[j] / (radius[i] + radius[j]);
            const double h = std::max(startGap_[p], minGap_);
            ContactConstraint& k = constraints_[K + l];
            k = constraints_[static_cast<std::size_t>(slot_[p])];
            k.friction = k.rollingFriction = 0.0;
            k.damping = sixPiMu_ * aStar * aStar * (1.0 / h - 1.0 / cutoff_);
            loads_[K + l] = lubLoad_[p];
            lubricated_[p] = 1;
        }
    };
    buildConstraints();

    // 2. The constraint problem. The gaps are linear in the motion; a fiber turning by theta = Omega dt moves a
    //    contact point at arm r by (R(theta) - I) r, not theta x r, and the difference (second order in
    //    theta) can exceed the tolerance where contacts turn fibers fast. So the solve is repeated (warm) with
    //    each gap shifted by that difference at the solved velocities, until the shifts settle.
    solverSettings_.dt = in.dt;
    static const std::vector<Vector6d> noFreeMotion;
    const std::vector<Vector6d>& free = freeMotion ? freeU : noFreeMotion; // rotationShift: empty, turns of dt Omega
    int iterations = 0;
    for (;;) {
        const std::size_t K = kept_.size();
        baseGap_.resize(K);
        for (std::size_t k = 0; k < K; ++k) baseGap_[k] = constraints_[k].gap;
        for (int pass = 0;; ++pass) {
            const auto started = std::chrono::steady_clock::now();
            report_ = solver_.solve(bodies->mobility, bodies->velocity, constraints_, loads_, solverSettings_);
            stats_.solverSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            stats_.constraintUpdates += report_.updates;
            iterations += report_.iterations;
            if (!report_.converged || pass == maxRotationPasses) break;
            const double change = parallelMax(K, serialSpheres, 0.0, [&](std::size_t k) {
                ContactConstraint& con = constraints_[k];
                const double shifted = baseGap_[k] + rotationShift(con, centreArm_[k], bodies->velocity, free, in.dt);
                const double moved = std::abs(shifted - con.gap);
                con.gap = shifted;
                return moved;
            });
            if (change <= 0.1 * solverSettings_.tolerance) break;
            std::copy(freeU.begin(), freeU.end(), bodies->velocity.begin());
        }
        if (!report_.converged) break;
        // Candidates left out whose gap the solved motion closes to within the margin join (slot -2), and the
        // problem is solved again from this solution; until the solved motion leaves every other gap open. A
        // candidate whose fibers both kept their free velocity keeps the end gap it was left out with.
        const std::span<const Vector6d> solved(bodies->velocity.begin(), bodies->velocity.end());
        const auto changed = [&](int body) { return body >= 0 && solved[static_cast<std::size_t>(body)] != freeU[static_cast<std::size_t>(body)]; };
        const long joined = parallelPick(
            n, serialSpheres, 0L,
            [&](std::size_t m) {
                if (slot_[m] >= 0) return 0L;
                const bool pair = m < P;
                const int b = in.fiber[static_cast<std::size_t>(pair ? pl.j[m] : c.wallSphere()[m - P])];
                if (!changed(b) && !(pair && changed(in.fiber[static_cast<std::size_t>(pl.i[m])]))) return 0L;
                ContactConstraint k;
                CentreArms arms;
                candidateConstraint(m, k, arms);
                if (!mayTouch(k, solved)) return 0L;
                slot_[m] = -2;
                return 1L;
            },
            [](long a, long b) { return a + b; });
        stats_.constraints += static_cast<double>(K);
        stats_.candidates += static_cast<double>(n);
        if (joined == 0) break;
        stats_.joined += joined;
        for (std::size_t e = 0; e < K; ++e) warmStart(static_cast<std::size_t>(kept_[e])) = loads_[e];
        for (std::size_t l = 0; l < lubPair_.size(); ++l) lubLoad_[static_cast<std::size_t>(lubPair_[l])] = loads_[K + l];
        for (int& m : slot_) m = m == -1 ? 0 : 1;
        buildConstraints();
        std::copy(freeU.begin(), freeU.end(), bodies->velocity.begin());
    }
    report_.iterations = iterations;
    ++stats_.solves;
    stats_.iterations += report_.iterations;
    stats_.maxIterations = std::max(stats_.maxIterations, report_.iterations);
    stats_.lastResidual = report_.residual;
    if (report_.converged) { // a solve that did not converge is redone in parts; its state is not kept
        stats_.largestPredicted = std::max(stats_.largestPredicted, report_.penetration);
        stats_.largestActive = std::max(stats_.largestActive, report_.active);
    }
    if (!report_.converged) {
        const ContactConstraint& k = constraints_[static_cast<std::size_t>(report_.worst)];
        std::ostringstream what;
        what << "the contact solver did not converge in " << report_.iterations << " iterations (contacts/maxIterations): residual "
             << diameters(report_.residual, sphereDiameter_) << " > contacts/tolerance " << tolerance_ << " at the contact of fiber "
             << in.fiberId[static_cast<std::size_t>(k.b)];
        if (k.a >= 0) what << " with fiber " << in.fiberId[static_cast<std::size_t>(k.a)];
        else what << " with a wall";
        what << " (" << report_.active << " contacts carrying load), also in 16 parts of the step: raise "
             << "contacts/maxIterations or contacts/tolerance, or lower time/maxStrainPerStep";
        throw ContactFailure{k.b, "contacts (hard constraints)", what.str(), true};
    }

    // 3. Loads on the spheres: the constraint's load acts on side b (sphere j or the wall's sphere) at its
    //    contact point; sphere i receives the opposite.
    fresh_.assign(P, 0);
    const std::size_t K = kept_.size();
    // A candidate without a constraint carries no load.
    static const ContactLoadPair none{};
    auto loadOf = [&](std::size_t m) -> const ContactLoadPair& {
        return slot_[m] >= 0 ? loads_[static_cast<std::size_t>(slot_[m])] : none;
    };
    auto normalOf = [&](std::size_t m) -> Vector3d {
        return slot_[m] >= 0 ? Vector3d(constraints_[static_cast<std::size_t>(slot_[m])].frame.row(0).transpose()) : Vector3d::UnitZ();
    };
    parallelFor(P, serialSpheres, [&](std::size_t p) {
        const Vector3d nrm = normalOf(p);
        const ContactLoadPair& l = loadOf(p);
        const int i = pl.i[p], j = pl.j[p];
        const bool active = l.force.dot(nrm) > 0.0;
        fresh_[p] = active && !touching_[p] ? 1 : 0;
        touching_[p] = active ? 1 : 0;
        pairLoad_[p] = l;
        force_[p] = -l.force;
        torqueI_[p] = (radius[i] * nrm).cross(-l.force) - l.torque;
        torqueJ_[p] = (-radius[j] * nrm).cross(l.force) + l.torque;
    });
    for (std::size_t m = 0; m < lubPair_.size(); ++m) {
        // The squeeze film acts along n on sphere j (load l), sphere i gets the opposite.
        const std::size_t p = static_cast<std::size_t>(lubPair_[m]);
        const ContactLoadPair& l = loads_[K + m];
        const Vector3d nrm = normalOf(p);
        const int i = pl.i[p], j = pl.j[p];
        lubLoad_[p] = l;
        force_[p] -= l.force;
        torqueI_[p] += (radius[i] * nrm).cross(-l.force);
        torqueJ_[p] += (-radius[j] * nrm).cross(l.force);
    }
    parallelFor(W, serialSpheres, [&](std::size_t w) {
        const int i = c.wallSphere()[w];
        const Vector3d nrm = normalOf(P + w);
        const ContactLoadPair& l = loadOf(P + w);
        wallTouching_[w] = l.force.dot(nrm) > 0.0 ? 1 : 0;
        wallPairLoad_[w] = l;
        wallLoad_[w] = l.force;
        wallTorque_[w] = (-radius[i] * nrm).cross(l.force) + l.torque;
    });
}

std::string HardContactLaw::summary(double d) const
{
    std::ostringstream s;
    const double mean = stats_.solves > 0 ? double(stats_.iterations) / double(stats_.solves) : 0.0;
    s << "contacts/model hard, solver iterations per step mean " << mean << ", max " << stats_.maxIterations
      << " (contacts/maxIterations " << solverSettings_.maxIterations << "), final residual "
      << stats_.lastResidual / d << " sphere diameters (contacts/tolerance " << tolerance_ << "), largest predicted "
      << "penetration " << stats_.largestPredicted / d << ", largest overlap " << stats_.largestPenetration / d
      << " sphere diameters, at most " << stats_.largestActive << " contacts carrying load";
    if (stats_.solverSeconds > 0.0)
        s << "; solver " << stats_.constraintUpdates / stats_.solverSeconds << " contact-iterations/s ("
          << stats_.constraintUpdates << " constraint updates in " << stats_.solverSeconds << " s of this run)";
    if (stats_.candidates > 0.0)
        s << "; constraints for " << 100.0 * stats_.constraints / stats_.candidates
          << " % of the candidates (the others could not touch within their steps), " << stats_.joined
          << " joined at the solved motion";
    return s.str();
}

template <class Self, class IO> void HardContactLaw::lawFields(Self& self, const IO& io)
{
    io("pairLoad", self.pairLoad_);
    io("wallPairLoad", self.wallPairLoad_);
    io("lubLoad", self.lubLoad_);
    io("lubricated", self.lubricated_);
    self.keptLub_.fields("keptLub", io);
    self.keptPairs_.fields("keptPairs", io);
    self.keptWalls_.fields("keptWalls", io);
    io("solves", self.stats_.solves);
    io("iterations", self.stats_.iterations);
    io("maxIterations", self.stats_.maxIterations);
    io("lastResidual", self.stats_.lastResidual);
    io("largestPredicted", self.stats_.largestPredicted);
    io("largestPenetration", self.stats_.largestPenetration);
    io("largestActive", self.stats_.largestActive);
}

void HardContactLaw::saveLaw(StateWriter& out) const { lawFields(*this, StateSaver(out, "hard/")); }

void HardContactLaw::loadLaw(const StateReader& in, const ContactCandidates& c)
{
    lawFields(*this, StateLoader(in, "hard/"));
    if (!keptPairs_.consistent() || !keptWalls_.consistent()) in.fail("the carried contact loads do not fit together");
    if (c.built() && (pairLoad_.size() != c.pairCount() || wallPairLoad_.size() != c.wallSphere().size()))
        in.fail("the warm-start loads do not fit the candidate lists");
}

} // namespace fnz::dem
