#include "ParticleStore.h"

#include <algorithm>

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

    for (int& n : sp.fiber) n = fiberMap[n] < 0 ? -1 : fiberMap[n];
    SphereArrays::fields(sp, [&](const char*, auto& v) { compact(v, keepSphere); });
    for (int& i : b.i) i = sphereMap[i] < 0 ? -1 : sphereMap[i];
    for (int& j : b.j) j = sphereMap[j] < 0 ? -1 : sphereMap[j];
    BondArrays::fields(b, [&](const char*, auto& v) { compact(v, keepBond); });
    FiberArrays::fields(f, [&](const char*, auto& v) { compact(v, keepFiber); });
    // Ranges of the kept fibers, in their (unchanged) order.
    int sphere = 0, bond = 0;
    for (std::size_t n = 0; n < f.size(); ++n) {
        f.firstSphere[n] = sphere;
        f.firstBond[n] = bond;
        sphere += f.sphereCount[n];
        bond += f.bondCount[n];
    }
    return sphereMap;
}

} // namespace fnz::dem
