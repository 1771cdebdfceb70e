// Verlet neighbour list of sphere pairs of different fibers, built through a cell list with cells of at
// least the cutoff 2 a_max + skin (the owner rebuilds it once a sphere has moved more than skin/2);
// periodic images by minimum image. Ref: Allen & Tildesley, Computer Simulation of Liquids, 5.3.
#pragma once

#include "Domain.h"
#include "MemoryUse.h"
#include "StateArchive.h"

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

namespace fnz::dem {

// Candidate pairs i < j (global sphere indices), sorted by (i, j), with the lattice vector to add to
// x_j - x_i (the periodic image of j nearest to i; stored only in periodic domains, empty otherwise: 24 B per
// pair, ~140 B per sphere of a dense nozzle). `incident` lists, for each sphere k, the pairs it
// belongs to: incident[incidentStart[k] .. incidentStart[k + 1]), in increasing pair order.
struct PairList {
    std::vector<int> i, j;
    std::vector<Eigen::Vector3d> shift;
    std::vector<int> incidentStart, incident;

    std::size_t size() const { return i.size(); }
    Eigen::Vector3d shiftOf(std::size_t p) const { return shift.empty() ? Eigen::Vector3d::Zero() : shift[p]; }
    static std::uint64_t key(int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }
};

class NeighborList {
public:
    // skin: m. The scene guarantees periodic box lengths above two cutoffs (minimum image is unique).
    NeighborList(const Domain& domain, double skin);

    // Pairs of different fibers; with `ring` (each sphere's ring index along its fiber) and a self-contact
    // gap (setSelfContact), also pairs of one fiber whose rings are at least that gap apart.
    void build(std::span<const Eigen::Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
               std::span<const int> ring = {});
    // The same with another skin (m) from now on.
    void build(std::span<const Eigen::Vector3d> x, std::span<const double> radius, std::span<const int> fiber, double skin,
               std::span<const int> ring = {})
    {
        skin_ = skin;
        build(x, radius, fiber, ring);
    }
    // Self-contact of bending fibers: pairs of one fiber whose ring indices differ by at least `gap` (0: none).
    void setSelfContact(int gap) { selfGap_ = gap; }
    int selfContactGap() const { return selfGap_; }
    // Spheres [first, x.size()) were appended (fibers entering): their pairs with every sphere, judged at
    // the positions x (for the spheres listed before, the owner's reference positions: see
    // ContactCandidates::addSpheres), merged into the (i, j) order. The cells are not kept for it: the
    // spheres are searched in the bounding box of the new ones.
    void addSpheres(std::span<const Eigen::Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                    std::size_t first, std::span<const int> ring = {});
    // Spheres removed (oldToNew[k]: new index of old sphere k, -1: gone; the kept ones keep their order, so
    // the (i, j) order holds): their pairs go, the others are renumbered; `count` spheres remain.
    void removeSpheres(const std::vector<int>& oldToNew, std::size_t count);

    const PairList& pairs() const { return pairs_; }
    bool periodic() const { return domain_.periodic; } // pairs carry their lattice vectors
    double skin() const { return skin_; }
    long builds() const { return builds_; }
    // Bytes of the pairs, their incidence and the cell-list scratch (while released: the most it held).
    std::size_t memoryBytes() const
    {
        return capacityBytes(pairs_.i, pairs_.j, pairs_.shift, pairs_.incidentStart, pairs_.incident) +
               std::max(scratchBytes(), releasedScratch_);
    }
    // Frees the cell-list scratch (~120 B per sphere; the next build allocates it again): for the owner to call
    // before it makes copies of the state for output, so that they do not add to the run's peak memory.
    void releaseScratch();
    // Checkpoints: the pairs of the last build (Engine::saveState).
    void saveState(StateWriter& out) const;
    void loadState(const StateReader& in);

private:
    // The checkpointed members, for saveState (Self const) and loadState.
    template <class Self, class IO> static void stateFields(Self& self, const IO& io);
    // Spheres of fibers fa and fb are no pair when of one fiber, unless self-contact (`self`) and their rings
    // ra, rb are at least selfGap_ apart: the rule of build() and addSpheres().
    bool sameFiberSkipped(int fa, int fb, bool self, int ra, int rb) const
    {
        return fa == fb && (!self || std::abs(ra - rb) < selfGap_);
    }
    // Whether spheres a and b (either order) are a candidate pair by fiber and ring, and if so within the
    // cutoff: then the lattice vector of b's nearest image is in shift.
    bool candidate(std::span<const Eigen::Vector3d> x, std::span<const double> radius, std::span<const int> fiber,
                   std::span<const int> ring, std::size_t a, std::size_t b, Eigen::Vector3d& shift) const;
    // incidentStart and incident of the pairs, for n spheres.
    void index(std::size_t n);
    Domain domain_;
    double skin_ = 0.0;
    PairList pairs_;
    long builds_ = 0;
    // Cell-list scratch, kept between builds (unless released).
    std::vector<int> cellOf_, cellStart_, cellSpheres_;
    std::vector<Eigen::Vector3d> cellX_; // positions, radii and fibers in cell order
    std::vector<double> cellRadius_;
    std::vector<int> cellFiber_, cellRing_;
    std::size_t releasedScratch_ = 0; // the most bytes the scratch held when released
    std::size_t scratchBytes() const
    {
        return capacityBytes(cellOf_, cellStart_, cellSpheres_, cellX_, cellRadius_, cellFiber_, cellRing_);
    }
    int selfGap_ = 0;
};

} // namespace fnz::dem
