// The outlet's orientation by radial bin, and A_zz weighted by the flow through each bin. Exits sample the
// streamlines in the proportion they have reached the outlet, not in the proportion of the flow: a run
// shorter than the near-wall residence times (postproc/results/nozzlePaper/README.md) under-samples the
// outer bins, and the plain mean of the exits is then biased towards the centre. The flow-weighted mean
// says what the sampled bins give for the whole flow, and how much of the flow no bin sample represents.
#pragma once

#include "StreamlineSeeding.h"

#include <cstddef>
#include <vector>

namespace fnz::postproc {

struct OutletBin {
    double xiLo = 0.0, xiHi = 0.0; // r / R_outlet
    std::size_t samples = 0;
    double azz = 0.0, stdError = 0.0; // mean p_z p_z and its standard error (independent exits); NaN if < 2 samples
    double flowFraction = 0.0;        // share of the outlet flow through the annulus (0 without a flux profile)
};

// `bins` equal bins in xi of the exits (xi = r / R_outlet, p_z^2 per exit; xi >= 1 in the last bin), with the
// flow fraction of each annulus from `flux` (the axial flux profile of a plane just above the outlet) when given.
std::vector<OutletBin> outletBins(const std::vector<double>& xi, const std::vector<double>& pzz, int bins,
                                  const FluxProfile* flux, double outletRadius);

struct FlowWeightedAzz {
    double azz = 0.0, stdError = 0.0;
    double unsampledFlow = 1.0; // share of the flow in bins with fewer than minSamples exits (left out)
};

// sum_b w_b A_b / W over the bins with at least minSamples exits (W = sum of their w_b), SE = sqrt(sum_b
// (w_b / W)^2 SE_b^2); NaN where no bin qualifies.
FlowWeightedAzz flowWeightedAzz(const std::vector<OutletBin>& bins, std::size_t minSamples);

} // namespace fnz::postproc
