// The converged OpenFOAM velocity field of a case as a DEM flow: u and L_ij = du_i/dx_j at sphere centres
// through the mesh library's FlowSampler (per-sphere tet hints, batch queries), plus the nozzle geometry
// and flow scales the scene needs (wall patch, barrel, inlet flow rate, time-step scales).
// Ref: README.md, Architecture; dem/README.md, Physics (flow-crossing time per cell); mesh/README.md (sampler, schemes, walls).
#pragma once

#include "Flow.h"

#include "FlowSampler.h"
#include "NozzleGeometry.h"
#include "PolyMesh.h"
#include "Scheme.h"
#include "VolField.h"
#include "WallSurface.h"

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>

namespace fnz::dem {

// Where a foam flow comes from (scene entries flow/case, flow/time, flow/scheme).
struct FoamFlowSettings {
    std::filesystem::path caseDir; // the case holding constant/polyMesh and <time>/U
    // The flow/case entry as written (relative to the DEM case, or absolute; "." when absent: the DEM case
    // itself): what the effective scene records, so that a case run as `-case .` and continued as `-case
    // /its/path` (or moved) is the same scene.
    std::string caseEntry = ".";
    std::string time = "latestTime";
    mesh::Scheme scheme = mesh::defaultScheme;
};

// The extent of the flow case in the terms dem/engine reads (seeding region, outlet plane, inflow rate):
// axis z, outlet plane at zOutlet, inlet at zInlet. For a case meshed by nozzleMesh these are the nozzle's
// own, from nozzle::NozzleGeometry (the same reader and geometry as fiberPost's; see FoamField::nozzle());
// for any other mesh they are measured from it. (Kept for dem/engine, which reads these members; the
// engine can read FoamField::nozzle() and inletFlowRate() directly instead.)
struct NozzleGeometry {
    double barrelRadius = 0.0;  // m: the bore radius (other meshes: largest wall radius)
    double zConvergence = 0.0;  // m: the top of the cone, 0 for a pipe (other meshes: lowest z of the wall at its largest radius)
    double zInlet = 0.0;        // m: the inlet plane (other meshes: highest z of the mesh)
    double zOutlet = 0.0;       // m: the outlet plane, 0 (other meshes: lowest z of the mesh)
    double inletFlowRate = 0.0; // m3/s, -sum U_b . S_f over the inlet patch of the field
};

// Loaded once, shared (read-only) by every copy of the scene's Flow.
class FoamField {
public:
    // Reads <caseDir>/constant/polyMesh and <caseDir>/<time>/U; throws InputError naming what is missing.
    explicit FoamField(const FoamFlowSettings& settings);

    const FoamFlowSettings& settings() const { return settings_; }
    const std::string& timeName() const { return timeName_; }
    const mesh::PolyMesh& mesh() const { return *mesh_; }
    const mesh::FlowSampler& sampler() const { return *sampler_; }
    const mesh::WallSurface& wall() const { return *wall_; }
    const NozzleGeometry& geometry() const { return geometry_; }
    // The nozzle of <caseDir>/system/nozzleDict (nozzle::readNozzleDict, as fiberPost reads it), checked
    // against the mesh; null for a flow case without one.
    const nozzle::NozzleGeometry* nozzle() const { return nozzle_ ? &*nozzle_ : nullptr; }
    double inletFlowRate() const { return geometry_.inletFlowRate; } // m3/s, of the field
    double maxShearRate() const { return maxShearRate_; } // 1/s, largest sqrt(2 D:D) at the cell centres
    double maxSpeed() const { return maxSpeed_; }         // m/s, largest cell speed
    double crossingTime() const { return crossingTime_; } // s, min over cells of cbrt(V)/|u|
    // 1/s, largest |L| (Frobenius, >= the spectral norm) over the cell centres, face centres and points: the
    // corners of the tets in which every scheme but `cell` interpolates L linearly, so a bound on |L| anywhere.
    double maxGradient() const { return maxGradient_; }
    // 1/s, largest shrinkRate(L) = -lambda_min(D) over the same points (mesh/sampling/VelocityGradient.h).
    double maxShrinkRate() const { return maxShrinkRate_; }
    bool inside(const Eigen::Vector3d& x) const;

private:
    FoamFlowSettings settings_;
    std::string timeName_;
    std::unique_ptr<mesh::PolyMesh> mesh_;
    std::unique_ptr<mesh::VolVectorField> U_;
    std::unique_ptr<mesh::FlowSampler> sampler_;
    std::unique_ptr<mesh::WallSurface> wall_;
    NozzleGeometry geometry_;
    std::optional<nozzle::NozzleGeometry> nozzle_;
    double maxShearRate_ = 0.0, maxSpeed_ = 0.0, crossingTime_ = 0.0, maxGradient_ = 0.0, maxShrinkRate_ = 0.0;
};

// Points below the outlet plane (fibers on their way out) see the flow just above it: the capillary flow
// is developed there. Other points outside the mesh see the wall's velocity, zero, and are flagged.
// `shearRate` (empty, or one per point): the effective shear rate sqrt(2 D:D) of the sampled gradient.
void sampleFoam(const FoamField& field, double rateFactor, std::span<const Eigen::Vector3d> x, std::span<int> hints,
                std::span<Eigen::Vector3d> u, std::span<Eigen::Vector3d> omegaF, std::span<unsigned char> outside,
                std::span<double> shearRate = {});

} // namespace fnz::dem
