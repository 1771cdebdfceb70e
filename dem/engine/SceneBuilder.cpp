#include "SceneBuilder.h"

#include "Dictionary.h"
#include "FoamFlow.h"
#include "InputError.h"
#include "Parallel.h"

#include <cmath>
#include <numbers>
#include <vector>

namespace fnz::dem {

using Eigen::Quaterniond;
using Eigen::Vector3d;

FiberTemplate fiberTemplate(const SceneParams& scene)
{
    const FiberParams& fp = scene.fibers;
    const FiberLayout& layout = fp.layout;
    FiberTemplate t;
    t.offsets = layout.sphereOffsets();
    if (fp.model == FiberModel::elastic)
        t.bonds = fp.bondType == BondType::truss ? layout.trussPairs() : layout.bondPairs();
    t.spheresPerRing = layout.spheresPerRing();
    t.radius = 0.5 * layout.sphereDiameter;
    t.mass = fp.density * 4.0 / 3.0 * std::numbers::pi * t.radius * t.radius * t.radius;
    t.material = fp.bondMaterial;
    t.bondRadius = fp.bondRadius;
    t.truss = fp.bondType == BondType::truss;
    return t;
}

namespace {

// The entry that places fiber n of the scene's placements (the single-fiber form names fibers/centre).
std::string placementEntry(const SceneParams& scene, std::size_t n)
{
    const std::vector<FiberPlacement>& p = scene.fibers.placements;
    const bool single = p.size() == 1 && p[0].name == "fiber0";
    return single ? std::string("fibers/centre") : "fibers/placement/" + p[n].name + "/centre";
}

// Placed fibers must start where the run can carry them: inside the plane walls and (with contacts) not
// overlapping each other, each by no more than contacts/maxOverlap (the bound the time step is planned for).
void checkPlacements(const SceneParams& scene, const ParticleStore& s)
{
    const SphereArrays& sp = s.spheres;
    auto fail = [&](int fiber, const std::string& what) {
        throw InputError(locate(scene.file.string(), 0, "entry '" + placementEntry(scene, static_cast<std::size_t>(fiber)) + "': " + what));
    };
    const Domain& d = scene.domain;
    // A wall, like a fiber, may be overlapped by up to contacts/maxOverlap (a sphere exactly touching a wall
    // must pass whatever the round-off).
    const double wallLimit = scene.contacts.maxOverlap * scene.fibers.layout.sphereDiameter;
    if (d.box && d.walls)
        for (std::size_t k = 0; k < sp.size(); ++k)
            if (sp.x[k].z() - sp.radius[k] < d.lo.z() - wallLimit || sp.x[k].z() + sp.radius[k] > d.hi.z() + wallLimit)
                fail(sp.fiber[k], "a sphere of the fiber reaches z = " + foam::formatNumber(sp.x[k].z()) + " +- " +
                                      foam::formatNumber(sp.radius[k]) + " m, outside the walls of the domain box (z from " +
                                      foam::formatNumber(d.lo.z()) + " to " + foam::formatNumber(d.hi.z()) +
                                      " m, domain/min and domain/max; contacts/maxOverlap " +
                                      foam::formatNumber(scene.contacts.maxOverlap) + " of a sphere diameter is admitted)");
    if (!scene.physics.contacts) return;
    const double limit = scene.contacts.maxOverlap * scene.fibers.layout.sphereDiameter;
    for (std::size_t i = 0; i < sp.size(); ++i)
        for (std::size_t j = i + 1; j < sp.size(); ++j) {
            if (sp.fiber[i] == sp.fiber[j]) continue;
            const double overlap = sp.radius[i] + sp.radius[j] - d.minimumImage(sp.x[j] - sp.x[i]).norm();
            if (overlap > limit)
                fail(sp.fiber[j], "the fiber overlaps the one placed by '" + placementEntry(scene, static_cast<std::size_t>(sp.fiber[i])) +
                                      "' by " + foam::formatNumber(overlap / scene.fibers.layout.sphereDiameter) +
                                      " sphere diameters, more than contacts/maxOverlap " +
                                      foam::formatNumber(scene.contacts.maxOverlap) + ": place the fibers apart");
        }
}

} // namespace

ParticleStore buildStore(const SceneParams& scene, SeedingResult* seeding)
{
    const FiberTemplate t = fiberTemplate(scene);
    ParticleStore s;
    s.bonds.truss = t.truss;
    const FoamField* foam = scene.flow.foam();
    if (scene.fibers.seeding.seeded()) {
        const SeedingResult seeded =
            foam ? seedFibersInNozzle(scene.fibers.layout, *foam, scene.fibers.seeding, scene.file.string())
                 : seedFibers(scene.fibers.layout, scene.domain, scene.fibers.seeding, scene.file.string());
        for (std::size_t n = 0; n < seeded.centre.size(); ++n) addFiber(s, t, seeded.centre[n], seeded.attitude[n]);
        if (seeding) *seeding = seeded;
    } else {
        for (const FiberPlacement& place : scene.fibers.placements) {
            const Quaterniond q = Quaterniond::FromTwoVectors(Vector3d::UnitZ(), place.direction).normalized();
            if (foam)
                for (const Vector3d& offset : t.offsets)
                    if (!foam->inside(place.centre + q * offset)) {
                        throw InputError(locate(scene.file.string(), 0,
                                                "entry '" + placementEntry(scene, s.fibers.size()) +
                                                    "': a sphere of the fiber at centre (" + foam::formatNumber(place.centre.x()) + " " +
                                                    foam::formatNumber(place.centre.y()) + " " + foam::formatNumber(place.centre.z()) +
                                                    ") is outside the mesh of the flow case " + foam->settings().caseDir.string()));
                    }
            addFiber(s, t, place.centre, q, place.velocity);
        }
        checkPlacements(scene, s);
    }
    updateFiberObservables(s, scene.fibers.bentTolerance);
    return s;
}

void updateFiberObservables(ParticleStore& s, double bentTolerance)
{
    const SphereArrays& sp = s.spheres;
    FiberArrays& f = s.fibers;
    parallelFor(f.size(), serialFibers, [&](std::size_t n) {
        const int first = f.firstSphere[n], count = f.sphereCount[n], m = f.spheresPerRing[n];
        const int rings = count / m;
        auto ringCentroid = [&](int ring) {
            Vector3d c = Vector3d::Zero();
            for (int k = 0; k < m; ++k) c += sp.x[first + ring * m + k];
            return Vector3d(c / m);
        };
        Vector3d c = Vector3d::Zero();
        for (int k = 0; k < count; ++k) c += sp.x[first + k];
        f.centroid[n] = c / count;
        const Vector3d a = ringCentroid(0), e = ringCentroid(rings - 1);
        f.p[n] = (e - a) / (e - a).norm();
        int state = 0;
        for (int k = f.firstBond[n]; k < f.firstBond[n] + f.bondCount[n]; ++k)
            if (s.bonds.broken[k]) state |= fiberBroken;
        // Pieces: runs of rings joined by an intact bond between consecutive rings (an intact fiber is one).
        // Bent: a ring centroid farther than bentTolerance x the piece's length off its end-to-end line, so
        // the pieces of a broken fiber drifting apart are no bending.
        std::vector<unsigned char> joined; // empty: all joined
        if (state & fiberBroken) {
            joined.assign(static_cast<std::size_t>(std::max(rings - 1, 0)), 0);
            for (int k = f.firstBond[n]; k < f.firstBond[n] + f.bondCount[n]; ++k) {
                if (s.bonds.broken[k]) continue;
                const int ri = (s.bonds.i[k] - first) / m, rj = (s.bonds.j[k] - first) / m;
                if (std::abs(ri - rj) == 1) joined[static_cast<std::size_t>(std::min(ri, rj))] = 1;
            }
        }
        for (int r0 = 0; r0 < rings;) {
            int r1 = r0;
            while (r1 + 1 < rings && (joined.empty() || joined[static_cast<std::size_t>(r1)])) ++r1;
            const Vector3d pa = ringCentroid(r0), pe = ringCentroid(r1);
            const double length = (pe - pa).norm();
            const Vector3d axis = length > 0.0 ? Vector3d((pe - pa) / length) : Vector3d::Zero();
            for (int ring = r0 + 1; ring < r1; ++ring) {
                const Vector3d d = ringCentroid(ring) - pa;
                if ((d - d.dot(axis) * axis).norm() > bentTolerance * length) state |= fiberBent;
            }
            r0 = r1 + 1;
        }
        f.state[n] = state;
    });
}

} // namespace fnz::dem
