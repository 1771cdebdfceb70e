#include "OutletProfile.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fnz::postproc {

std::vector<OutletBin> outletBins(const std::vector<double>& xi, const std::vector<double>& pzz, int bins,
                                  const FluxProfile* flux, double outletRadius)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<OutletBin> out(static_cast<std::size_t>(bins));
    std::vector<double> sum(out.size(), 0.0), sum2(out.size(), 0.0);
    for (std::size_t k = 0; k < xi.size(); ++k) {
        const auto b = std::min<std::size_t>(out.size() - 1, static_cast<std::size_t>(std::max(0.0, xi[k]) * bins));
        sum[b] += pzz[k], sum2[b] += pzz[k] * pzz[k], ++out[b].samples;
    }
    const bool flowKnown = flux && flux->flowRate() > 0.0;
    for (std::size_t b = 0; b < out.size(); ++b) {
        OutletBin& o = out[b];
        o.xiLo = static_cast<double>(b) / bins;
        o.xiHi = static_cast<double>(b + 1) / bins;
        const double n = static_cast<double>(o.samples);
        o.azz = o.samples ? sum[b] / n : nan;
        const double var = o.samples > 1 ? std::max(0.0, (sum2[b] - n * o.azz * o.azz) / (n - 1.0)) : nan;
        o.stdError = std::sqrt(var / n);
        if (flowKnown)
            o.flowFraction = (flux->fluxBelow(o.xiHi * outletRadius) - flux->fluxBelow(o.xiLo * outletRadius)) / flux->flowRate();
    }
    return out;
}

FlowWeightedAzz flowWeightedAzz(const std::vector<OutletBin>& bins, std::size_t minSamples)
{
    FlowWeightedAzz r;
    double weight = 0.0, total = 0.0, mean = 0.0, var = 0.0;
    for (const OutletBin& b : bins) {
        total += b.flowFraction;
        if (b.samples < std::max<std::size_t>(minSamples, 2)) continue;
        weight += b.flowFraction;
        mean += b.flowFraction * b.azz;
        var += b.flowFraction * b.flowFraction * b.stdError * b.stdError;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.unsampledFlow = total > 0.0 ? 1.0 - weight / total : 1.0;
    r.azz = weight > 0.0 ? mean / weight : nan;
    r.stdError = weight > 0.0 ? std::sqrt(var) / weight : nan;
    return r;
}

} // namespace fnz::postproc
