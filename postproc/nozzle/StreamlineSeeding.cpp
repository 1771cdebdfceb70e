#include "StreamlineSeeding.h"

#include "InputError.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fnz::postproc {

using Eigen::Vector3d;

double goldenAngle() { return std::numbers::pi * (3.0 - std::sqrt(5.0)); }

double FluxProfile::radiusAtFraction(double q) const
{
    if (radius.size() < 2 || !(flowRate() > 0.0)) throw std::logic_error("FluxProfile: no flux");
    const double target = std::clamp(q, 0.0, 1.0) * flowRate();
    const auto it = std::lower_bound(cumulativeFlux.begin(), cumulativeFlux.end(), target);
    if (it == cumulativeFlux.begin()) return radius.front();
    if (it == cumulativeFlux.end()) return radius.back();
    const std::size_t i = static_cast<std::size_t>(it - cumulativeFlux.begin());
    const double q0 = cumulativeFlux[i - 1], q1 = cumulativeFlux[i];
    const double s = q1 > q0 ? (target - q0) / (q1 - q0) : 0.0;
    return radius[i - 1] + s * (radius[i] - radius[i - 1]);
}

double FluxProfile::fluxBelow(double r) const
{
    if (radius.size() < 2) return 0.0;
    if (r <= radius.front()) return cumulativeFlux.front();
    if (r >= radius.back()) return cumulativeFlux.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(radius.begin(), radius.end(), r) - radius.begin());
    const double s = (r - radius[i - 1]) / (radius[i] - radius[i - 1]);
    return cumulativeFlux[i - 1] + s * (cumulativeFlux[i] - cumulativeFlux[i - 1]);
}

FluxProfile fluxProfile(const FlowFn& flow, double z, double maxRadius, const FluxSampling& sampling)
{
    if (sampling.radialSamples < 2 || sampling.azimuths < 1 || !(maxRadius > 0.0))
        throw std::invalid_argument("fluxProfile: need radialSamples >= 2, azimuths >= 1, maxRadius > 0");
    FluxProfile prof;
    prof.z = z;
    const int n = sampling.radialSamples;
    std::vector<double> w(static_cast<std::size_t>(n) + 1, 0.0);
    for (int k = 0; k < sampling.azimuths; ++k) {
        const double phi = (k + 0.5) * 2.0 * std::numbers::pi / sampling.azimuths;
        int hint = -1;
        for (int i = 0; i <= n; ++i) {
            const double r = maxRadius * i / n;
            const FlowPoint f = flow(Vector3d(r * std::cos(phi), r * std::sin(phi), z), hint);
            if (f.inside) w[i] += std::max(0.0, -f.u.z()) / sampling.azimuths;
        }
    }
    prof.radius.resize(w.size());
    prof.cumulativeFlux.assign(w.size(), 0.0);
    for (int i = 0; i <= n; ++i) prof.radius[i] = maxRadius * i / n;
    for (int i = 1; i <= n; ++i)
        prof.cumulativeFlux[i] = prof.cumulativeFlux[i - 1] + std::numbers::pi * (prof.radius[i] - prof.radius[i - 1]) *
                                                                   (w[i] * prof.radius[i] + w[i - 1] * prof.radius[i - 1]);
    if (!(prof.flowRate() > 0.0)) {
        std::string s = "no flow toward -z through the plane z = " + std::to_string(z) + " m within r < " +
                        std::to_string(maxRadius) + " m (the seed plane must cut the duct, flow toward -z)";
        throw InputError(s);
    }
    return prof;
}

std::vector<Seed> fluxWeightedSeeds(const FlowFn& flow, const FluxProfile& profile, int n)
{
    if (n < 1) throw std::invalid_argument("fluxWeightedSeeds: need at least one seed");
    std::vector<Seed> seeds;
    seeds.reserve(static_cast<std::size_t>(n));
    const double dr = profile.radius.back() / static_cast<double>(profile.radius.size() - 1);
    for (int k = 0; k < n; ++k) {
        Seed s;
        s.fluxFraction = (k + 0.5) / n;
        s.weight = 1.0 / n;
        double r = profile.radiusAtFraction(s.fluxFraction);
        const double phi = k * goldenAngle();
        const Vector3d dir(std::cos(phi), std::sin(phi), 0.0);
        int hint = -1;
        while (r > 0.0 && !flow(Vector3d(r * dir.x(), r * dir.y(), profile.z), hint).inside) {
            r = std::max(0.0, (std::ceil(r / dr) - 1.0) * dr);
            s.movedInward = true;
        }
        s.x = Vector3d(r * dir.x(), r * dir.y(), profile.z);
        seeds.push_back(s);
    }
    return seeds;
}

} // namespace fnz::postproc
