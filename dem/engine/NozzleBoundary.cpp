#include "NozzleBoundary.h"

#include "FoamFlow.h"
#include "Seeding.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

namespace fnz::dem {

using Eigen::Vector3d;

namespace {

// Placement attempts per inflow fiber and step; a fiber not placed is owed to the next step.
constexpr int inflowAttempts = 100;
// The inflow's random numbers differ from the initial seeding's (same fibers/seed).
constexpr unsigned long inflowStream = 0x9e3779b97f4a7c15ul;

} // namespace

double fiberBending(const ParticleStore& store, int n)
{
    const FiberArrays& f = store.fibers;
    const int first = f.firstSphere[n], m = f.spheresPerRing[n], rings = f.sphereCount[n] / m;
    auto ring = [&](int r) {
        Vector3d c = Vector3d::Zero();
        for (int k = 0; k < m; ++k) c += store.spheres.x[first + r * m + k];
        return Vector3d(c / m);
    };
    double worst = 0.0;
    for (int r = 1; r + 1 < rings; ++r) {
        const Vector3d a = ring(r) - ring(r - 1), b = ring(r + 1) - ring(r);
        worst = std::max(worst, std::atan2(a.cross(b).norm(), a.dot(b)));
    }
    return worst;
}

NozzleBoundary::NozzleBoundary(const Engine& engine) : rng_(engine.scene().fibers.seeding.seed ^ inflowStream)
{
    const SceneParams& sc = engine.scene();
    balance_.inserted = static_cast<long>(engine.store().fibers.size());
    balance_.inside = balance_.inserted;
    const FoamField& field = *sc.flow.foam();
    const SeedingParams& sp = sc.fibers.seeding;
    if (!sp.inflow) return;
    const FiberLayout& l = sc.fibers.layout;
    const NozzleRegion region = nozzleRegion(field, sp);
    radius_ = region.radius;
    slabHi_ = region.zMax;
    slabLo_ = std::max(region.zMin, region.zMax - (l.length() + l.sphereDiameter));
    rate_ = sp.volumeFraction * field.geometry().inletFlowRate / fiberEnvelopeVolume(l);
    axialSpeed_ = std::abs(sampleFlowAt(sc.flow, 0.0, Vector3d(0.0, 0.0, 0.5 * (slabLo_ + slabHi_))).u.z());
}

void NozzleBoundary::update(Engine& engine, std::vector<ExitRecord>& exits)
{
    const auto start = std::chrono::steady_clock::now();
    struct Timed {
        Engine& engine;
        std::chrono::steady_clock::time_point start;
        ~Timed() { engine.addBoundaryTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()); }
    } timed{engine, start};
    const ParticleStore& s = engine.store();
    const FiberArrays& f = s.fibers;
    const double zOut = engine.scene().flow.foam()->geometry().zOutlet;
    const std::vector<unsigned char>& outside = engine.outsideSpheres();
    std::vector<int> gone;
    std::vector<int> lostNow;
    FiberContactFields contact;
    for (std::size_t n = 0; n < f.size(); ++n) {
        const int i = static_cast<int>(n);
        if (f.centroid[n].z() < zOut) {
            if (contact.wallForce.empty()) contact = engine.fiberContactFields();
            ExitRecord e;
            e.time = engine.time();
            e.fiber = f.id[n];
            e.centroid = f.centroid[n];
            e.p = f.p[n];
            e.bending = fiberBending(s, i);
            e.contacts = f.contactEvents[n];
            e.maxContactForce = f.maxContactForce[n];
            e.wallForce = contact.wallForce.empty() ? 0.0 : contact.wallForce[n];
            for (int b = f.firstBond[n]; b < f.firstBond[n] + f.bondCount[n]; ++b) e.brokenBonds += s.bonds.broken[b];
            exits.push_back(e);
            gone.push_back(i);
            ++balance_.exited;
            continue;
        }
        for (int k = f.firstSphere[n]; k < f.firstSphere[n] + f.sphereCount[n]; ++k)
            if (outside[static_cast<std::size_t>(k)]) {
                lostNow.push_back(i);
                gone.push_back(i);
                ++balance_.lost;
                break;
            }
    }
    const bool stop = !lostNow.empty() && static_cast<double>(balance_.lost) >
                                              engine.scene().physics.lostTolerance * static_cast<double>(balance_.inserted);
    std::ostringstream report;
    if (stop) {
        const int n = lostNow.front();
        report << "step " << engine.stepIndex() << " (t = " << engine.time() << " s), fiber " << f.id[n]
               << ", term 'walls (sphere left the mesh)': a sphere centre of the fiber (centroid at ("
               << f.centroid[n].transpose() << ") m) is outside the mesh above the outlet; " << balance_.lost << " of "
               << balance_.inserted << " inserted fibers lost, more than physics/lostTolerance "
               << engine.scene().physics.lostTolerance << " (walls off, too large a deltaT or too soft contacts/wall)";
    }
    if (!gone.empty()) engine.removeFibers(gone);
    balance_.inside = static_cast<long>(engine.store().fibers.size());
    if (stop) throw NumericalError(report.str());
    if (rate_ > 0.0) insertInflow(engine);
    engine.listInsertedSpheres(); // before a checkpoint: the lists it stores are those the next step uses
    balance_.inside = static_cast<long>(engine.store().fibers.size());
}

void NozzleBoundary::insertInflow(Engine& engine)
{
    due_ += rate_ * engine.deltaT();
    if (static_cast<double>(inflowInserted_) + 1.0 > due_) return;
    const SceneParams& sc = engine.scene();
    const FoamField& field = *sc.flow.foam();
    const FiberLayout& l = sc.fibers.layout;
    const std::vector<Vector3d> offsets = l.sphereOffsets();
    const double a = 0.5 * l.sphereDiameter, contact = seedingContactDistance(l);
    // Spheres already near the slab.
    Domain box;
    box.box = true;
    box.lo = Vector3d(-radius_, -radius_, slabLo_ - l.length());
    box.hi = Vector3d(radius_, radius_, slabHi_ + l.length());
    SphereGrid grid(box, contact, engine.store().spheres.x);
    std::vector<Vector3d> trial(offsets.size());
    while (static_cast<double>(inflowInserted_) + 1.0 <= due_) {
        bool placed = false;
        for (int attempt = 0; attempt < inflowAttempts && !placed; ++attempt) {
            const Eigen::Quaterniond q = randomAttitude(rng_);
            const double r = radius_ * std::sqrt(uniform01(rng_)), phi = 2.0 * std::numbers::pi * uniform01(rng_);
            const Vector3d c(r * std::cos(phi), r * std::sin(phi), slabLo_ + (slabHi_ - slabLo_) * uniform01(rng_));
            // Flux weighting: fibers enter where the fluid does, at the local axial speed.
            const double uz = std::abs(sampleFlowAt(sc.flow, engine.time(), c).u.z());
            if (uniform01(rng_) * axialSpeed_ > uz) continue;
            // The slab bounds the centroid only, as in seedFibersInNozzle (no bias against axial fibers).
            bool ok = true;
            for (std::size_t k = 0; k < offsets.size() && ok; ++k) {
                trial[k] = c + q * offsets[k];
                ok = grid.clear(trial[k], contact) && admittedInNozzle(field, trial[k], a);
            }
            if (!ok) continue;
            engine.insertFiber(c, q);
            for (const Vector3d& x : trial) grid.insert(x);
            placed = true;
        }
        if (!placed) return; // owed to the next step (the slab is momentarily full)
        ++inflowInserted_;
        ++balance_.inserted;
    }
}

} // namespace fnz::dem
