// Contact loads of a scene: Hertz-Mindlin between spheres of different fibers (candidates from the
// Verlet list) and between spheres and walls: planes, or a triangulated mesh wall whose closest point and
// normal act as the local plane of the sphere-plane contact (one contact per sphere with the mesh wall). Tangential histories live in flat arrays keyed by
// the sphere pair (no per-contact objects), carried over at every rebuild; per-sphere loads are gathered
// in a fixed order, so results do not depend on the thread count. Ref: DESIGN.md 4 (contacts and walls).
#pragma once

#include "HertzMindlin.h"
#include "NeighborList.h"
#include "PlaneWall.h"
#include "SceneParams.h"
#include "StateArchive.h"

#include <Eigen/Core>

#include <span>
#include <vector>

namespace fnz::mesh {
class WallSurface;
}

namespace fnz::dem {

// Largest overlap of the last evaluation and where it was (sphere index, -1 without contact).
struct OverlapRecord {
    double overlap = 0.0; // m
    int sphere = -1;
    bool wall = false;
};

class ContactPhase {
public:
    // sphereDiameter scales the skin; contacts: sphere-sphere contacts on; walls: the scene's plane walls;
    // simpleShear: the flow's own (affine) motion does not age the lists (below): simple shear v_x = gammaDot z,
    // or a sampled field whose gradient is bounded by the rate given to advanceAffine.
    // meshWall: the nozzle's wall patch (at rest), or nullptr; it must outlive the phase.
    ContactPhase(const ContactSettings& settings, const Domain& domain, double sphereDiameter, bool contacts,
                 std::size_t walls, bool simpleShear, const mesh::WallSurface* meshWall = nullptr);

    // The affine part of the motion over the coming step: fluid velocity u at the spheres, shear rate.
    void advanceAffine(std::span<const Eigen::Vector3d> u, double shearRate, double dt);
    // True when a pair outside the lists could touch: with e the largest displacement since the build
    // minus the affine one (the flow's own motion) and g the shear strain since then, when
    // 2 e + g (2 a_max + 4 e) exceeds the skin. In simple shear two spheres' affine motions differ by
    // g times their z separation along x, and that separation changes only by the non-affine motion, so
    // a pair that comes into contact was never more than 2 a_max + 4 e apart in z. Without simple shear
    // the affine part is zero and this is the classic 2 e > skin. In a sampled field the fluid displacements
    // of two spheres differ by at most g = integral of max |L| dt times their separation, which is bounded
    // the same way (the rate given is that bound).
    bool stale(std::span<const Eigen::Vector3d> x) const;
    // New candidate lists (sphere pairs, sphere-wall pairs within the skin); histories carried over.
    void rebuild(std::span<const Eigen::Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                 std::span<const PlaneWall> walls);
    // Loads F, T (overwritten) on every sphere at positions x. v, omega: sphere velocities (for damping
    // and the tangential springs, which advance by dt); mass: the mass each sphere brings into m*.
    void compute(std::span<const Eigen::Vector3d> x, std::span<const double> radius,
                 std::span<const Eigen::Vector3d> v, std::span<const Eigen::Vector3d> omega,
                 std::span<const double> mass, std::span<const PlaneWall> walls, double dt,
                 std::span<Eigen::Vector3d> F, std::span<Eigen::Vector3d> T);
    // After spheres were removed or reordered: oldToNew[k] is the new index of old sphere k (-1: gone).
    // Histories follow their spheres; the next step rebuilds the lists.
    void remap(const std::vector<int>& oldToNew);
    // Checkpoints: lists, histories and the staleness state, exactly (Engine::saveState).
    void saveState(StateWriter& out) const;
    void loadState(const StateReader& in);

    // Per-sphere results of the last compute: touching sphere-sphere contacts, those new this step, the
    // largest pair force (N) and the summed wall force.
    const std::vector<int>& sphereContacts() const { return contacts_; }
    const std::vector<int>& sphereNewContacts() const { return newContacts_; }
    const std::vector<double>& sphereMaxForce() const { return maxForce_; }
    const std::vector<Eigen::Vector3d>& sphereWallForce() const { return wallForce_; }
    OverlapRecord largestOverlap() const { return largest_; }
    long touchingPairs() const { return touchingPairs_; }
    long wallContacts() const { return touchingWalls_; }
    const NeighborList& neighbors() const { return list_; }
    const ContactParams& pairParams() const { return pair_; }
    const ContactParams& wallParams() const { return wallParams_; }

private:
    // The checkpointed members, for saveState (Self const) and loadState.
    template <class Self, class IO> static void stateFields(Self& self, const IO& io);
    ContactParams pair_, wallParams_;
    // The mesh wall as a local plane at the closest point to x (normal into the fluid; a centre beyond the
    // wall gets the overlap a + distance).
    PlaneWall meshWallPlane(const Eigen::Vector3d& x, double& distance) const;

    bool contactsOn_ = false;
    std::size_t wallCount_ = 0;
    const mesh::WallSurface* meshWall_ = nullptr; // wall index wallCount_ in the sphere-wall pairs
    std::vector<Eigen::Vector3d> meshNormal_;     // unit outward normal of each wall triangle
    // Per sphere: where its distance to the mesh wall was last queried and that distance (< 0: unknown). A
    // sphere that has moved less than distance - radius - skin since cannot be a wall candidate: no query.
    std::vector<Eigen::Vector3d> wallQueryX_;
    std::vector<double> wallQueryD_;
    double skin_ = 0.0;
    NeighborList list_;
    // Sphere pairs, parallel to list_.pairs(): tangential spring, touching flag, loads of the last compute.
    std::vector<Eigen::Vector3d> shear_, force_, torqueI_, torqueJ_;
    std::vector<unsigned char> touching_, fresh_;
    // Sphere-wall pairs sorted by (sphere, wall), per-sphere ranges in wallStart_.
    std::vector<int> wallSphere_, wallIndex_, wallStart_;
    std::vector<Eigen::Vector3d> wallShear_, wallLoad_, wallTorque_;
    std::vector<unsigned char> wallTouching_;
    // Histories of the previous lists while they are carried over (keys sorted).
    std::vector<std::uint64_t> keptKeys_, keptWallKeys_;
    std::vector<Eigen::Vector3d> keptShear_, keptWallShear_;
    std::vector<int> contacts_, newContacts_;
    std::vector<double> maxForce_;
    std::vector<Eigen::Vector3d> wallForce_;
    OverlapRecord largest_;
    long touchingPairs_ = 0, touchingWalls_ = 0;
    std::vector<Eigen::Vector3d> xBuild_; // positions at the last rebuild (empty: rebuild due)
    std::vector<Eigen::Vector3d> affine_; // the flow's displacement of each sphere since then
    double strain_ = 0.0;                 // shear strain since then
    double aMax_ = 0.0;
    bool simpleShear_ = false;            // the affine motion is tracked (simple shear or a sampled field)
    bool shearExact_ = false;             // simple shear: the separation changes by the non-affine motion only
    bool carried_ = false;                // kept* hold the histories (set by remap)
};

} // namespace fnz::dem
