#include "AlignmentContacts.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace fnz::postproc {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr std::size_t variables = 4; // contacts, contactForce, maxContactForce, wallForce

double valueOf(const ContactSample& f, std::size_t variable)
{
    switch (variable) {
    case 0: return static_cast<double>(f.contacts);
    case 1: return f.contactForce;
    case 2: return f.maxContactForce;
    default: return f.wallForce;
    }
}

// The bins of one variable: their edges and the rule that puts a value into one of them.
struct Binning {
    std::string variable;
    std::vector<double> lo, hi;
    bool integer = false;            // contacts: [k, k + 1), the last [maxCount, inf)
    double logLo = 0.0, logHi = 0.0; // forces: log of the positive range
    int logBins = 0;

    std::size_t index(double v) const
    {
        if (integer) return static_cast<std::size_t>(std::min(v, lo.back()));
        if (v == 0.0) return 0;
        if (logBins == 1) return 1;
        const double t = (std::log(v) - logLo) / (logHi - logLo);
        return 1 + static_cast<std::size_t>(std::clamp(std::floor(t * logBins), 0.0, logBins - 1.0));
    }
};

Binning countBinning(long maxCount)
{
    Binning b{"contacts", {}, {}, true};
    for (long k = 0; k <= maxCount; ++k) {
        b.lo.push_back(static_cast<double>(k));
        b.hi.push_back(k == maxCount ? inf : static_cast<double>(k + 1));
    }
    return b;
}

// The zero bin, then `bins` logarithmic bins over [smallest, largest] (none if nothing is positive).
Binning forceBinning(const std::string& variable, double smallest, double largest, int bins)
{
    Binning b{variable, {0.0}, {0.0}};
    if (!(largest > 0.0)) return b;
    b.logLo = std::log(smallest);
    b.logHi = std::log(largest);
    b.logBins = largest > smallest ? bins : 1;
    const auto edge = [&](int k) {
        return k == 0 ? smallest : k == b.logBins ? largest : std::exp(b.logLo + (b.logHi - b.logLo) * k / b.logBins);
    };
    for (int k = 0; k < b.logBins; ++k) b.lo.push_back(edge(k)), b.hi.push_back(edge(k + 1));
    return b;
}

// Sums of one bin: overall, per batch of frames, per fiber.
struct Accumulator {
    std::size_t n = 0;
    double sumDev = 0.0, sumDev2 = 0.0, sumValue = 0.0;
    std::vector<double> batchN, batchDev, batchValue;
    std::unordered_map<long, std::pair<double, double>> fiber; // id -> (samples, sum of deviations)
};

// Ratio estimator of the mean sum(S_g) / sum(n_g) over sampling units g (batches, fibers):
// SE^2 = G/(G-1) sum_g (S_g - mean n_g)^2 / N^2; NaN with fewer than two non-empty units.
double ratioStdError(const std::vector<double>& n, const std::vector<double>& s, double mean)
{
    double total = 0.0, sum2 = 0.0;
    std::size_t nonEmpty = 0;
    for (std::size_t g = 0; g < n.size(); ++g) {
        total += n[g];
        sum2 += (s[g] - mean * n[g]) * (s[g] - mean * n[g]);
        nonEmpty += n[g] > 0.0;
    }
    if (nonEmpty < 2) return nan;
    const double units = static_cast<double>(n.size());
    return std::sqrt(units / (units - 1.0) * sum2) / total;
}

} // namespace

void ForceRanges::add(const std::vector<ContactSample>& frame)
{
    for (const ContactSample& f : frame)
        for (std::size_t v = 0; v < variables; ++v) {
            const double x = valueOf(f, v);
            if (!(x >= 0.0) || !std::isfinite(x))
                throw std::invalid_argument("negative or non-finite contact value of fiber " + std::to_string(f.fiber));
            if (v > 0 && x > 0.0)
                smallest[v - 1] = std::min(smallest[v - 1], x), largest[v - 1] = std::max(largest[v - 1], x);
        }
}

struct AlignmentContactBins::Impl {
    std::vector<NozzleRegion> regions;
    nozzle::NozzleGeometry g;
    std::vector<Binning> binnings;
    std::size_t frames = 0, batches = 0, added = 0;
    std::vector<std::vector<std::vector<Accumulator>>> acc; // [region][variable][bin]
};

AlignmentContactBins::AlignmentContactBins(std::vector<NozzleRegion> regions, const nozzle::NozzleGeometry& g,
                                           const ForceRanges& r, std::size_t frames, const AlignmentContactSettings& s)
    : impl_(std::make_unique<Impl>())
{
    if (s.maxCount < 1 || s.forceBins < 1)
        throw std::invalid_argument("alignmentContacts: need maxCount >= 1 and forceBins >= 1");
    Impl& m = *impl_;
    m.regions = std::move(regions);
    m.g = g;
    m.binnings = {countBinning(s.maxCount), forceBinning("contactForce", r.smallest[0], r.largest[0], s.forceBins),
                  forceBinning("maxContactForce", r.smallest[1], r.largest[1], s.forceBins),
                  forceBinning("wallForce", r.smallest[2], r.largest[2], 1)};
    m.frames = frames;
    m.batches = frames >= 4 ? std::min(s.batches, frames / 2) : 0;
    m.acc.resize(m.regions.size());
    for (auto& region : m.acc) {
        region.resize(variables);
        for (std::size_t v = 0; v < variables; ++v) {
            region[v].resize(m.binnings[v].lo.size());
            for (Accumulator& a : region[v]) a.batchN.assign(m.batches, 0.0), a.batchDev = a.batchValue = a.batchN;
        }
    }
}

AlignmentContactBins::~AlignmentContactBins() = default;

void AlignmentContactBins::add(const std::vector<ContactSample>& frame)
{
    Impl& m = *impl_;
    if (m.added == m.frames) throw std::logic_error("AlignmentContactBins: more frames than announced");
    // Frame i of F falls in batch floor(i B / F): B contiguous batches of floor(F/B) or ceil(F/B) frames.
    const std::size_t batch = m.batches ? m.added * m.batches / m.frames : 0;
    ++m.added;
    for (const ContactSample& f : frame) {
        const double pz = f.p.normalized().z(), dev = 1.0 - pz * pz;
        for (std::size_t k = 0; k < m.regions.size(); ++k) {
            if (!inRegion(m.regions[k], m.g, f.x)) continue;
            for (std::size_t v = 0; v < variables; ++v) {
                const double x = valueOf(f, v);
                Accumulator& a = m.acc[k][v][m.binnings[v].index(x)];
                ++a.n;
                a.sumDev += dev, a.sumDev2 += dev * dev, a.sumValue += x;
                if (m.batches) a.batchN[batch] += 1.0, a.batchDev[batch] += dev, a.batchValue[batch] += x;
                auto& c = a.fiber[f.fiber];
                c.first += 1.0, c.second += dev;
            }
        }
    }
}

std::vector<AlignmentBin> AlignmentContactBins::result() const
{
    const Impl& m = *impl_;
    if (m.added != m.frames) throw std::logic_error("AlignmentContactBins: fewer frames than announced");
    std::vector<AlignmentBin> out;
    for (std::size_t k = 0; k < m.regions.size(); ++k)
        for (std::size_t v = 0; v < variables; ++v)
            for (std::size_t j = 0; j < m.binnings[v].lo.size(); ++j) {
                const Accumulator& a = m.acc[k][v][j];
                AlignmentBin b{m.regions[k].name, m.binnings[v].variable, m.binnings[v].lo[j], m.binnings[v].hi[j],
                               a.n, a.fiber.size(), m.batches};
                const double n = static_cast<double>(a.n);
                b.meanValue = a.n ? a.sumValue / n : nan;
                b.meanDeviation = a.n ? a.sumDev / n : nan;
                b.valueStdError = m.batches ? ratioStdError(a.batchN, a.batchValue, b.meanValue) : nan;
                b.deviationStdError = m.batches ? ratioStdError(a.batchN, a.batchDev, b.meanDeviation) : nan;
                std::vector<double> cn, cs;
                for (const auto& [id, c] : a.fiber) cn.push_back(c.first), cs.push_back(c.second);
                b.fiberStdError = ratioStdError(cn, cs, b.meanDeviation);
                b.naiveStdError =
                    a.n > 1 ? std::sqrt(std::max(0.0, a.sumDev2 - n * b.meanDeviation * b.meanDeviation) / (n - 1.0) / n)
                            : nan;
                out.push_back(b);
            }
    return out;
}

std::vector<AlignmentBin> alignmentContacts(const std::vector<NozzleRegion>& regions, const nozzle::NozzleGeometry& g,
                                            const std::vector<ContactFrame>& frames, const AlignmentContactSettings& s)
{
    ForceRanges ranges;
    for (const ContactFrame& f : frames) ranges.add(f.fibers);
    AlignmentContactBins bins(regions, g, ranges, frames.size(), s);
    for (const ContactFrame& f : frames) bins.add(f.fibers);
    return bins.result();
}

std::string alignmentContactsTable(const std::vector<AlignmentBin>& bins)
{
    std::ostringstream t;
    t.precision(10);
    t << "region,variable,binLo,binHi,samples,fibers,meanValue,valueStdError,meanDeviation,deviationStdError,"
         "fiberStdError,naiveStdError,batches\n";
    for (const AlignmentBin& b : bins)
        t << b.region << ',' << b.variable << ',' << b.lo << ',' << b.hi << ',' << b.samples << ',' << b.fibers << ','
          << b.meanValue << ',' << b.valueStdError << ',' << b.meanDeviation << ',' << b.deviationStdError << ','
          << b.fiberStdError << ',' << b.naiveStdError << ',' << b.batches << '\n';
    return t.str();
}

} // namespace fnz::postproc
