#include "HertzMindlinLaw.h"

#include "Dictionary.h"
#include "Drag.h"
#include "Parallel.h"
#include "RigidFiber.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <sstream>

namespace fnz::dem {

using Eigen::Vector3d;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Largest eigenvalue of the point compliance G(r) X^-1 G(r)^T of a rigid fiber (G maps the fiber's
// (V, Omega) to the velocity of the point r about the centroid), over the sphere surface points
// r_k +- a e_axis: with X the drag resistance it is the contact point's mobility (m/s per N), with X
// the mass matrix its inverse mass (1/kg).
double pointCompliance(const Matrix6d& X, const std::vector<Vector3d>& r, double a)
{
    const Matrix6d inverse = X.inverse();
    double worst = 0.0;
    for (const Vector3d& c : r)
        for (int axis = 0; axis < 3; ++axis)
            for (const double side : {-1.0, 1.0}) {
                const Vector3d p = c + side * a * Vector3d::Unit(axis);
                Eigen::Matrix<double, 3, 6> G;
                G << Eigen::Matrix3d::Identity(),
                    -(Eigen::Matrix3d() << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0).finished();
                const Eigen::Matrix3d M = G * inverse * G.transpose();
                worst = std::max(worst, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues().maxCoeff());
            }
    return worst;
}

struct ContactRates {
    double overdamped = 0.0; // k x mobility, 1/s
    double inertial = 0.0;   // k / m (squared angular frequency), 1/s^2
    double dampingRatio = 0.0;
};

// Stiffest contact rates: the Hertz stiffness at the largest admissible overlap (contacts/maxOverlap),
// a pair of fibers (twice the point compliance) or a fiber on a wall (once, the wall's stiffness).
ContactRates contactRates(const SceneParams& scene, const ParticleStore& s, const ContactParams& pair,
                          const ContactParams& wall)
{
    ContactRates out;
    if (s.fibers.size() == 0) return out;
    const FiberLayout& l = scene.fibers.layout;
    const double d = l.sphereDiameter, a = 0.5 * d;
    const int n = s.fibers.sphereCount[0];
    const double Sp = scene.physics.drag ? schillerNaumannDrag(scene.fluid, d, Vector3d::Zero()).Sp : 0.0;
    const double Cr = scene.physics.drag && l.rotationalDrag ? rotationalDragCoefficient(scene.fluid, d) : 0.0;
    const double m = s.spheres.mass[0];
    double mobility = Sp > 0.0 ? 1.0 / Sp : 0.0, inverseMass = 1.0 / m;
    if (scene.fibers.model == FiberModel::rigid) {
        std::vector<Vector3d> r(s.spheres.bodyOffset.begin(), s.spheres.bodyOffset.begin() + n);
        const std::vector<Vector3d> zero(n, Vector3d::Zero());
        const std::vector<double> sp(n, Sp), cr(n, Cr), mass(n, m), radius(n, a);
        if (Sp > 0.0) mobility = pointCompliance(rigidResistance(r, zero, zero, sp, cr).A, r, a);
        inverseMass = pointCompliance(rigidMassMatrix(r, mass, radius), r, a);
    }
    const double overlap = scene.contacts.maxOverlap * d;
    auto stiffness = [&](const ContactParams& p, double Rstar) {
        return std::max(hertzNormalStiffness(p, Rstar, overlap), mindlinTangentialStiffness(p, Rstar, overlap));
    };
    if (scene.physics.contacts) {
        out.overdamped = stiffness(pair, 0.5 * a) * 2.0 * mobility;
        out.inertial = stiffness(pair, 0.5 * a) * 2.0 * inverseMass;
        out.dampingRatio = -std::sqrt(5.0 / 6.0) * pair.beta;
    }
    if (scene.physics.walls) {
        out.overdamped = std::max(out.overdamped, stiffness(wall, a) * mobility);
        out.inertial = std::max(out.inertial, stiffness(wall, a) * inverseMass);
        out.dampingRatio = std::max(out.dampingRatio, -std::sqrt(5.0 / 6.0) * wall.beta);
    }
    return out;
}

} // namespace

HertzMindlinLaw::HertzMindlinLaw(const ContactSettings& settings)
    : pair_(contactParams(settings.fiber, settings.fiber)), wall_(contactParams(settings.fiber, settings.wall)),
      maxOverlap_(settings.maxOverlap)
{
}

std::vector<TimeStepLimit> HertzMindlinLaw::timeStepLimits(const SceneParams& scene, const ParticleStore& s,
                                                           ContactScales& cs) const
{
    // Contact loads are explicit in every scheme (frozen over the step).
    const bool inertial = scene.fibers.inertia;
    const ContactRates c = contactRates(scene, s, pair_, wall_);
    const FiberLayout& l = scene.fibers.layout;
    const double Rstar = 0.25 * l.sphereDiameter;
    const double Sp = scene.physics.drag ? schillerNaumannDrag(scene.fluid, l.sphereDiameter, Vector3d::Zero()).Sp : 0.0;
    cs.Estar = pair_.Estar;
    cs.Gstar = pair_.Gstar;
    cs.beta = pair_.beta;
    cs.maxOverlap = maxOverlap_ * l.sphereDiameter;
    cs.stiffness = std::max(hertzNormalStiffness(pair_, Rstar, cs.maxOverlap), mindlinTangentialStiffness(pair_, Rstar, cs.maxOverlap));
    cs.dragForce = l.sphereCount() * Sp * scene.flow.effectiveShearRate() * l.length() / 2.0;
    cs.dragOverlap = cs.dragForce > 0.0 ? hertzOverlap(pair_, Rstar, cs.dragForce) : 0.0;
    const double contactDrag = c.overdamped > 0.0 ? 1.0 / c.overdamped : inf;
    // Explicit spring-dashpot of damping ratio z: stable for omega dt < 2 (sqrt(1 + z^2) - z).
    const double contactPeriod = 1.0 / std::sqrt(c.inertial);
    const double damped = 2.0 * contactPeriod * (std::sqrt(1.0 + c.dampingRatio * c.dampingRatio) - c.dampingRatio);
    std::vector<TimeStepLimit> limits;
    limits.push_back({"contacts c/k", contactDrag, 2.0 * contactDrag, "explicit", !inertial});
    if (inertial) {
        limits.push_back({"contacts sqrt(m/k)", contactPeriod, damped, "explicit", !scene.physics.drag});
        if (scene.physics.drag)
            limits.push_back({"contacts (exponential scheme)", std::min(contactDrag, contactPeriod),
                              std::max(2.0 * contactDrag, damped), "explicit", true});
    } else {
        limits.push_back({"contacts sqrt(m/k)", contactPeriod, damped, "inertialess", false});
    }
    return limits;
}

void HertzMindlinLaw::beforeRebuild(const ContactCandidates& c)
{
    const PairList& pl = c.pairs();
    keptPairs_.keep(std::min(c.pairCount(), touching_.size()), [&](std::size_t p) { return PairList::key(pl.i[p], pl.j[p]); },
                    touching_, shear_);
    keptWalls_.keep(std::min(c.wallSphere().size(), wallTouching_.size()),
                    [&](std::size_t w) { return PairList::key(c.wallSphere()[w], c.wallIndex()[w]); }, wallTouching_,
                    wallShear_);
}

void HertzMindlinLaw::afterRebuild(const ContactCandidates& c)
{
    const PairList& pl = c.pairs();
    keptPairs_.restore(c.pairCount(), [&](std::size_t p) { return PairList::key(pl.i[p], pl.j[p]); }, shear_, touching_,
                       Vector3d(Vector3d::Zero()));
    keptWalls_.restore(c.wallSphere().size(), [&](std::size_t w) { return PairList::key(c.wallSphere()[w], c.wallIndex()[w]); },
                       wallShear_, wallTouching_, Vector3d(Vector3d::Zero()));
    resizeLoads(c);
}

void HertzMindlinLaw::remapHistories(const std::vector<int>& oldToNew, const ContactCandidates& c)
{
    // The tangential spring is j's displacement relative to i: the pair's spheres swapped by a reordering
    // see the opposite one.
    const PairList& pl = c.pairs();
    keptPairs_.keepRemapped(
        std::min(c.pairCount(), touching_.size()), [&](std::size_t p) { return remappedPairKey(oldToNew, pl.i[p], pl.j[p]); },
        touching_, shear_, [](const Vector3d& s) -> Vector3d { return -s; });
    keptWalls_.keepRemapped(
        std::min(c.wallSphere().size(), wallTouching_.size()),
        [&](std::size_t w) { return remappedWallKey(oldToNew, c.wallSphere()[w], c.wallIndex()[w]); }, wallTouching_,
        wallShear_, [](const Vector3d& s) { return s; });
}

namespace {

// 1/m of sphere k's body at a contact point along n: its point mass, or its rigid fiber's effective mass
// there (exact for eccentric impacts too; a central one has r x n = 0 and gives the fiber's mass).
double inverseMassAt(const ContactInputs& in, int k, const Vector3d& point, const Vector3d& n)
{
    const std::size_t s = static_cast<std::size_t>(k);
    if (in.inverseInertia.empty()) return 1.0 / in.mass[s];
    const std::size_t f = static_cast<std::size_t>(in.fiber[s]);
    const Vector3d rn = (point - in.centroid[f]).cross(n);
    return 1.0 / in.mass[s] + rn.dot(in.inverseInertia[f] * rn);
}

} // namespace

void HertzMindlinLaw::computeLoads(const ContactCandidates& c, const ContactInputs& in, FiberMobility*)
{
    const PairList& pl = c.pairs();
    const std::size_t P = c.pairCount();
    const std::span<const Vector3d> x = in.x, v = in.v, omega = in.omega;
    const std::span<const double> radius = in.radius;
    const double dt = in.dt;
    for (auto* a : {&force_, &torqueI_, &torqueJ_}) a->assign(P, Vector3d::Zero());
    fresh_.assign(P, 0);
    OverlapTracker deepest;

    // 1. Sphere pairs: loads on i (j gets the opposite force) and torques on both.
    forEach(P, serialSpheres, [&](std::size_t p) {
        const int i = pl.i[p], j = pl.j[p];
        const Vector3d d = x[j] - x[i] + pl.shiftOf(p);
        const double reach = radius[i] + radius[j];
        const double r2 = d.squaredNorm();
        if (r2 >= reach * reach) {
            if (touching_[p]) {
                touching_[p] = 0;
                shear_[p].setZero();
            }
            return;
        }
        const double r = std::sqrt(r2);
        ContactKinematics k;
        k.n = d / r;
        k.overlap = reach - r;
        k.Rstar = radius[i] * radius[j] / reach;
        const Vector3d armI = (radius[i] - 0.5 * k.overlap) * k.n, armJ = -(radius[j] - 0.5 * k.overlap) * k.n;
        k.mstar = 1.0 / (inverseMassAt(in, i, x[i] + armI, k.n) + inverseMassAt(in, j, x[j] + armJ, k.n));
        k.vRel = (v[j] + omega[j].cross(armJ)) - (v[i] + omega[i].cross(armI));
        k.omegaRel = omega[i] - omega[j];
        const ContactLoad load = hertzMindlin(pair_, k, shear_[p], dt);
        fresh_[p] = touching_[p] ? 0 : 1;
        touching_[p] = 1;
        shear_[p] = load.shear;
        force_[p] = load.force;
        torqueI_[p] = armI.cross(load.tangentialForce) + load.rollingTorque;
        torqueJ_[p] = armJ.cross(-load.tangentialForce) - load.rollingTorque;
        deepest.record(k.overlap, i, false);
    });

    // 2. Sphere-wall pairs (the wall is body j: infinite radius and mass, moving with its velocity).
    const std::size_t W = c.wallSphere().size();
    forEach(W, serialSpheres, [&](std::size_t w) {
        const int i = c.wallSphere()[w];
        double distance = 0.0;
        const PlaneWall wall = c.wallPlane(w, x[i], in.walls, distance);
        const double overlap = radius[i] - distance;
        // A centre beyond the mesh wall has left the domain: no contact (the nozzle boundary counts it lost).
        if (overlap <= 0.0 || (c.isMeshWall(w) && distance < 0.0)) {
            wallTouching_[w] = 0;
            wallShear_[w].setZero();
            wallLoad_[w].setZero();
            wallTorque_[w].setZero();
            return;
        }
        ContactKinematics k;
        k.n = -wall.normal;
        k.overlap = overlap;
        k.Rstar = radius[i];
        const Vector3d arm = (radius[i] - 0.5 * overlap) * k.n;
        k.mstar = 1.0 / inverseMassAt(in, i, x[i] + arm, k.n);
        k.vRel = wall.velocity - (v[i] + omega[i].cross(arm));
        k.omegaRel = omega[i];
        const ContactLoad load = hertzMindlin(wall_, k, wallShear_[w], dt);
        wallTouching_[w] = 1;
        wallShear_[w] = load.shear;
        wallLoad_[w] = load.force;
        wallTorque_[w] = arm.cross(load.tangentialForce) + load.rollingTorque;
        deepest.record(overlap, i, true);
    });
    largest_ = deepest.result();
    runLargestOverlap_ = std::max(runLargestOverlap_, largest_.overlap);
    const double d = 2.0 * (x.empty() ? 0.0 : radius[0]);
    if (largest_.overlap > maxOverlap_ * d)
        throw ContactFailure{in.fiber[static_cast<std::size_t>(largest_.sphere)],
                             largest_.wall ? "walls (overlap)" : "contacts (overlap)",
                             "overlap " + foam::formatNumber(largest_.overlap / d) + " sphere diameters at sphere " +
                                 std::to_string(largest_.sphere) + " exceeds contacts/maxOverlap " +
                                 foam::formatNumber(maxOverlap_) +
                                 " (the bound the time step was planned for): raise contacts/youngsModulus for smaller "
                                 "overlaps, or contacts/maxOverlap (a smaller auto deltaT)"};
}

std::string HertzMindlinLaw::summary(double sphereDiameter) const
{
    std::ostringstream s;
    s << "contacts/model hertzMindlin, largest overlap " << runLargestOverlap_ / sphereDiameter
      << " sphere diameters (limit contacts/maxOverlap " << maxOverlap_ << ")";
    return s.str();
}

template <class Self, class IO> void HertzMindlinLaw::lawFields(Self& self, const IO& io)
{
    io("shear", self.shear_);
    io("wallShear", self.wallShear_);
    self.keptPairs_.fields("keptPairs", io);
    self.keptWalls_.fields("keptWalls", io);
    io("runLargestOverlap", self.runLargestOverlap_);
}

void HertzMindlinLaw::saveLaw(StateWriter& out) const { lawFields(*this, StateSaver(out, "hertzMindlin/")); }

void HertzMindlinLaw::loadLaw(const StateReader& in, const ContactCandidates& c)
{
    lawFields(*this, StateLoader(in, "hertzMindlin/"));
    if (!keptPairs_.consistent() || !keptWalls_.consistent()) in.fail("the carried contact histories do not fit together");
    if (c.built() && (shear_.size() != c.pairCount() || wallShear_.size() != c.wallSphere().size()))
        in.fail("the tangential springs do not fit the candidate lists");
}

} // namespace fnz::dem
