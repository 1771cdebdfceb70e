#include "FoamFlow.h"
#include "Parallel.h"

#include "Dictionary.h"
#include "InputError.h"
#include "TimeDirectories.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

namespace fnz::dem {

using Eigen::Vector3d;

namespace {

// A wall point belongs to the barrel when its radius is within this fraction of the largest radius
// (blockMesh puts the O-grid's wall points on the circle to round-off).
constexpr double barrelRadiusTolerance = 1e-3;
// Points below the outlet plane are sampled this fraction of the barrel radius above it.
constexpr double outletOffset = 1e-9;
// A nozzleDict describes the mesh when every extent agrees to this fraction of the nozzle's length.
constexpr double geometryTolerance = 1e-9;

// The extent of any mesh: z range of its points, largest radius of the wall points and the lowest z where
// the wall is at that radius.
NozzleGeometry measureExtent(const mesh::PolyMesh& mesh, const std::vector<Vector3d>& wallPoints)
{
    NozzleGeometry g;
    g.zInlet = -std::numeric_limits<double>::infinity();
    g.zOutlet = std::numeric_limits<double>::infinity();
    for (const Vector3d& p : mesh.points()) {
        g.zInlet = std::max(g.zInlet, p.z());
        g.zOutlet = std::min(g.zOutlet, p.z());
    }
    for (const Vector3d& p : wallPoints) g.barrelRadius = std::max(g.barrelRadius, std::hypot(p.x(), p.y()));
    g.zConvergence = g.zInlet;
    for (const Vector3d& p : wallPoints)
        if (std::hypot(p.x(), p.y()) >= g.barrelRadius * (1.0 - barrelRadiusTolerance))
            g.zConvergence = std::min(g.zConvergence, p.z());
    return g;
}

} // namespace

FoamField::FoamField(const FoamFlowSettings& settings) : settings_(settings)
{
    mesh_ = std::make_unique<mesh::PolyMesh>(mesh::readPolyMesh(settings_.caseDir));
    timeName_ = mesh::selectTime(settings_.caseDir, settings_.time == "latestTime" ? "" : settings_.time);
    U_ = std::make_unique<mesh::VolVectorField>(mesh::readVolVectorField(settings_.caseDir, timeName_, "U", *mesh_));
    sampler_ = std::make_unique<mesh::FlowSampler>(*mesh_, *U_, settings_.scheme);
    wall_ = std::make_unique<mesh::WallSurface>(mesh::wallTriangles(*mesh_, {"wall"}));

    NozzleGeometry& g = geometry_;
    const NozzleGeometry measured = measureExtent(*mesh_, wall_->triangles().points);
    g = measured;
    const std::filesystem::path dictFile = settings_.caseDir / "system" / "nozzleDict";
    if (std::filesystem::exists(dictFile)) {
        nozzle_ = nozzle::readNozzleDict(foam::Dictionary::read(dictFile));
        const nozzle::NozzleGeometry& n = *nozzle_;
        g.barrelRadius = n.boreRadius();
        g.zConvergence = n.isPipe() ? 0.0 : n.coneTopZ();
        g.zInlet = n.totalLength();
        g.zOutlet = 0.0;
        // The mesh must be the one nozzleMesh made from this dictionary (blockMesh puts the block vertices,
        // and the wall points on the circle, at the nominal positions to round-off).
        const double tol = geometryTolerance * n.totalLength();
        auto off = [&](double a, double b) { return !(std::abs(a - b) <= tol); };
        if (off(measured.zOutlet, g.zOutlet) || off(measured.zInlet, g.zInlet) ||
            off(measured.barrelRadius, g.barrelRadius) || off(measured.zConvergence, g.zConvergence))
            throw InputError(dictFile.string() + ": the nozzle it describes (outlet at z = 0, inlet at z = " +
                             foam::formatNumber(g.zInlet) + " m, bore radius " + foam::formatNumber(g.barrelRadius) +
                             " m, barrel from z = " + foam::formatNumber(g.zConvergence) + " m) is not the mesh of " +
                             (settings_.caseDir / "constant" / "polyMesh").string() + " (z from " +
                             foam::formatNumber(measured.zOutlet) + " to " + foam::formatNumber(measured.zInlet) +
                             " m, wall radius up to " + foam::formatNumber(measured.barrelRadius) + " m, barrel from z = " +
                             foam::formatNumber(measured.zConvergence) + " m): mesh the case again (nozzleMesh, blockMesh)");
    }
    const int inlet = mesh_->findPatch("inlet");
    if (inlet >= 0) {
        const mesh::Patch& patch = mesh_->patches()[static_cast<std::size_t>(inlet)];
        const std::vector<Vector3d>& values = U_->boundary[static_cast<std::size_t>(inlet)].values;
        for (int f = 0; f < patch.size; ++f)
            g.inletFlowRate -= values[static_cast<std::size_t>(f)].dot(mesh_->faceAreas()[patch.start + f]);
    }

    crossingTime_ = std::numeric_limits<double>::infinity();
    for (int c = 0; c < mesh_->nCells(); ++c) {
        const Vector3d& uc = U_->internal[static_cast<std::size_t>(c)];
        maxSpeed_ = std::max(maxSpeed_, uc.norm());
        if (uc.norm() > 0.0) crossingTime_ = std::min(crossingTime_, std::cbrt(mesh_->cellVolumes()[c]) / uc.norm());
        const mesh::FlowSampler::Sample s = sampler_->sample(mesh_->cellCentres()[c]);
        if (!s.inside) continue;
        maxShearRate_ = std::max(maxShearRate_, effectiveShearRate(s.gradU));
    }
    for (const std::vector<Vector3d>* corners : {&mesh_->cellCentres(), &mesh_->faceCentres(), &mesh_->points()})
        for (const Vector3d& x : *corners) {
            const mesh::FlowSampler::Sample s = sampler_->sample(x);
            if (!s.inside) continue;
            maxGradient_ = std::max(maxGradient_, s.gradU.norm());
            maxShrinkRate_ = std::max(maxShrinkRate_, mesh::shrinkRate(s.gradU));
        }
    if (!(maxSpeed_ > 0.0))
        throw InputError(U_->file + ": the velocity field is zero everywhere: expected a converged flow");
}

bool FoamField::inside(const Vector3d& x) const { return sampler_->locator().locate(x).inside(); }

namespace {

// One block of points (one thread's share).
void sampleBlock(const FoamField& field, double rateFactor, std::span<const Vector3d> x, std::span<int> hints,
                 std::span<Vector3d> u, std::span<Vector3d> omegaF, std::span<unsigned char> outside,
                 std::span<double> shearRate)
{
    // A per-thread buffer: no allocation per step.
    thread_local std::vector<mesh::FlowSampler::Sample> out;
    thread_local std::vector<int> ownHints;
    if (out.size() < x.size()) out.resize(x.size());
    std::span<int> h = hints;
    if (h.size() != x.size()) {
        ownHints.assign(x.size(), -1);
        h = ownHints;
    }
    const mesh::FlowSampler& sampler = field.sampler();
    sampler.sample(x, h, std::span(out.data(), x.size()));
    const double zOut = field.geometry().zOutlet;
    for (std::size_t k = 0; k < x.size(); ++k) {
        mesh::FlowSampler::Sample s = out[k];
        bool away = !s.inside;
        if (away && x[k].z() <= zOut) {
            const Vector3d above(x[k].x(), x[k].y(), zOut + outletOffset * field.geometry().barrelRadius);
            s = sampler.sample(above);
            away = false; // leaving through the outlet, not through a wall
        }
        if (!s.inside) {
            u[k].setZero();
            omegaF[k].setZero();
            if (!shearRate.empty()) shearRate[k] = 0.0;
        } else {
            u[k] = rateFactor * s.u;
            omegaF[k] = rateFactor * fluidAngularVelocity(s.gradU);
            if (!shearRate.empty()) shearRate[k] = rateFactor * effectiveShearRate(s.gradU);
        }
        if (!outside.empty()) outside[k] = away ? 1 : 0;
    }
}

// Points per block of the threaded sampling (small batches stay on the calling thread).
constexpr std::size_t blockSize = 1024;

} // namespace

void sampleFoam(const FoamField& field, double rateFactor, std::span<const Vector3d> x, std::span<int> hints,
                std::span<Vector3d> u, std::span<Vector3d> omegaF, std::span<unsigned char> outside,
                std::span<double> shearRate)
{
    const std::size_t n = x.size(), blocks = (n + blockSize - 1) / blockSize;
    const bool withHints = hints.size() == n, withFlags = outside.size() == n, withRates = shearRate.size() == n;
    forEach(blocks, 2, [&](std::size_t b) {
        const std::size_t first = b * blockSize, count = std::min(blockSize, n - first);
        sampleBlock(field, rateFactor, x.subspan(first, count), withHints ? hints.subspan(first, count) : std::span<int>(),
                    u.subspan(first, count), omegaF.subspan(first, count),
                    withFlags ? outside.subspan(first, count) : std::span<unsigned char>(),
                    withRates ? shearRate.subspan(first, count) : std::span<double>());
    });
}

} // namespace fnz::dem
