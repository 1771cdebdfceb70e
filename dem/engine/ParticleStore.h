// Structure-of-arrays store of every sphere, fiber and bond of a scene, owned in one place: fibers are
// index ranges into the sphere arrays and bonds are stored per fiber, contiguously. Fibers are appended
// (seeding, inflow) and removed (outflow) whole, keeping persistent ids and the order of the others, and
// reordered whole (spatial sorting).
#pragma once

#include "BeamBond.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace fnz::dem {

struct SphereArrays {
    std::vector<Eigen::Vector3d> x;          // centre, m
    std::vector<Eigen::Vector3d> v;          // velocity, m/s
    std::vector<Eigen::Vector3d> omega;      // angular velocity, rad/s
    std::vector<Eigen::Quaterniond> q;       // orientation (body to world)
    std::vector<Eigen::Vector3d> bodyOffset; // centre in its fiber's body frame (rigid fibers), m
    std::vector<double> radius;              // m
    std::vector<double> mass;                // kg
    std::vector<int> fiber;                  // index of the owning fiber

    std::size_t size() const { return x.size(); }
    // Every array above, once (name, array): removal, checkpoints and their length checks iterate this list.
    template <class Self, class Visit> static void fields(Self& s, Visit&& visit)
    {
        visit("x", s.x);
        visit("v", s.v);
        visit("omega", s.omega);
        visit("q", s.q);
        visit("bodyOffset", s.bodyOffset);
        visit("radius", s.radius);
        visit("mass", s.mass);
        visit("fiber", s.fiber);
    }
};

// Fiber state bits written to the output (dem/README.md, Output).
enum FiberStateBit : int { fiberBent = 1, fiberBroken = 2 };

struct FiberArrays {
    std::vector<long> id;             // persistent identity
    std::vector<int> firstSphere;     // spheres [firstSphere, firstSphere + sphereCount)
    std::vector<int> sphereCount;
    std::vector<int> spheresPerRing;  // 6 (hexagon) or 1 (chain); rings are consecutive
    std::vector<int> firstBond;       // bonds [firstBond, firstBond + bondCount)
    std::vector<int> bondCount;
    std::vector<Eigen::Vector3d> centroid;    // m
    std::vector<Eigen::Quaterniond> attitude; // body frame of a rigid fiber
    std::vector<Eigen::Vector3d> V, Omega;    // rigid-body velocities (inertial rigid fibers)
    std::vector<Eigen::Vector3d> p;           // unit vector between the end-ring centroids
    std::vector<int> state;                   // FiberStateBit flags
    // Over the fiber's life (contacts on): contacts made (a sphere pair that starts touching) and the
    // largest single contact force, N.
    std::vector<long> contactEvents;
    std::vector<double> maxContactForce;

    std::size_t size() const { return id.size(); }
    // Every array above, once (name, array): removal, checkpoints and their length checks iterate this list.
    template <class Self, class Visit> static void fields(Self& f, Visit&& visit)
    {
        visit("id", f.id);
        visit("firstSphere", f.firstSphere);
        visit("sphereCount", f.sphereCount);
        visit("spheresPerRing", f.spheresPerRing);
        visit("firstBond", f.firstBond);
        visit("bondCount", f.bondCount);
        visit("centroid", f.centroid);
        visit("attitude", f.attitude);
        visit("V", f.V);
        visit("Omega", f.Omega);
        visit("p", f.p);
        visit("state", f.state);
        visit("contactEvents", f.contactEvents);
        visit("maxContactForce", f.maxContactForce);
    }
};

struct BondArrays {
    std::vector<int> i, j; // global sphere indices
    std::vector<BondReference> ref;
    std::vector<BondStiffness> stiffness;
    std::vector<unsigned char> broken; // 1 once broken; never re-forms
    std::vector<BondStress> stress;    // peripheral stresses at the last load evaluation, Pa
    bool truss = false;                // every bond is a central spring (stiffness.kn, ref.L0), else a beam

    std::size_t size() const { return i.size(); }
    // Every per-bond array above, once (name, array): removal, checkpoints and their length checks iterate it.
    template <class Self, class Visit> static void fields(Self& b, Visit&& visit)
    {
        visit("i", b.i);
        visit("j", b.j);
        visit("ref", b.ref);
        visit("stiffness", b.stiffness);
        visit("broken", b.broken);
        visit("stress", b.stress);
    }
};

struct ParticleStore {
    SphereArrays spheres;
    FiberArrays fibers;
    BondArrays bonds;
    long nextFiberId = 0; // id of the next fiber added
};

// What a new fiber is made of: the layout's body-frame sphere offsets (rings consecutive) and bonded
// pairs, sphere radius and mass, bond material.
struct FiberTemplate {
    std::vector<Eigen::Vector3d> offsets;
    std::vector<std::pair<int, int>> bonds;
    int spheresPerRing = 1;
    double radius = 0.0, mass = 0.0;
    BondMaterial material;
    double bondRadius = 0.0;
    bool truss = false;
};

// Appends one fiber with the next persistent id: spheres at centre + attitude * offset moving with
// `velocity`, bonds with their reference state taken in this placement; returns the fiber's index.
int addFiber(ParticleStore& store, const FiberTemplate& t, const Eigen::Vector3d& centre,
             const Eigen::Quaterniond& attitude, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());

// Removes the fibers with the given indices (any order, duplicates ignored), compacting every array
// and keeping the order of the others; returns the new index of every old sphere (-1: removed).
std::vector<int> removeFibers(ParticleStore& store, std::vector<int> fibers);

// Puts the fibers in the given order (order[new index] = old index, a permutation), each fiber's spheres and
// bonds staying contiguous and in their order; returns the new index of every old sphere.
std::vector<int> reorderFibers(ParticleStore& store, const std::vector<int>& order);

// The indices of the points in Morton (Z-curve) order on a cubic grid over their bounding box: points close in space end up
// mostly close in the order (for fiber centroids: the spheres that touch, and the mesh cells they sample,
// close in memory).
std::vector<int> spatialOrder(const std::vector<Eigen::Vector3d>& points);

// Room for n elements, growing by 1/8 (plus a few) when full instead of the standard library's doubling: the
// per-sphere arrays of a nozzle filling with inflow grow a few fibers at a time, and doubling left up to half
// of every array unused at the peak.
inline constexpr std::size_t grownCapacity(std::size_t n) { return n + n / 8 + 16; }
template <class T> void reserveFor(std::vector<T>& v, std::size_t n)
{
    if (n > v.capacity()) v.reserve(grownCapacity(n));
}
template <class T> void growTo(std::vector<T>& v, std::size_t n, const T& fill)
{
    reserveFor(v, n);
    v.resize(n, fill);
}

// Applies such an old -> new index map (-1: removed) to a per-sphere array, then sizes it to `n` with `fill`.
template <class T> void remapArray(std::vector<T>& v, const std::vector<int>& oldToNew, std::size_t n, const T& fill)
{
    // A map that keeps the order and moves nothing up (removals: every step of a nozzle with an outflow) is
    // applied in place, keeping the array's memory: a fresh array per step and per field cost the nozzle
    // ~20 % of its step time in page faults and copies. Other maps go through a copy. Either way element
    // oldToNew[k] gets v[k], and the elements nothing maps to get `fill`.
    const std::size_t m = std::min(oldToNew.size(), v.size());
    bool inPlace = true;
    long last = -1;
    for (std::size_t k = 0; k < m && inPlace; ++k)
        if (const int to = oldToNew[k]; to >= 0) {
            inPlace = to > last && static_cast<std::size_t>(to) <= k;
            last = to;
        }
    if (!inPlace) {
        std::vector<T> out(n, fill);
        for (std::size_t k = 0; k < m; ++k)
            if (oldToNew[k] >= 0) out[static_cast<std::size_t>(oldToNew[k])] = v[k];
        v.swap(out);
        return;
    }
    std::size_t next = 0; // elements below it are placed (or filled)
    for (std::size_t k = 0; k < m; ++k) {
        if (oldToNew[k] < 0) continue;
        const std::size_t to = static_cast<std::size_t>(oldToNew[k]);
        for (; next < to && next < n; ++next) v[next] = fill; // old elements there were read already
        if (to < n) v[to] = std::move(v[k]);
        next = to + 1;
    }
    for (; next < std::min(n, v.size()); ++next) v[next] = fill;
    growTo(v, n, fill);
}

// The sphere count such a map leaves: one past its largest new index.
inline std::size_t remappedCount(const std::vector<int>& oldToNew)
{
    std::size_t n = 0;
    for (int k : oldToNew) n = std::max(n, static_cast<std::size_t>(k + 1));
    return n;
}

} // namespace fnz::dem
