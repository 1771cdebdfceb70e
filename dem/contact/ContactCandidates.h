// The candidates every contact law works on: sphere pairs of different fibers within the Verlet skin
// (NeighborList, periodic images by minimum image) and sphere-wall pairs within the skin of a plane wall
// or of the nozzle's mesh wall (a triangulated patch whose closest point and normal act as the local
// plane of the contact). Tracks when the lists are stale, discounting the flow's own (affine) motion.
// Ref: Allen & Tildesley, Computer Simulation of Liquids, 5.3; dem/README.md, "Contacts and walls".
#pragma once

#include "Domain.h"
#include "NeighborList.h"
#include "PlaneWall.h"
#include "StateArchive.h"
#include "WallSurface.h"

#include <Eigen/Core>

#include <array>
#include <span>
#include <vector>

namespace fnz::mesh {
class WallSurface;
}

namespace fnz::dem {

// What made the lists stale (ContactCandidates::staleCause): no lists for these spheres (first build, a
// reordering, spheres the lists were not told of); a sphere come near the mesh wall; the spheres' motion
// relative to the flow (the bound's 2 e part larger than its strain part); the flow's strain since the build
// (the strain part larger: the smaller of the two bounds' strain parts, see staleAfter).
enum class StaleCause { unbuilt, meshWall, motion, strain };
inline constexpr int staleCauseCount = 4;

// The flow's strain over a stretch of time, two ways (dimensionless): the integral of a bound of |L|
// (how far two points' separation vector can turn and stretch) and of a bound of -lambda_min(D) (how far
// their distance can shrink; at most the first, half of it in simple shear). Flow::gradientBound,
// shrinkBound.
struct FlowStrain {
    double gradient = 0.0;
    double shrink = 0.0;
};

class ContactCandidates {
public:
    // skin: m; contacts: sphere pairs wanted; walls: number of plane walls; simpleShear: the flow is simple
    // shear v_x = gammaDot z (the affine motion changes separations only along x); meshWall: the nozzle's
    // wall patch (at rest) or nullptr, it must outlive this object.
    ContactCandidates(const Domain& domain, double skin, bool contacts, std::size_t walls, bool simpleShear,
                      const mesh::WallSurface* meshWall = nullptr);

    // The affine part of the motion over the coming step: fluid velocity u at the spheres, the step's strain.
    void advanceAffine(std::span<const Eigen::Vector3d> u, FlowStrain step, double dt);
    // True when a pair outside the lists could touch, by two bounds that must both fail (either alone keeps
    // every pair of spheres i, j listed that can come within a_i + a_j). With e the largest displacement
    // since the build minus the affine one (e* the largest e seen at any step since), g and h the strains
    // (FlowStrain) since the build:
    // - displacement: 2 e + g (2 a_max + 4 e) > skin (simple shear: two spheres' affine motions differ by
    //   g times their z separation along x, which changes by the non-affine motion only; a sampled field:
    //   the separation itself grows by at most 1/(1 - g), so g (...)/(1 - g));
    // - distance: 2 e + 2 e* g + h (2 a_max + skin) > skin (or h >= 1): s = r - (E_j - E_i), the separation
    //   less the non-affine displacements, changes by u(x_j) - u(x_i) = Lbar r at each step (Lbar the mean
    //   of L on the segment), so |s| shrinks at most at h's rate times |s| plus g's times 2 e*, from at least
    //   a_i + a_j + skin for an unlisted pair; |r| >= |s| - 2 e. dem/README.md, "Contacts and walls".
    // Or when a sphere that was no mesh-wall candidate has moved (affine motion included) within half the
    // skin of the wall.
    // (Mesh wall: spheres that have moved their wall budget are queried again, see staleAfter.)
    bool stale(std::span<const Eigen::Vector3d> x) { return staleAfter(x, {}, {}, {}); }
    // Whether the lists would be stale after the spheres moved on by `move` (per sphere, m), of which the
    // flow's own motion is `flowMove`, with the step's strain (empty spans: no motion).
    bool staleAfter(std::span<const Eigen::Vector3d> x, std::span<const Eigen::Vector3d> move,
                    std::span<const Eigen::Vector3d> flowMove, FlowStrain step);
    // Why the last verdict of stale()/staleAfter() that said stale did so.
    StaleCause staleCause() const { return staleCause_; }
    // New lists at positions x, with the base skin or (skin > 0) a larger one until the next rebuild.
    // `ring`: each sphere's ring index along its fiber, for self-contact (setSelfContact; empty: none).
    void rebuild(std::span<const Eigen::Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                 std::span<const PlaneWall> walls, double skin = 0.0, std::span<const int> ring = {});
    // Spheres appended since the lists were built (fibers entering; indices xBuild.size() .. x.size()) join
    // the lists without a rebuild: their pairs and wall candidates at their positions (the pairs judged
    // against the listed spheres' reference positions, see the .cpp). Nothing if a rebuild is due.
    void addSpheres(std::span<const Eigen::Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                    std::span<const PlaneWall> walls, std::span<const int> ring = {});
    // Spheres the lists know (those appended since are not candidates until addSpheres or a rebuild).
    std::size_t listedSpheres() const { return xBuild_.size(); }
    // Pairs of one fiber whose rings are at least `gap` apart are candidates too (0: none; elastic fibers).
    void setSelfContact(int gap) { list_.setSelfContact(gap); }
    // Whether pairs of one fiber can be candidates (self-contact on); without it every pair is of two fibers.
    bool selfContact() const { return list_.selfContactGap() > 0; }
    // The skin that keeps lists built now valid over a step moving the spheres by at most `nonAffine` (m)
    // relative to the flow with the step's strain; and the largest skin minimum images allow (m).
    double skinFor(double nonAffine, FlowStrain step) const;
    double largestSkin() const { return largestSkin_; }
    // After spheres were removed or reordered (oldToNew[k]: new index of old sphere k, -1: gone): removal
    // that keeps the others' order drops the gone spheres' candidates and renumbers the rest (the lists stay
    // valid); a reordering, or lists not built, leaves a rebuild due (the per-sphere wall queries follow).
    void remap(const std::vector<int>& oldToNew);

    const PairList& pairs() const { return list_.pairs(); }
    // Bytes of the neighbour list, the wall candidates and the staleness references.
    std::size_t memoryBytes() const;
    std::size_t pairCount() const { return contacts_ ? list_.pairs().size() : 0; }
    // Sphere-wall candidates, sorted by (sphere, wall); per-sphere ranges wallStart()[k] .. wallStart()[k + 1].
    // Wall index w < planeWallCount() is a plane wall, w >= planeWallCount() a face of the mesh wall: a sphere
    // near two faces meeting at an angle (the barrel's corner with the cone) gets one candidate for each.
    const std::vector<int>& wallSphere() const { return wallSphere_; }
    const std::vector<int>& wallIndex() const { return wallIndex_; }
    const std::vector<int>& wallStart() const { return wallStart_; }
    std::size_t planeWallCount() const { return wallCount_; }
    bool isMeshWall(std::size_t candidate) const
    {
        return meshWall_ && static_cast<std::size_t>(wallIndex_[candidate]) >= wallCount_;
    }
    // The wall of candidate w at sphere centre x as a plane (normal into the fluid) and the signed distance
    // of x from it (mesh wall: negative when the centre is beyond the wall), m.
    PlaneWall wallPlane(std::size_t candidate, const Eigen::Vector3d& x, std::span<const PlaneWall> walls,
                        double& distance) const;
    double skin() const { return skin_; }
    double baseSkin() const { return baseSkin_; }
    const NeighborList& neighbors() const { return list_; }
    // Frees the neighbour search's scratch until the next build (NeighborList::releaseScratch).
    void releaseScratch() { list_.releaseScratch(); }
    bool built() const { return !xBuild_.empty(); }

    // Checkpoints: lists and the staleness state, exactly.
    void saveState(StateWriter& out) const;
    void loadState(const StateReader& in);

private:
    template <class Self, class IO> static void stateFields(Self& self, const IO& io);
    // Wall candidates of spheres [first, x.size()), appended (wallStart_ extended).
    void addWallCandidates(std::span<const Eigen::Vector3d> x, std::span<const double> radius, std::span<const PlaneWall> walls,
                           std::size_t first);
    // The mesh wall as a local plane at the closest point to x.
    PlaneWall meshWallPlane(const Eigen::Vector3d& x, double& distance) const;
    // The mesh wall's faces within `reach` of x, one plane per direction (closest first, at most 3), and the
    // signed distances of x from them.
    std::vector<PlaneWall> meshWallFaces(const Eigen::Vector3d& x, double reach, std::vector<double>& distances) const;

    bool contacts_ = false;
    std::size_t wallCount_ = 0;
    const mesh::WallSurface* meshWall_ = nullptr;
    std::vector<Eigen::Vector3d> meshNormal_; // unit outward normal of each wall triangle
    std::vector<std::array<bool, 3>> openEdges_; // per triangle: edge (v_e, v_e+1) used by no other triangle
    std::vector<unsigned char> openVertex_;      // per wall point: on an open edge
    bool beyondWall(const mesh::WallSurface::Hit& hit, const Eigen::Vector3d& x) const;
    double baseSkin_ = 0.0, skin_ = 0.0; // the scene's skin, and that of the current lists (m)
    double largestSkin_ = 0.0;
    NeighborList list_;
    std::vector<int> wallSphere_, wallIndex_, wallStart_;
    // Per mesh-wall candidate: the plane's normal at the build (which of a sphere's faces it is), zero for a
    // sphere with one face (its closest point is the plane).
    std::vector<Eigen::Vector3d> wallReference_;
    // Per sphere: where its mesh-wall distance was last queried and that distance (< 0: unknown), and
    // whether it is a mesh-wall candidate. A sphere that moved less than distance - radius - skin since
    // cannot be one: no query.
    std::vector<Eigen::Vector3d> wallQueryX_;
    std::vector<double> wallQueryD_;
    std::vector<unsigned char> nearMesh_;
    std::vector<double> radius_;          // sphere radii at the build (for the mesh-wall staleness test)
    std::vector<Eigen::Vector3d> xBuild_; // positions at the last rebuild (empty: rebuild due)
    std::vector<Eigen::Vector3d> affine_; // the flow's displacement of each sphere since then
    double strain_ = 0.0;        // FlowStrain::gradient since the build
    double shrink_ = 0.0;        // FlowStrain::shrink since the build
    double largestMotion_ = 0.0; // e*: the largest non-affine displacement at a step since the build (m)
    double aMax_ = 0.0;
    StaleCause staleCause_ = StaleCause::unbuilt;
    bool affineTracked_ = false; // simple shear or a sampled field
    bool shearExact_ = false;    // simple shear
};

} // namespace fnz::dem
