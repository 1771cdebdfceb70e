#include "ContactCandidates.h"

#include "Parallel.h"
#include "ParticleStore.h"
#include "WallSurface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace fnz::dem {

using Eigen::Vector3d;

ContactCandidates::ContactCandidates(const Domain& domain, double skin, bool contacts, std::size_t walls, bool simpleShear,
                                     const mesh::WallSurface* meshWall)
    : contacts_(contacts), wallCount_(walls), meshWall_(meshWall), baseSkin_(skin), skin_(skin), list_(domain, skin),
      affineTracked_(simpleShear || meshWall != nullptr), shearExact_(simpleShear)
{
    // Minimum images stay unique while the cutoff 2 a + skin is below the half periodic lengths minus a
    // fiber (the scene checks the base skin: a fiber length plus two cutoffs fit in the box).
    largestSkin_ = std::numeric_limits<double>::infinity();
    if (domain.periodic)
        for (int a = 0; a < 2; ++a) largestSkin_ = std::min(largestSkin_, std::max(skin, 0.25 * (domain.hi[a] - domain.lo[a])));
    if (!meshWall_) return;
    const mesh::WallTriangles& t = meshWall_->triangles();
    for (const auto& tri : t.triangles) {
        const Vector3d n = (t.points[tri[1]] - t.points[tri[0]]).cross(t.points[tri[2]] - t.points[tri[0]]);
        meshNormal_.push_back(n.normalized());
    }
    // Open edges: used by one wall triangle only (the rims where the wall meets the inlet and the outlet).
    std::map<std::pair<int, int>, int> uses;
    for (const auto& tri : t.triangles)
        for (int e = 0; e < 3; ++e) ++uses[std::minmax(tri[e], tri[(e + 1) % 3])];
    openEdges_.resize(t.triangles.size());
    openVertex_.assign(t.points.size(), 0);
    for (std::size_t k = 0; k < t.triangles.size(); ++k)
        for (int e = 0; e < 3; ++e) {
            const int a = t.triangles[k][e], b = t.triangles[k][(e + 1) % 3];
            openEdges_[k][e] = uses[std::minmax(a, b)] == 1;
            if (openEdges_[k][e]) openVertex_[static_cast<std::size_t>(a)] = openVertex_[static_cast<std::size_t>(b)] = 1;
        }
}

bool ContactCandidates::beyondWall(const mesh::WallSurface::Hit& hit, const Vector3d& x) const
{
    // Beyond the wall: on the outer side of the closest triangle's plane, unless the closest point is on
    // an open edge (a sphere past the outlet's rim is outside the domain, not inside the wall).
    const std::size_t k = static_cast<std::size_t>(hit.triangle);
    if ((x - hit.point).dot(meshNormal_[k]) <= 0.0) return false;
    const mesh::WallTriangles& t = meshWall_->triangles();
    for (int e = 0; e < 3; ++e) {
        const int ia = t.triangles[k][e];
        const Vector3d a = t.points[ia], b = t.points[t.triangles[k][(e + 1) % 3]];
        const Vector3d ab = b - a;
        const double tol = 1e-9 * ab.norm();
        // The closest point at a vertex on an open edge (of this triangle or another), or on an open edge.
        if (openVertex_[static_cast<std::size_t>(ia)] && (hit.point - a).norm() <= tol) return false;
        if (!openEdges_[k][e]) continue;
        const double s = std::clamp((hit.point - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        if ((a + s * ab - hit.point).norm() <= tol) return false;
    }
    return true;
}

PlaneWall ContactCandidates::meshWallPlane(const Vector3d& x, double& distance) const
{
    const mesh::WallSurface::Hit hit = meshWall_->closest(x);
    const Vector3d outward = meshNormal_[static_cast<std::size_t>(hit.triangle)];
    PlaneWall plane;
    plane.point = hit.point;
    // Closest points on edges and corners give the direction to the centre; on (or beyond) the wall the
    // facet normal decides the side.
    const Vector3d d = x - hit.point;
    const bool beyond = beyondWall(hit, x);
    plane.normal = hit.distance > 0.0 && !beyond ? Vector3d(d / hit.distance) : Vector3d(-outward);
    distance = beyond ? -hit.distance : hit.distance;
    return plane;
}

namespace {

// Faces of the mesh wall whose normals differ by more than this angle are separate contacts of a sphere.
const double faceAngleCosine = std::cos(25.0 * 3.14159265358979323846 / 180.0);
constexpr int maxFacesPerSphere = 3;

} // namespace

std::vector<PlaneWall> ContactCandidates::meshWallFaces(const Vector3d& x, double reach, std::vector<double>& distances) const
{
    // Every triangle within reach as a local plane (closest first), one per direction.
    thread_local std::vector<mesh::WallSurface::Hit> hits;
    meshWall_->within(x, reach, hits);
    std::sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) {
        return a.distance < b.distance || (a.distance == b.distance && a.triangle < b.triangle);
    });
    std::vector<PlaneWall> faces;
    distances.clear();
    for (const auto& hit : hits) {
        const Vector3d outward = meshNormal_[static_cast<std::size_t>(hit.triangle)];
        const Vector3d d = x - hit.point;
        const bool beyond = beyondWall(hit, x);
        PlaneWall plane;
        plane.point = hit.point;
        plane.normal = hit.distance > 0.0 && !beyond ? Vector3d(d / hit.distance) : Vector3d(-outward);
        bool known = false;
        for (const PlaneWall& f : faces) known = known || f.normal.dot(plane.normal) > faceAngleCosine;
        if (known) continue;
        faces.push_back(plane);
        distances.push_back(beyond ? -hit.distance : hit.distance);
        if (faces.size() == maxFacesPerSphere) break;
    }
    return faces;
}

PlaneWall ContactCandidates::wallPlane(std::size_t w, const Vector3d& x, std::span<const PlaneWall> walls,
                                       double& distance) const
{
    if (isMeshWall(w)) {
        const Vector3d& reference = wallReference_[w];
        if (reference.isZero()) return meshWallPlane(x, distance);
        // The face of the sphere's candidate: the nearest plane facing as it did at the build.
        std::vector<double> d;
        const std::size_t k = static_cast<std::size_t>(wallSphere_[w]);
        const std::vector<PlaneWall> faces = meshWallFaces(x, radius_[k] + 2.0 * skin_, d);
        std::size_t best = faces.size();
        for (std::size_t f = 0; f < faces.size(); ++f)
            if (faces[f].normal.dot(reference) > faceAngleCosine && (best == faces.size() || d[f] < d[best])) best = f;
        if (best == faces.size()) return meshWallPlane(x, distance);
        distance = d[best];
        return faces[best];
    }
    const PlaneWall& wall = walls[static_cast<std::size_t>(wallIndex_[w])];
    distance = (x - wall.point).dot(wall.normal);
    return wall;
}

void ContactCandidates::advanceAffine(std::span<const Vector3d> u, FlowStrain step, double dt)
{
    if (!affineTracked_ || affine_.size() != u.size()) return;
    strain_ += std::abs(step.gradient);
    shrink_ += std::abs(step.shrink);
    forEach(u.size(), serialSpheres, [&](std::size_t k) { affine_[k] += u[k] * dt; });
}

bool ContactCandidates::staleAfter(std::span<const Vector3d> x, std::span<const Vector3d> move,
                                   std::span<const Vector3d> flowMove, FlowStrain step)
{
    if (x.size() != xBuild_.size() || xBuild_.empty()) {
        staleCause_ = StaleCause::unbuilt;
        return true;
    }
    const bool moving = !move.empty();
    const bool mesh = meshWall_ != nullptr;
    // A sphere that is no mesh-wall candidate and has moved its budget (distance - radius - skin/2 at its last
    // query) may have come near the wall: its distance is queried again there. Still at least a skin away,
    // it stays no candidate with a new budget (distance is 1-Lipschitz in position, so the test holds from
    // any query point); nearer, the lists are stale. Spheres gliding along the wall (the capillary) thus
    // cost a query, not a rebuild.
    const auto at = [&](std::size_t k) { return moving ? Vector3d(x[k] + move[k]) : x[k]; };
    const auto budgetSpent = [&](std::size_t k) {
        const double budget = wallQueryD_[k] - radius_[k] - 0.5 * skin_;
        return budget <= 0.0 || (at(k) - wallQueryX_[k]).squaredNorm() >= budget * budget;
    };
    // In one pass over the spheres: whether one came near the mesh wall, and the largest squared non-affine
    // displacement.
    const auto [nearWall, e2] = parallelPick(
        x.size(), serialSpheres, std::pair{false, 0.0},
        [&](std::size_t k) {
            bool near = false;
            if (mesh && !nearMesh_[k] && budgetSpent(k)) {
                double distance = 0.0;
                meshWallPlane(at(k), distance);
                wallQueryX_[k] = at(k);
                wallQueryD_[k] = std::max(distance, 0.0);
                near = distance - radius_[k] < skin_;
            }
            const Vector3d affine = moving && !flowMove.empty() ? Vector3d(affine_[k] + flowMove[k]) : affine_[k];
            return std::pair{near, (at(k) - xBuild_[k] - affine).squaredNorm()};
        },
        [](const std::pair<bool, double>& a, const std::pair<bool, double>& b) {
            return std::pair{a.first || b.first, std::max(a.second, b.second)};
        });
    if (nearWall) {
        staleCause_ = StaleCause::meshWall;
        return true;
    }
    const double e = std::sqrt(e2), g = strain_ + step.gradient, h = shrink_ + step.shrink;
    if (!moving) largestMotion_ = std::max(largestMotion_, e);
    const double eStar = std::max(largestMotion_, e);
    // Both bounds are 2 e plus a strain part (header): the lists are stale when the smaller exceeds the skin.
    constexpr double never = std::numeric_limits<double>::infinity();
    const double displacement = shearExact_ ? g * (2.0 * aMax_ + 4.0 * e)
                                : g < 1.0   ? g * (2.0 * aMax_ + 4.0 * e) / (1.0 - g)
                                            : never;
    const double distance = h < 1.0 ? 2.0 * eStar * g + h * (2.0 * aMax_ + skin_) : never;
    const double strainPart = std::min(displacement, distance), motion = 2.0 * e;
    const bool stale = motion + strainPart > skin_;
    if (stale) staleCause_ = strainPart > motion ? StaleCause::strain : StaleCause::motion;
    return stale;
}

double ContactCandidates::skinFor(double nonAffine, FlowStrain step) const
{
    // The smaller skin of the two bounds of staleAfter for lists built now (e = e* = nonAffine), a quarter more.
    const double g = std::min(step.gradient, 0.5), h = std::min(step.shrink, 0.5), n = nonAffine;
    const double displacement = 2.0 * n + g * (2.0 * aMax_ + 4.0 * n) / (1.0 - g);
    const double distance = (2.0 * n * (1.0 + g) + 2.0 * aMax_ * h) / (1.0 - h);
    return std::max(baseSkin_, 1.25 * std::min(displacement, distance));
}

void ContactCandidates::rebuild(std::span<const Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                                std::span<const PlaneWall> walls, double skin, std::span<const int> ring)
{
    skin_ = skin > 0.0 ? skin : baseSkin_;
    xBuild_.assign(x.begin(), x.end());
    affine_.assign(x.size(), Vector3d::Zero());
    radius_.assign(radius.begin(), radius.end());
    strain_ = 0.0;
    shrink_ = 0.0;
    largestMotion_ = 0.0;
    aMax_ = radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
    if (contacts_) list_.build(x, radius, fiber, skin_, ring);

    // Sphere-wall candidates: spheres within the skin of a wall.
    wallSphere_.clear();
    wallIndex_.clear();
    wallReference_.clear();
    wallStart_.assign(1, 0);
    addWallCandidates(x, radius, walls, 0);
}

void ContactCandidates::addWallCandidates(std::span<const Vector3d> x, std::span<const double> radius,
                                          std::span<const PlaneWall> walls, std::size_t first)
{
    // Spheres [first, n) in order after those listed: their wall candidates are appended.
    const std::size_t n = x.size();
    wallStart_.resize(n + 1, static_cast<int>(wallSphere_.size()));
    if (meshWall_) {
        wallQueryX_.resize(n, Vector3d::Zero());
        wallQueryD_.resize(n, -1.0);
        nearMesh_.resize(n, 0);
        const auto query = [&](std::size_t k) {
            const double budget = wallQueryD_[k] - radius[k] - skin_;
            if (wallQueryD_[k] >= 0.0 && budget > 0.0 && (x[k] - wallQueryX_[k]).squaredNorm() < budget * budget) {
                nearMesh_[k] = 0;
                return;
            }
            double distance = 0.0;
            meshWallPlane(x[k], distance);
            wallQueryX_[k] = x[k];
            wallQueryD_[k] = std::max(distance, 0.0);
            nearMesh_[k] = distance - radius[k] < skin_ ? 1 : 0;
        };
        if (worthParallel(n - first, serialSpheres)) {
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 256) // the queries' cost varies with the distance to the wall
#endif
            for (std::size_t k = first; k < n; ++k) query(k);
        } else {
            for (std::size_t k = first; k < n; ++k) query(k);
        }
    }
    for (std::size_t k = first; k < n; ++k) {
        for (std::size_t w = 0; w < walls.size(); ++w)
            if (walls[w].overlap(x[k], radius[k]) > -skin_) {
                wallSphere_.push_back(static_cast<int>(k));
                wallIndex_.push_back(static_cast<int>(w));
                wallReference_.push_back(Vector3d::Zero());
            }
        if (meshWall_ && nearMesh_[k]) {
            std::vector<double> distances;
            const std::vector<PlaneWall> faces = meshWallFaces(x[k], radius[k] + skin_, distances);
            for (std::size_t f = 0; f < std::max<std::size_t>(faces.size(), 1); ++f) {
                wallSphere_.push_back(static_cast<int>(k));
                wallIndex_.push_back(static_cast<int>(wallCount_ + f));
                wallReference_.push_back(faces.size() > 1 ? faces[f].normal : Vector3d(Vector3d::Zero()));
            }
        }
        wallStart_[k + 1] = static_cast<int>(wallSphere_.size());
    }
}

std::size_t ContactCandidates::memoryBytes() const
{
    return list_.memoryBytes() + capacityBytes(meshNormal_, openEdges_, openVertex_, wallSphere_, wallIndex_, wallStart_,
                                               wallReference_, wallQueryX_, wallQueryD_, nearMesh_, radius_, xBuild_, affine_);
}

void ContactCandidates::addSpheres(std::span<const Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                                   std::span<const PlaneWall> walls, std::span<const int> ring)
{
    // A pair of a new sphere k and a listed sphere j is judged at k's position and at j's reference
    // position xBuild_j + affine_j (where j would be had it moved with the flow since the build): the
    // staleness test bounds every pair's approach from such reference positions (the new sphere's being
    // its own, with no affine or non-affine motion yet), so pairs farther apart than the cutoff there
    // cannot touch before the test asks for a rebuild, as at a build. Strain since the build only
    // over-counts the new pairs' (the test stays conservative).
    const std::size_t first = xBuild_.size(), n = x.size();
    if (!built() || first >= n) return;
    for (std::size_t k = first; k < n; ++k) aMax_ = std::max(aMax_, radius[k]);
    if (contacts_) {
        std::vector<Vector3d> reference(x.begin(), x.end());
        for (std::size_t j = 0; j < first; ++j) reference[j] = xBuild_[j] + affine_[j];
        list_.addSpheres(reference, radius, fiber, first, ring);
    }
    xBuild_.insert(xBuild_.end(), x.begin() + static_cast<std::ptrdiff_t>(first), x.end());
    affine_.resize(n, Vector3d::Zero());
    radius_.insert(radius_.end(), radius.begin() + static_cast<std::ptrdiff_t>(first), radius.end());
    addWallCandidates(x, radius, walls, first);
}

void ContactCandidates::remap(const std::vector<int>& oldToNew)
{
    const std::size_t n = remappedCount(oldToNew);
    // Removal keeps the order of the spheres that stay: their lists stay valid (a pair's approach is
    // bounded from its two spheres' reference positions, whatever the others do), renumbered.
    bool compaction = built() && oldToNew.size() == xBuild_.size();
    for (std::size_t k = 0, next = 0; compaction && k < oldToNew.size(); ++k)
        if (oldToNew[k] >= 0) compaction = static_cast<std::size_t>(oldToNew[k]) == next++;
    if (!compaction) {
        xBuild_.clear(); // reordered: the next stale() asks for a rebuild
        remapArray(wallQueryX_, oldToNew, n, Vector3d(Vector3d::Zero()));
        remapArray(wallQueryD_, oldToNew, n, -1.0);
        remapArray(nearMesh_, oldToNew, n, static_cast<unsigned char>(1));
        return;
    }
    if (contacts_) list_.removeSpheres(oldToNew, n);
    remapArray(xBuild_, oldToNew, n, Vector3d(Vector3d::Zero()));
    remapArray(affine_, oldToNew, n, Vector3d(Vector3d::Zero()));
    remapArray(radius_, oldToNew, n, 0.0);
    if (meshWall_) {
        remapArray(wallQueryX_, oldToNew, n, Vector3d(Vector3d::Zero()));
        remapArray(wallQueryD_, oldToNew, n, -1.0);
        remapArray(nearMesh_, oldToNew, n, static_cast<unsigned char>(1));
    }
    std::size_t out = 0;
    wallStart_.assign(n + 1, 0);
    for (std::size_t w = 0; w < wallSphere_.size(); ++w) {
        const int k = oldToNew[static_cast<std::size_t>(wallSphere_[w])];
        if (k < 0) continue;
        wallSphere_[out] = k;
        wallIndex_[out] = wallIndex_[w];
        wallReference_[out] = wallReference_[w];
        ++out;
        ++wallStart_[static_cast<std::size_t>(k) + 1];
    }
    wallSphere_.resize(out);
    wallIndex_.resize(out);
    wallReference_.resize(out);
    std::partial_sum(wallStart_.begin(), wallStart_.end(), wallStart_.begin());
}

template <class Self, class IO> void ContactCandidates::stateFields(Self& self, const IO& io)
{
    io("wallSphere", self.wallSphere_);
    io("wallIndex", self.wallIndex_);
    io("wallStart", self.wallStart_);
    io("wallReference", self.wallReference_);
    io("wallQueryX", self.wallQueryX_);
    io("wallQueryD", self.wallQueryD_);
    io("nearMesh", self.nearMesh_);
    io("radius", self.radius_);
    io("xBuild", self.xBuild_);
    io("affine", self.affine_);
    io("strain", self.strain_);
    io("aMax", self.aMax_);
    io("skin", self.skin_);
}

void ContactCandidates::saveState(StateWriter& out) const
{
    stateFields(*this, StateSaver(out, "candidates/"));
    out.putValue("candidates/shrink", shrink_);
    out.putValue("candidates/largestMotion", largestMotion_);
    list_.saveState(out);
}

void ContactCandidates::loadState(const StateReader& in)
{
    stateFields(*this, StateLoader(in, "candidates/"));
    // Checkpoints from before the distance bound (2026-12-21) lack its state: shrink 1 leaves the
    // displacement bound alone in charge until the next build.
    shrink_ = 1.0;
    largestMotion_ = 0.0;
    if (in.has("candidates/shrink")) in.getValue("candidates/shrink", shrink_);
    if (in.has("candidates/largestMotion")) in.getValue("candidates/largestMotion", largestMotion_);
    if (!(shrink_ >= 0.0) || !(largestMotion_ >= 0.0) || !std::isfinite(shrink_) || !std::isfinite(largestMotion_))
        in.fail("entries 'candidates/shrink' and 'candidates/largestMotion' must be finite and not negative");
    list_.loadState(in);
    const std::size_t n = xBuild_.size();
    if (n == 0) return; // a rebuild is due
    const PairList& p = list_.pairs();
    bool ok = affine_.size() == n && radius_.size() == n && p.j.size() == p.i.size() &&
              p.shift.size() == (list_.periodic() ? p.i.size() : 0) &&
              wallStart_.size() == n + 1 && wallIndex_.size() == wallSphere_.size();
    for (std::size_t k = 0; ok && k < p.size(); ++k)
        ok = p.i[k] >= 0 && p.j[k] >= 0 && static_cast<std::size_t>(std::max(p.i[k], p.j[k])) < n;
    for (std::size_t w = 0; ok && w < wallSphere_.size(); ++w)
        ok = wallSphere_[w] >= 0 && static_cast<std::size_t>(wallSphere_[w]) < n && wallIndex_[w] >= 0 &&
             static_cast<std::size_t>(wallIndex_[w]) < wallCount_ + (meshWall_ ? maxFacesPerSphere : 0);
    ok = ok && wallReference_.size() == wallSphere_.size();
    if (meshWall_) ok = ok && wallQueryX_.size() == n && wallQueryD_.size() == n && nearMesh_.size() == n;
    // Offsets: per-sphere ranges that start at 0, never decrease and end at their list's length; incident
    // pair indices inside the pair list (found by the checkpoint fuzz harness: a step read out of bounds).
    const auto ranges = [](const std::vector<int>& start, std::size_t length) {
        if (start.empty() || start.front() != 0 || static_cast<std::size_t>(start.back()) != length) return false;
        return std::is_sorted(start.begin(), start.end());
    };
    ok = ok && ranges(wallStart_, wallSphere_.size());
    if (ok && p.size() > 0) {
        ok = p.incidentStart.size() == n + 1 && ranges(p.incidentStart, p.incident.size());
        for (std::size_t e = 0; ok && e < p.incident.size(); ++e)
            ok = p.incident[e] >= 0 && static_cast<std::size_t>(p.incident[e]) < p.size();
    }
    if (!ok) in.fail("the contact candidate lists do not fit together");
}

} // namespace fnz::dem
