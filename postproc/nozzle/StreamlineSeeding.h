// Flux-weighted streamline seeds on a cross-section of a duct flowing toward -z: a Vogel
// (sunflower) spiral in the cumulative-flux coordinate, so every streamline carries equal flux.
#pragma once

#include "FoamFlow.h"

#include <Eigen/Core>

#include <vector>

namespace fnz::postproc {

// Azimuth-averaged axial flux through the disc r < R of the plane z: Q(r) = int_0^r w 2 pi r' dr',
// w = max(0, -u_z) averaged over `azimuths` rays (points outside the mesh count as w = 0).
struct FluxProfile {
    double z = 0.0;
    std::vector<double> radius;         // sample radii 0 ... maxRadius, m
    std::vector<double> cumulativeFlux; // Q(radius[i]), m3/s (trapezoidal rule in r)
    double flowRate() const { return cumulativeFlux.empty() ? 0.0 : cumulativeFlux.back(); }
    // r with Q(r) = q Q(maxRadius), 0 <= q <= 1 (linear interpolation of the samples).
    double radiusAtFraction(double q) const;
    // Q(r), m3/s (linear interpolation of the samples; Q(maxRadius) beyond).
    double fluxBelow(double r) const;
};

struct FluxSampling {
    int radialSamples = 400; // intervals on [0, maxRadius]
    int azimuths = 8;        // rays at (k + 1/2) 2 pi / azimuths
};

FluxProfile fluxProfile(const FlowFn& flow, double z, double maxRadius, const FluxSampling& sampling = {});

struct Seed {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    double fluxFraction = 0.0; // q of the seed (the midpoint of its flux ring)
    double weight = 0.0;       // share of the flow rate the streamline represents (sum 1)
    bool movedInward = false;  // the spiral point was outside the faceted wall: moved inward
};

// The golden angle pi (3 - sqrt 5), rad: azimuth increment between successive seeds.
double goldenAngle();

// n seeds: seed k at flux fraction q_k = (k + 1/2)/n, radius profile.radiusAtFraction(q_k),
// azimuth k * goldenAngle(), weight 1/n (midpoint rule in q, so the plain mean over the
// streamlines is the flux-weighted mean). A seed outside the mesh (the faceted wall lies inside
// the nominal circle) is moved inward along its ray to the nearest inside sample radius.
std::vector<Seed> fluxWeightedSeeds(const FlowFn& flow, const FluxProfile& profile, int n);

} // namespace fnz::postproc
