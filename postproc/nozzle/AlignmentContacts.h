// Per-fiber alignment against contacts (the paper's Fig. 14): the deviation from alignment 1 - p_z^2
// of every fiber sample (fiber x steady frame), binned by region and by the fiber's contact count,
// contact force, largest pair force and wall force, with standard errors that respect the
// correlation of the samples (batch means over frames, clusters by fiber). Method: postproc/README.md.
#pragma once

#include "NozzleRegions.h"

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace fnz::postproc {

// One fiber at one frame, with the frame's per-fiber contact fields (dem/io/FiberFile.h).
struct ContactSample {
    long fiber = 0;                              // persistent fiber id
    Eigen::Vector3d x = Eigen::Vector3d::Zero(); // centroid, m
    Eigen::Vector3d p = Eigen::Vector3d::UnitZ(); // orientation (normalised here)
    long contacts = 0;                           // touching sphere pairs with other fibers
    double contactForce = 0.0;                   // magnitude of the summed fiber-fiber force, N
    double maxContactForce = 0.0;                // largest pair force, N
    double wallForce = 0.0;                      // magnitude of the summed wall force, N
};

struct ContactFrame {
    double time = 0.0;
    std::vector<ContactSample> fibers;
};

struct AlignmentContactSettings {
    long maxCount = 6;        // contact-count bins 0, 1, ..., maxCount - 1 and ">= maxCount"
    int forceBins = 8;        // logarithmic bins over the observed positive range (plus the zero bin)
    std::size_t batches = 20; // batch-means batches over the frames (at most frames / 2)
};

// One row of alignmentContacts.csv.
struct AlignmentBin {
    std::string region, variable; // variable: contacts, contactForce, maxContactForce, wallForce
    double lo = 0.0, hi = 0.0;    // contacts: [lo, hi) (hi = inf for the last); forces: [0, 0] = zero, else log bins
    std::size_t samples = 0;      // fiber x frame samples in the bin
    std::size_t fibers = 0;       // distinct fibers among them
    std::size_t batches = 0;      // batches the batch-means errors used (0: too few frames)
    double meanValue = 0.0;       // mean of the variable in the bin
    double valueStdError = 0.0;   // its batch-means standard error
    double meanDeviation = 0.0;   // mean of 1 - p_z^2
    double deviationStdError = 0.0; // batch means over frames (ratio estimator)
    double fiberStdError = 0.0;      // clusters = fibers (each fiber's samples in the bin together)
    double naiveStdError = 0.0;      // sd / sqrt(samples), as if independent
};

// The positive range of each force (contactForce, maxContactForce, wallForce) over all samples of
// the frames, which the force bins of every region share. Pass every frame to `add` first.
struct ForceRanges {
    double smallest[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity()};
    double largest[3] = {0.0, 0.0, 0.0};
    // Throws std::invalid_argument for a negative or non-finite value, naming the fiber.
    void add(const std::vector<ContactSample>& frame);
};

// The binned statistics, fed frame by frame (so that the frames need not be held in memory). Every
// region gets every bin of every variable; empty bins have samples 0 and NaN means. Bins:
// contacts 0, 1, ..., maxCount - 1, [maxCount, inf); each force the zero bin [0, 0], then
// forceBins logarithmic bins over [smallest, largest] of its range (the last includes the largest;
// none if no value is positive); wallForce only the zero bin and one bin over the whole positive
// range (the fibers touching a wall). Memory: the sums per bin, per batch and per (fiber, bin).
class AlignmentContactBins {
public:
    // `frames`: how many frames add() will get (for the batches).
    AlignmentContactBins(std::vector<NozzleRegion> regions, const nozzle::NozzleGeometry& g, const ForceRanges& ranges,
                         std::size_t frames, const AlignmentContactSettings& s);
    ~AlignmentContactBins();
    void add(const std::vector<ContactSample>& frame); // frames in time order
    std::vector<AlignmentBin> result() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Both passes over frames held in memory, in time order (the steady window).
std::vector<AlignmentBin> alignmentContacts(const std::vector<NozzleRegion>& regions, const nozzle::NozzleGeometry& g,
                                            const std::vector<ContactFrame>& frames, const AlignmentContactSettings& s);

// CSV: region,variable,binLo,binHi,samples,fibers,meanValue,valueStdError,meanDeviation,
// deviationStdError,fiberStdError,naiveStdError,batches.
std::string alignmentContactsTable(const std::vector<AlignmentBin>& bins);

} // namespace fnz::postproc
