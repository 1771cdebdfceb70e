// Seeding of a suspension: fibers at uniformly random positions and orientations, added one by one without
// overlap (random sequential addition), or a regular lattice of fibers aligned with z; in a box domain or
// in the barrel of an OpenFOAM nozzle mesh; reproducible from the seed.
// Ref: Feder (1980) random sequential adsorption; Evans (1993) RSA review.
#pragma once

#include "Domain.h"
#include "FiberLayout.h"
#include "SceneParams.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace fnz::dem {

class FoamField;

struct SeedingResult {
    std::vector<Eigen::Vector3d> centre;
    std::vector<Eigen::Quaterniond> attitude;
    double volumeFraction = 0.0; // reached: fibers x envelope volume pi/4 D^2 L / region volume
    double regionVolume = 0.0;   // m3
    long attempts = 0;
};

// Envelope volume pi/4 D^2 L of one fiber (the definition fiberPost uses for volume fractions), m3.
double fiberEnvelopeVolume(const FiberLayout& layout);

// Number of fibers of the layout giving the target fraction in the box (rounded to the nearest).
long fiberCountFor(const FiberLayout& layout, const Domain& domain, double volumeFraction);

// Places the fibers of `params` (fibers/count, or the count for the volume fraction) in the box: sphere
// centres of different fibers at least (1 + clearance) contact distances apart (periodic images included),
// every sphere inside non-periodic box faces. Throws InputError naming `file` and the entry, with the
// fraction reached, if the fibers cannot be packed (random: maxFailures consecutive attempts fail).
SeedingResult seedFibers(const FiberLayout& layout, const Domain& domain, const SeedingParams& params,
                         const std::string& file);

// The seeding region of a nozzle: the barrel cylinder (axis z) above the convergence, or fibers/region.
struct NozzleRegion {
    double radius = 0.0, zMin = 0.0, zMax = 0.0;
    double volume() const;
};
NozzleRegion nozzleRegion(const FoamField& field, const SeedingParams& params);

// The same in the region of a nozzle mesh: every sphere inside the mesh, at least (1 + clearance) sphere
// radii from the wall patch and inside the region's z range.
SeedingResult seedFibersInNozzle(const FiberLayout& layout, const FoamField& field, const SeedingParams& params,
                                 const std::string& file);

// Building blocks shared with the inflow.
// Uniform double in [0, 1) from the top 53 bits (the same numbers on every platform).
double uniform01(std::mt19937_64& rng);
// Uniform random rotation: axis uniform on the sphere, then a uniform roll about it.
Eigen::Quaterniond randomAttitude(std::mt19937_64& rng);
// A sphere of radius a at x is admissible in the nozzle: inside the mesh, clear of the wall.
bool admittedInNozzle(const FoamField& field, const Eigen::Vector3d& x, double a);
// Contact distance (centre to centre) that seeded spheres of different fibers keep, m.
double seedingContactDistance(const FiberLayout& layout);

// Hash grid of placed sphere centres (periodic cell indices along the periodic axes of the domain).
class SphereGrid {
public:
    SphereGrid(const Domain& d, double cell);
    // With the centres `x` placed at once (sorted into flat cells of the box; centres outside the box are
    // left out, so the box must reach a cell beyond every query: for a non-periodic box only).
    SphereGrid(const Domain& d, double cell, std::span<const Eigen::Vector3d> x);
    void insert(const Eigen::Vector3d& x);
    // No placed centre closer than `distance` (minimum image).
    bool clear(const Eigen::Vector3d& x, double distance) const;

private:
    std::array<int, 3> index(const Eigen::Vector3d& x) const;
    std::uint64_t key(std::array<int, 3> c) const;
    Domain domain_;
    double cell_;
    std::array<int, 3> dims_{};
    std::unordered_map<std::uint64_t, std::vector<Eigen::Vector3d>> cells_;
    // The centres placed at construction, by flat cell index ix + nx (iy + ny iz) (-1: outside those cells).
    long flatCell(std::array<int, 3> c) const;
    std::array<int, 3> flatDims_{};
    std::vector<int> flatStart_;
    std::vector<Eigen::Vector3d> flat_;
};

} // namespace fnz::dem
