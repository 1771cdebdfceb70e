// Elastic fibers in postproc (postproc/nozzle/FiberFragments.h, ElasticFibers.h): fragments as connected
// components of the intact bonds on hand-built frames, the bending measure against a circular arc,
// and the entering/leaving bookkeeping on a synthetic two-frame fiber file with an exits.csv, against
// values worked out by hand from the frames' construction.
#include "ConvergedCases.h"
#include "CsvRows.h"
#include "ElasticFibers.h"
#include "ExitRecords.h"
#include "FiberFile.h"
#include "FiberFragments.h"
#include "InputError.h"
#include "NozzleRegions.h"
#include "TestSupport.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

using namespace fnz::postproc;
using Catch::Matchers::Contains;
using Eigen::Vector3d;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double a = 15e-6, s = 30e-6; // chain: touching spheres of radius a, spacing s = 2a

// Appends a chain fiber of the sphere centres `x` with bonds (k, k+1); the bonds whose index is in
// `broken` (0-based: bond k joins spheres k and k+1) are broken. Bonds are appended in reverse order
// (the file order must not matter).
void addChain(fnz::io::FiberFrame& fr, long id, const std::vector<Vector3d>& x, const std::vector<int>& broken = {},
              int state = 0)
{
    const long first = static_cast<long>(fr.position.size());
    Vector3d c = Vector3d::Zero();
    for (const Vector3d& p : x) c += p / static_cast<double>(x.size());
    fr.fiberId.push_back(id);
    fr.centroid.push_back(c);
    fr.orientation.push_back((x.back() - x.front()).normalized());
    fr.fiberState.push_back(state);
    fr.firstSphere.push_back(first);
    fr.sphereCount.push_back(static_cast<long>(x.size()));
    fr.spheresPerRing.push_back(1);
    for (const Vector3d& p : x) {
        fr.position.push_back(p);
        fr.velocity.push_back(Vector3d::Zero());
        fr.angularVelocity.push_back(Vector3d::Zero());
        fr.sphereFiber.push_back(id);
        fr.radius.push_back(a);
    }
    for (int k = static_cast<int>(x.size()) - 2; k >= 0; --k) {
        fr.bondSpheres.push_back({first + k, first + k + 1});
        fr.bondState.push_back(std::find(broken.begin(), broken.end(), k) != broken.end() ? 1 : 0);
    }
}

// n sphere centres spaced s from `start` along `dir`.
std::vector<Vector3d> straight(const Vector3d& start, const Vector3d& dir, int n = 8)
{
    std::vector<Vector3d> x;
    for (int k = 0; k < n; ++k) x.push_back(start + k * s * dir.normalized());
    return x;
}

// n points on a circle of radius R about `centre` in the plane of the orthonormal (e1, e2), chord
// spacing s between neighbours.
std::vector<Vector3d> arc(const Vector3d& centre, const Vector3d& e1, const Vector3d& e2, double R, int n = 8)
{
    const double step = 2.0 * std::asin(s / (2.0 * R));
    std::vector<Vector3d> x;
    for (int k = 0; k < n; ++k) x.push_back(centre + R * (std::cos(k * step) * e1 + std::sin(k * step) * e2));
    return x;
}

// 1 - endToEnd/contour of n points on a circle of radius R at chord spacing s, by hand: the chord
// of the whole arc 2R sin(Theta/2) over (n-1) chords of 2R sin(delta/2) = s.
double arcDeviation(double R, int n = 8)
{
    const double step = 2.0 * std::asin(s / (2.0 * R));
    return 1.0 - 2.0 * R * std::sin(0.5 * (n - 1) * step) / ((n - 1) * s);
}

} // namespace

TEST_CASE("fragments: a chain of 8 with its third and sixth bonds broken is three pieces of 3, 3 and 2 spheres",
          "[postproc][elastic][fragments]")
{
    fnz::io::FiberFrame fr;
    const Vector3d dir = Vector3d(1, 2, -2).normalized();
    addChain(fr, 7, straight(Vector3d(1e-3, 0, 2e-3), Vector3d(0, 0, 1)));   // intact, first in the frame
    addChain(fr, 9, straight(Vector3d(0, 1e-4, 3e-3), dir), {2, 5});          // spheres 8..15 of the frame
    const auto bonds = bondsByFiber(fr, "frame.h5");
    REQUIRE(bonds.size() == 2);
    CHECK(bonds[0].size() == 7);
    CHECK(bonds[1].size() == 7);

    const std::vector<Fragment> whole = fiberFragments(fr, 0, bonds[0]);
    REQUIRE(whole.size() == 1);
    CHECK(whole[0].spheres.size() == 8);
    CHECK(whole[0].length == Approx(7 * s + 2 * a).epsilon(1e-12));

    const std::vector<Fragment> parts = fiberFragments(fr, 1, bonds[1]);
    REQUIRE(parts.size() == 3);
    CHECK(parts[0].spheres == std::vector<long>{8, 9, 10});
    CHECK(parts[1].spheres == std::vector<long>{11, 12, 13});
    CHECK(parts[2].spheres == std::vector<long>{14, 15});
    // Principal extent + one sphere diameter: (n - 1) s + 2a.
    CHECK(parts[0].length == Approx(2 * s + 2 * a).epsilon(1e-12));
    CHECK(parts[1].length == Approx(2 * s + 2 * a).epsilon(1e-12));
    CHECK(parts[2].length == Approx(s + 2 * a).epsilon(1e-12));
    const Vector3d start(0, 1e-4, 3e-3);
    CHECK((parts[1].centroid - (start + 4 * s * dir)).norm() < 1e-15);
    // A lone sphere is one diameter.
    CHECK(principalLength({Vector3d(1, 2, 3)}, 2 * a) == 2 * a);

    // Every bond broken: eight single spheres.
    fnz::io::FiberFrame single;
    addChain(single, 1, straight(Vector3d::Zero(), dir), {0, 1, 2, 3, 4, 5, 6});
    const auto solo = fiberFragments(single, 0, bondsByFiber(single, "f")[0]);
    REQUIRE(solo.size() == 8);
    for (const Fragment& f : solo) CHECK(f.length == 2 * a);
}

TEST_CASE("fragments: a hexagon fiber cut between its rings; bad bond data is named", "[postproc][elastic][fragments]")
{
    // 4 rings of 6 spheres (ring radius rho) at spacing 4a along x; ring bonds and axial bonds; the six
    // axial bonds between rings 1 and 2 broken: two pieces of two rings, each s_ring + 2a long.
    const double rho = a, ringSpacing = 4 * a;
    fnz::io::FiberFrame fr;
    fr.fiberId = {3};
    fr.centroid = {Vector3d::Zero()};
    fr.orientation = {Vector3d::UnitX()};
    fr.fiberState = {2};
    fr.firstSphere = {0};
    fr.sphereCount = {24};
    fr.spheresPerRing = {6};
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 6; ++k) {
            fr.position.emplace_back(r * ringSpacing, rho * std::cos(k * pi / 3), rho * std::sin(k * pi / 3));
            fr.radius.push_back(a);
        }
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 6; ++k) {
            fr.bondSpheres.push_back({6 * r + k, 6 * r + (k + 1) % 6});
            fr.bondState.push_back(0);
            if (r < 3) {
                fr.bondSpheres.push_back({6 * r + k, 6 * (r + 1) + k});
                fr.bondState.push_back(r == 1 ? 1 : 0);
            }
        }
    const auto parts = fiberFragments(fr, 0, bondsByFiber(fr, "f")[0]);
    REQUIRE(parts.size() == 2);
    CHECK(parts[0].spheres.size() == 12);
    CHECK(parts[1].spheres.size() == 12);
    CHECK(parts[0].length == Approx(ringSpacing + 2 * a).epsilon(1e-12));
    CHECK(parts[1].length == Approx(ringSpacing + 2 * a).epsilon(1e-12));
    // Its axis: the two ring centroids of the piece.
    const auto axis = fragmentAxis(fr, 0, parts[1]);
    REQUIRE(axis.size() == 2);
    CHECK((axis[0] - Vector3d(2 * ringSpacing, 0, 0)).norm() < 1e-18);
    CHECK((axis[1] - Vector3d(3 * ringSpacing, 0, 0)).norm() < 1e-18);

    fnz::io::FiberFrame bad = fr;
    bad.bondState[3] = 2;
    CHECK_THROWS_WITH(bondsByFiber(bad, "dem/frames/000004.h5"),
                      Contains("dem/frames/000004.h5") && Contains("bond 3") && Contains("expected 0 (intact) or 1"));
    bad = fr;
    bad.bondSpheres[5] = {2, 24};
    CHECK_THROWS_WITH(bondsByFiber(bad, "x.h5"), Contains("bond 5") && Contains("sphere indices"));
    bad = fr;
    bad.bondState.pop_back();
    CHECK_THROWS_WITH(bondsByFiber(bad, "x.h5"), Contains("one state per bond"));
    // Two fibers joined by a bond.
    fnz::io::FiberFrame two;
    addChain(two, 1, straight(Vector3d::Zero(), Vector3d::UnitZ(), 3));
    addChain(two, 2, straight(Vector3d(1e-3, 0, 0), Vector3d::UnitZ(), 3));
    two.bondSpheres.push_back({2, 3});
    two.bondState.push_back(0);
    CHECK_THROWS_WITH(bondsByFiber(two, "x.h5"), Contains("fiber 1 and fiber 2") && Contains("within one fiber"));
}

TEST_CASE("bending measure: points on a circular arc have curvature 1/R and the chord-over-contour ratio",
          "[postproc][elastic][bending]")
{
    const Vector3d e1 = Vector3d(1, 1, 0).normalized(), e2 = Vector3d(-1, 1, 1).normalized().cross(e1).normalized();
    for (double R : {0.3e-3, 1e-3, 10e-3}) {
        const std::vector<Vector3d> x = arc(Vector3d(2e-3, -1e-3, 4e-3), e1, e2, R);
        const ChainShape c = chainShape(x);
        const double step = 2.0 * std::asin(s / (2.0 * R));
        CHECK(c.points == 8);
        CHECK(c.maxCurvature == Approx(1.0 / R).epsilon(1e-7));
        CHECK(c.contour == Approx(7 * s).epsilon(1e-12));
        CHECK(c.endToEnd == Approx(2.0 * R * std::sin(3.5 * step)).epsilon(1e-12));
        // The deviation itself to 1e-6 of its value (R = 10 mm: 1.8e-5).
        CHECK(1.0 - c.straightness == Approx(arcDeviation(R)).epsilon(1e-6));
        // Small-angle limit: 1 - chord/contour -> Theta^2 (1 - 1/(n-1)^2) / 24 with Theta = 7 s / R.
        if (R >= 1e-3) CHECK(1.0 - c.straightness == Approx(std::pow(7 * s / R, 2) * (1.0 - 1.0 / 49.0) / 24.0).epsilon(0.01));
    }
    const ChainShape line = chainShape(straight(Vector3d(0, 0, 1e-3), Vector3d(0.3, -0.2, 1)));
    CHECK(line.maxCurvature < 1e-6);
    CHECK(line.straightness == Approx(1.0).epsilon(1e-14));
    CHECK(chainShape({Vector3d::Zero(), Vector3d::UnitX()}).maxCurvature == 0.0);
}

TEST_CASE("elastic fibers over two frames: fragments entering and leaving, bond breaks by region, bending",
          "[postproc][elastic][fragments]")
{
    const fnz::nozzle::NozzleGeometry g; // the default nozzle: barrel above z = 1.856 mm, cone from 0.6 mm
    const Vector3d z = Vector3d::UnitZ();
    const double R = 1e-3; // fiber 2's arc
    fnz::test::TempDir tmp("elasticFibers");
    const auto h5 = tmp / "fibers.h5";
    {
        // Frame 0 (t = 0.1 s): fibers 1 (straight) and 2 (an arc) in the barrel, both intact.
        fnz::io::FiberFrame f0;
        f0.time = 0.1;
        addChain(f0, 1, straight(Vector3d(0, 0, 4e-3), z));
        addChain(f0, 2, arc(Vector3d(-R, 0, 3.5e-3), Vector3d::UnitX(), z, R), {}, 1);
        // Frame 1 (t = 0.2 s): fiber 2 has left (exits.csv, t = 0.15 s); fiber 1 in the cone with its third
        // and sixth bonds broken; new fibers 3 (intact) and 4 (its first bond broken) in the barrel.
        fnz::io::FiberFrame f1;
        f1.time = 0.2;
        f1.step = 10;
        addChain(f1, 3, straight(Vector3d(1e-4, 0, 4.2e-3), z));
        addChain(f1, 1, straight(Vector3d(0, 0, 1.1e-3), z), {2, 5}, 2);
        addChain(f1, 4, straight(Vector3d(-1e-4, 0, 4.4e-3), z), {0}, 2);
        fnz::io::FiberFileWriter w(h5, {{"scene", "two elastic frames"}});
        w.write(f0);
        w.write(f1);
        w.finish();
    }
    fnz::test::writeText(tmp / "exits.csv", std::string(exitRecordsHeader) +
                                                 "\n0.15,2,0,0,-1e-5,0,0,1,0,0,0\n0.25,1,0,0,-1e-5,0,0,1,0,0,0\n"
                                                 "0.3,99,0,0,-1e-5,0,0,1,0,0,0\n");
    std::map<long, double> exits;
    for (const ExitRecord& e : readExitRecords(tmp / "exits.csv")) exits.emplace(e.fiber, e.time);

    std::vector<NozzleRegion> sections;
    for (const NozzleRegion& r : nozzleRegions(g, RegionSettings{24, {0.0, 0.5, 1.0}, 5e-5}))
        if (r.kind == "section") sections.push_back(r);
    ElasticFiberTracker tracker(sections, g, ElasticSettings{22, 20});
    const fnz::io::FiberFileReader reader(h5);
    REQUIRE(reader.frameCount() == 2);
    for (std::size_t k = 0; k < 2; ++k) tracker.add(reader.frame(k, true), "frame " + std::to_string(k));
    const ElasticResult r = tracker.result(exits, 0.0);

    CHECK(r.frames == 2);
    CHECK(r.steadyFrames == 2);
    CHECK(r.exitsWithoutFrame == 1); // fiber 99

    // Breaks: fiber 1's two bonds, first seen in frame 1 (previous frame 0.1 s), in the cone; fiber 4's
    // bond in its first frame (no previous frame), in the barrel.
    REQUIRE(r.events.size() == 3);
    int fiber1 = 0;
    for (const BondBreak& e : r.events) {
        CHECK(e.time == 0.2);
        if (e.fiber == 1) {
            ++fiber1;
            CHECK(e.previousTime == 0.1);
            CHECK(((e.sphereA == 2 && e.sphereB == 3) || (e.sphereA == 5 && e.sphereB == 6)));
            CHECK(e.x.z() == Approx(1.1e-3 + 3.5 * s).epsilon(1e-12));
        } else {
            CHECK(e.fiber == 4);
            CHECK(std::isnan(e.previousTime));
            CHECK(e.sphereA == 0);
            CHECK(e.sphereB == 1);
        }
    }
    CHECK(fiber1 == 2);
    const auto breaksIn = [&](const std::string& name) {
        for (const BreakRegion& b : r.breaks)
            if (b.region == name) return std::make_pair(b.bonds, b.fibers);
        FAIL("no region " << name);
        return std::make_pair(std::size_t{0}, std::size_t{0});
    };
    CHECK(breaksIn("cone") == std::make_pair(std::size_t{2}, std::size_t{1}));
    CHECK(breaksIn("barrel") == std::make_pair(std::size_t{1}, std::size_t{1}));
    CHECK(breaksIn("nozzle") == std::make_pair(std::size_t{3}, std::size_t{2}));
    CHECK(breaksIn("capillary").first == 0);
    CHECK(breaksIn("cone/r0-0.5").first == 2);
    CHECK(breaksIn("cone/r0.5-1").first == 0);

    // Entering: fibers 1, 2 (frame 0), 3, 4 (frame 1): 8 + 8 + 8 + (1 + 7 spheres) = 5 fragments.
    const double whole = 7 * s + 2 * a, three = 2 * s + 2 * a, two = s + 2 * a, seven = 6 * s + 2 * a, one = 2 * a;
    REQUIRE(r.lengths.size() == 2);
    const LengthPopulation& in = r.lengths[0];
    const LengthPopulation& out = r.lengths[1];
    CHECK(in.name == "entering");
    CHECK(in.fibers == 4);
    CHECK(in.fragments == 5);
    CHECK(in.brokenFibers == 1);
    // Fiber 2 (an arc) is measured along its principal axis: shorter than its contour; its length by hand
    // is the extent of the arc's points along the bisecting chord direction: the chord of the whole arc.
    const double step = 2.0 * std::asin(s / (2.0 * R)), arcLength = 2.0 * R * std::sin(3.5 * step) + 2 * a;
    CHECK(in.numberMean == Approx((2 * whole + arcLength + one + seven) / 5).epsilon(1e-9));
    CHECK(in.shortest == Approx(one).epsilon(1e-12));
    // Leaving: fiber 2 at frame 0 (one piece), fiber 1 at frame 1 (3 + 3 + 2 spheres); fiber 99 has no frame.
    CHECK(out.name == "leaving");
    CHECK(out.fibers == 2);
    CHECK(out.fragments == 4);
    CHECK(out.brokenFibers == 1);
    const double sumL = arcLength + 2 * three + two, sumL2 = arcLength * arcLength + 2 * three * three + two * two;
    CHECK(out.numberMean == Approx(sumL / 4).epsilon(1e-9));
    CHECK(out.weightMean == Approx(sumL2 / sumL).epsilon(1e-9));
    CHECK(out.longest == Approx(arcLength).epsilon(1e-9));
    // Ratio-estimator SE with the two fibers as clusters, written out: Y = (arcLength, 2 three + two),
    // X = (1, 3): SE = sqrt(2 sum (Y - mean X)^2) / 4.
    const double mean = sumL / 4, e1 = arcLength - mean, e2 = 2 * three + two - 3 * mean;
    CHECK(out.numberMeanStdError == Approx(std::sqrt(2.0 * (e1 * e1 + e2 * e2)) / 4.0).epsilon(1e-9));
    // The histogram (22 bins up to 1.1 x the longest: 0.05 x the longest each) holds every fragment.
    REQUIRE(r.lengthEdges.size() == 23);
    CHECK(r.lengthEdges.back() == Approx(1.1 * whole).epsilon(1e-12));
    std::size_t counted = 0;
    for (std::size_t c : out.count) counted += c;
    CHECK(counted == 4);
    const double w = r.lengthEdges[1];
    CHECK(out.count[static_cast<std::size_t>(two / w)] == 1);
    CHECK(out.count[static_cast<std::size_t>(three / w)] == 2);

    // Per fiber: first/last frames, exits.
    REQUIRE(r.fibers.size() == 4);
    const FiberLife& f1 = r.fibers[0];
    CHECK(f1.fiber == 1);
    CHECK(f1.firstTime == 0.1);
    CHECK(f1.lastTime == 0.2);
    CHECK(f1.firstLengths.size() == 1);
    CHECK(f1.lastLengths.size() == 3);
    CHECK(f1.lastBroken == 2);
    CHECK(f1.exited);
    CHECK(f1.exitTime == 0.25);
    CHECK(r.fibers[1].exited);
    CHECK(r.fibers[1].lastTime == 0.1);
    CHECK_FALSE(r.fibers[2].exited);
    CHECK_FALSE(r.fibers[3].exited);
    CHECK(r.fibers[3].firstBroken == 1);

    // Bending, both frames steady. Barrel: fibers 1, 2 (frame 0), 3 and fiber 4's 7-sphere piece (frame 1);
    // only fiber 2 bends. Cone: fiber 1's two 3-sphere pieces (its 2-sphere piece has too few rings).
    const auto bendIn = [&](const std::string& name) -> const BendingRegion& {
        for (const BendingRegion& b : r.bending)
            if (b.region == name) return b;
        throw std::logic_error("no region " + name);
    };
    const BendingRegion& barrel = bendIn("barrel");
    CHECK(barrel.samples == 4);
    CHECK(barrel.bent == 1);
    CHECK(barrel.meanDeviation == Approx(arcDeviation(R) / 4).epsilon(1e-6));
    CHECK(barrel.largestDeviation == Approx(arcDeviation(R)).epsilon(1e-6));
    CHECK(barrel.meanCurvature == Approx(0.25 / R).epsilon(1e-6));
    CHECK(barrel.largestCurvature == Approx(1.0 / R).epsilon(1e-7));
    CHECK(std::isnan(barrel.deviationStdError)); // two frames: too few for batch means
    REQUIRE(barrel.histogram.size() == bendingDecades + 1);
    CHECK(barrel.histogram[0] == 3);                // straight
    CHECK(barrel.histogram[bendingDecades - 2] == 1); // arcDeviation(1 mm) = 1.8e-3: [1e-3, 1e-2)
    const BendingRegion& cone = bendIn("cone");
    CHECK(cone.samples == 2);
    CHECK(cone.meanDeviation < 1e-12);
    CHECK(bendIn("capillary").samples == 0);
    CHECK(std::isnan(bendIn("capillary").meanDeviation));
    // A steady window from 0.15 s keeps frame 1 only.
    const ElasticResult late = tracker.result(exits, 0.15);
    CHECK(late.steadyFrames == 1);
    for (const BendingRegion& b : late.bending)
        if (b.region == "barrel") CHECK(b.samples == 2);

    // Frames out of time order are refused.
    CHECK_THROWS_WITH(tracker.add(reader.frame(0, true), "frames/000000.h5"),
                      Contains("frames/000000.h5") && Contains("time order"));
}

TEST_CASE("fiberPost -case DIR with elastic frames writes the fragment, break and bending tables; rigid frames skip them",
          "[postproc][elastic][nozzle][foam]")
{
    namespace fs = std::filesystem;
    using fnz::test::num;
    fnz::test::TempDir tmp("elasticNozzle");
    const auto dir = tmp / "nozzle";
    fnz::test::convergedCase("nozzle", dir);
    fnz::test::writeText(dir / "constant" / "fiberCloudProperties",
                         "FoamFile { version 2.0; format ascii; class dictionary; object fiberCloudProperties; }\n"
                         "flow { type foam; }\nfibers { aspectRatio 5.67; volumeFraction 0.1; }\n");
    fnz::test::writeText(dir / "system" / "fiberPostDict",
                         "FoamFile { version 2.0; format ascii; class dictionary; object fiberPostDict; }\n"
                         "steadyState { start 0; }\nfragments { lengthBins 8; }\n");
    // Five frames 0.1 s apart: fiber 1 moves down the axis from the barrel (4 mm) into the cone (0.8 mm),
    // its middle bond broken from frame 3 on, and leaves after frame 4; fiber 2 stays in the barrel.
    const auto write = [&](bool bonds) {
        fs::remove_all(dir / "dem");
        fs::create_directories(dir / "dem");
        fnz::io::FiberFileWriter w(dir / "dem" / "fibers.h5", {{"scene", "elastic nozzle"}});
        for (int k = 0; k < 5; ++k) {
            fnz::io::FiberFrame fr;
            fr.time = 0.1 * k;
            fr.step = k;
            addChain(fr, 1, straight(Vector3d(0, 0, 4e-3 - 0.8e-3 * k), Vector3d::UnitZ()),
                     k >= 3 ? std::vector<int>{3} : std::vector<int>{});
            addChain(fr, 2, straight(Vector3d(3e-4, 0, 3.5e-3), Vector3d::UnitX()));
            if (!bonds) fr.bondSpheres.clear(), fr.bondState.clear();
            w.write(fr);
        }
        w.finish();
        // Fiber 99 (no frame shows it) makes the outlet series, and so the steady window, start at 0.05 s.
        fnz::test::writeText(dir / "dem" / "exits.csv", std::string(exitRecordsHeader) +
                                                            "\n0.05,99,0,0,-1e-5,0,0,1,0,0,0\n0.45,1,0,0,-1e-5,0,0,1,0,0,0\n");
    };
    const std::string cmd = (fnz::test::binDir() / "fiberPost").string() + " -case '" + dir.string() + "'";
    const fs::path out = dir / "postProcessing" / "fiberPost";

    write(true);
    auto r = fnz::test::run(cmd);
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, Contains("fiberPost: broken bonds: 1 over 5 frames") && Contains("cone 1 (1 fibers)") &&
                             Contains("fiberPost: fragments leaving: 1 fibers, 2 fragments (1 fibers in pieces)") &&
                             Contains("1 exits of") && Contains("are of fibers no frame shows"));
    const auto summary = fnz::test::readCsv(out / "fragmentSummary.csv");
    REQUIRE(summary.size() == 2);
    CHECK(summary[0].at("population") == "entering");
    CHECK(num(summary[0], "fibers") == 2);
    CHECK(num(summary[0], "numberMeanLength") == Approx(7 * s + 2 * a).epsilon(1e-8));
    CHECK(summary[1].at("population") == "leaving");
    CHECK(num(summary[1], "fragments") == 2);
    CHECK(num(summary[1], "numberMeanLength") == Approx(3 * s + 2 * a).epsilon(1e-8)); // two halves of 4
    const auto breaks = fnz::test::readCsv(out / "bondBreaks.csv");
    REQUIRE(breaks.size() == 1);
    CHECK(num(breaks[0], "time") == Approx(0.3));
    CHECK(num(breaks[0], "previousTime") == Approx(0.2));
    CHECK(num(breaks[0], "sphereA") == 3);
    CHECK(num(breaks[0], "z") == Approx(4e-3 - 2.4e-3 + 3.5 * s).epsilon(1e-9)); // the cone
    const auto lengths = fnz::test::readCsv(out / "fragmentLengths.csv");
    CHECK(lengths.size() == 16); // two populations x 8 bins
    // Bending of straight fibers over the steady frames 1-4: 0 in every sample (barrel: fiber 2 in 4 frames,
    // fiber 1 in frames 1 and 2; cone: fiber 1's two halves in frames 3 and 4).
    for (const auto& row : fnz::test::readCsv(out / "bending.csv"))
        if (row.at("region") == "barrel" || row.at("region") == "cone") {
            CHECK(num(row, "frames") == 4);
            CHECK(num(row, "samples") == (row.at("region") == "barrel" ? 6 : 4));
            CHECK(num(row, "meanDeviation") < 1e-12);
        }
    for (const char* f : {"bendingHistogram.csv", "brokenBonds.csv", "fiberFragments.csv"}) CHECK(fs::exists(out / f));

    // The same frames without bonds (rigid fibers): a notice, and the tables of the run before removed.
    write(false);
    r = fnz::test::run(cmd);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, Contains("fiberPost: elastic fiber analyses skipped") && Contains("carry no bonds"));
    for (const char* f : {"bending.csv", "fragmentSummary.csv", "bondBreaks.csv", "fiberFragments.csv"})
        CHECK_FALSE(fs::exists(out / f));
}
