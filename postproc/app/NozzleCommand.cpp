#include "NozzleCommand.h"

#include "AlignmentContacts.h"
#include "CellOrientation.h"
#include "Dictionary.h"
#include "ElasticFibers.h"
#include "ExitRecords.h"
#include "FiberFile.h"
#include "FiberMeasures.h"
#include "FiberTable.h"
#include "FoamFieldWriter.h"
#include "FoamFlow.h"
#include "InputError.h"
#include "NozzleFrameStats.h"
#include "NozzleSettings.h"
#include "OutletProfile.h"
#include "Plots.h"
#include "SteadyOrientation.h"
#include "StreamlineCommand.h"
#include "TextFile.h"
#include "WallLoads.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>

namespace fnz::postproc {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr int outletRadialBins = 8; // equal bins in r / R_outlet for the outlet profile table
constexpr std::size_t outletMinBinSamples = 10; // exits a bin needs to enter the flow-weighted A_zz
// (i, j) of A11, A12, A13, A22, A23: the components whose errors follow AzzStdError in regionsSteady.csv.
constexpr std::array<std::pair<int, int>, 5> otherComponents{{{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}}};

struct OutletEstimate {
    std::string source; // "exits", "frames" or "" (none)
    SteadyOrientation steady;
    std::vector<double> time;
    std::vector<Matrix3d> samples;
    std::vector<double> radius; // exits: radius at exit (frames: empty)
};

void tensorColumns(std::ostringstream& o, const Matrix3d& a)
{
    o << ',' << a(0, 0) << ',' << a(0, 1) << ',' << a(0, 2) << ',' << a(1, 1) << ',' << a(1, 2) << ',' << a(2, 2);
}

std::vector<FiberSample> samplesOf(const io::FiberFrame& fr, const std::vector<FiberMeasure>& m,
                                   std::optional<double> fiberVolume)
{
    std::vector<FiberSample> out(fr.fiberId.size());
    for (std::size_t f = 0; f < out.size(); ++f)
        out[f] = {fr.fiberId[f], fr.centroid[f], fr.orientation[f], fiberVolume.value_or(m[f].volume), m[f].velocity};
    return out;
}

std::size_t regionIndex(const std::vector<NozzleRegion>& regions, const std::string& name)
{
    for (std::size_t k = 0; k < regions.size(); ++k)
        if (regions[k].name == name) return k;
    throw std::logic_error("no region " + name);
}

// ---- regional tables ------------------------------------------------------------------------

void writeRegionTables(const fs::path& dir, const std::vector<NozzleRegion>& regions, const nozzle::NozzleGeometry& g,
                       const std::vector<FrameStats>& stats, double steadyStart, std::size_t batches,
                       std::vector<double>& steadyFraction)
{
    std::ostringstream t;
    t.precision(10);
    t << "time,region,kind,zLo,zHi,xiLo,xiHi,volume,fibers,fiberVolume,volumeFraction,A11,A12,A13,A22,A23,A33\n";
    for (const FrameStats& fs : stats)
        for (std::size_t k = 0; k < regions.size(); ++k) {
            const NozzleRegion& r = regions[k];
            const RegionFrameStats& s = fs.regions[k];
            const double v = regionVolume(r, g);
            t << fs.time << ',' << r.name << ',' << r.kind << ',' << r.zLo << ',' << r.zHi << ',' << r.xiLo << ','
              << r.xiHi << ',' << v << ',' << s.fibers << ',' << s.fiberVolume << ',' << s.fiberVolume / v;
            tensorColumns(t, s.fibers ? Matrix3d(s.sumPP / static_cast<double>(s.fibers)) : Matrix3d::Constant(nan));
            t << '\n';
        }
    foam::writeFileAtomic(dir / "regions.csv", t.str());

    std::ostringstream m;
    m.precision(10);
    m << "region,kind,zLo,zHi,xiLo,xiHi,volume,frames,meanFibers,volumeFraction,volumeFractionStdError,samples,"
         "A11,A12,A13,A22,A23,A33,AzzStdError,A11StdError,A12StdError,A13StdError,A22StdError,A23StdError\n";
    steadyFraction.assign(regions.size(), nan);
    for (std::size_t k = 0; k < regions.size(); ++k) {
        const NozzleRegion& r = regions[k];
        const double v = regionVolume(r, g);
        std::vector<double> phi;
        std::vector<Matrix3d> a; // per-frame A of the frames with fibers
        Matrix3d sum = Matrix3d::Zero();
        std::size_t n = 0;
        for (const FrameStats& fs : stats) {
            if (fs.time < steadyStart) continue;
            const RegionFrameStats& s = fs.regions[k];
            phi.push_back(s.fiberVolume / v);
            sum += s.sumPP;
            n += s.fibers;
            if (s.fibers) a.push_back(s.sumPP / static_cast<double>(s.fibers));
        }
        const BatchMeans bp = batchMeans(phi, batches);
        // Batch means over the per-frame components: A33 (AzzStdError, the first column), then the
        // other five components in the order of the A columns (trace 1 leaves five independent ones;
        // every component's error is given).
        const auto componentError = [&](int i, int j) {
            std::vector<double> x(a.size());
            for (std::size_t f = 0; f < a.size(); ++f) x[f] = a[f](i, j);
            return batchMeans(x, batches).standardError;
        };
        double meanFibers = 0.0;
        for (const FrameStats& fs : stats)
            if (fs.time >= steadyStart) meanFibers += static_cast<double>(fs.regions[k].fibers);
        meanFibers /= std::max<double>(1.0, static_cast<double>(phi.size()));
        steadyFraction[k] = bp.mean;
        m << r.name << ',' << r.kind << ',' << r.zLo << ',' << r.zHi << ',' << r.xiLo << ',' << r.xiHi << ',' << v << ','
          << phi.size() << ',' << meanFibers << ',' << bp.mean << ',' << bp.standardError << ',' << n;
        tensorColumns(m, n ? Matrix3d(sum / static_cast<double>(n)) : Matrix3d::Constant(nan));
        m << ',' << componentError(2, 2);
        for (const auto& [i, j] : otherComponents) m << ',' << componentError(i, j);
        m << '\n';
    }
    foam::writeFileAtomic(dir / "regionsSteady.csv", m.str());
}

void writeHistograms(const fs::path& dir, const std::vector<NozzleRegion>& regions, const std::vector<FrameStats>& stats,
                     double steadyStart, std::size_t bins)
{
    std::ostringstream t;
    t.precision(10);
    t << "region,tStart,tEnd,frames,binLo,binHi,count,density\n";
    double tEnd = steadyStart;
    std::size_t frames = 0;
    for (const FrameStats& fs : stats)
        if (fs.time >= steadyStart) ++frames, tEnd = std::max(tEnd, fs.time);
    for (std::size_t k = 0; k < regions.size(); ++k) {
        std::vector<std::size_t> count(bins, 0);
        std::size_t total = 0;
        for (const FrameStats& fs : stats)
            if (fs.time >= steadyStart)
                for (std::size_t b = 0; b < bins; ++b) count[b] += fs.regions[k].pzpz[b], total += fs.regions[k].pzpz[b];
        const double w = 1.0 / static_cast<double>(bins);
        for (std::size_t b = 0; b < bins; ++b)
            t << regions[k].name << ',' << steadyStart << ',' << tEnd << ',' << frames << ',' << static_cast<double>(b) * w << ','
              << static_cast<double>(b + 1) * w << ',' << count[b] << ','
              << (total ? static_cast<double>(count[b]) / static_cast<double>(total) / w : nan) << '\n';
    }
    foam::writeFileAtomic(dir / "histograms.csv", t.str());
}

// ---- the outlet -----------------------------------------------------------------------------

OutletEstimate outletEstimate(const fs::path& caseDir, const std::vector<FrameStats>& stats, const NozzleSettings& s,
                              std::ostream& log)
{
    OutletEstimate e;
    const fs::path exits = caseDir / "dem" / "exits.csv";
    if (fs::exists(exits)) {
        const std::vector<ExitRecord> rows = readExitRecords(exits);
        for (const ExitRecord& r : rows) {
            e.time.push_back(r.time);
            e.samples.push_back(r.p * r.p.transpose());
            e.radius.push_back(std::hypot(r.x.x(), r.x.y()));
        }
        if (!rows.empty()) e.source = "exits";
        else log << "fiberPost: warning: " << exits.string() << " has no exits yet; using the outlet slab of the frames\n";
    }
    if (e.source.empty()) {
        e.radius.clear();
        for (const FrameStats& f : stats)
            if (f.outletFlux > 0.0) {
                e.time.push_back(f.time);
                e.samples.push_back(f.outletFluxPP / f.outletFlux);
            }
        if (!e.time.empty()) e.source = "frames";
    }
    if (e.source.empty()) return e;
    if (s.steadyStart && *s.steadyStart > e.time.back()) {
        std::ostringstream m;
        m << "steadyState/start " << *s.steadyStart << " s is after the last outlet sample (t = " << e.time.back()
          << " s, " << e.source << ")";
        throw InputError(m.str());
    }
    e.steady = steadyOrientation(e.time, e.samples, s.steadyStart, s.batches);
    return e;
}

// The outlet profile (outletRadial.csv) and the flow-weighted A_zz of its bins (exits only: the frames' outlet
// slab is weighted by the flux already).
FlowWeightedAzz writeOutletRadial(const fs::path& dir, const OutletEstimate& e, const FoamFlow& flow, double zOutlet,
                                  double outletRadius)
{
    std::ostringstream t;
    t.precision(10);
    t << "xiLo,xiHi,samples,Azz,AzzStdError,flowFraction\n";
    FlowWeightedAzz weighted;
    weighted.azz = weighted.stdError = nan;
    if (e.source == "exits") {
        std::vector<double> xi, pzz;
        for (std::size_t k = e.steady.discarded; k < e.samples.size(); ++k) {
            xi.push_back(e.radius[k] / outletRadius);
            pzz.push_back(e.samples[k](2, 2));
        }
        // The axial flux a quarter of the outlet radius above the outlet plane (the developed capillary flow).
        const FluxProfile flux = fluxProfile(flow.function(), zOutlet + 0.25 * outletRadius, outletRadius);
        const std::vector<OutletBin> bins = outletBins(xi, pzz, outletRadialBins, &flux, outletRadius);
        for (const OutletBin& b : bins)
            t << b.xiLo << ',' << b.xiHi << ',' << b.samples << ',' << b.azz << ',' << b.stdError << ',' << b.flowFraction << '\n';
        weighted = flowWeightedAzz(bins, outletMinBinSamples);
    }
    foam::writeFileAtomic(dir / "outletRadial.csv", t.str());
    return weighted;
}

// ---- the orientation field on the mesh ------------------------------------------------------

std::size_t writeMeshFields(const FoamFlow& flow, const io::FiberFileReader& reader, double steadyStart,
                            std::size_t& frames, std::size_t& outside)
{
    const mesh::PolyMesh& mesh = flow.mesh();
    CellOrientation bins(flow.locator(), mesh.nCells());
    frames = 0;
    for (std::size_t f = 0; f < reader.frameCount(); ++f) {
        const io::FiberFrame fr = reader.frame(f);
        if (fr.time < steadyStart) continue;
        ++frames;
        for (std::size_t n = 0; n < fr.fiberId.size(); ++n) bins.add(fr.fiberId[n], fr.centroid[n], fr.orientation[n]);
    }
    std::vector<Matrix3d> a(static_cast<std::size_t>(mesh.nCells()));
    std::vector<double> azz(a.size()), count(a.size());
    for (int c = 0; c < mesh.nCells(); ++c) {
        a[c] = bins.mean(c);
        azz[c] = a[c](2, 2);
        count[c] = bins.count(c);
    }
    std::ostringstream note;
    note << "fiberPost: <p p> of fiber centroids per cell over " << frames << " DEM frames with t >= " << steadyStart
         << " s; 0 where fiberCount is 0";
    const fs::path timeDir = flow.caseDir() / flow.timeName();
    writeVolSymmTensorField(timeDir, "fiberA", mesh, a, note.str());
    writeVolScalarField(timeDir, "fiberAzz", mesh, azz, note.str());
    writeVolScalarField(timeDir, "fiberCount", mesh, count, note.str());
    outside = bins.outside();
    return bins.samples();
}

// ---- per-fiber alignment against contacts (the paper's Fig. 14) -----------------------------

// "<frame file>: frame f" for messages (version 1 files: the index file).
std::string frameWhere(const io::FiberFileReader& reader, const fs::path& h5, std::size_t f)
{
    return (reader.version() >= 2 ? h5.parent_path() / io::frameFileName(f) : h5).string() + ": frame " +
           std::to_string(f);
}

// The frame's per-fiber contact fields as samples; empty if the frame carries none. `where` names
// the frame file for errors.
std::vector<ContactSample> contactSamples(const io::FiberFrame& fr, const std::string& where)
{
    const std::size_t n = fr.fiberId.size();
    if (fr.contacts.empty() && fr.maxContactForce.empty() && fr.contactForce.empty() && fr.wallForce.empty()) return {};
    if (fr.contacts.size() != n || fr.maxContactForce.size() != n || fr.contactForce.size() != n ||
        fr.wallForce.size() != n)
        throw InputError(where + ": fiber/contacts, maxContactForce, contactForce and wallForce need one entry per fiber (" +
                         std::to_string(n) + "); got " + std::to_string(fr.contacts.size()) + ", " +
                         std::to_string(fr.maxContactForce.size()) + ", " + std::to_string(fr.contactForce.size()) +
                         ", " + std::to_string(fr.wallForce.size()));
    std::vector<ContactSample> out(n);
    for (std::size_t f = 0; f < n; ++f) {
        out[f] = {fr.fiberId[f], fr.centroid[f], fr.orientation[f], fr.contacts[f], fr.contactForce[f],
                  fr.maxContactForce[f], fr.wallForce[f]};
        const ContactSample& c = out[f];
        if (c.contacts < 0 || !(c.contactForce >= 0.0 && c.maxContactForce >= 0.0 && c.wallForce >= 0.0) ||
            !std::isfinite(c.contactForce + c.maxContactForce + c.wallForce))
            throw InputError(where + ": fiber " + std::to_string(c.fiber) +
                             ": expected contacts >= 0 and finite forces >= 0 (N), got contacts " +
                             std::to_string(c.contacts) + ", contactForce " + foam::formatNumber(c.contactForce) +
                             ", maxContactForce " + foam::formatNumber(c.maxContactForce) + ", wallForce " +
                             foam::formatNumber(c.wallForce));
    }
    return out;
}

// alignmentContacts.csv and .png over the steady frames, in two passes over the frames (force
// ranges, then the bins); when the frames carry no contacts, a notice (and earlier tables removed).
// Prints the deviation by contact count in `section`.
void writeAlignmentContacts(const fs::path& dir, const fs::path& h5, const io::FiberFileReader& reader,
                            const std::vector<NozzleRegion>& regions, const nozzle::NozzleGeometry& g,
                            double steadyStart, const AlignmentContactSettings& settings, const std::string& section,
                            std::ostream& out, std::ostream& log)
{
    std::vector<NozzleRegion> sections;
    for (const NozzleRegion& r : regions)
        if (r.kind == "section") sections.push_back(r);
    const auto where = [&](std::size_t f) { return frameWhere(reader, h5, f); };
    std::vector<std::size_t> steady;
    ForceRanges ranges;
    std::size_t withContacts = 0, withFibers = 0;
    for (std::size_t f = 0; f < reader.frameCount(); ++f) {
        const io::FiberFrame fr = reader.frame(f);
        if (fr.time < steadyStart) continue;
        steady.push_back(f);
        const std::vector<ContactSample> c = contactSamples(fr, where(f));
        withFibers += !fr.fiberId.empty();
        withContacts += !c.empty();
        ranges.add(c);
    }
    if (withContacts == 0) {
        fs::remove(dir / "alignmentContacts.csv");
        fs::remove(dir / "alignmentContacts.png");
        out << "fiberPost: alignmentContacts skipped: the frames of " << h5.string()
            << " carry no per-fiber contacts (a scene without physics/contacts or walls)\n";
        return;
    }
    if (withContacts != withFibers)
        throw InputError(h5.string() + ": " + std::to_string(withFibers - withContacts) + " of " +
                         std::to_string(withFibers) + " steady frames with fibers carry no fiber/contacts while the others do");
    AlignmentContactBins bins(sections, g, ranges, steady.size(), settings);
    for (std::size_t f : steady) bins.add(contactSamples(reader.frame(f), where(f)));
    const std::vector<AlignmentBin> rows = bins.result();
    foam::writeFileAtomic(dir / "alignmentContacts.csv", alignmentContactsTable(rows));
    runPlot("plotAlignmentContacts.py", {(dir / "alignmentContacts.csv").string(), (dir / "alignmentContacts.png").string()},
            log);

    const auto old = out.precision(4);
    out << "fiberPost: deviation from alignment 1 - p_z^2 in the " << section << " by contact count (" << steady.size()
        << " steady frames; mean +- the larger SE (samples)):";
    const char* sep = " ";
    for (const AlignmentBin& b : rows)
        if (b.region == section && b.variable == "contacts" && b.samples > 0) {
            out << sep << b.lo << (std::isinf(b.hi) ? "+" : "") << ": " << b.meanDeviation << " +- "
                << std::fmax(b.deviationStdError, b.fiberStdError) << " (" << b.samples << ")";
            sep = ", ";
        }
    out << "\n";
    out.precision(old);
}

// ---- elastic fibers: bending, broken bonds, fragments entering and leaving ------------------

constexpr const char* elasticFiles[] = {"bending.csv",         "bendingHistogram.csv", "brokenBonds.csv",
                                        "bondBreaks.csv",      "fragmentLengths.csv",  "fragmentSummary.csv",
                                        "fiberFragments.csv",  "elasticFibers.png"};

// The tables and plot of the tracker that saw every frame; without bonds in the frames (rigid
// fibers) a notice, and earlier tables removed. Prints the bending of `section`, the broken bonds per
// section and the fragment lengths entering and leaving.
void writeElasticFibers(const fs::path& dir, const fs::path& caseDir, const fs::path& h5,
                        const ElasticFiberTracker& tracker, bool withBonds, double steadyStart,
                        const std::string& section, std::ostream& out, std::ostream& log)
{
    if (!withBonds) {
        for (const char* f : elasticFiles) fs::remove(dir / f);
        out << "fiberPost: elastic fiber analyses skipped: the frames of " << h5.string()
            << " carry no bonds (rigid fibers)\n";
        return;
    }
    std::map<long, double> exits;
    const fs::path exitFile = caseDir / "dem" / "exits.csv";
    if (fs::exists(exitFile))
        for (const ExitRecord& e : readExitRecords(exitFile)) exits.emplace(e.fiber, e.time);
    const ElasticResult r = tracker.result(exits, steadyStart);
    foam::writeFileAtomic(dir / "bending.csv", bendingTable(r));
    foam::writeFileAtomic(dir / "bendingHistogram.csv", bendingHistogramTable(r));
    foam::writeFileAtomic(dir / "brokenBonds.csv", brokenBondsTable(r));
    foam::writeFileAtomic(dir / "bondBreaks.csv", bondBreaksTable(r));
    foam::writeFileAtomic(dir / "fragmentLengths.csv", fragmentLengthsTable(r));
    foam::writeFileAtomic(dir / "fragmentSummary.csv", fragmentSummaryTable(r));
    foam::writeFileAtomic(dir / "fiberFragments.csv", fiberFragmentsTable(r));
    runPlot("plotElasticFibers.py", {dir.string(), (dir / "elasticFibers.png").string()}, log);

    const auto old = out.precision(4);
    for (const BendingRegion& b : r.bending)
        if (b.region == section)
            out << "fiberPost: bending in the " << section << " (" << b.frames << " steady frames, " << b.samples
                << " fragment samples): 1 - end-to-end/contour " << b.meanDeviation << " +- " << b.deviationStdError
                << " (largest " << b.largestDeviation << "), largest curvature " << b.meanCurvature << " +- "
                << b.curvatureStdError << " 1/m (largest " << b.largestCurvature << " 1/m), bent (DEM flag) "
                << (b.samples ? 100.0 * static_cast<double>(b.bent) / static_cast<double>(b.samples) : nan) << " %\n";
    out << "fiberPost: broken bonds: " << r.events.size() << " over " << r.frames << " frames, by the fiber's section in "
        << "the first frame that shows them:";
    const char* sep = " ";
    for (const BreakRegion& b : r.breaks)
        if (b.region.find('/') == std::string::npos && b.region != "nozzle")
            out << sep << b.region << " " << b.bonds << " (" << b.fibers << " fibers)", sep = ", ";
    out << "\n";
    for (const LengthPopulation& p : r.lengths)
        out << "fiberPost: fragments " << p.name << ": " << p.fibers << " fibers, " << p.fragments << " fragments ("
            << p.brokenFibers << " fibers in pieces), number-mean length " << p.numberMean * 1e3 << " +- "
            << p.numberMeanStdError * 1e3 << " mm, weight-mean " << p.weightMean * 1e3 << " mm, shortest "
            << p.shortest * 1e3 << " mm\n";
    if (r.exitsWithoutFrame)
        log << "fiberPost: warning: " << r.exitsWithoutFrame << " exits of " << exitFile.string()
            << " are of fibers no frame shows (left before their first frame): not in the leaving fragments\n";
    out.precision(old);
}

// ---- fiber-wall loads over the steady window ------------------------------------------------

constexpr const char* wallFieldNames[] = {"fiberWallLoad", "fiberWallNormalLoad", "fiberWallTangentialLoad",
                                          "fiberWallWear"};

WallTally wallTally(const io::FiberFrame& fr)
{
    return {fr.time, fr.wallFace, fr.wallImpulse, fr.wallNormalImpulse, fr.wallTangentialImpulse, fr.wallWear,
            fr.wallContactTime};
}

// The fiber-wall fields on the boundary faces of the mesh (zero off the tallied faces).
void writeWallFields(const FoamFlow& flow, const WallLoads& w)
{
    const mesh::PolyMesh& mesh = flow.mesh();
    const auto nb = static_cast<std::size_t>(mesh.nFaces() - mesh.nInternalFaces());
    std::vector<Vector3d> load(nb, Vector3d::Zero());
    std::vector<double> normal(nb, 0.0), tangential(nb, 0.0), wear(nb, 0.0);
    for (const WallFaceLoad& f : w.faces) {
        const auto b = static_cast<std::size_t>(f.face - mesh.nInternalFaces());
        load[b] = f.force / f.area;
        normal[b] = f.normalLoad / f.area;
        tangential[b] = f.tangentialLoad / f.area;
        wear[b] = f.wearPower / f.area;
    }
    std::ostringstream window;
    window.precision(6);
    window << "mean over the DEM frames t = " << w.tFirst << " to " << w.tLast << " s (" << w.frames
           << " frames: the tallies' difference over the time difference), per face area |S_f|; 0 off the wall";
    const fs::path timeDir = flow.caseDir() / flow.timeName();
    const std::string pa = "[1 -1 -2 0 0 0 0]";
    writeBoundaryVectorField(timeDir, wallFieldNames[0], mesh, pa, load,
                             "fiberPost: force of the fibers on the wall face per area, Pa, " + window.str());
    writeBoundaryScalarField(timeDir, wallFieldNames[1], mesh, pa, normal,
                             "fiberPost: normal force of the fibers pressing on the wall face per area, Pa, " +
                                 window.str());
    writeBoundaryScalarField(timeDir, wallFieldNames[2], mesh, pa, tangential,
                             "fiberPost: magnitude of the tangential force of the fibers on the wall face per area "
                             "(mean of the magnitude), Pa, " + window.str());
    writeBoundaryScalarField(timeDir, wallFieldNames[3], mesh, "[1 0 -3 0 0 0 0]", wear,
                             "fiberPost: Archard wear rate per area, F_n |v_slip| summed over the touching spheres "
                             "per face area, W/m2 (times k/H, wear coefficient over hardness: the wall's recession "
                             "speed in m/s), " + window.str());
}

// wallLoad.csv, wallLoadAxial.csv, wallLoad.png and (meshFields on) the fiberWall* fields over the
// steady frames; when the frames carry no wall tallies, a notice (and earlier outputs removed).
void writeWallLoads(const fs::path& dir, const fs::path& h5, const io::FiberFileReader& reader, const FoamFlow& flow,
                    const nozzle::NozzleGeometry& g, double steadyStart, const NozzleSettings& s, std::ostream& out,
                    std::ostream& log)
{
    const auto where = [&](std::size_t f) { return frameWhere(reader, h5, f); };
    const fs::path timeDir = flow.caseDir() / flow.timeName();
    const auto skip = [&](const std::string& why) {
        for (const char* f : {"wallLoad.csv", "wallLoadAxial.csv", "wallLoad.png"}) fs::remove(dir / f);
        for (const char* f : wallFieldNames) fs::remove(timeDir / f);
        out << "fiberPost: wall loads skipped: " << why << "\n";
    };
    WallLoadWindow window(flow.mesh(), g, s.wallAxialBins);
    std::size_t steady = 0, withWall = 0;
    for (std::size_t f = 0; f < reader.frameCount(); ++f) {
        const io::FiberFrame fr = reader.frame(f);
        if (fr.time < steadyStart) continue;
        ++steady;
        if (fr.wallFace.empty()) continue;
        if (withWall != steady - 1)
            throw InputError(where(f) + ": carries wall tallies (group wall) while the earlier steady frames do not");
        ++withWall;
        window.add(wallTally(fr), where(f));
    }
    if (withWall == 0) {
        skip("the frames of " + h5.string() + " carry no wall tallies (a scene without a mesh wall or physics/walls)");
        return;
    }
    if (withWall != steady)
        throw InputError(h5.string() + ": " + std::to_string(steady - withWall) + " of " + std::to_string(steady) +
                         " steady frames carry no wall tallies (group wall) while the others do");
    if (window.frames() < 2) {
        skip("the steady window holds " + std::to_string(window.frames()) + " frame; the mean loads need two");
        return;
    }
    const WallLoads w = window.result(s.batches);
    foam::writeFileAtomic(dir / "wallLoad.csv", wallLoadTable(w, flow.mesh()));
    foam::writeFileAtomic(dir / "wallLoadAxial.csv", wallLoadAxialTable(w));
    if (s.meshFields) writeWallFields(flow, w);
    runPlot("plotWallLoad.py",
            {(dir / "wallLoadAxial.csv").string(), (dir / "wallLoad.png").string(),
             foam::formatNumber(g.capillaryLength), foam::formatNumber(g.coneTopZ()),
             foam::formatNumber(g.totalLength())},
            log);

    // The axial bin of the highest wear rate per area (over bins with wall area).
    const WallAxialBin* peak = &w.axial.front();
    for (const WallAxialBin& x : w.axial)
        if (x.area > 0.0 && (!(peak->area > 0.0) || x.wearPower / x.area > peak->wearPower / peak->area)) peak = &x;
    const auto old = out.precision(4);
    out << "fiberPost: wall load over t = " << w.tFirst << " to " << w.tLast << " s (" << w.frames << " frames, "
        << w.faces.size() << " wall faces): normal " << w.normalLoad << " +- " << w.normalLoadStdError
        << " N, tangential " << w.tangentialLoad << " N, wear power " << w.wearPower << " +- " << w.wearPowerStdError
        << " W; peak wear rate " << peak->wearPower / peak->area << " +- " << peak->wearPowerStdError / peak->area
        << " W/m2 at z = " << peak->zLo * 1e3 << " - " << peak->zHi * 1e3 << " mm (" << peak->section << ")\n";
    if (s.meshFields)
        out << "fiberPost: wrote fiberWallLoad, fiberWallNormalLoad, fiberWallTangentialLoad (Pa), fiberWallWear (W/m2) "
               "on the wall patch into "
            << timeDir.string() << "\n";
    out.precision(old);
}

std::string describeOutlet(const OutletEstimate& e)
{
    std::ostringstream o;
    o.precision(4);
    const SteadyOrientation& s = e.steady;
    o << s.a(2, 2) << " +- " << s.standardError(2, 2) << " (DEM, " << s.samples - s.discarded << " "
      << (e.source == "exits" ? "exits" : "frames of the outlet slab, flux-weighted") << " from t = " << s.start
      << " s" << (s.startDetected ? " (MSER)" : " (given)") << ", batch means of " << s.zz.batches << " x "
      << s.zz.batchSize << ")";
    return o.str();
}

} // namespace

int runNozzleCommand(const fs::path& caseDir, std::ostream& out, std::ostream& log)
{
    const NozzleSettings s = resolveModel(readNozzleInputs(caseDir));
    const nozzle::NozzleGeometry& g = s.geometry;
    const fs::path dir = caseDir / "postProcessing" / "fiberPost";
    fs::create_directories(dir);
    const std::vector<NozzleRegion> regions = nozzleRegions(g, s.regions);
    const NozzleRegion& outletRegion = regions[regionIndex(regions, "outlet")];

    // 1. Regional statistics of every frame (spheres are read for fiber volumes and velocities).
    const fs::path h5 = caseDir / "dem" / "fibers.h5";
    const io::FiberFileReader reader(h5);
    if (reader.frameCount() == 0) throw InputError(h5.string() + ": no frames yet");
    std::vector<FrameStats> stats;
    std::string lastFiberTable;
    std::vector<NozzleRegion> sections;
    for (const NozzleRegion& r : regions)
        if (r.kind == "section") sections.push_back(r);
    ElasticFiberTracker elastic(sections, g, s.elastic); // fragments, bending, breaks (frames with bonds)
    bool withBonds = false;
    for (std::size_t f = 0; f < reader.frameCount(); ++f) {
        const io::FiberFrame fr = reader.frame(f, true);
        const std::vector<FiberMeasure> m = measureFibers(fr, h5.string());
        withBonds = withBonds || !fr.bondSpheres.empty();
        elastic.add(fr, frameWhere(reader, h5, f));
        stats.push_back(frameStats(fr.time, regions, outletRegion, g, samplesOf(fr, m, s.fiberVolume), s.histogramBins));
        if (f + 1 == reader.frameCount()) lastFiberTable = fiberTable(fr, m, g, optionalFiberColumns(fr));
    }
    foam::writeFileAtomic(dir / "fibers.csv", lastFiberTable);

    // 2. The outlet at steady state: exits.csv, else the outlet slab of the frames.
    const OutletEstimate outlet = outletEstimate(caseDir, stats, s, log);
    const double steadyStart = !outlet.source.empty() ? outlet.steady.start : s.steadyStart.value_or(stats.front().time);
    if (outlet.steady.transientAtLimit)
        log << "fiberPost: warning: MSER put the end of the transient at the half-way limit of the " << outlet.source
            << " series: the outlet may not have reached a steady state yet\n";
    const FoamFlow flow(caseDir, s.flowTime, s.schemes);
    const FlowWeightedAzz weighted = writeOutletRadial(dir, outlet, flow, 0.0, g.outletRadius()); // outlet at z = 0

    // 3. Regions, histograms.
    std::vector<double> steadyFraction;
    writeRegionTables(dir, regions, g, stats, steadyStart, s.batches, steadyFraction);
    writeHistograms(dir, regions, stats, steadyStart, s.histogramBins);

    // Per-fiber alignment against contacts and forces over the steady window (printed below).
    const std::string section = g.coneLength() > 0.0 ? "cone" : "nozzle";
    std::ostringstream alignment;
    writeAlignmentContacts(dir, h5, reader, regions, g, steadyStart, s.alignment, section, alignment, log);
    std::ostringstream elasticOut;
    writeElasticFibers(dir, caseDir, h5, elastic, withBonds, steadyStart, section, elasticOut, log);

    // 4. The streamline Folgar-Tucker model on the same flow; 5. the binned orientation field; 6. the
    // fiber-wall loads over the steady window (printed below).
    const StreamlineModelResult ft = runStreamlineAnalysis(flow, s, dir, out);
    std::size_t fieldFrames = 0, outside = 0, samples = 0;
    if (s.meshFields) samples = writeMeshFields(flow, reader, steadyStart, fieldFrames, outside);
    std::ostringstream wall;
    writeWallLoads(dir, h5, reader, flow, g, steadyStart, s, wall, log);

    // 7. Summary table, plots, printed summary.
    const std::vector<double>& bins = s.regions.radialBins;
    const std::string centreName = radialBinName(section, bins[0], bins[1]);
    const std::string edgeName = radialBinName(section, bins[bins.size() - 2], bins.back());
    const double phiCentre = steadyFraction[regionIndex(regions, centreName)];
    const double phiEdge = steadyFraction[regionIndex(regions, edgeName)];
    const double phiSection = steadyFraction[regionIndex(regions, section)];
    std::ostringstream sum;
    sum.precision(10);
    sum << "outletSource,outletAzz,outletAzzStdError,outletSamples,discarded,steadyStart,startDetected,"
           "transientAtLimit,batches,batchSize,batchLag1,naiveStdError,streamlineAzz,streamlinesReached,closure,Ci,"
           "CiSource,aspectRatio,section,volumeFractionCentre,volumeFractionEdge,volumeFractionSection,frames,"
           "outletRadius,outletAzzFlowWeighted,outletAzzFlowWeightedStdError,outletUnsampledFlow\n";
    const SteadyOrientation& st = outlet.steady;
    sum << (outlet.source.empty() ? "none" : outlet.source) << ',' << (outlet.source.empty() ? nan : st.a(2, 2)) << ','
        << (outlet.source.empty() ? nan : st.standardError(2, 2)) << ',' << st.samples - st.discarded << ','
        << st.discarded << ',' << steadyStart << ',' << st.startDetected << ',' << st.transientAtLimit << ','
        << st.zz.batches << ',' << st.zz.batchSize << ',' << st.zz.lag1 << ',' << st.zz.naiveError << ','
        << ft.outletA(2, 2) << ',' << ft.reached << ',' << closureName(s.closure) << ',' << s.ci << ',' << s.ciSource
        << ',' << s.aspectRatio << ',' << section << ',' << phiCentre << ',' << phiEdge << ',' << phiSection << ','
        << stats.size() << ',' << g.outletRadius() << ',' << weighted.azz << ',' << weighted.stdError << ','
        << (outlet.source == "exits" ? weighted.unsampledFlow : nan) << '\n';
    foam::writeFileAtomic(dir / "nozzleSummary.csv", sum.str());
    runPlot("plotNozzle.py", {dir.string()}, log);
    runPlot("plotStreamlineFT.py",
            {(dir / "streamlineFT.csv").string(), (dir / "streamlineProfiles.csv").string(),
             (dir / "streamlineFT.png").string()},
            log);

    const auto old = out.precision(4);
    out << "fiberPost: " << stats.size() << " frames of " << h5.string() << ", steady window t >= " << steadyStart
        << " s\n";
    if (outlet.source.empty())
        out << "fiberPost: outlet A_zz: no fiber has reached the outlet slab yet (no exits.csv rows either)\n";
    else
        out << "fiberPost: outlet A_zz = " << describeOutlet(outlet) << "\n";
    if (outlet.source == "exits")
        out << "fiberPost: outlet A_zz weighted by the flow through its " << outletRadialBins << " radial bins = " << weighted.azz
            << " +- " << weighted.stdError << " (outletRadial.csv; " << 100.0 * weighted.unsampledFlow
            << " % of the flow is in bins with fewer than " << outletMinBinSamples << " exits and left out"
            << (weighted.unsampledFlow > 0.01 ? ": the exits do not sample the whole outlet yet" : "") << ")\n";
    out << "fiberPost: streamline Folgar-Tucker outlet A_zz = " << ft.outletA(2, 2) << " (" << closureName(s.closure)
        << ", Ci " << s.ci << ", " << ft.reached << " streamlines)\n"
        << "fiberPost: volume fraction in the " << section << ": centre (" << centreName.substr(section.size() + 1)
        << ") " << phiCentre << ", edge (" << edgeName.substr(section.size() + 1) << ") " << phiEdge << ", whole "
        << phiSection << "\n";
    out << alignment.str();
    out << elasticOut.str();
    if (s.meshFields)
        out << "fiberPost: wrote fiberA, fiberAzz, fiberCount (" << samples << " centroid samples over " << fieldFrames
            << " frames, " << outside << " outside the mesh) into " << (flow.caseDir() / flow.timeName()).string()
            << "\n";
    out << wall.str();
    out << "fiberPost: wrote " << dir.string() << "/\n";
    out.precision(old);
    return 0;
}

} // namespace fnz::postproc
