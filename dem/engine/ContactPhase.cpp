#include "ContactPhase.h"

#include "Parallel.h"
#include "WallSurface.h"

#include <algorithm>
#include <numeric>

namespace fnz::dem {

using Eigen::Vector3d;

ContactPhase::ContactPhase(const ContactSettings& settings, const Domain& domain, double sphereDiameter, bool contacts,
                           std::size_t walls, bool simpleShear, const mesh::WallSurface* meshWall)
    : pair_(contactParams(settings.fiber, settings.fiber)), wallParams_(contactParams(settings.fiber, settings.wall)),
      contactsOn_(contacts), wallCount_(walls), meshWall_(meshWall), skin_(settings.skin * sphereDiameter),
      list_(domain, settings.skin * sphereDiameter), simpleShear_(simpleShear || meshWall != nullptr),
      shearExact_(simpleShear)
{
    if (!meshWall_) return;
    const mesh::WallTriangles& t = meshWall_->triangles();
    for (const auto& tri : t.triangles) {
        const Vector3d n = (t.points[tri[1]] - t.points[tri[0]]).cross(t.points[tri[2]] - t.points[tri[0]]);
        meshNormal_.push_back(n.normalized());
    }
}

PlaneWall ContactPhase::meshWallPlane(const Vector3d& x, double& distance) const
{
    const mesh::WallSurface::Hit hit = meshWall_->closest(x);
    const Vector3d outward = meshNormal_[static_cast<std::size_t>(hit.triangle)];
    PlaneWall plane;
    plane.point = hit.point;
    // Closest points on edges and corners give the direction to the centre; on (or beyond) the wall the
    // facet normal decides the side.
    const Vector3d d = x - hit.point;
    const bool beyond = d.dot(outward) > 0.0;
    plane.normal = hit.distance > 0.0 && !beyond ? Vector3d(d / hit.distance) : Vector3d(-outward);
    distance = beyond ? -hit.distance : hit.distance;
    return plane;
}

void ContactPhase::advanceAffine(std::span<const Vector3d> u, double shearRate, double dt)
{
    if (!simpleShear_ || affine_.size() != u.size()) return;
    strain_ += std::abs(shearRate) * dt;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (u.size() >= serialSpheres)
#endif
    for (std::size_t k = 0; k < u.size(); ++k) affine_[k] += u[k] * dt;
}

bool ContactPhase::stale(std::span<const Vector3d> x) const
{
    if (x.size() != xBuild_.size() || xBuild_.empty()) return true;
    double e2 = 0.0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(max : e2) if (x.size() >= serialSpheres)
#endif
    for (std::size_t k = 0; k < x.size(); ++k) e2 = std::max(e2, (x[k] - xBuild_[k] - affine_[k]).squaredNorm());
    const double e = std::sqrt(e2);
    if (shearExact_) return 2.0 * e + strain_ * (2.0 * aMax_ + 4.0 * e) > skin_;
    // A sampled field: the pair's separation itself grows with the affine motion, by at most the factor
    // 1/(1 - g) while g < 1.
    return strain_ >= 1.0 || 2.0 * e + strain_ * (2.0 * aMax_ + 4.0 * e) / (1.0 - strain_) > skin_;
}

namespace {

// Carries tangential springs of touching pairs from sorted (key, shear) arrays into a new sorted list.
template <class KeyOf>
void carryOver(const std::vector<std::uint64_t>& keys, const std::vector<Vector3d>& shear, std::size_t count,
               KeyOf keyOf, std::vector<Vector3d>& newShear, std::vector<unsigned char>& touching)
{
    newShear.assign(count, Vector3d::Zero());
    touching.assign(count, 0);
    std::size_t at = 0;
    for (std::size_t p = 0; p < count && at < keys.size(); ++p) {
        const std::uint64_t k = keyOf(p);
        while (at < keys.size() && keys[at] < k) ++at;
        if (at < keys.size() && keys[at] == k) {
            newShear[p] = shear[at];
            touching[p] = 1;
        }
    }
}

} // namespace

void ContactPhase::rebuild(std::span<const Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                           std::span<const PlaneWall> walls)
{
    // Keep the springs of touching pairs, keyed by their spheres (remap() has already done so).
    if (!carried_) {
        keptKeys_.clear();
        keptShear_.clear();
        keptWallKeys_.clear();
        keptWallShear_.clear();
        const PairList& old = list_.pairs();
        for (std::size_t p = 0; p < touching_.size(); ++p)
            if (touching_[p]) {
                keptKeys_.push_back(PairList::key(old.i[p], old.j[p]));
                keptShear_.push_back(shear_[p]);
            }
        for (std::size_t w = 0; w < wallSphere_.size(); ++w)
            if (wallTouching_[w]) {
                keptWallKeys_.push_back(PairList::key(wallSphere_[w], wallIndex_[w]));
                keptWallShear_.push_back(wallShear_[w]);
            }
    }
    carried_ = false;
    xBuild_.assign(x.begin(), x.end());
    affine_.assign(x.size(), Vector3d::Zero());
    strain_ = 0.0;
    aMax_ = radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
    const std::size_t n = x.size();

    if (contactsOn_) list_.build(x, radius, fiber);
    const PairList& pl = list_.pairs();
    const std::size_t P = contactsOn_ ? pl.size() : 0;
    carryOver(keptKeys_, keptShear_, P, [&](std::size_t p) { return PairList::key(pl.i[p], pl.j[p]); }, shear_, touching_);
    force_.assign(P, Vector3d::Zero());
    torqueI_.assign(P, Vector3d::Zero());
    torqueJ_.assign(P, Vector3d::Zero());
    fresh_.assign(P, 0);

    // Sphere-wall candidates: spheres within the skin of a wall.
    wallSphere_.clear();
    wallIndex_.clear();
    wallStart_.assign(n + 1, 0);
    std::vector<unsigned char> nearMesh(meshWall_ ? n : 0, 0);
    if (meshWall_) {
        wallQueryX_.resize(n, Vector3d::Zero());
        wallQueryD_.resize(n, -1.0);
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 256) if (n >= serialSpheres)
#endif
        for (std::size_t k = 0; k < n; ++k) {
            const double budget = wallQueryD_[k] - radius[k] - skin_;
            if (wallQueryD_[k] >= 0.0 && budget > 0.0 && (x[k] - wallQueryX_[k]).squaredNorm() < budget * budget) continue;
            double distance = 0.0;
            meshWallPlane(x[k], distance);
            wallQueryX_[k] = x[k];
            wallQueryD_[k] = std::max(distance, 0.0);
            nearMesh[k] = distance - radius[k] < skin_ ? 1 : 0;
        }
    }
    for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t w = 0; w < walls.size(); ++w)
            if (walls[w].overlap(x[k], radius[k]) > -skin_) {
                wallSphere_.push_back(static_cast<int>(k));
                wallIndex_.push_back(static_cast<int>(w));
            }
        if (meshWall_ && nearMesh[k]) {
            wallSphere_.push_back(static_cast<int>(k));
            wallIndex_.push_back(static_cast<int>(wallCount_));
        }
        wallStart_[k + 1] = static_cast<int>(wallSphere_.size());
    }
    carryOver(keptWallKeys_, keptWallShear_, wallSphere_.size(),
              [&](std::size_t w) { return PairList::key(wallSphere_[w], wallIndex_[w]); }, wallShear_, wallTouching_);
    wallLoad_.assign(wallSphere_.size(), Vector3d::Zero());
    wallTorque_.assign(wallSphere_.size(), Vector3d::Zero());
    keptKeys_.clear();
    keptShear_.clear();
    keptWallKeys_.clear();
    keptWallShear_.clear();

    contacts_.assign(n, 0);
    newContacts_.assign(n, 0);
    maxForce_.assign(n, 0.0);
    wallForce_.assign(n, Vector3d::Zero());
}

void ContactPhase::remap(const std::vector<int>& oldToNew)
{
    auto carry = [&](auto sphereA, auto sphereB, std::size_t count, const std::vector<unsigned char>& touching,
                     const std::vector<Vector3d>& shear, bool secondIsSphere, std::vector<std::uint64_t>& keys,
                     std::vector<Vector3d>& kept) {
        std::vector<std::pair<std::uint64_t, Vector3d>> entries;
        for (std::size_t p = 0; p < count; ++p) {
            if (!touching[p]) continue;
            const int a = oldToNew[sphereA(p)];
            const int b = secondIsSphere ? oldToNew[sphereB(p)] : sphereB(p);
            if (a < 0 || b < 0) continue;
            entries.emplace_back(secondIsSphere ? PairList::key(std::min(a, b), std::max(a, b)) : PairList::key(a, b),
                                 shear[p]);
        }
        std::sort(entries.begin(), entries.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
        keys.clear();
        kept.clear();
        for (const auto& [k, s] : entries) {
            keys.push_back(k);
            kept.push_back(s);
        }
    };
    const PairList& pl = list_.pairs();
    carry([&](std::size_t p) { return pl.i[p]; }, [&](std::size_t p) { return pl.j[p]; }, touching_.size(), touching_,
          shear_, true, keptKeys_, keptShear_);
    carry([&](std::size_t w) { return wallSphere_[w]; }, [&](std::size_t w) { return wallIndex_[w]; }, wallSphere_.size(),
          wallTouching_, wallShear_, false, keptWallKeys_, keptWallShear_);
    carried_ = true;
    xBuild_.clear(); // the next stale() asks for a rebuild
    // Per-sphere results of the last compute follow their spheres (new spheres get none).
    auto follow = [&](auto& v, auto fill) {
        std::size_t n = 0;
        for (int k : oldToNew) n = std::max(n, static_cast<std::size_t>(k + 1));
        std::remove_reference_t<decltype(v)> out(n, fill);
        for (std::size_t k = 0; k < oldToNew.size() && k < v.size(); ++k)
            if (oldToNew[k] >= 0) out[static_cast<std::size_t>(oldToNew[k])] = v[k];
        v.swap(out);
    };
    follow(contacts_, 0);
    follow(newContacts_, 0);
    follow(maxForce_, 0.0);
    follow(wallForce_, Vector3d(Vector3d::Zero()));
    follow(wallQueryX_, Vector3d(Vector3d::Zero()));
    follow(wallQueryD_, -1.0);
}

void ContactPhase::compute(std::span<const Vector3d> x, std::span<const double> radius, std::span<const Vector3d> v,
                           std::span<const Vector3d> omega, std::span<const double> mass,
                           std::span<const PlaneWall> walls, double dt, std::span<Vector3d> F, std::span<Vector3d> T)
{
    const PairList& pl = list_.pairs();
    const std::size_t P = contactsOn_ ? pl.size() : 0;
    const int threads = threadCount();
    std::vector<OverlapRecord> deepest(static_cast<std::size_t>(threads));
    auto record = [&](double overlap, int sphere, bool wall) {
        OverlapRecord& r = deepest[static_cast<std::size_t>(threadIndex())];
        if (overlap > r.overlap || (overlap == r.overlap && sphere < r.sphere)) r = {overlap, sphere, wall};
    };

    // 1. Sphere pairs: loads on i (j gets the opposite force) and torques on both.
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (P >= serialSpheres)
#endif
    for (std::size_t p = 0; p < P; ++p) {
        const int i = pl.i[p], j = pl.j[p];
        const Vector3d d = x[j] - x[i] + pl.shift[p];
        const double reach = radius[i] + radius[j];
        const double r2 = d.squaredNorm();
        if (r2 >= reach * reach) {
            // A pair that was not touching already has no spring and is not fresh (rebuild, remap and
            // this loop keep that so): only a release writes.
            if (touching_[p]) {
                touching_[p] = 0;
                fresh_[p] = 0;
                shear_[p].setZero();
            }
            continue;
        }
        const double r = std::sqrt(r2);
        ContactKinematics k;
        k.n = d / r;
        k.overlap = reach - r;
        k.Rstar = radius[i] * radius[j] / reach;
        k.mstar = mass[i] * mass[j] / (mass[i] + mass[j]);
        const Vector3d armI = (radius[i] - 0.5 * k.overlap) * k.n, armJ = -(radius[j] - 0.5 * k.overlap) * k.n;
        k.vRel = (v[j] + omega[j].cross(armJ)) - (v[i] + omega[i].cross(armI));
        k.omegaRel = omega[i] - omega[j];
        const ContactLoad load = hertzMindlin(pair_, k, shear_[p], dt);
        fresh_[p] = touching_[p] ? 0 : 1;
        touching_[p] = 1;
        shear_[p] = load.shear;
        force_[p] = load.force;
        torqueI_[p] = armI.cross(load.tangentialForce) + load.rollingTorque;
        torqueJ_[p] = armJ.cross(-load.tangentialForce) - load.rollingTorque;
        record(k.overlap, i, false);
    }

    // 2. Sphere-wall pairs (the wall is body j: infinite radius and mass, moving with its velocity).
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (wallSphere_.size() >= serialSpheres)
#endif
    for (std::size_t w = 0; w < wallSphere_.size(); ++w) {
        const int i = wallSphere_[w];
        double distance = 0.0;
        const bool mesh = static_cast<std::size_t>(wallIndex_[w]) == wallCount_ && meshWall_;
        const PlaneWall wall = mesh ? meshWallPlane(x[i], distance) : walls[static_cast<std::size_t>(wallIndex_[w])];
        const double overlap = mesh ? radius[i] - distance : wall.overlap(x[i], radius[i]);
        // A centre beyond the mesh wall has left the domain: no contact (the nozzle boundary counts it lost).
        if (overlap <= 0.0 || (mesh && distance < 0.0)) {
            wallTouching_[w] = 0;
            wallShear_[w].setZero();
            wallLoad_[w].setZero();
            wallTorque_[w].setZero();
            continue;
        }
        ContactKinematics k;
        k.n = -wall.normal;
        k.overlap = overlap;
        k.Rstar = radius[i];
        k.mstar = mass[i];
        const Vector3d arm = (radius[i] - 0.5 * overlap) * k.n;
        k.vRel = wall.velocity - (v[i] + omega[i].cross(arm));
        k.omegaRel = omega[i];
        const ContactLoad load = hertzMindlin(wallParams_, k, wallShear_[w], dt);
        wallTouching_[w] = 1;
        wallShear_[w] = load.shear;
        wallLoad_[w] = load.force;
        wallTorque_[w] = arm.cross(load.tangentialForce) + load.rollingTorque;
        record(overlap, i, true);
    }

    // 3. Per sphere, in a fixed order: its pairs (increasing pair index), then its walls.
    const std::size_t n = x.size();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (n >= serialSpheres)
#endif
    for (std::size_t kk = 0; kk < n; ++kk) {
        const int k = static_cast<int>(kk);
        Vector3d f = Vector3d::Zero(), t = Vector3d::Zero();
        int touching = 0, fresh = 0;
        double biggest = 0.0;
        if (P > 0)
            for (int e = pl.incidentStart[kk]; e < pl.incidentStart[kk + 1]; ++e) {
                const int p = pl.incident[e];
                if (!touching_[p]) continue;
                ++touching;
                fresh += fresh_[p];
                biggest = std::max(biggest, force_[p].norm());
                if (pl.i[p] == k) {
                    f += force_[p];
                    t += torqueI_[p];
                } else {
                    f -= force_[p];
                    t += torqueJ_[p];
                }
            }
        Vector3d fw = Vector3d::Zero();
        for (int w = wallStart_[kk]; w < wallStart_[kk + 1]; ++w) {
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
    }

    largest_ = OverlapRecord{};
    for (const OverlapRecord& r : deepest)
        if (r.overlap > largest_.overlap || (r.overlap == largest_.overlap && r.sphere >= 0 && r.sphere < largest_.sphere))
            largest_ = r;
    touchingPairs_ = 0;
    for (unsigned char t : touching_) touchingPairs_ += t;
    touchingWalls_ = 0;
    for (unsigned char t : wallTouching_) touchingWalls_ += t;
}

} // namespace fnz::dem
