// The fluid velocity and its gradient L_ij = du_i/dx_j at arbitrary points of an OpenFOAM
// mesh (the DEM engine's view of the flow), plus scalar fields such as nu or p.
#pragma once

#include "FieldInterpolator.h"
#include "Scheme.h"
#include "TetLocator.h"
#include "VertexRecords.h"

#include <Eigen/Core>

#include <memory>
#include <span>

namespace fnz::mesh {

// Build once, then query from any number of threads: every method is const, touches no shared
// mutable state and allocates nothing. Outside the mesh: inside = false, cell = -1, and u and
// gradU are NaN (never extrapolated).
class FlowSampler {
public:
    struct Sample {
        bool inside = false;
        int cell = -1;
        Eigen::Vector3d u;
        Eigen::Matrix3d gradU; // L_ij = du_i/dx_j (the transpose of OpenFOAM's grad(U))
    };

    FlowSampler(const PolyMesh& mesh, const VolVectorField& U, Scheme scheme = defaultScheme);
    // Shares an existing locator (one per mesh) between several samplers.
    FlowSampler(std::shared_ptr<const TetLocator> locator, const PolyMesh& mesh, const VolVectorField& U,
                Scheme scheme = defaultScheme);

    // `hint`: per-particle tet index, -1 initially; updated to the tet found.
    Sample sample(const Eigen::Vector3d& x, int& hint) const;
    Sample sample(const Eigen::Vector3d& x) const { return evaluate(locator_->locate(x), x); }
    Sample evaluate(const TetLocation& at, const Eigen::Vector3d& x) const;
    // Many points at once (the DEM's spheres each step): out[i] = sample(x[i], hints[i]) exactly,
    // with the memory latency of each query hidden behind the others (TetLocator's batch locate,
    // field values prefetched a few points ahead). Allocation-free.
    void sample(std::span<const Eigen::Vector3d> x, std::span<int> hints, std::span<Sample> out) const;

    Scheme scheme() const { return scheme_; }
    const TetLocator& locator() const { return *locator_; }
    const std::shared_ptr<const TetLocator>& sharedLocator() const { return locator_; }
    const FieldInterpolator<Eigen::Vector3d>& interpolator() const { return field_; }

private:
    Sample evaluate(int tet, const Eigen::Vector3d& x) const;

    std::shared_ptr<const TetLocator> locator_;
    FieldInterpolator<Eigen::Vector3d> field_;
    Scheme scheme_;
    VertexRecords vertices_; // the hinted and batch queries of the tet schemes read these
};

// A scalar field (nu for shear-thinning melts, p) sampled with the same locator.
class ScalarSampler {
public:
    struct Sample {
        bool inside = false;
        int cell = -1;
        double value;
        Eigen::Vector3d gradient;
    };

    ScalarSampler(std::shared_ptr<const TetLocator> locator, const PolyMesh& mesh, const VolScalarField& field,
                  Scheme scheme = defaultScheme);

    Sample sample(const Eigen::Vector3d& x, int& hint) const { return evaluate(locator_->locate(x, hint), x); }
    Sample evaluate(const TetLocation& at, const Eigen::Vector3d& x) const;

private:
    std::shared_ptr<const TetLocator> locator_;
    FieldInterpolator<double> field_;
    Scheme scheme_;
};

} // namespace fnz::mesh
