#include "NozzleSettings.h"

#include "CiFit.h"
#include "Dictionary.h"
#include "InputError.h"
#include "Options.h"

#include <cmath>
#include <sstream>

namespace fnz::postproc {

namespace fs = std::filesystem;
using foam::Dictionary;

namespace {

std::optional<double> scenePositive(const Dictionary& scene, const char* sub, const char* key)
{
    const Dictionary* d = scene.findDict(sub);
    if (d == nullptr || !d->found(key)) return std::nullopt;
    return d->getPositive(key);
}

void readStreamlineDict(const Dictionary& d, NozzleSettings& s)
{
    d.requireOnly({"streamlines", "seedZ", "maxCourant", "maxStrain", "gradientScheme", "velocityScheme",
                   "profileRadii"});
    StreamlineModelSettings& m = s.streamline;
    if (d.found("streamlines")) m.streamlines = static_cast<int>(d.getInRange("streamlines", 1, 1e6, "(count)"));
    if (d.found("seedZ")) m.seedZ = d.getInRange("seedZ", 0.0, s.geometry.totalLength(), "m (inside the nozzle)");
    if (d.found("maxCourant")) m.line.maxCourant = d.getInRange("maxCourant", 1e-4, 1.0, "(cell crossings per step)");
    if (d.found("maxStrain")) m.line.maxStrain = d.getInRange("maxStrain", 1e-5, 1.0, "(strain per step)");
    if (d.found("gradientScheme"))
        s.schemes.gradient = gradientSchemeFromName(d.get<std::string>("gradientScheme"), d.where("gradientScheme"));
    if (d.found("velocityScheme"))
        s.schemes.velocity = mesh::schemeFromName(d.get<std::string>("velocityScheme"), d.where("velocityScheme"));
    if (d.found("profileRadii")) {
        m.profileRadii = d.get<std::vector<double>>("profileRadii");
        for (double x : m.profileRadii)
            if (!(x >= 0.0 && x <= 1.0)) d.fail("profileRadii", "values must lie in [0, 1] (fractions of R at seedZ)");
    }
}

void readRegionsDict(const Dictionary& d, NozzleSettings& s)
{
    d.requireOnly({"slabs", "radialBins", "outletSlab", "histogramBins"});
    RegionSettings& r = s.regions;
    if (d.found("slabs")) r.slabs = static_cast<int>(d.getInRange("slabs", 1, 10000, "(count)"));
    if (d.found("radialBins")) {
        r.radialBins = d.get<std::vector<double>>("radialBins");
        bool ok = r.radialBins.size() >= 2 && r.radialBins.front() == 0.0 && r.radialBins.back() == 1.0;
        for (std::size_t k = 1; ok && k < r.radialBins.size(); ++k) ok = r.radialBins[k] > r.radialBins[k - 1];
        if (!ok) d.fail("radialBins", "expected increasing edges in r/R from 0 to 1, e.g. (0 0.5 1)");
    }
    if (d.found("outletSlab"))
        r.outletSlab = d.getInRange("outletSlab", 1e-12, s.geometry.totalLength(), "m (thickness above z = 0)");
    if (d.found("histogramBins"))
        s.histogramBins = static_cast<std::size_t>(d.getInRange("histogramBins", 1, 1000, "(bins)"));
}

void readSteadyDict(const Dictionary& d, NozzleSettings& s)
{
    d.requireOnly({"start", "batches"});
    if (d.found("start")) {
        const Dictionary::Entry& e = d.entry("start");
        if (e.tokens.size() == 1 && e.tokens[0].kind == foam::Token::Kind::Word) {
            if (e.tokens[0].text != "auto") d.fail("start", "expected auto or a time in s");
        } else {
            s.steadyStart = d.getNonNegative("start");
        }
    }
    if (d.found("batches")) s.batches = static_cast<std::size_t>(d.getInRange("batches", 2, 10000, "(batches)"));
}

void readAlignmentDict(const Dictionary& d, NozzleSettings& s)
{
    d.requireOnly({"maxCount", "forceBins"});
    const auto integer = [&](const char* key) {
        const double x = d.getInRange(key, 1, 1000, "(an integer)");
        if (x != std::floor(x)) d.fail(key, "expected an integer from 1 to 1000");
        return static_cast<int>(x);
    };
    if (d.found("maxCount")) s.alignment.maxCount = integer("maxCount");
    if (d.found("forceBins")) s.alignment.forceBins = integer("forceBins");
}

void readWallLoadDict(const Dictionary& d, NozzleSettings& s)
{
    d.requireOnly({"axialBins"});
    if (!d.found("axialBins")) return;
    const double x = d.getInRange("axialBins", 1, 10000, "(an integer)");
    if (x != std::floor(x)) d.fail("axialBins", "expected an integer from 1 to 10000");
    s.wallAxialBins = static_cast<int>(x);
}

void readFragmentsDict(const Dictionary& d, NozzleSettings& s)
{
    d.requireOnly({"lengthBins"});
    if (!d.found("lengthBins")) return;
    const double x = d.getInRange("lengthBins", 1, 10000, "(an integer)");
    if (x != std::floor(x)) d.fail("lengthBins", "expected an integer from 1 to 10000");
    s.elastic.lengthBins = static_cast<std::size_t>(x);
}

} // namespace

bool sceneUsesFoamFlow(const fs::path& caseDir)
{
    const fs::path sceneFile = caseDir / "constant" / "fiberCloudProperties";
    if (!fs::exists(sceneFile)) return false;
    const Dictionary scene = Dictionary::read(sceneFile);
    const Dictionary* flow = scene.findDict("flow");
    return flow != nullptr && flow->found("type") && flow->get<std::string>("type") == "foam";
}

NozzleInputs readNozzleInputs(const fs::path& caseDir)
{
    NozzleInputs in;
    NozzleSettings& s = in.settings;
    const fs::path nozzleFile = caseDir / "system" / "nozzleDict";
    if (!fs::exists(nozzleFile))
        throw InputError(nozzleFile.string() + ": missing; the nozzle analyses need the case's geometry");
    s.geometry = nozzle::readNozzleDict(Dictionary::read(nozzleFile));
    s.streamline.seedZ = defaultSeedZ(s.geometry);
    s.streamline.line.maxTime = defaultMaxTime(s.geometry);
    s.regions.outletSlab = 0.25 * s.geometry.outletRadius();

    in.sceneFile = caseDir / "constant" / "fiberCloudProperties";
    if (fs::exists(in.sceneFile)) {
        const Dictionary scene = Dictionary::read(in.sceneFile);
        in.sceneAspectRatio = scenePositive(scene, "fibers", "aspectRatio");
        if (const Dictionary* f = scene.findDict("fibers"); f != nullptr && f->found("volumeFraction"))
            in.sceneVolumeFraction = f->getInRange("volumeFraction", 0.0, 1.0, "(fraction)");
    }
    in.dictFile = caseDir / "system" / "fiberPostDict";
    if (!fs::exists(in.dictFile)) return in;
    const Dictionary d = Dictionary::read(in.dictFile);
    d.requireOnly({"aspectRatio", "volumeFraction", "Ci", "closure", "flowTime", "streamlineFT", "regions",
                   "steadyState", "meshFields", "fiberVolume", "alignmentContacts", "wallLoad", "fragments"});
    if (d.found("aspectRatio")) in.aspectRatio = d.getPositive("aspectRatio");
    if (d.found("volumeFraction")) s.volumeFraction = d.getInRange("volumeFraction", 0.0, 1.0, "(fraction)");
    if (d.found("Ci")) in.ci = d.getNonNegative("Ci");
    if (d.found("closure")) s.closure = parseClosure(d.get<std::string>("closure"), d.where("closure"));
    if (d.found("flowTime")) s.flowTime = d.get<std::string>("flowTime");
    if (d.found("meshFields")) s.meshFields = d.get<bool>("meshFields");
    if (d.found("fiberVolume")) s.fiberVolume = d.getPositive("fiberVolume");
    if (d.found("streamlineFT")) readStreamlineDict(d.subDict("streamlineFT"), s);
    if (d.found("regions")) readRegionsDict(d.subDict("regions"), s);
    if (d.found("steadyState")) readSteadyDict(d.subDict("steadyState"), s);
    if (d.found("alignmentContacts")) readAlignmentDict(d.subDict("alignmentContacts"), s);
    if (d.found("wallLoad")) readWallLoadDict(d.subDict("wallLoad"), s);
    if (d.found("fragments")) readFragmentsDict(d.subDict("fragments"), s);
    s.alignment.batches = s.batches;
    s.elastic.batches = s.batches;
    return in;
}

void applyStreamlineOptions(NozzleInputs& in, const Options& o)
{
    NozzleSettings& s = in.settings;
    if (o.has("-aspectRatio")) in.aspectRatio = o.positive("-aspectRatio", "the fiber (equivalent) aspect ratio");
    if (o.has("-Ci")) in.ci = o.nonNegative("-Ci", "the Folgar-Tucker interaction coefficient");
    if (o.has("-volumeFraction")) {
        const double phi = o.positive("-volumeFraction", "the fiber volume fraction for Phan-Thien's Ci");
        if (phi >= 1.0) throw InputError("option -volumeFraction: got " + o.text("-volumeFraction", "") +
                                         "; expected a fraction 0 < phi < 1");
        s.volumeFraction = phi;
    }
    if (o.has("-closure")) s.closure = parseClosure(o.text("-closure", "the closure name"), "option -closure");
    if (o.has("-streamlines")) {
        const double n = o.positive("-streamlines", "the number of flux-weighted streamlines");
        if (n != std::floor(n) || n > 1e6)
            throw InputError("option -streamlines: got " + o.text("-streamlines", "") + "; expected an integer 1 to 1000000");
        s.streamline.streamlines = static_cast<int>(n);
    }
    if (o.has("-seedZ")) {
        const double z = o.positive("-seedZ", "the seed plane height in m");
        if (z >= s.geometry.totalLength())
            throw InputError("option -seedZ: got " + o.text("-seedZ", "") + " m; expected 0 < seedZ < " +
                             foam::formatNumber(s.geometry.totalLength()) + " m (inside the nozzle)");
        s.streamline.seedZ = z;
    }
    const auto fraction = [&](const char* name, const char* what, double& target) {
        if (!o.has(name)) return;
        const double x = o.positive(name, what);
        if (x > 1.0) throw InputError(std::string("option ") + name + ": got " + o.text(name, "") + "; expected 0 < value <= 1 (" + what + ")");
        target = x;
    };
    fraction("-maxCourant", "the step as a fraction of the local cell crossing time", s.streamline.line.maxCourant);
    fraction("-maxStrain", "the strain per step", s.streamline.line.maxStrain);
    if (o.has("-gradientScheme"))
        s.schemes.gradient = gradientSchemeFromName(o.text("-gradientScheme", ""), "option -gradientScheme");
    if (o.has("-time")) s.flowTime = o.text("-time", "the OpenFOAM time directory");
}

NozzleSettings resolveModel(NozzleInputs in)
{
    NozzleSettings s = std::move(in.settings);
    if (in.aspectRatio) {
        s.aspectRatio = *in.aspectRatio;
        s.aspectRatioSource = "given";
    } else if (in.sceneAspectRatio) {
        s.aspectRatio = *in.sceneAspectRatio;
        s.aspectRatioSource = "scene fibers/aspectRatio";
    } else {
        throw InputError("the fiber aspect ratio is unknown: give -aspectRatio, aspectRatio in " + in.dictFile.string() +
                         ", or fibers/aspectRatio in " + in.sceneFile.string());
    }
    if (!s.volumeFraction && in.sceneVolumeFraction) s.volumeFraction = in.sceneVolumeFraction;
    if (in.ci) {
        s.ci = *in.ci;
        s.ciSource = "given";
    } else if (s.volumeFraction) {
        s.ci = phanThienCi(s.aspectRatio, *s.volumeFraction);
        std::ostringstream src;
        src << "Phan-Thien(ar " << s.aspectRatio << " phi " << *s.volumeFraction << ")";
        s.ciSource = src.str();
    } else {
        throw InputError("Ci is unknown: give -Ci or -volumeFraction, Ci or volumeFraction in " + in.dictFile.string() +
                         ", or fibers/volumeFraction in " + in.sceneFile.string() + " (Phan-Thien Ci)");
    }
    s.streamline.line.ft = {shapeFactor(s.aspectRatio), s.ci, s.closure};
    return s;
}

} // namespace fnz::postproc
