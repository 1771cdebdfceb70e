#include "Seeding.h"

#include "Dictionary.h"
#include "FoamFlow.h"
#include "InputError.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <numeric>

namespace fnz::dem {

using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

// Seeded sphere centres of different fibers start this fraction of a contact distance apart.
constexpr double clearance = 0.01;
// Consecutive failed placements after which the fraction counts as not packable by random addition
// (near the RSA jamming limit the acceptance rate falls towards zero).
constexpr long maxFailures = 20000;
// Aligned lattices: the transverse spacing shrinks by this factor until enough sites are admissible.
constexpr double latticeShrink = 0.98;

std::string countText(const SeedingParams& p) { return p.count > 0 ? "fibers/count" : "fibers/volumeFraction"; }

std::string targetText(const SeedingParams& p)
{
    return p.count > 0 ? std::to_string(p.count) : foam::formatNumber(p.volumeFraction);
}

// Where fibers may go: proposals of centres, admission of single spheres, the region's volume.
struct Region {
    Domain grid;    // box of the centres for the hash grid and the lattice (periodic axes as the scene's)
    double volume = 0.0;
    std::function<Vector3d(std::mt19937_64&)> propose;
    std::function<bool(const Vector3d&)> admits;
};

SeedingResult addRandomly(const FiberLayout& layout, const Region& region, long target, const SeedingParams& params,
                          const std::string& file)
{
    const std::vector<Vector3d> offsets = layout.sphereOffsets();
    const double contact = seedingContactDistance(layout);
    std::mt19937_64 rng(params.seed);
    SphereGrid grid(region.grid, contact);
    SeedingResult out;
    out.regionVolume = region.volume;
    std::vector<Vector3d> trial(offsets.size());
    long failures = 0;
    while (static_cast<long>(out.centre.size()) < target) {
        ++out.attempts;
        const Quaterniond q = randomAttitude(rng);
        const Vector3d c = region.propose(rng);
        bool ok = true;
        for (std::size_t k = 0; k < offsets.size() && ok; ++k) {
            trial[k] = c + q * offsets[k];
            ok = region.admits(trial[k]) && grid.clear(trial[k], contact);
        }
        if (!ok) {
            if (++failures >= maxFailures) {
                const double reached = static_cast<double>(out.centre.size()) * fiberEnvelopeVolume(layout) / region.volume;
                throw InputError(locate(file, 0, "entry '" + countText(params) + "': value " + targetText(params) +
                                                     " could not be packed: random sequential addition placed " +
                                                     std::to_string(out.centre.size()) + " of " + std::to_string(target) +
                                                     " fibers (volume fraction " + foam::formatNumber(reached) + ") before " +
                                                     std::to_string(maxFailures) +
                                                     " attempts in a row failed; lower the fraction or the aspect ratio"));
            }
            continue;
        }
        failures = 0;
        for (const Vector3d& x : trial) grid.insert(x);
        out.centre.push_back(c);
        out.attitude.push_back(q);
    }
    out.volumeFraction = static_cast<double>(out.centre.size()) * fiberEnvelopeVolume(layout) / region.volume;
    return out;
}

// Fibers along z on a lattice over the region's box: axial spacing one fiber length plus a contact distance,
// transverse spacing from the target count, shrunk until enough sites admit every sphere.
SeedingResult addAligned(const FiberLayout& layout, const Region& region, long target, const SeedingParams& params,
                         const std::string& file)
{
    const std::vector<Vector3d> offsets = layout.sphereOffsets();
    const double contact = seedingContactDistance(layout);
    const Vector3d lo = region.grid.lo, hi = region.grid.hi, size = hi - lo;
    const double sz = layout.length() + contact;
    const double minimum = layout.envelopeDiameter() * (1.0 + clearance);
    double sxy = std::sqrt(region.volume / (static_cast<double>(target) * sz));
    SeedingResult out;
    out.regionVolume = region.volume;
    while (sxy >= minimum) {
        out.centre.clear();
        const int nx = std::max(1, static_cast<int>(std::floor(size.x() / sxy)));
        const int ny = std::max(1, static_cast<int>(std::floor(size.y() / sxy)));
        const int nz = std::max(1, static_cast<int>(std::floor(size.z() / sz)));
        for (int k = nz - 1; k >= 0 && static_cast<long>(out.centre.size()) < target; --k)
            for (int j = 0; j < ny && static_cast<long>(out.centre.size()) < target; ++j)
                for (int i = 0; i < nx && static_cast<long>(out.centre.size()) < target; ++i) {
                    ++out.attempts;
                    const Vector3d c(lo.x() + (i + 0.5) * size.x() / nx, lo.y() + (j + 0.5) * size.y() / ny,
                                     lo.z() + (k + 0.5) * size.z() / nz);
                    bool ok = true;
                    for (std::size_t m = 0; m < offsets.size() && ok; ++m) ok = region.admits(c + offsets[m]);
                    if (ok) out.centre.push_back(c);
                }
        if (static_cast<long>(out.centre.size()) >= target) break;
        sxy *= latticeShrink;
    }
    if (static_cast<long>(out.centre.size()) < target)
        throw InputError(locate(file, 0, "entry '" + countText(params) + "': value " + targetText(params) +
                                             " cannot be placed as an aligned lattice (at most " +
                                             std::to_string(out.centre.size()) +
                                             " fibers fit with a fiber diameter between them): lower the count or use "
                                             "fibers/seeding random"));
    out.attitude.assign(out.centre.size(), Quaterniond::Identity());
    out.volumeFraction = static_cast<double>(out.centre.size()) * fiberEnvelopeVolume(layout) / region.volume;
    return out;
}

SeedingResult place(const FiberLayout& layout, const Region& region, const SeedingParams& params, const std::string& file)
{
    const long target = params.count > 0 ? params.count
                                         : std::lround(params.volumeFraction * region.volume / fiberEnvelopeVolume(layout));
    if (target < 1)
        throw InputError(locate(file, 0, "entry 'fibers/volumeFraction': value " + foam::formatNumber(params.volumeFraction) +
                                             " gives no fiber in the region (" + foam::formatNumber(region.volume) +
                                             " m3): raise it or use fibers/count"));
    return params.mode == SeedingMode::aligned ? addAligned(layout, region, target, params, file)
                                               : addRandomly(layout, region, target, params, file);
}

} // namespace

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Quaterniond randomAttitude(std::mt19937_64& rng)
{
    const double z = 2.0 * uniform01(rng) - 1.0, phi = 2.0 * std::numbers::pi * uniform01(rng);
    const double roll = 2.0 * std::numbers::pi * uniform01(rng);
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vector3d p(rho * std::cos(phi), rho * std::sin(phi), z);
    return (Quaterniond::FromTwoVectors(Vector3d::UnitZ(), p) * Eigen::AngleAxisd(roll, Vector3d::UnitZ())).normalized();
}

double seedingContactDistance(const FiberLayout& layout) { return layout.sphereDiameter * (1.0 + clearance); }

bool admittedInNozzle(const FoamField& field, const Vector3d& x, double a)
{
    return field.inside(x) && field.wall().closest(x).distance >= a * (1.0 + clearance);
}

SphereGrid::SphereGrid(const Domain& d, double cell) : domain_(d), cell_(cell)
{
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, static_cast<int>(std::floor(d.size()[a] / cell)));
}

SphereGrid::SphereGrid(const Domain& d, double cell, std::span<const Vector3d> x) : SphereGrid(d, cell)
{
    // Counting sort of the centres inside the box by cell.
    // One cell more per axis than the hash grid counts: the cells cover the box up to its upper faces.
    for (int a = 0; a < 3; ++a) flatDims_[a] = dims_[a] + 1;
    const auto flatIndex = [&](const Vector3d& p) -> long {
        for (int a = 0; a < 3; ++a)
            if (!(p[a] >= d.lo[a] && p[a] <= d.hi[a])) return -1;
        const std::array<int, 3> c = index(p);
        return flatCell(c);
    };
    flatStart_.assign(static_cast<std::size_t>(flatDims_[0]) * flatDims_[1] * flatDims_[2] + 1, 0);
    std::vector<long> at(x.size());
    for (std::size_t k = 0; k < x.size(); ++k)
        if ((at[k] = flatIndex(x[k])) >= 0) ++flatStart_[static_cast<std::size_t>(at[k]) + 1];
    std::partial_sum(flatStart_.begin(), flatStart_.end(), flatStart_.begin());
    flat_.resize(static_cast<std::size_t>(flatStart_.back()));
    std::vector<int> fill(flatStart_.begin(), flatStart_.end() - 1);
    for (std::size_t k = 0; k < x.size(); ++k)
        if (at[k] >= 0) flat_[static_cast<std::size_t>(fill[static_cast<std::size_t>(at[k])]++)] = x[k];
}

void SphereGrid::insert(const Vector3d& x) { cells_[key(index(x))].push_back(x); }

bool SphereGrid::clear(const Vector3d& x, double distance) const
{
    const std::array<int, 3> c = index(x);
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const std::array<int, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
                if (const long f = flatStart_.empty() ? -1 : flatCell(n); f >= 0) {
                    for (int s = flatStart_[static_cast<std::size_t>(f)]; s < flatStart_[static_cast<std::size_t>(f) + 1]; ++s)
                        if ((flat_[static_cast<std::size_t>(s)] - x).squaredNorm() < distance * distance) return false;
                }
                const auto it = cells_.find(key(n));
                if (it == cells_.end()) continue;
                for (const Vector3d& y : it->second)
                    if (domain_.minimumImage(y - x).squaredNorm() < distance * distance) return false;
            }
    return true;
}

std::array<int, 3> SphereGrid::index(const Vector3d& x) const
{
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = static_cast<int>(std::floor((x[a] - domain_.lo[a]) / cell_));
    return c;
}

long SphereGrid::flatCell(std::array<int, 3> c) const
{
    for (int a = 0; a < 3; ++a)
        if (c[a] < 0 || c[a] >= flatDims_[a]) return -1;
    return c[0] + static_cast<long>(flatDims_[0]) * (c[1] + static_cast<long>(flatDims_[1]) * c[2]);
}

std::uint64_t SphereGrid::key(std::array<int, 3> c) const
{
    for (int a = 0; a < 2; ++a)
        if (domain_.periodicAxis(a) && dims_[a] >= 3) c[a] = ((c[a] % dims_[a]) + dims_[a]) % dims_[a];
    return (std::uint64_t(std::uint32_t(c[0] + (1 << 20))) << 42) ^ (std::uint64_t(std::uint32_t(c[1] + (1 << 20))) << 21) ^
           std::uint64_t(std::uint32_t(c[2] + (1 << 20)));
}

double fiberEnvelopeVolume(const FiberLayout& l)
{
    return 0.25 * std::numbers::pi * l.envelopeDiameter() * l.envelopeDiameter() * l.length();
}

long fiberCountFor(const FiberLayout& l, const Domain& d, double volumeFraction)
{
    const Vector3d size = d.size();
    return std::lround(volumeFraction * size.x() * size.y() * size.z() / fiberEnvelopeVolume(l));
}

SeedingResult seedFibers(const FiberLayout& layout, const Domain& domain, const SeedingParams& params,
                         const std::string& file)
{
    const double a = 0.5 * layout.sphereDiameter;
    const Vector3d size = domain.size();
    Region region;
    region.grid = domain;
    region.volume = size.x() * size.y() * size.z();
    region.propose = [&](std::mt19937_64& rng) {
        Vector3d c;
        for (int ax = 0; ax < 3; ++ax) c[ax] = domain.lo[ax] + size[ax] * uniform01(rng);
        return c;
    };
    region.admits = [&](const Vector3d& x) {
        for (int ax = 0; ax < 3; ++ax)
            if (!domain.periodicAxis(ax) &&
                (x[ax] < domain.lo[ax] + a * (1.0 + clearance) || x[ax] > domain.hi[ax] - a * (1.0 + clearance)))
                return false;
        return true;
    };
    return place(layout, region, params, file);
}

double NozzleRegion::volume() const { return std::numbers::pi * radius * radius * (zMax - zMin); }

NozzleRegion nozzleRegion(const FoamField& field, const SeedingParams& params)
{
    const NozzleGeometry& g = field.geometry();
    NozzleRegion r{g.barrelRadius, g.zConvergence, g.zInlet};
    if (params.hasRegion) {
        r.zMin = params.zMin;
        r.zMax = params.zMax;
    }
    return r;
}

SeedingResult seedFibersInNozzle(const FiberLayout& layout, const FoamField& field, const SeedingParams& params,
                                 const std::string& file)
{
    const NozzleRegion nr = nozzleRegion(field, params);
    const NozzleGeometry& g = field.geometry();
    if (params.hasRegion && (nr.zMin < g.zOutlet || nr.zMax > g.zInlet))
        throw InputError(locate(file, 0, "entry 'fibers/region': (" + foam::formatNumber(nr.zMin) + " " +
                                             foam::formatNumber(nr.zMax) + ") m reaches outside the mesh (z from " +
                                             foam::formatNumber(g.zOutlet) + " to " + foam::formatNumber(g.zInlet) + " m)"));
    const double a = 0.5 * layout.sphereDiameter;
    Region region;
    region.grid.box = true;
    region.grid.lo = Vector3d(-nr.radius, -nr.radius, nr.zMin);
    region.grid.hi = Vector3d(nr.radius, nr.radius, nr.zMax);
    region.volume = nr.volume();
    region.propose = [&](std::mt19937_64& rng) {
        const double r = nr.radius * std::sqrt(uniform01(rng)), phi = 2.0 * std::numbers::pi * uniform01(rng);
        return Vector3d(r * std::cos(phi), r * std::sin(phi), nr.zMin + (nr.zMax - nr.zMin) * uniform01(rng));
    };
    // The slab bounds the proposed centroids only: a test of every sphere against it would reject most axial
    // fibers of a slab about one fiber length thick and bias random seeding to transverse fibers.
    region.admits = [&](const Vector3d& x) { return admittedInNozzle(field, x, a); };
    return place(layout, region, params, file);
}

} // namespace fnz::dem
