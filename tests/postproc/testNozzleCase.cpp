// fiberPost -case DIR on a nozzle scene (flow/type foam): synthetic DEM frames (written with the
// DEM module's FiberFileWriter) in the real OpenFOAM nozzle case, with orientations, positions
// and exit records whose regional statistics are known or recomputed here independently.
#include "ConvergedCases.h"
#include "CsvRows.h"
#include "FiberFile.h"
#include "FiberTable.h"
#include "TestSupport.h"
#include "TimeDirectories.h"
#include "VolField.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <tuple>

using Eigen::Vector3d;
using fnz::test::num;
using fnz::test::readCsv;
using fnz::test::run;
using fnz::test::TempDir;
namespace fs = std::filesystem;

namespace {

constexpr double pi = std::numbers::pi;
// The template's default geometry (system/nozzleDict), written out by hand.
constexpr double rb = 0.925e-3, ro = 0.2e-3, capillary = 0.6e-3, barrel = 3e-3;
const double tanAlpha = std::tan(30.0 * pi / 180.0), cone = (rb - ro) / tanAlpha, top = capillary + cone + barrel;
double radius(double z) { return z <= capillary ? ro : z >= capillary + cone ? rb : ro + (z - capillary) * tanAlpha; }

// Synthetic fibers: 4 rings of 6 spheres (radius a) on a ring of radius a, ring spacing s:
// envelope length 3 s + 2 a, diameter 4 a.
constexpr double a = 1.75e-6, s = 1e-5;
constexpr int fibersPerFrame = 3000, frames = 30;
constexpr double dtFrame = 0.1;
const double fiberVolume = pi / 4.0 * (4 * a) * (4 * a) * (3 * s + 2 * a);

struct Fiber {
    Vector3d c, p;
    double w; // downward speed, m/s
};

// Axial speed of the synthetic fibers: a Poiseuille-like profile in r / R(z).
double speed(const Vector3d& c)
{
    const double xi = std::hypot(c.x(), c.y()) / radius(c.z());
    return 1e-3 * (1.05 - xi * xi);
}

// Uniform in the nozzle, plus 40 in the outlet slab (0 <= z < R_o/4); inner fibers (r/R < 0.5)
// along z, outer ones isotropic.
std::vector<Fiber> drawFrame(std::mt19937_64& rng, int count = fibersPerFrame)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g;
    std::vector<Fiber> out;
    while (static_cast<int>(out.size()) < count) {
        const bool slab = out.size() < 40;
        const double r = (slab ? ro : rb) * std::sqrt(u(rng)), phi = 2 * pi * u(rng);
        const double z = (slab ? 0.25 * ro : top) * u(rng);
        if (r >= radius(z)) continue;
        const Vector3d c(r * std::cos(phi), r * std::sin(phi), z);
        const Vector3d p = r / radius(z) < 0.5 ? Vector3d::UnitZ() : Vector3d(g(rng), g(rng), g(rng)).normalized();
        out.push_back({c, p, speed(c)});
    }
    return out;
}

fnz::io::FiberFrame toFrame(const std::vector<Fiber>& fibers, double t, long step)
{
    fnz::io::FiberFrame fr;
    fr.time = t;
    fr.step = step;
    for (std::size_t f = 0; f < fibers.size(); ++f) {
        const Fiber& fb = fibers[f];
        fr.fiberId.push_back(static_cast<long>(f));
        fr.centroid.push_back(fb.c);
        fr.orientation.push_back(fb.p);
        fr.fiberState.push_back(f % 3 == 0 ? 1 : 0);
        fr.firstSphere.push_back(static_cast<long>(fr.position.size()));
        fr.sphereCount.push_back(24);
        fr.spheresPerRing.push_back(6);
        const Vector3d e1 = fb.p.unitOrthogonal(), e2 = fb.p.cross(e1);
        for (int ring = 0; ring < 4; ++ring)
            for (int k = 0; k < 6; ++k) {
                const double th = k * pi / 3;
                fr.position.push_back(fb.c + (ring - 1.5) * s * fb.p + a * (std::cos(th) * e1 + std::sin(th) * e2));
                fr.velocity.push_back(Vector3d(0, 0, -fb.w));
                fr.angularVelocity.push_back(Vector3d::Zero());
                fr.sphereFiber.push_back(static_cast<long>(f));
                fr.radius.push_back(a);
            }
    }
    return fr;
}

// Writes the nozzle scene and (unless empty) system/fiberPostDict.
void writeInputs(const fs::path& dir, const std::string& dict)
{
    fnz::test::writeText(dir / "constant" / "fiberCloudProperties",
                         "FoamFile { version 2.0; format ascii; class dictionary; object fiberCloudProperties; }\n"
                         "flow { type foam; }\nfibers { aspectRatio 5.67; volumeFraction 0.05; }\n");
    if (!dict.empty())
        fnz::test::writeText(dir / "system" / "fiberPostDict",
                             "FoamFile { version 2.0; format ascii; class dictionary; object fiberPostDict; }\n" + dict);
    fs::create_directories(dir / "dem");
}

// Writes the scene, the dictionary and the fiber file; returns the frames' fibers.
std::vector<std::vector<Fiber>> writeDem(const fs::path& dir, const std::string& dict)
{
    writeInputs(dir, dict);
    std::mt19937_64 rng(31);
    std::vector<std::vector<Fiber>> all;
    fnz::io::FiberFileWriter w(dir / "dem" / "fibers.h5", {{"scene", "synthetic nozzle"}});
    for (int k = 0; k < frames; ++k) {
        all.push_back(drawFrame(rng));
        w.write(toFrame(all.back(), k * dtFrame, k));
    }
    w.finish();
    return all;
}

// exits.csv: isotropic exits before t = 0.5 s, then cos(theta) uniform on [0.5, 1], for which
// <pz^2> = (1 - 0.5^3) / (3 * 0.5) = 0.583333 and var(pz^2) = 0.3875 - 0.583333^2.
void writeExits(const fs::path& dir, int n)
{
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::ostringstream t;
    t.precision(17);
    t << "time,fiber,x,y,z,px,py,pz,bending,contacts,maxContactForce\n";
    for (int k = 0; k < n; ++k) {
        const double time = 3.0 * (k + 0.5) / n, phi = 2 * pi * u(rng);
        const double c = time < 0.5 ? 2.0 * u(rng) - 1.0 : 0.5 + 0.5 * u(rng), sn = std::sqrt(1.0 - c * c);
        const double r = ro * std::sqrt(u(rng));
        t << time << ',' << k << ',' << r << ",0,0," << sn * std::cos(phi) << ',' << sn * std::sin(phi) << ',' << c
          << ",0.01," << k % 5 << ",1e-7\n";
    }
    fnz::test::writeText(dir / "dem" / "exits.csv", t.str());
}

} // namespace

TEST_CASE("fiberPost -case DIR on a nozzle scene: regions, outlet A_zz from exits, mesh fields, streamline FT",
          "[postproc][nozzle][foam]")
{
    TempDir tmp("nozzleCase");
    const auto dir = tmp / "nozzle";
    fnz::test::convergedCase("nozzle", dir);
    const auto frameFibers = writeDem(dir, "regions { slabs 8; radialBins (0 0.5 1); }\nsteadyState { batches 20; }\n");
    writeExits(dir, 4000);
    const auto r = run((fnz::test::binDir() / "fiberPost").string() + " -case '" + dir.string() + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    const fs::path out = dir / "postProcessing" / "fiberPost";

    // Regions per frame: counts recomputed here with the hand-written R(z); volume fraction =
    // count * fiber envelope volume / exact region volume; A_zz of the inner bins is exactly 1.
    const auto regions = readCsv(out / "regions.csv");
    REQUIRE(regions.size() == static_cast<std::size_t>(frames) * 3 * (5 + 8));
    const auto inside = [](const std::map<std::string, std::string>& row, const Vector3d& c) {
        const double xi = std::hypot(c.x(), c.y()) / radius(c.z());
        return c.z() >= num(row, "zLo") && (c.z() < num(row, "zHi") || num(row, "zHi") == top) &&
               xi >= num(row, "xiLo") && (xi < num(row, "xiHi") || num(row, "xiHi") == 1.0);
    };
    for (const auto& row : regions) {
        const int k = static_cast<int>(std::lround(num(row, "time") / dtFrame));
        int count = 0;
        for (const Fiber& f : frameFibers[k]) count += inside(row, f.c);
        INFO(row.at("region") << " at t = " << row.at("time"));
        CHECK(num(row, "fibers") == count);
        // Exact volume: (xiHi^2 - xiLo^2) * (pieces of pi R^2 dz), the cone by the frustum formula.
        const double z0 = num(row, "zLo"), z1 = num(row, "zHi");
        double v = 0.0;
        const double n = 20000; // midpoint rule on R(z)^2 (quadratic in the cone): error ~1e-9
        for (int j = 0; j < n; ++j) v += pi * std::pow(radius(z0 + (j + 0.5) * (z1 - z0) / n), 2) * (z1 - z0) / n;
        v *= std::pow(num(row, "xiHi"), 2) - std::pow(num(row, "xiLo"), 2);
        CHECK(num(row, "volume") == Approx(v).epsilon(1e-7));
        CHECK(num(row, "volumeFraction") == Approx(count * fiberVolume / v).epsilon(1e-8));
        if (row.at("region").find("/r0-0.5") != std::string::npos && count > 0) CHECK(num(row, "A33") == Approx(1.0));
    }

    // Standard errors of every component over the steady frames (batch means of the per-frame A):
    // the inner bins hold aligned fibers only (error 0); in the outer ones each frame's n fibers are
    // drawn afresh, isotropic, so the per-frame A_ij scatter by sqrt(4/45/n) (diagonal) and
    // sqrt(1/15/n) (off-diagonal) and the error of the mean over F frames is that / sqrt(F).
    const auto steadyRows = readCsv(out / "regionsSteady.csv");
    const auto steadyStart = num(readCsv(out / "nozzleSummary.csv").at(0), "steadyStart");
    int checkedBins = 0;
    for (const auto& row : steadyRows) {
        INFO(row.at("region"));
        for (const char* c : {"AzzStdError", "A11StdError", "A12StdError", "A13StdError", "A22StdError", "A23StdError"})
            REQUIRE(row.count(c) == 1);
        if (row.at("kind") != "section" || row.at("region").find('/') == std::string::npos) continue;
        if (row.at("region").find("/r0-0.5") != std::string::npos) {
            for (const char* c : {"AzzStdError", "A11StdError", "A12StdError", "A13StdError", "A22StdError", "A23StdError"})
                CHECK(num(row, c) == Approx(0.0).margin(1e-12));
            continue;
        }
        // Outer bins with at least 100 fibers per frame (the per-frame A is then near-Gaussian).
        double perFrame = 0.0;
        int nFrames = 0;
        for (int k = 0; k < frames; ++k) {
            if (k * dtFrame < steadyStart) continue;
            for (const Fiber& f : frameFibers[k]) perFrame += inside(row, f.c);
            ++nFrames;
        }
        perFrame /= nFrames;
        if (perFrame < 100) continue;
        ++checkedBins;
        const double diag = std::sqrt(4.0 / 45.0 / perFrame / nFrames), off = std::sqrt(1.0 / 15.0 / perFrame / nFrames);
        // At most 10 batches of the ~24 steady frames: the estimate scatters by ~1/sqrt(2 x 9) = 24 %.
        for (const char* c : {"AzzStdError", "A11StdError", "A22StdError"}) {
            CHECK(num(row, c) > 0.5 * diag);
            CHECK(num(row, c) < 1.7 * diag);
        }
        for (const char* c : {"A12StdError", "A13StdError", "A23StdError"}) {
            CHECK(num(row, c) > 0.5 * off);
            CHECK(num(row, c) < 1.7 * off);
        }
    }
    CHECK(checkedBins >= 2);
    // The implementation, recomputed from the frames: B = min(20, F / 2) batches of floor(F / B)
    // frames (the oldest remainder dropped), SE = sd(batch means) / sqrt(B), per component.
    for (const auto& row : steadyRows) {
        if (row.at("kind") != "section") continue;
        INFO(row.at("region"));
        std::vector<Eigen::Matrix3d> perFrame;
        for (int k = 0; k < frames; ++k) {
            if (k * dtFrame < steadyStart) continue;
            Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
            int n = 0;
            for (const Fiber& f : frameFibers[k])
                if (inside(row, f.c)) sum += f.p * f.p.transpose(), ++n;
            if (n > 0) perFrame.push_back(sum / static_cast<double>(n));
        }
        const std::size_t b = std::min<std::size_t>(20, perFrame.size() / 2), m = perFrame.size() / b;
        const std::size_t first = perFrame.size() - b * m;
        const double bd = static_cast<double>(b), md = static_cast<double>(m);
        const std::vector<std::tuple<const char*, int, int>> columns{{"AzzStdError", 2, 2}, {"A11StdError", 0, 0},
                                                                     {"A12StdError", 0, 1}, {"A13StdError", 0, 2},
                                                                     {"A22StdError", 1, 1}, {"A23StdError", 1, 2}};
        for (const auto& [column, i, j] : columns) {
            std::vector<double> means(b, 0.0);
            for (std::size_t q = 0; q < b * m; ++q) means[q / m] += perFrame[first + q](i, j) / md;
            double mean = 0.0, var = 0.0;
            for (double x : means) mean += x / bd;
            for (double x : means) var += (x - mean) * (x - mean) / (bd - 1.0);
            CHECK(num(row, column) == Approx(std::sqrt(var / bd)).epsilon(1e-7).margin(1e-13));
        }
    }
    // No contact fields in these frames: the per-fiber contact analysis says so and writes nothing.
    CHECK(r.output.find("fiberPost: alignmentContacts skipped: the frames of ") != std::string::npos);
    CHECK_FALSE(fs::exists(out / "alignmentContacts.csv"));

    // Outlet from the exits: the steady mean of pz^2 (after the isotropic start) within 3.5 SE,
    // and a batch-means SE consistent with the independent-sample value sd / sqrt(n).
    const auto summary = readCsv(out / "nozzleSummary.csv").at(0);
    CHECK(summary.at("outletSource") == "exits");
    const double mean = 0.875 / 1.5, sd = std::sqrt(0.3875 - mean * mean);
    const double used = num(summary, "outletSamples");
    const double se = num(summary, "outletAzzStdError");
    CHECK(num(summary, "steadyStart") >= 0.49);
    CHECK(num(summary, "steadyStart") < 1.0); // MSER removes the transient, not much more
    CHECK(num(summary, "outletAzz") == Approx(mean).margin(3.5 * sd / std::sqrt(used)));
    // 20 batches: the SE estimate scatters by 1/sqrt(2 * 19) = 16 %; [0.6, 1.5] is ~ -2.5/+3 sigma.
    CHECK(se > 0.6 * sd / std::sqrt(used));
    CHECK(se < 1.5 * sd / std::sqrt(used));
    CHECK(num(summary, "streamlineAzz") > 0.5);
    CHECK(num(summary, "streamlineAzz") < 1.0);
    CHECK(r.output.find("fiberPost: outlet A_zz = ") != std::string::npos);
    CHECK(r.output.find("volume fraction in the cone: centre (r0-0.5)") != std::string::npos);
    // The synthetic exits are uniform over the outlet area with p_z independent of r: weighting the radial bins
    // by the flow gives the same mean within a few SE, and every bin is sampled. The converged nozzle's
    // outlet flow is developed (Newtonian, Poiseuille-like): the bins' flow fractions within 0.02 of
    // (1 - a^2)^2 - (1 - b^2)^2 and summing to 1.
    CHECK(r.output.find("fiberPost: outlet A_zz weighted by the flow through its 8 radial bins = ") != std::string::npos);
    CHECK(num(summary, "outletUnsampledFlow") == 0.0);
    CHECK(num(summary, "outletAzzFlowWeighted") == Approx(num(summary, "outletAzz")).margin(4.0 * num(summary, "outletAzzFlowWeightedStdError")));
    CHECK(num(summary, "outletAzzFlowWeightedStdError") > se);
    const auto radial = readCsv(out / "outletRadial.csv");
    REQUIRE(radial.size() == 8);
    double flowSum = 0.0;
    for (const auto& row : radial) {
        const double a = num(row, "xiLo"), b = num(row, "xiHi");
        CHECK(num(row, "flowFraction") == Approx(std::pow(1 - a * a, 2) - std::pow(1 - b * b, 2)).margin(0.02));
        flowSum += num(row, "flowFraction");
    }
    CHECK(flowSum == Approx(1.0).margin(1e-9));

    // Per-fiber table of the last frame: envelope volume and the state bits.
    const auto fibers = readCsv(out / "fibers.csv");
    REQUIRE(fibers.size() == static_cast<std::size_t>(fibersPerFrame));
    CHECK(num(fibers[0], "volume") == Approx(fiberVolume).epsilon(1e-9)); // 10 significant digits
    CHECK(num(fibers[0], "bent") == 1);
    CHECK(num(fibers[1], "bent") == 0);
    CHECK(num(fibers[0], "bending") < 1e-7); // straight synthetic fibers
    CHECK(num(fibers[2], "vz") == Approx(-frameFibers.back()[2].w).epsilon(1e-9));

    // Mesh fields over the steady frames: cells near the axis hold only aligned fibers.
    const std::string time = fnz::mesh::selectTime(dir, "latestTime");
    const auto mesh = fnz::mesh::readPolyMesh(dir);
    const auto azz = fnz::mesh::readVolScalarField(dir, time, "fiberAzz", mesh);
    const auto count = fnz::mesh::readVolScalarField(dir, time, "fiberCount", mesh);
    double total = 0.0;
    int axisCells = 0;
    for (int c = 0; c < mesh.nCells(); ++c) {
        total += count.internal[c];
        const Vector3d& x = mesh.cellCentres()[c];
        if (count.internal[c] > 0 && std::hypot(x.x(), x.y()) < 0.3 * radius(x.z())) {
            ++axisCells;
            CHECK(azz.internal[c] == Approx(1.0).margin(1e-12));
        }
    }
    CHECK(axisCells > 100);
    std::size_t expected = 0;
    for (int k = 0; k < frames; ++k)
        if (k * dtFrame >= num(summary, "steadyStart")) expected += frameFibers[k].size();
    // A few centroids lie between the faceted wall and the nominal circle (outside the mesh).
    CHECK(total <= static_cast<double>(expected));
    CHECK(total > 0.99 * static_cast<double>(expected));
    for (const char* png : {"nozzleOrientation.png", "volumeFraction.png", "nozzleHistograms.png",
                            "outletComparison.png", "streamlineFT.png"})
        if (run("/usr/bin/python3 -c 'import matplotlib'").status == 0) CHECK(fs::exists(out / png));
}

TEST_CASE("fiberPost -case DIR on a nozzle scene without exits.csv: the flux-weighted outlet slab of the frames",
          "[postproc][nozzle][foam]")
{
    TempDir tmp("nozzleFrames");
    const auto dir = tmp / "nozzle";
    fnz::test::convergedCase("nozzle", dir);
    const auto frameFibers = writeDem(dir, "steadyState { start 0; batches 5; }\nmeshFields off;\n"
                                           "streamlineFT { streamlines 8; }\n");
    const auto r = run((fnz::test::binDir() / "fiberPost").string() + " -case '" + dir.string() + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    const auto summary = readCsv(dir / "postProcessing" / "fiberPost" / "nozzleSummary.csv").at(0);
    CHECK(summary.at("outletSource") == "frames");
    // Default outlet slab: 0 <= z < R_o / 4. Per frame sum w pz^2 / sum w, w = the fiber's
    // downward speed; 30 frames in 5 batches of 6: the mean over all frames.
    double sum = 0.0;
    for (const auto& frame : frameFibers) {
        double wz = 0.0, w = 0.0;
        for (const Fiber& f : frame)
            if (f.c.z() < 0.25 * ro) wz += f.w * f.p.z() * f.p.z(), w += f.w;
        REQUIRE(w > 0.0); // the 40 slab fibers of every frame
        sum += wz / w / frames;
    }
    CHECK(num(summary, "outletAzz") == Approx(sum).epsilon(1e-9));
    CHECK(num(summary, "batches") == 5);
    CHECK_FALSE(fs::exists(dir / fnz::mesh::selectTime(dir, "latestTime") / "fiberAzz"));
}

namespace {

// A fiber of the contacts scene: touching pairs c uniform on 0..7; without contacts no force and
// deviation 1 - p_z^2 = 0.1 + e; with contacts the force F = 1e-9 x 10^(3 u) N (log-uniform over
// three decades), the largest pair force 2 F, and 1 - p_z^2 = 0.1 + 0.1 min(c, 4) + 0.1 u + e
// (u uniform on [0, 1), e on [-0.05, 0.05]). Fibers at r/R > 0.9 with an even id touch the wall
// with 1e-7 (1 + u') N. Before t = 0.5 s (the transient) every fiber has 1 - p_z^2 = 0.95 and
// F = 1e-3 N, which must stay out of the steady bins and their force range.
struct ContactFiber {
    Fiber f;
    long contacts = 0;
    double force = 0.0, wall = 0.0, deviation = 0.0;
};

std::vector<ContactFiber> contactFrame(std::mt19937_64& rng, bool transient)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<long> count(0, 7);
    std::vector<ContactFiber> out;
    const std::vector<Fiber> placed = drawFrame(rng, 1000);
    for (std::size_t k = 0; k < placed.size(); ++k) {
        ContactFiber c{placed[k]};
        c.contacts = count(rng);
        const double v = u(rng), e = 0.1 * (u(rng) - 0.5);
        c.force = c.contacts ? 1e-9 * std::pow(10.0, 3.0 * v) : 0.0;
        c.deviation = c.contacts ? 0.1 + 0.1 * static_cast<double>(std::min(c.contacts, 4L)) + 0.1 * v + e : 0.1 + e;
        const double xi = std::hypot(c.f.c.x(), c.f.c.y()) / radius(c.f.c.z());
        c.wall = xi > 0.9 && k % 2 == 0 ? 1e-7 * (1.0 + u(rng)) : 0.0;
        if (transient) c.deviation = 0.95, c.force = c.contacts ? 1e-3 : 0.0;
        const double phi = 2 * pi * u(rng), t = std::sqrt(c.deviation);
        c.f.p = Vector3d(t * std::cos(phi), t * std::sin(phi), std::sqrt(1.0 - c.deviation));
        out.push_back(c);
    }
    return out;
}

void writeContactFrames(const fs::path& dir, const std::vector<std::vector<ContactFiber>>& all)
{
    fnz::io::FiberFileWriter w(dir / "dem" / "fibers.h5", {{"scene", "synthetic nozzle with contacts"}});
    for (std::size_t k = 0; k < all.size(); ++k) {
        std::vector<Fiber> fibers;
        for (const ContactFiber& c : all[k]) fibers.push_back(c.f);
        fnz::io::FiberFrame fr = toFrame(fibers, static_cast<double>(k) * dtFrame, static_cast<long>(k));
        for (const ContactFiber& c : all[k]) {
            fr.contacts.push_back(c.contacts);
            fr.contactForce.push_back(c.force);
            fr.maxContactForce.push_back(2.0 * c.force);
            fr.wallForce.push_back(c.wall);
        }
        w.write(fr);
    }
    w.finish();
}

} // namespace

TEST_CASE("fiberPost -case DIR on a nozzle scene with contacts: deviation from alignment against contacts, forces "
          "and wall contact per region",
          "[postproc][nozzle][foam][alignment]")
{
    TempDir tmp("nozzleContacts");
    const auto dir = tmp / "nozzle";
    fnz::test::convergedCase("nozzle", dir);
    writeInputs(dir, "steadyState { start 0.5; batches 20; }\nmeshFields off;\nstreamlineFT { streamlines 8; }\n"
                     "alignmentContacts { maxCount 4; forceBins 6; }\n");
    constexpr int nFrames = 40, firstSteady = 5; // t = 0.5 s: 35 steady frames, 17 batches of 2 or 3
    std::mt19937_64 rng(17);
    std::vector<std::vector<ContactFiber>> all;
    for (int k = 0; k < nFrames; ++k) all.push_back(contactFrame(rng, k < firstSteady));
    writeContactFrames(dir, all);
    const auto r = run((fnz::test::binDir() / "fiberPost").string() + " -case '" + dir.string() + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("deviation from alignment 1 - p_z^2 in the cone by contact count (35 steady frames") !=
          std::string::npos);
    const fs::path out = dir / "postProcessing" / "fiberPost";
    const auto rows = readCsv(out / "alignmentContacts.csv");

    // Region membership by the hand-written R(z) (as the regions test above); the sections only.
    const auto inRow = [](const std::map<std::string, std::string>& row, const Vector3d& c) {
        const std::string name = row.at("region"), base = name.substr(0, name.find('/'));
        const double zLo = base == "barrel" ? capillary + cone : base == "cone" ? capillary : 0.0;
        const double zHi = base == "barrel" || base == "nozzle" ? top : base == "cone" ? capillary + cone
                           : base == "capillary"                   ? capillary
                                                                   : 0.25 * ro; // outlet: the default slab
        double xiLo = 0.0, xiHi = 1.0;
        if (name.find("/r0-0.5") != std::string::npos) xiHi = 0.5;
        if (name.find("/r0.5-1") != std::string::npos) xiLo = 0.5;
        const double xi = std::hypot(c.x(), c.y()) / radius(c.z());
        return c.z() >= zLo && (c.z() < zHi || zHi == top) && xi >= xiLo && (xi < xiHi || xiHi == 1.0);
    };
    // The steady samples' force range (the transient's 1e-3 N excluded).
    double fMin = 1.0, fMax = 0.0;
    for (int k = firstSteady; k < nFrames; ++k)
        for (const ContactFiber& c : all[k])
            if (c.force > 0.0) fMin = std::min(fMin, c.force), fMax = std::max(fMax, c.force);

    std::map<std::string, int> rowsPerRegion;
    int checkedSe = 0;
    for (const auto& row : rows) {
        const std::string region = row.at("region"), variable = row.at("variable");
        INFO(region << " " << variable << " [" << row.at("binLo") << ", " << row.at("binHi") << "]");
        ++rowsPerRegion[region];
        const double lo = num(row, "binLo"), hi = num(row, "binHi");
        // The samples of this bin, from the test's own data.
        std::vector<double> dev;
        double sumValue = 0.0;
        for (int k = firstSteady; k < nFrames; ++k)
            for (const ContactFiber& c : all[k]) {
                if (!inRow(row, c.f.c)) continue;
                const double value = variable == "contacts"       ? static_cast<double>(c.contacts)
                                     : variable == "contactForce" ? c.force
                                     : variable == "wallForce"    ? c.wall
                                                                  : 2.0 * c.force;
                // Force edges carry 10 digits in the table (the outer ones are the extreme samples).
                const bool in = variable == "contacts" ? value >= lo && value < hi
                                : hi == 0.0            ? value == 0.0
                                                       : value >= lo * (1 - 1e-9) && value <= hi * (1 + 1e-9) && value > 0.0;
                if (in) dev.push_back(c.deviation), sumValue += value;
            }
        REQUIRE(num(row, "samples") == static_cast<double>(dev.size()));
        if (dev.empty()) continue;
        const double n = static_cast<double>(dev.size());
        double mean = 0.0;
        for (double d : dev) mean += d / n;
        CHECK(num(row, "meanDeviation") == Approx(mean).epsilon(1e-8));
        CHECK(num(row, "meanValue") == Approx(sumValue / n).epsilon(1e-8));

        // Analytic means: by count (the >= 4 bin: 0.1 + 0.4 + 0.05), by force (E[min(c, 4) | c >= 1]
        // = 22/7; u uniform in the bin's log range), no force: 0.1.
        double expected = 0.0, sd = 0.0;
        const double eVar = 0.01 / 12.0, uVar = 0.01 / 12.0;
        if (variable == "contacts") {
            expected = lo == 0.0 ? 0.1 : 0.1 + 0.1 * lo + 0.05;
            sd = std::sqrt(eVar + (lo == 0.0 ? 0.0 : uVar));
        } else if (variable != "wallForce" && hi == 0.0) {
            expected = 0.1, sd = std::sqrt(eVar);
        } else if (variable != "wallForce") {
            const double scale = variable == "maxContactForce" ? 2.0 : 1.0;
            const double u0 = (std::log10(lo / scale) + 9.0) / 3.0, u1 = (std::log10(hi / scale) + 9.0) / 3.0;
            expected = 0.1 + 0.1 * 22.0 / 7.0 + 0.1 * 0.5 * (u0 + u1);
            sd = std::sqrt(eVar + 0.01 * (u1 - u0) * (u1 - u0) / 12.0 + 0.01 * (78.0 / 7.0 - 22.0 * 22.0 / 49.0));
        }
        if (sd > 0.0) CHECK(num(row, "meanDeviation") == Approx(expected).margin(4.5 * sd / std::sqrt(n)));
        // Every sample is drawn afresh: batch means and per-fiber errors agree with sd / sqrt(n).
        if (sd > 0.0 && region == "nozzle" && n >= 2000) {
            ++checkedSe;
            const double se = sd / std::sqrt(n);
            CHECK(num(row, "batches") == 17);
            CHECK(num(row, "deviationStdError") > 0.6 * se); // 17 batches: the estimate scatters by 18 %
            CHECK(num(row, "deviationStdError") < 1.5 * se);
            // ~1000 fiber clusters of ~4 samples each: that estimate scatters by ~3 %, the naive one by < 1 %.
            CHECK(num(row, "fiberStdError") == Approx(se).epsilon(0.15));
            CHECK(num(row, "naiveStdError") == Approx(se).epsilon(0.05));
        }
    }
    CHECK(checkedSe >= 10);
    // 5 count bins + (1 + 6) x 2 force bins + 2 wall rows per section and radial bin.
    REQUIRE(rowsPerRegion.size() == 5 * 3);
    for (const auto& [region, count] : rowsPerRegion) CHECK(count == 5 + 14 + 2);

    // Bin edges: the steady range of each force, logarithmic; wall contact: the touching fibers.
    for (const auto& row : rows) {
        if (row.at("region") != "nozzle") continue;
        const double lo = num(row, "binLo"), hi = num(row, "binHi");
        if (row.at("variable") == "contactForce" && hi > 0.0) {
            const double k = std::round(6.0 * std::log(lo / fMin) / std::log(fMax / fMin));
            CHECK(lo == Approx(fMin * std::pow(fMax / fMin, k / 6.0)).epsilon(1e-9));
            CHECK(hi == Approx(fMin * std::pow(fMax / fMin, (k + 1) / 6.0)).epsilon(1e-9));
        }
        if (row.at("variable") == "wallForce" && hi > 0.0) {
            CHECK(lo >= 1e-7);
            CHECK(hi < 2e-7);
            CHECK(num(row, "meanValue") == Approx(1.5e-7).margin(4.5 * 1e-7 / std::sqrt(12.0 * num(row, "samples"))));
        }
    }
    if (run("/usr/bin/python3 -c 'import matplotlib'").status == 0) CHECK(fs::exists(out / "alignmentContacts.png"));

    // A negative force in a frame is an input error naming the frame file and the fiber.
    all.resize(10);
    all[7][3].force = -1e-9;
    writeContactFrames(dir, all);
    const auto bad = run((fnz::test::binDir() / "fiberPost").string() + " -case '" + dir.string() + "'");
    CHECK(bad.status == 1);
    CHECK(bad.output.find("frames/000007.h5: frame 7: fiber 3: expected contacts >= 0 and finite forces >= 0 (N), got "
                          "contacts ") != std::string::npos);
}

TEST_CASE("nozzle scene input errors name the file and entry", "[postproc][nozzle][foam][cli]")
{
    TempDir tmp("nozzleErrors");
    const auto dir = tmp / "nozzle";
    fnz::test::convergedCase("nozzle", dir);
    writeDem(dir, "regions { radialBins (0 0.7 0.6 1); }\n");
    const std::string cmd = (fnz::test::binDir() / "fiberPost").string() + " -case '" + dir.string() + "'";
    // fiberPost with this fiberPostDict (empty: the one above) fails with all these parts in its message.
    const auto fails = [&](const std::string& dict, std::initializer_list<const char*> parts) {
        if (!dict.empty()) fnz::test::writeText(dir / "system" / "fiberPostDict", dict);
        const auto r = run(cmd);
        INFO(dict << "\n" << r.output);
        CHECK(r.status == 1);
        for (const char* part : parts) CHECK(r.output.find(part) != std::string::npos);
    };
    fails("", {"fiberPostDict", "regions/radialBins"});
    fails("steadyState { start 100; }\n", {"steadyState/start 100 s is after the last outlet sample"});
    fails("slabs 3;\n", {"unknown entry 'slabs'"});
    fails("alignmentContacts { maxCount 2.5; }\n", {"alignmentContacts/maxCount", "expected an integer from 1 to 1000"});
    fails("alignmentContacts { forceBins 0; }\n", {"alignmentContacts/forceBins"});
    fails("alignmentContacts { bins 3; }\n", {"unknown entry 'alignmentContacts/bins'"});
    fails("wallLoad { axialBins 0; }\n", {"wallLoad/axialBins"});
    fails("wallLoad { axialBins 2.5; }\n", {"wallLoad/axialBins", "expected an integer from 1 to 10000"});
    fails("wallLoad { slabs 3; }\n", {"unknown entry 'wallLoad/slabs'"});
    fails("fragments { lengthBins 0; }\n", {"fragments/lengthBins"});
    fails("fragments { lengthBins 2.5; }\n", {"fragments/lengthBins", "expected an integer from 1 to 10000"});
    fails("fragments { bins 3; }\n", {"unknown entry 'fragments/bins'"});
}

namespace {

// A frame type with the per-fiber contact fields the DEM is to add (FiberTable.h).
struct FrameWithContacts : fnz::io::FiberFrame {
    std::vector<long> contacts;
    std::vector<double> maxContactForce;
    std::vector<double> wallForce;
};

} // namespace

TEST_CASE("per-fiber contact columns appear when the frame carries them", "[postproc][nozzle]")
{
    FrameWithContacts fr;
    fr.fiberId = {4, 9};
    CHECK(fnz::postproc::optionalFiberColumns(static_cast<const fnz::io::FiberFrame&>(fr)).empty());
    fr.contacts = {3, 0};
    fr.maxContactForce = {1e-6, 0.0};
    fr.wallForce = {}; // present but not filled: no column
    const auto cols = fnz::postproc::optionalFiberColumns(fr);
    REQUIRE(cols.size() == 2);
    CHECK(cols[0].name == "contacts");
    CHECK(cols[0].values == std::vector<double>{3.0, 0.0});
    CHECK(cols[1].name == "maxContactForce");
}
