#include "Flow.h"
#include "Parallel.h"

#include "FoamFlow.h"

#include <cmath>
#include <type_traits>

namespace fnz::dem {

namespace {

// Points from which the analytic fields are sampled by every thread (below, starting the threads costs
// more than the loop).
constexpr std::size_t parallelPoints = 4096;

} // namespace

FlowSample SimpleShear::at(const Eigen::Vector3d& x, double rateFactor) const
{
    const double g = shearRate * rateFactor;
    FlowSample s;
    s.u = Eigen::Vector3d(g * x.z(), 0.0, 0.0);
    s.L(0, 2) = g;
    return s;
}

FlowSample UniaxialExtension::at(const Eigen::Vector3d& x, double rateFactor) const
{
    const double e = extensionRate * rateFactor;
    FlowSample s;
    s.u = Eigen::Vector3d(-0.5 * e * x.x(), -0.5 * e * x.y(), e * x.z());
    s.L.diagonal() << -0.5 * e, -0.5 * e, e;
    return s;
}

FlowSample FoamFlow::at(const Eigen::Vector3d& x, double rateFactor) const
{
    FlowSample s;
    Eigen::Vector3d omega;
    int hint = -1;
    sampleFoam(*field, rateFactor, std::span(&x, 1), std::span(&hint, 1), std::span(&s.u, 1), std::span(&omega, 1), {});
    const mesh::FlowSampler::Sample full = field->sampler().sample(x);
    if (full.inside) s.L = rateFactor * full.gradU;
    return s;
}

const FoamField* Flow::foam() const
{
    const FoamFlow* f = std::get_if<FoamFlow>(&field);
    return f ? f->field.get() : nullptr;
}

namespace {

// The full-rate analytic flow at the origin (its L is uniform).
FlowSample fullRateAtOrigin(const FlowField& field) { return sampleFlowAt(Flow{field, 0.0}, 1.0, Eigen::Vector3d::Zero()); }

} // namespace

double Flow::effectiveShearRate() const
{
    if (const FoamField* f = foam()) return f->maxShearRate();
    return fnz::dem::effectiveShearRate(fullRateAtOrigin(field).L);
}

double Flow::gradientBound() const
{
    if (const FoamField* f = foam()) return f->maxGradient();
    return fullRateAtOrigin(field).L.norm();
}

double Flow::shrinkBound() const
{
    if (const FoamField* f = foam()) return f->maxShrinkRate();
    return fnz::dem::shrinkRate(fullRateAtOrigin(field).L);
}

double Flow::speedScale(double radius) const
{
    if (const FoamField* f = foam()) return f->maxSpeed();
    const FlowSample s = fullRateAtOrigin(field);
    return s.L.norm() * radius;
}

void sampleFlow(const Flow& flow, double t, std::span<const Eigen::Vector3d> x, std::span<Eigen::Vector3d> u,
                std::span<Eigen::Vector3d> omegaF, std::span<int> hints, std::span<unsigned char> outside,
                std::span<double> shearRate)
{
    const double factor = flow.rateFactor(t);
    const bool rates = shearRate.size() == x.size();
    std::visit(
        [&](const auto& field) {
            if constexpr (std::is_same_v<std::decay_t<decltype(field)>, FoamFlow>) {
                sampleFoam(*field.field, factor, x, hints, u, omegaF, outside, shearRate);
                return;
            } else if constexpr (std::is_same_v<std::decay_t<decltype(field)>, SimpleShear>) {
                // The common case without a per-point gradient: u = (g z, 0, 0), omega_f = (0, g/2, 0).
                const double g = field.shearRate * factor;
                const Eigen::Vector3d spin(0.0, 0.5 * g, 0.0);
                forEach(x.size(), parallelPoints, [&](std::size_t k) {
                    u[k] = Eigen::Vector3d(g * x[k].z(), 0.0, 0.0);
                    omegaF[k] = spin;
                    if (rates) shearRate[k] = std::abs(g);
                });
                return;
            }
            forEach(x.size(), parallelPoints, [&](std::size_t k) {
                const FlowSample s = field.at(x[k], factor);
                u[k] = s.u;
                omegaF[k] = fluidAngularVelocity(s.L);
                if (rates) shearRate[k] = fnz::dem::effectiveShearRate(s.L);
            });
        },
        flow.field);
}

FlowSample sampleFlowAt(const Flow& flow, double t, const Eigen::Vector3d& x)
{
    const double factor = flow.rateFactor(t);
    return std::visit([&](const auto& field) { return field.at(x, factor); }, flow.field);
}

} // namespace fnz::dem
