#include "ElasticFibers.h"

#include "FiberFile.h"
#include "FiberFragments.h"
#include "InputError.h"
#include "SteadyState.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace fnz::postproc {

using Eigen::Vector3d;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// a / b, NaN when b is 0.
double ratio(std::size_t a, std::size_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : nan; }

// Bin of the bending deviation d = 1 - endToEnd/contour: 0 for d < 1e-12, then one per decade up to 1.
std::size_t bendingBin(double d)
{
    if (!(d >= std::pow(10.0, -bendingDecades))) return 0;
    const int k = static_cast<int>(std::floor(std::log10(d))) + bendingDecades + 1; // 1e-12 -> 1
    return static_cast<std::size_t>(std::clamp(k, 1, bendingDecades));
}

struct Tracked {
    FiberLife life;
    std::set<std::pair<long, long>> broken; // fiber-local sphere pairs of its broken bonds
};

// One frame's bending samples in one region.
struct RegionSums {
    double sumDeviation = 0.0, sumCurvature = 0.0, largestCurvature = 0.0, largestDeviation = 0.0;
    std::size_t samples = 0, bent = 0;
    std::vector<std::size_t> histogram = std::vector<std::size_t>(bendingDecades + 1, 0);
};

struct FrameBending {
    double time = 0.0;
    std::vector<RegionSums> regions;
};

LengthPopulation population(const std::string& name, const std::vector<const std::vector<double>*>& fibers,
                            const std::vector<double>& edges)
{
    LengthPopulation p;
    p.name = name;
    p.fibers = fibers.size();
    const std::size_t bins = edges.size() - 1;
    p.count.assign(bins, 0);
    p.lengthSum.assign(bins, 0.0);
    double sum = 0.0, sum2 = 0.0;
    p.shortest = fibers.empty() ? nan : std::numeric_limits<double>::infinity();
    p.longest = fibers.empty() ? nan : 0.0;
    for (const std::vector<double>* l : fibers) {
        p.fragments += l->size();
        p.brokenFibers += l->size() > 1;
        for (double x : *l) {
            sum += x, sum2 += x * x;
            p.shortest = std::min(p.shortest, x), p.longest = std::max(p.longest, x);
            const double w = edges.back() / static_cast<double>(bins);
            const auto b = std::min(bins - 1, static_cast<std::size_t>(x / w));
            ++p.count[b];
            p.lengthSum[b] += x;
        }
    }
    p.numberMean = p.fragments ? sum / static_cast<double>(p.fragments) : nan;
    p.weightMean = sum > 0.0 ? sum2 / sum : nan;
    // Ratio estimator with fibers as clusters: R = sum Y / sum X (Y: a fiber's summed length, X: its
    // fragments), var(R) = n / (n - 1) sum (Y - R X)^2 / (sum X)^2.
    p.numberMeanStdError = nan;
    if (fibers.size() >= 2) {
        double ss = 0.0;
        for (const std::vector<double>* l : fibers) {
            double y = 0.0;
            for (double x : *l) y += x;
            const double e = y - p.numberMean * static_cast<double>(l->size());
            ss += e * e;
        }
        const auto n = static_cast<double>(fibers.size());
        p.numberMeanStdError = std::sqrt(n / (n - 1.0) * ss) / static_cast<double>(p.fragments);
    }
    return p;
}

} // namespace

struct ElasticFiberTracker::Impl {
    std::vector<NozzleRegion> regions;
    nozzle::NozzleGeometry g;
    ElasticSettings settings;
    double lastTime = -std::numeric_limits<double>::infinity();
    std::map<long, Tracked> fibers;
    std::vector<BondBreak> events;
    std::vector<FrameBending> frames;
};

ElasticFiberTracker::ElasticFiberTracker(std::vector<NozzleRegion> regions, const nozzle::NozzleGeometry& g,
                                         const ElasticSettings& s)
    : impl_(std::make_unique<Impl>())
{
    impl_->regions = std::move(regions);
    impl_->g = g;
    impl_->settings = s;
}

ElasticFiberTracker::~ElasticFiberTracker() = default;

void ElasticFiberTracker::add(const io::FiberFrame& fr, const std::string& where)
{
    Impl& m = *impl_;
    if (!(fr.time > m.lastTime))
        throw InputError(where + ": frame time " + std::to_string(fr.time) + " s is not after the previous frame's " +
                         std::to_string(m.lastTime) + " s; expected frames in time order");
    m.lastTime = fr.time;
    const std::vector<std::vector<std::size_t>> bonds = bondsByFiber(fr, where);
    FrameBending& frame = m.frames.emplace_back();
    frame.time = fr.time;
    frame.regions.resize(m.regions.size());
    for (std::size_t f = 0; f < fr.fiberId.size(); ++f) {
        const std::vector<Fragment> frags = fiberFragments(fr, f, bonds[f]);
        const long id = fr.fiberId[f], first = fr.firstSphere[f];
        std::set<std::pair<long, long>> broken;
        for (std::size_t b : bonds[f])
            if (fr.bondState[b] == 1) {
                const long i = fr.bondSpheres[b][0] - first, j = fr.bondSpheres[b][1] - first;
                broken.insert({std::min(i, j), std::max(i, j)});
            }
        std::vector<double> lengths;
        for (const Fragment& x : frags) lengths.push_back(x.length);
        const auto [it, isNew] = m.fibers.try_emplace(id);
        Tracked& t = it->second;
        if (isNew) {
            t.life.fiber = id;
            t.life.firstTime = fr.time;
            t.life.firstLengths = lengths;
            t.life.firstBroken = static_cast<int>(broken.size());
        }
        for (const auto& pair : broken)
            if (!t.broken.count(pair))
                m.events.push_back({fr.time, isNew ? nan : t.life.lastTime, id, pair.first, pair.second, fr.centroid[f]});
        t.broken = std::move(broken);
        t.life.lastTime = fr.time;
        t.life.lastLengths = std::move(lengths);
        t.life.lastBroken = static_cast<int>(t.broken.size());
        t.life.lastCentroid = fr.centroid[f];

        const bool bent = fr.fiberState.size() == fr.fiberId.size() && (fr.fiberState[f] & 1);
        for (const Fragment& x : frags) {
            const std::vector<Vector3d> axis = fragmentAxis(fr, f, x);
            if (axis.size() < 3) continue;
            const ChainShape s = chainShape(axis);
            const double dev = std::max(0.0, 1.0 - s.straightness);
            for (std::size_t k = 0; k < m.regions.size(); ++k) {
                if (!inRegion(m.regions[k], m.g, x.centroid)) continue;
                RegionSums& r = frame.regions[k];
                r.sumDeviation += dev, r.sumCurvature += s.maxCurvature, ++r.samples, r.bent += bent;
                r.largestCurvature = std::max(r.largestCurvature, s.maxCurvature);
                r.largestDeviation = std::max(r.largestDeviation, dev);
                ++r.histogram[bendingBin(dev)];
            }
        }
    }
}

ElasticResult ElasticFiberTracker::result(const std::map<long, double>& exits, double steadyStart) const
{
    const Impl& m = *impl_;
    ElasticResult r;
    r.frames = m.frames.size();
    for (const FrameBending& f : m.frames) r.steadyFrames += f.time >= steadyStart;
    r.events = m.events;
    std::stable_sort(r.events.begin(), r.events.end(), [](const BondBreak& a, const BondBreak& b) { return a.time < b.time; });

    for (std::size_t k = 0; k < m.regions.size(); ++k) {
        // Pooled over the steady frames; the batch means run over the per-frame means.
        RegionSums s;
        std::vector<double> frameDeviation, frameCurvature;
        for (const FrameBending& f : m.frames) {
            if (f.time < steadyStart) continue;
            const RegionSums& x = f.regions[k];
            s.sumDeviation += x.sumDeviation, s.sumCurvature += x.sumCurvature;
            s.samples += x.samples, s.bent += x.bent;
            s.largestCurvature = std::max(s.largestCurvature, x.largestCurvature);
            s.largestDeviation = std::max(s.largestDeviation, x.largestDeviation);
            for (std::size_t b = 0; b < s.histogram.size(); ++b) s.histogram[b] += x.histogram[b];
            if (!x.samples) continue;
            frameDeviation.push_back(x.sumDeviation / static_cast<double>(x.samples));
            frameCurvature.push_back(x.sumCurvature / static_cast<double>(x.samples));
        }
        BendingRegion b;
        b.region = m.regions[k].name;
        b.frames = r.steadyFrames, b.samples = s.samples, b.bent = s.bent;
        const double n = static_cast<double>(s.samples);
        b.meanDeviation = s.samples ? s.sumDeviation / n : nan;
        b.meanCurvature = s.samples ? s.sumCurvature / n : nan;
        b.deviationStdError = batchMeans(frameDeviation, m.settings.batches).standardError;
        b.curvatureStdError = batchMeans(frameCurvature, m.settings.batches).standardError;
        b.largestCurvature = s.samples ? s.largestCurvature : nan;
        b.largestDeviation = s.samples ? s.largestDeviation : nan;
        b.histogram = s.histogram;
        r.bending.push_back(std::move(b));

        BreakRegion br;
        br.region = m.regions[k].name;
        std::set<long> fibers;
        for (const BondBreak& e : r.events)
            if (inRegion(m.regions[k], m.g, e.x)) ++br.bonds, fibers.insert(e.fiber);
        br.fibers = fibers.size();
        r.breaks.push_back(std::move(br));
    }

    std::vector<const std::vector<double>*> entering, leaving;
    double longest = 0.0;
    for (const auto& [id, t] : m.fibers) {
        FiberLife life = t.life;
        if (const auto e = exits.find(id); e != exits.end()) life.exited = true, life.exitTime = e->second;
        else life.exitTime = nan;
        for (double x : life.firstLengths) longest = std::max(longest, x);
        for (double x : life.lastLengths) longest = std::max(longest, x);
        r.fibers.push_back(std::move(life));
    }
    for (const auto& [id, time] : exits) r.exitsWithoutFrame += !m.fibers.count(id);
    for (const FiberLife& f : r.fibers) {
        entering.push_back(&f.firstLengths);
        if (f.exited) leaving.push_back(&f.lastLengths);
    }
    const std::size_t bins = std::max<std::size_t>(1, m.settings.lengthBins);
    const double top = longest > 0.0 ? 1.1 * longest : 1.0;
    for (std::size_t b = 0; b <= bins; ++b) r.lengthEdges.push_back(top * static_cast<double>(b) / static_cast<double>(bins));
    r.lengths.push_back(population("entering", entering, r.lengthEdges));
    r.lengths.push_back(population("leaving", leaving, r.lengthEdges));
    return r;
}

// ---- tables ---------------------------------------------------------------------------------

std::string bendingTable(const ElasticResult& r)
{
    std::ostringstream t;
    t.precision(10);
    t << "region,frames,samples,bentFraction,meanDeviation,deviationStdError,largestDeviation,meanCurvature,"
         "curvatureStdError,largestCurvature\n";
    for (const BendingRegion& b : r.bending)
        t << b.region << ',' << b.frames << ',' << b.samples << ','
          << ratio(b.bent, b.samples) << ',' << b.meanDeviation
          << ',' << b.deviationStdError << ',' << b.largestDeviation << ',' << b.meanCurvature << ','
          << b.curvatureStdError << ',' << b.largestCurvature << '\n';
    return t.str();
}

std::string bendingHistogramTable(const ElasticResult& r)
{
    std::ostringstream t;
    t.precision(10);
    t << "region,binLo,binHi,samples,fraction\n";
    for (const BendingRegion& b : r.bending)
        for (std::size_t k = 0; k < b.histogram.size(); ++k) {
            const double lo = k == 0 ? 0.0 : std::pow(10.0, static_cast<double>(k) - bendingDecades - 1);
            const double hi = std::pow(10.0, static_cast<double>(k) - bendingDecades);
            t << b.region << ',' << lo << ',' << hi << ',' << b.histogram[k] << ','
              << ratio(b.histogram[k], b.samples) << '\n';
        }
    return t.str();
}

std::string brokenBondsTable(const ElasticResult& r)
{
    std::ostringstream t;
    t << "region,brokenBonds,fibers\n";
    for (const BreakRegion& b : r.breaks) t << b.region << ',' << b.bonds << ',' << b.fibers << '\n';
    return t.str();
}

std::string bondBreaksTable(const ElasticResult& r)
{
    std::ostringstream t;
    t.precision(10);
    t << "time,previousTime,fiber,sphereA,sphereB,x,y,z,r\n";
    for (const BondBreak& e : r.events)
        t << e.time << ',' << e.previousTime << ',' << e.fiber << ',' << e.sphereA << ',' << e.sphereB << ',' << e.x.x()
          << ',' << e.x.y() << ',' << e.x.z() << ',' << std::hypot(e.x.x(), e.x.y()) << '\n';
    return t.str();
}

std::string fragmentLengthsTable(const ElasticResult& r)
{
    std::ostringstream t;
    t.precision(10);
    t << "population,binLo,binHi,fragments,fraction,lengthFraction\n";
    for (const LengthPopulation& p : r.lengths) {
        double total = 0.0;
        for (double x : p.lengthSum) total += x;
        for (std::size_t b = 0; b < p.count.size(); ++b)
            t << p.name << ',' << r.lengthEdges[b] << ',' << r.lengthEdges[b + 1] << ',' << p.count[b] << ','
              << ratio(p.count[b], p.fragments) << ','
              << (total > 0.0 ? p.lengthSum[b] / total : nan) << '\n';
    }
    return t.str();
}

std::string fragmentSummaryTable(const ElasticResult& r)
{
    std::ostringstream t;
    t.precision(10);
    t << "population,fibers,fragments,fragmentsPerFiber,brokenFibers,numberMeanLength,numberMeanLengthStdError,"
         "weightMeanLength,shortest,longest\n";
    for (const LengthPopulation& p : r.lengths)
        t << p.name << ',' << p.fibers << ',' << p.fragments << ','
          << ratio(p.fragments, p.fibers) << ',' << p.brokenFibers
          << ',' << p.numberMean << ',' << p.numberMeanStdError << ',' << p.weightMean << ',' << p.shortest << ','
          << p.longest << '\n';
    return t.str();
}

std::string fiberFragmentsTable(const ElasticResult& r)
{
    std::ostringstream t;
    t.precision(10);
    t << "fiber,firstTime,firstFragments,firstBrokenBonds,lastTime,lastFragments,lastBrokenBonds,exited,exitTime,lastZ,"
         "firstLengths,lastLengths\n";
    const auto list = [&](const std::vector<double>& l) {
        for (std::size_t k = 0; k < l.size(); ++k) t << (k ? ";" : "") << l[k];
    };
    for (const FiberLife& f : r.fibers) {
        t << f.fiber << ',' << f.firstTime << ',' << f.firstLengths.size() << ',' << f.firstBroken << ',' << f.lastTime
          << ',' << f.lastLengths.size() << ',' << f.lastBroken << ',' << f.exited << ',' << f.exitTime << ','
          << f.lastCentroid.z() << ',';
        list(f.firstLengths);
        t << ',';
        list(f.lastLengths);
        t << '\n';
    }
    return t.str();
}

} // namespace fnz::postproc
