// Elastic (bonded, breakable) fibers through the nozzle, followed over the DEM frames: bending of
// the fragments per region over the steady window, bond breaks by region (where the fiber was in the
// first frame that shows the bond broken), and the fragment lengths of every fiber where it enters
// (its first frame) against where it leaves (its last frame before its exits.csv row). Method:
// postproc/README.md, "Elastic fibers".
#pragma once

#include "NozzleRegions.h"

#include <Eigen/Core>

#include <cstddef>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace fnz::io {
struct FiberFrame;
}

namespace fnz::postproc {

struct ElasticSettings {
    std::size_t lengthBins = 20; // equal bins of fragment length over [0, 1.1 x the longest fragment]
    std::size_t batches = 20;    // batch-means batches over the steady frames
};

// Decade bins of the bending deviation 1 - endToEnd/contour: [0, 1e-12), [1e-12, 1e-11), ..., [0.1, 1].
inline constexpr int bendingDecades = 12;

// A bond first seen broken in the frame at `time`.
struct BondBreak {
    double time = 0.0;         // s: the first frame with the bond broken
    double previousTime = 0.0; // s: the fiber's frame before it (NaN: broken in the fiber's first frame)
    long fiber = 0;
    long sphereA = 0, sphereB = 0;               // the bond's spheres, numbered within the fiber
    Eigen::Vector3d x = Eigen::Vector3d::Zero(); // the fiber's centroid in that frame, m
};

// A fiber's fragments where it enters and where it leaves (or was last seen).
struct FiberLife {
    long fiber = 0;
    double firstTime = 0.0, lastTime = 0.0; // s: its first and last frame
    std::vector<double> firstLengths, lastLengths; // fragment lengths (m) there, by first sphere
    int firstBroken = 0, lastBroken = 0;           // broken bonds there
    Eigen::Vector3d lastCentroid = Eigen::Vector3d::Zero();
    bool exited = false; // has an exits.csv row
    double exitTime = 0.0;
};

// Bending per region over the steady frames: samples are fragments with at least three whole rings
// (an unbroken fiber is one fragment), in the region of their centroid.
struct BendingRegion {
    std::string region;
    std::size_t frames = 0, samples = 0, bent = 0; // bent: samples of fibers with state bit 0
    double meanDeviation = 0.0, deviationStdError = 0.0; // 1 - endToEnd/contour: pooled mean, batch-means SE
    double meanCurvature = 0.0, curvatureStdError = 0.0; // largest Menger curvature, 1/m
    double largestCurvature = 0.0;                       // over all samples, 1/m
    double largestDeviation = 0.0;
    std::vector<std::size_t> histogram; // bendingDecades + 1 decade bins of 1 - endToEnd/contour
};

// Bond breaks per region (sections and their radial bins, the regions given).
struct BreakRegion {
    std::string region;
    std::size_t bonds = 0, fibers = 0; // broken bonds; distinct fibers with a break there
};

// Fragment lengths of one population ("entering": every fiber at its first frame; "leaving": every
// exited fiber at its last frame before the exit).
struct LengthPopulation {
    std::string name;
    std::size_t fibers = 0, fragments = 0, brokenFibers = 0; // brokenFibers: fibers in more than one piece
    double numberMean = 0.0, numberMeanStdError = 0.0; // sum L / fragments; SE with fibers as clusters (ratio estimator)
    double weightMean = 0.0;                           // sum L^2 / sum L
    double shortest = 0.0, longest = 0.0;
    std::vector<std::size_t> count; // fragments per length bin
    std::vector<double> lengthSum;  // summed fragment length per bin, m
};

struct ElasticResult {
    std::vector<BendingRegion> bending;
    std::vector<BreakRegion> breaks;
    std::vector<BondBreak> events; // in time order
    std::vector<FiberLife> fibers; // by fiber id
    std::vector<LengthPopulation> lengths; // entering, leaving
    std::vector<double> lengthEdges;       // lengthBins + 1 edges, m
    std::size_t frames = 0, steadyFrames = 0, exitsWithoutFrame = 0; // exits of fibers never seen in a frame
};

// Fed every frame in time order, so that one pass over the frames serves the other analyses too (needs the DEM's reader, dem/io/FiberFile.h; target fnz_fiberio) (with its spheres); `exits` maps the fibers of dem/exits.csv to their
// exit time. Memory: per fiber its first and last fragments and broken bonds.
class ElasticFiberTracker {
public:
    ElasticFiberTracker(std::vector<NozzleRegion> regions, const nozzle::NozzleGeometry& g, const ElasticSettings& s);
    ~ElasticFiberTracker();
    // Throws InputError naming `where` for bad bond data (bondsByFiber) or frames out of time order.
    void add(const io::FiberFrame& frame, const std::string& where);
    // Bending over the frames at or after steadyStart; fragments and breaks over all frames.
    ElasticResult result(const std::map<long, double>& exits, double steadyStart) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// CSV tables (10 significant digits):
// bending.csv: region,frames,samples,bentFraction,meanDeviation,deviationStdError,largestDeviation,
//   meanCurvature,curvatureStdError,largestCurvature;
// bendingHistogram.csv: region,binLo,binHi,samples,fraction (decades of 1 - endToEnd/contour);
// brokenBonds.csv: region,brokenBonds,fibers; bondBreaks.csv: time,previousTime,fiber,sphereA,sphereB,x,y,z,r;
// fragmentLengths.csv: population,binLo,binHi,fragments,fraction,lengthFraction;
// fragmentSummary.csv: population,fibers,fragments,fragmentsPerFiber,brokenFibers,numberMeanLength,
//   numberMeanLengthStdError,weightMeanLength,shortest,longest;
// fiberFragments.csv: fiber,firstTime,firstFragments,firstBrokenBonds,lastTime,lastFragments,lastBrokenBonds,
//   exited,exitTime,lastZ,firstLengths,lastLengths (lengths separated by ';').
std::string bendingTable(const ElasticResult& r);
std::string bendingHistogramTable(const ElasticResult& r);
std::string brokenBondsTable(const ElasticResult& r);
std::string bondBreaksTable(const ElasticResult& r);
std::string fragmentLengthsTable(const ElasticResult& r);
std::string fragmentSummaryTable(const ElasticResult& r);
std::string fiberFragmentsTable(const ElasticResult& r);

} // namespace fnz::postproc
