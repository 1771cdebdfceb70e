#include "ParticleStore.h"

#include <algorithm>
#include <cstdint>

namespace fnz::dem {

using Eigen::Quaterniond;
using Eigen::Vector3d;

int addFiber(ParticleStore& s, const FiberTemplate& t, const Vector3d& centre, const Quaterniond& attitude,
             const Vector3d& velocity)
{
    SphereArrays& sp = s.spheres;
    FiberArrays& f = s.fibers;
    BondArrays& b = s.bonds;
    const int n = static_cast<int>(f.size());
    const int first = static_cast<int>(sp.size());
    const auto room = [](std::size_t need) { return [need](const char*, auto& v) { reserveFor(v, need); }; };
    SphereArrays::fields(sp, room(sp.size() + t.offsets.size()));
    FiberArrays::fields(f, room(f.size() + 1));
    BondArrays::fields(b, room(b.size() + t.bonds.size()));
    f.id.push_back(s.nextFiberId++);
    f.firstSphere.push_back(first);
    f.sphereCount.push_back(static_cast<int>(t.offsets.size()));
    f.spheresPerRing.push_back(t.spheresPerRing);
    f.firstBond.push_back(static_cast<int>(b.size()));
    f.bondCount.push_back(static_cast<int>(t.bonds.size()));
    f.centroid.push_back(centre);
    f.attitude.push_back(attitude);
    f.V.push_back(velocity);
    f.Omega.push_back(Vector3d::Zero());
    f.p.push_back(attitude * Vector3d::UnitZ());
    f.state.push_back(0);
    f.contactEvents.push_back(0);
    f.maxContactForce.push_back(0.0);
    for (const Vector3d& r : t.offsets) {
        sp.x.push_back(centre + attitude * r);
        sp.v.push_back(velocity);
        sp.omega.push_back(Vector3d::Zero());
        sp.q.push_back(attitude);
        sp.bodyOffset.push_back(r);
        sp.radius.push_back(t.radius);
        sp.mass.push_back(t.mass);
        sp.fiber.push_back(n);
    }
    b.truss = t.truss;
    for (const auto& [li, lj] : t.bonds) {
        const int i = first + li, j = first + lj;
        b.i.push_back(i);
        b.j.push_back(j);
        b.ref.push_back(makeBondReference(sp.x[i], sp.q[i], sp.x[j], sp.q[j]));
        b.stiffness.push_back(bondStiffness(t.material, t.bondRadius, b.ref.back().L0));
        b.broken.push_back(0);
        b.stress.push_back({});
    }
    return n;
}

namespace {

// After the arrays were moved (removal, reordering): the owners and bond ends under the new indices (every
// entry left is kept), and each fiber's sphere and bond ranges, contiguous in the new order.
void renumber(ParticleStore& s, const std::vector<int>& fiberMap, const std::vector<int>& sphereMap)
{
    for (int& n : s.spheres.fiber) n = fiberMap[static_cast<std::size_t>(n)];
    for (int& i : s.bonds.i) i = sphereMap[static_cast<std::size_t>(i)];
    for (int& j : s.bonds.j) j = sphereMap[static_cast<std::size_t>(j)];
    FiberArrays& f = s.fibers;
    int sphere = 0, bond = 0;
    for (std::size_t n = 0; n < f.size(); ++n) {
        f.firstSphere[n] = sphere;
        f.firstBond[n] = bond;
        sphere += f.sphereCount[n];
        bond += f.bondCount[n];
    }
}

// Keeps the entries whose flag is set, in order.
template <class T> void compact(std::vector<T>& v, const std::vector<unsigned char>& keep)
{
    std::size_t out = 0;
    for (std::size_t k = 0; k < v.size(); ++k)
        if (keep[k]) v[out++] = std::move(v[k]);
    v.resize(out);
}

} // namespace

std::vector<int> removeFibers(ParticleStore& s, std::vector<int> fibers)
{
    SphereArrays& sp = s.spheres;
    FiberArrays& f = s.fibers;
    BondArrays& b = s.bonds;
    std::vector<unsigned char> keepFiber(f.size(), 1), keepSphere(sp.size(), 1), keepBond(b.size(), 1);
    for (int n : fibers) {
        keepFiber[n] = 0;
        std::fill_n(keepSphere.begin() + f.firstSphere[n], f.sphereCount[n], 0);
        std::fill_n(keepBond.begin() + f.firstBond[n], f.bondCount[n], 0);
    }
    std::vector<int> sphereMap(sp.size(), -1), fiberMap(f.size(), -1);
    int next = 0;
    for (std::size_t k = 0; k < sp.size(); ++k)
        if (keepSphere[k]) sphereMap[k] = next++;
    next = 0;
    for (std::size_t n = 0; n < f.size(); ++n)
        if (keepFiber[n]) fiberMap[n] = next++;

    SphereArrays::fields(sp, [&](const char*, auto& v) { compact(v, keepSphere); });
    BondArrays::fields(b, [&](const char*, auto& v) { compact(v, keepBond); });
    FiberArrays::fields(f, [&](const char*, auto& v) { compact(v, keepFiber); });
    renumber(s, fiberMap, sphereMap);
    return sphereMap;
}

namespace {

// v[k] <- old v[from[k]].
template <class T> void gather(std::vector<T>& v, const std::vector<int>& from)
{
    std::vector<T> out;
    out.reserve(v.capacity());
    for (int k : from) out.push_back(std::move(v[static_cast<std::size_t>(k)]));
    v.swap(out);
}

} // namespace

std::vector<int> reorderFibers(ParticleStore& s, const std::vector<int>& order)
{
    SphereArrays& sp = s.spheres;
    FiberArrays& f = s.fibers;
    BondArrays& b = s.bonds;
    // Old index of every sphere and bond in the new order, and the new index of every old sphere and fiber.
    std::vector<int> sphereFrom, bondFrom, sphereMap(sp.size(), -1), fiberMap(f.size(), -1);
    sphereFrom.reserve(sp.size());
    bondFrom.reserve(b.size());
    for (std::size_t n = 0; n < order.size(); ++n) {
        const int old = order[n];
        fiberMap[static_cast<std::size_t>(old)] = static_cast<int>(n);
        for (int k = f.firstSphere[old]; k < f.firstSphere[old] + f.sphereCount[old]; ++k) {
            sphereMap[static_cast<std::size_t>(k)] = static_cast<int>(sphereFrom.size());
            sphereFrom.push_back(k);
        }
        for (int k = f.firstBond[old]; k < f.firstBond[old] + f.bondCount[old]; ++k) bondFrom.push_back(k);
    }
    SphereArrays::fields(sp, [&](const char*, auto& v) { gather(v, sphereFrom); });
    BondArrays::fields(b, [&](const char*, auto& v) { gather(v, bondFrom); });
    FiberArrays::fields(f, [&](const char*, auto& v) { gather(v, order); });
    renumber(s, fiberMap, sphereMap);
    return sphereMap;
}

std::vector<int> spatialOrder(const std::vector<Vector3d>& points)
{
    // Morton (Z-order) keys of the points on a cubic grid of 2^21 cells along the bounding box's longest side
    // (cubic: an axis along which the points hardly differ must not get the resolution of the others), sorted;
    // ties by index.
    const std::size_t n = points.size();
    std::vector<int> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<int>(k);
    if (n < 2) return order;
    Vector3d lo = points[0], hi = points[0];
    for (const Vector3d& p : points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    constexpr double cells = double(1 << 21);
    const double scale = (cells - 1.0) / std::max((hi - lo).maxCoeff(), 1e-300);
    // Spreads the low 21 bits of v to every third bit.
    const auto spread = [](std::uint64_t v) {
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
    };
    std::vector<std::uint64_t> key(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vector3d c = scale * (points[k] - lo);
        key[k] = spread(static_cast<std::uint64_t>(c.x())) | spread(static_cast<std::uint64_t>(c.y())) << 1 |
                 spread(static_cast<std::uint64_t>(c.z())) << 2;
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
    return order;
}

} // namespace fnz::dem
