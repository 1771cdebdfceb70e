// Fiber-wall loads (postproc/nozzle/WallLoads.h, fiberPost -case DIR): synthetic cumulative wall tallies
// (written with the DEM module's FiberFileWriter) in the real OpenFOAM nozzle case, growing at known rates
// on chosen wall faces after a transient that the steady window must exclude; the window means per face,
// the boundary fields (read back by our reader, foamDictionary and ParaView's OpenFOAM reader), the tables,
// the batch-means errors recomputed here, and the errors for tallies that do not fit the mesh.
#include "ConvergedCases.h"
#include "CsvRows.h"
#include "FiberFile.h"
#include "PolyMesh.h"
#include "TestSupport.h"
#include "TimeDirectories.h"
#include "VolField.h"
#include "WallLoads.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

using Eigen::Vector3d;
using fnz::test::num;
using fnz::test::readCsv;
using fnz::test::run;
using fnz::test::TempDir;
namespace fs = std::filesystem;

namespace {

// Frames at k / 16 s (exact in binary): the steady window starts at frame 8 (t = 0.5 s, given in
// fiberPostDict), so 24 steady frames and 23 intervals; before it every rate is 10 times larger.
constexpr int nFrames = 32, firstSteady = 8;
constexpr double dtFrame = 0.0625, transientFactor = 10.0;
// The default nozzle (system/nozzleDict), by hand: capillary 0.6 mm, cone top 0.6 + 0.725 / tan 30 deg mm.
const double capillary = 0.6e-3, coneTop = capillary + 0.725e-3 / std::tan(30.0 * 3.14159265358979323846 / 180.0);
const double top = coneTop + 3e-3;

// The face's vector area by Newell's formula, 1/2 sum p_i x p_(i+1): the sum of any fan of triangles'
// area vectors, pointing out of the owner cell (out of the fluid on the boundary).
Vector3d vectorArea(const fnz::mesh::PolyMesh& m, int f)
{
    const auto v = m.face(f);
    Vector3d s = Vector3d::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) s += m.points()[v[i]].cross(m.points()[v[(i + 1) % v.size()]]);
    return 0.5 * s;
}

// The tallied rates of one face in the steady window (normal and tangential force, wear power, contact
// time per time); `noise`: the normal force and the wear power get a fresh uniform deviate per interval.
struct FaceRates {
    int face = 0;
    double normal = 0.0, tangential = 0.0, wear = 0.0, contact = 0.0;
    bool noise = false;
    bool transientOnly = false; // loaded before the window only: zero in every result
};

struct Synthetic {
    std::vector<long> faces;                   // every wall face, in mesh order
    std::vector<FaceRates> loaded;
    std::vector<std::vector<double>> noiseDev; // [loaded face][interval]: the deviate of each interval
    std::vector<fnz::io::FiberFrame> frames;
};

// The force the fibers exert: F_n along the outward normal plus F_t along a fixed tangent.
Vector3d forceOf(const fnz::mesh::PolyMesh& m, const FaceRates& r, double normal)
{
    const Vector3d n = vectorArea(m, r.face).normalized();
    return normal * n + r.tangential * n.unitOrthogonal();
}

Synthetic makeTallies(const fnz::mesh::PolyMesh& m, const std::vector<FaceRates>& loaded)
{
    Synthetic s;
    s.loaded = loaded;
    const auto& wall = m.patches()[static_cast<std::size_t>(m.findPatch("wall"))];
    for (int f = wall.start; f < wall.start + wall.size; ++f) s.faces.push_back(f);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    s.noiseDev.assign(loaded.size(), std::vector<double>(nFrames - 1, 0.0));
    const std::size_t n = s.faces.size();
    fnz::io::FiberFrame fr;
    fr.wallFace = s.faces;
    fr.wallImpulse.assign(n, Vector3d::Zero());
    fr.wallNormalImpulse.assign(n, 0.0);
    fr.wallTangentialImpulse.assign(n, 0.0);
    fr.wallWear.assign(n, 0.0);
    fr.wallContactTime.assign(n, 0.0);
    for (int k = 0; k < nFrames; ++k) {
        if (k > 0) // the interval (k - 1, k)
            for (std::size_t j = 0; j < loaded.size(); ++j) {
                const FaceRates& r = loaded[j];
                const bool transient = k <= firstSteady;
                if (r.transientOnly && !transient) continue;
                const double factor = transient ? transientFactor : 1.0;
                const double e = r.noise && !transient ? u(rng) : 0.0;
                s.noiseDev[j][static_cast<std::size_t>(k - 1)] = e;
                const double normal = factor * r.normal * (1.0 + 0.5 * e), wear = factor * r.wear * (1.0 + 0.5 * e);
                const auto i = static_cast<std::size_t>(r.face - wall.start);
                fr.wallImpulse[i] += dtFrame * factor * forceOf(m, r, normal / factor);
                fr.wallNormalImpulse[i] += dtFrame * normal;
                fr.wallTangentialImpulse[i] += dtFrame * factor * r.tangential;
                fr.wallWear[i] += dtFrame * wear;
                fr.wallContactTime[i] += dtFrame * factor * r.contact;
            }
        fr.time = k * dtFrame;
        fr.step = k;
        s.frames.push_back(fr);
    }
    return s;
}

void writeCase(const fs::path& dir, const std::vector<fnz::io::FiberFrame>& frames, const std::string& dict)
{
    fnz::test::writeText(dir / "constant" / "fiberCloudProperties",
                         "FoamFile { version 2.0; format ascii; class dictionary; object fiberCloudProperties; }\n"
                         "flow { type foam; }\nfibers { aspectRatio 5.67; volumeFraction 0.05; }\n");
    fnz::test::writeText(dir / "system" / "fiberPostDict",
                         "FoamFile { version 2.0; format ascii; class dictionary; object fiberPostDict; }\n"
                         "steadyState { start 0.5; batches 20; }\nstreamlineFT { streamlines 8; }\n" + dict);
    fs::create_directories(dir / "dem");
    fnz::io::FiberFileWriter w(dir / "dem" / "fibers.h5", {{"scene", "synthetic nozzle wall loads"}});
    for (const auto& fr : frames) w.write(fr);
    w.finish();
}

// The wall face whose centre is nearest to (r, 0, z) with r the wall radius there.
int faceNear(const fnz::mesh::PolyMesh& m, double z)
{
    const auto& wall = m.patches()[static_cast<std::size_t>(m.findPatch("wall"))];
    int best = -1;
    double d = 1e9;
    for (int f = wall.start; f < wall.start + wall.size; ++f) {
        const Vector3d& c = m.faceCentres()[static_cast<std::size_t>(f)];
        const double dist = std::abs(c.z() - z) + std::abs(std::atan2(c.y(), c.x())) * 1e-4;
        if (dist < d) d = dist, best = f;
    }
    return best;
}

// Batch means as SteadyState.h defines them: min(20, n / 2) batches of floor(n / B) values, the oldest
// remainder dropped; SE = sd(batch means) / sqrt(B).
double batchError(const std::vector<double>& x)
{
    const std::size_t b = std::min<std::size_t>(20, x.size() / 2), m = x.size() / b, first = x.size() - b * m;
    std::vector<double> means(b, 0.0);
    for (std::size_t q = 0; q < b * m; ++q) means[q / m] += x[first + q] / static_cast<double>(m);
    double mean = 0.0, var = 0.0;
    for (double v : means) mean += v / static_cast<double>(b);
    for (double v : means) var += (v - mean) * (v - mean) / static_cast<double>(b - 1);
    return std::sqrt(var / static_cast<double>(b));
}

} // namespace

TEST_CASE("fiberPost -case DIR with wall tallies: mean loads per wall face over the steady window, boundary fields "
          "and tables",
          "[postproc][nozzle][foam][wall]")
{
    TempDir tmp("wallLoads");
    const auto dir = tmp / "nozzle";
    fnz::test::convergedCase("nozzle", dir);
    const fnz::mesh::PolyMesh mesh = fnz::mesh::readPolyMesh(dir);
    const auto& wall = mesh.patches()[static_cast<std::size_t>(mesh.findPatch("wall"))];
    // Faces in the capillary, the cone (two, one with noisy rates) and the barrel; one loaded only in the
    // transient.
    const std::vector<FaceRates> loaded{{faceNear(mesh, 0.3e-3), 2e-6, 5e-7, 3e-9, 0.7},
                                        {faceNear(mesh, 1.0e-3), 5e-6, 1e-6, 1e-8, 1.3},
                                        {faceNear(mesh, 1.6e-3), 3e-6, 2e-7, 6e-9, 0.4, true},
                                        {faceNear(mesh, 4.0e-3), 1e-7, 0.0, 0.0, 0.1},
                                        {faceNear(mesh, 2.5e-3), 4e-6, 4e-6, 4e-9, 1.0, false, true}};
    const Synthetic syn = makeTallies(mesh, loaded);
    writeCase(dir, syn.frames, "wallLoad { axialBins 30; }\n");
    const auto r = run((fnz::test::binDir() / "fiberPost").string() + " -case '" + dir.string() + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);

    // The expected window means: the steady rate (the noisy faces: the mean over the 23 steady intervals).
    const double window = (nFrames - 1 - firstSteady) * dtFrame;
    std::map<int, FaceRates> expected;
    for (std::size_t j = 0; j < loaded.size(); ++j) {
        FaceRates e = loaded[j];
        if (e.transientOnly) e = {e.face};
        double meanDev = 0.0;
        for (int k = firstSteady; k < nFrames - 1; ++k) meanDev += syn.noiseDev[j][static_cast<std::size_t>(k)];
        meanDev /= nFrames - 1 - firstSteady;
        e.normal *= 1.0 + 0.5 * meanDev;
        e.wear *= 1.0 + 0.5 * meanDev;
        expected[e.face] = e;
    }
    const auto expect = [&](int f) { return expected.count(f) ? expected.at(f) : FaceRates{f}; };

    // wallLoad.csv: one row per wall face with the analytic means; zeros elsewhere.
    const fs::path out = dir / "postProcessing" / "fiberPost";
    const auto rows = readCsv(out / "wallLoad.csv");
    REQUIRE(rows.size() == static_cast<std::size_t>(wall.size));
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const auto& row = rows[k];
        const int f = wall.start + static_cast<int>(k);
        INFO("face " << f);
        REQUIRE(num(row, "face") == f);
        CHECK(row.at("patch") == "wall");
        const double area = vectorArea(mesh, f).norm();
        const Vector3d& c = mesh.faceCentres()[static_cast<std::size_t>(f)];
        CHECK(num(row, "area") == Approx(area).epsilon(1e-9));
        CHECK(num(row, "z") == Approx(c.z()).epsilon(1e-9));
        CHECK(num(row, "r") == Approx(std::hypot(num(row, "x"), num(row, "y"))).epsilon(1e-9));
        const FaceRates e = expect(f);
        CHECK(num(row, "normalLoad") == Approx(e.normal).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "tangentialLoad") == Approx(e.tangential).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "normalPressure") == Approx(e.normal / area).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "tangentialPressure") == Approx(e.tangential / area).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "wearRate") == Approx(e.wear / area).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "contactFraction") == Approx(e.contact).epsilon(1e-9).margin(1e-30));
        const Vector3d force = forceOf(mesh, e, e.normal);
        CHECK(num(row, "forceX") == Approx(force.x()).margin(1e-9 * force.norm() + 1e-30));
        CHECK(num(row, "forceZ") == Approx(force.z()).margin(1e-9 * force.norm() + 1e-30));
    }

    // The boundary fields, read back with our reader: internal field 0, the wall patch's face values the
    // analytic per-area means, the other patches 0.
    const std::string time = fnz::mesh::selectTime(dir, "latestTime");
    const auto load = fnz::mesh::readVolVectorField(dir, time, "fiberWallLoad", mesh);
    const auto normal = fnz::mesh::readVolScalarField(dir, time, "fiberWallNormalLoad", mesh);
    const auto tangential = fnz::mesh::readVolScalarField(dir, time, "fiberWallTangentialLoad", mesh);
    const auto wear = fnz::mesh::readVolScalarField(dir, time, "fiberWallWear", mesh);
    for (const auto* field : {&normal, &tangential, &wear})
        CHECK(std::all_of(field->internal.begin(), field->internal.end(), [](double x) { return x == 0.0; }));
    CHECK(std::all_of(load.internal.begin(), load.internal.end(), [](const Vector3d& x) { return x.isZero(0.0); }));
    for (std::size_t p = 0; p < mesh.patches().size(); ++p) {
        const auto& patch = mesh.patches()[p];
        INFO("patch " << patch.name);
        CHECK(wear.boundary[p].type == "calculated");
        CHECK(load.boundary[p].type == "calculated");
        for (int k = 0; k < patch.size; ++k) {
            const int f = patch.start + k;
            const FaceRates e = patch.name == "wall" ? expect(f) : FaceRates{f};
            const double area = vectorArea(mesh, f).norm();
            CHECK(normal.boundary[p].values[k] == Approx(e.normal / area).epsilon(1e-9).margin(1e-30));
            CHECK(tangential.boundary[p].values[k] == Approx(e.tangential / area).epsilon(1e-9).margin(1e-30));
            CHECK(wear.boundary[p].values[k] == Approx(e.wear / area).epsilon(1e-9).margin(1e-30));
            const Vector3d force = forceOf(mesh, e, e.normal) / area;
            CHECK((load.boundary[p].values[k] - force).norm() <= 1e-9 * force.norm());
        }
    }
    // OpenFOAM reads them: the wall's condition, the dimensions of Pa and W/m2.
    const auto cd = "cd '" + dir.string() + "' && ";
    const auto bc = run(cd + "foamDictionary -entry boundaryField/wall/type -value " + time + "/fiberWallLoad");
    INFO(bc.output);
    CHECK(bc.status == 0);
    CHECK(bc.output.find("calculated") != std::string::npos);
    const auto dims = run(cd + "foamDictionary -entry dimensions -value " + time + "/fiberWallNormalLoad && " +
                          "foamDictionary -entry dimensions -value " + time + "/fiberWallWear");
    INFO(dims.output);
    CHECK(dims.status == 0);
    CHECK(dims.output.find("1 -1 -2 0 0 0 0") != std::string::npos); // foamDictionary prints "[ 1 -1 ... ]"
    CHECK(dims.output.find("1 0 -3 0 0 0 0") != std::string::npos);

    // wallLoadAxial.csv: 30 equal bins over the nozzle by face-centre z, sums over the bin's faces.
    const auto axial = readCsv(out / "wallLoadAxial.csv");
    REQUIRE(axial.size() == 30);
    const double h = top / 30;
    std::vector<double> area(30, 0.0), load1(30, 0.0), tang(30, 0.0), wearPower(30, 0.0), contacts(30, 0.0);
    std::vector<int> faces(30, 0), binOf(static_cast<std::size_t>(mesh.nFaces()), -1);
    for (int f = wall.start; f < wall.start + wall.size; ++f) {
        const int b = std::clamp(static_cast<int>(mesh.faceCentres()[static_cast<std::size_t>(f)].z() / h), 0, 29);
        binOf[static_cast<std::size_t>(f)] = b;
        const FaceRates e = expect(f);
        ++faces[b];
        area[b] += vectorArea(mesh, f).norm();
        load1[b] += e.normal;
        tang[b] += e.tangential;
        wearPower[b] += e.wear;
        contacts[b] += e.contact;
    }
    int peak = 0;
    for (int b = 0; b < 30; ++b) {
        const auto& row = axial[static_cast<std::size_t>(b)];
        INFO("bin " << b);
        const double zc = (b + 0.5) * h;
        CHECK(num(row, "zLo") == Approx(b * h).epsilon(1e-9));
        CHECK(num(row, "zHi") == Approx((b + 1) * h).epsilon(1e-9));
        CHECK(row.at("section") == (zc < capillary ? "capillary" : zc < coneTop ? "cone" : "barrel"));
        CHECK(num(row, "faces") == faces[b]);
        CHECK(num(row, "area") == Approx(area[b]).epsilon(1e-9));
        CHECK(num(row, "normalLoad") == Approx(load1[b]).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "normalLoadPerLength") == Approx(load1[b] / h).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "tangentialLoadPerLength") == Approx(tang[b] / h).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "normalPressure") == Approx(load1[b] / area[b]).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "wearRate") == Approx(wearPower[b] / area[b]).epsilon(1e-9).margin(1e-30));
        CHECK(num(row, "contacts") == Approx(contacts[b]).epsilon(1e-9).margin(1e-30));
        if (wearPower[b] / area[b] > wearPower[peak] / area[peak]) peak = b;
    }
    // Standard errors: 0 where the rates are constant; for the noisy face's bin the batch means over its
    // 23 per-interval rates (11 batches of 2), recomputed here.
    const FaceRates& noisy = loaded[2];
    std::vector<double> normalSeries, wearSeries;
    for (int k = firstSteady; k < nFrames - 1; ++k) {
        const double e = syn.noiseDev[2][static_cast<std::size_t>(k)];
        normalSeries.push_back(noisy.normal * (1.0 + 0.5 * e));
        wearSeries.push_back(noisy.wear * (1.0 + 0.5 * e));
    }
    const int noisyBin = binOf[static_cast<std::size_t>(noisy.face)];
    for (int b = 0; b < 30; ++b) {
        const auto& row = axial[static_cast<std::size_t>(b)];
        INFO("bin " << b);
        if (b == noisyBin) {
            CHECK(num(row, "normalLoadPerLengthStdError") == Approx(batchError(normalSeries) / h).epsilon(1e-6));
            CHECK(num(row, "wearRateStdError") == Approx(batchError(wearSeries) / area[b]).epsilon(1e-6));
            CHECK(num(row, "normalLoadPerLengthStdError") > 0.0);
        } else {
            CHECK(num(row, "normalLoadPerLengthStdError") == Approx(0.0).margin(1e-12 * (load1[b] / h) + 1e-30));
            CHECK(num(row, "wearRateStdError") == Approx(0.0).margin(1e-12 * (wearPower[b] / area[b]) + 1e-30));
        }
    }

    // The printed summary: the window, the total normal load and the peak wear bin.
    double total = 0.0, totalWear = 0.0;
    for (int b = 0; b < 30; ++b) total += load1[b], totalWear += wearPower[b];
    const auto at = r.output.find("fiberPost: wall load over t = 0.5 to 1.938 s (24 frames, " +
                                  std::to_string(wall.size) + " wall faces): normal ");
    REQUIRE(at != std::string::npos);
    const std::string line = r.output.substr(at, r.output.find('\n', at) - at);
    INFO(line);
    CHECK(std::stod(line.substr(line.find("normal ") + 7)) == Approx(total).epsilon(1e-3));
    CHECK(std::stod(line.substr(line.find("wear power ") + 11)) == Approx(totalWear).epsilon(1e-3));
    CHECK(std::stod(line.substr(line.find("peak wear rate ") + 15)) == Approx(wearPower[peak] / area[peak]).epsilon(1e-3));
    CHECK(std::stod(line.substr(line.find(" at z = ") + 8)) == Approx(peak * h * 1e3).epsilon(1e-3));
    CHECK(line.find(axial[static_cast<std::size_t>(peak)].at("section")) != std::string::npos);
    CHECK(window == Approx(1.4375));
    if (run("/usr/bin/python3 -c 'import matplotlib'").status == 0) CHECK(fs::exists(out / "wallLoad.png"));

    // ParaView's built-in OpenFOAM reader shows fiberWallWear on the wall patch of nozzle.foam: one value per
    // face, the loaded faces' rates (it reads 32-bit floats: 1e-6).
    if (run("command -v pvpython").status != 0) {
        WARN("pvpython is not installed (apt-get install python3-paraview): ParaView check skipped");
        return;
    }
    fnz::test::writeText(tmp / "wall.py",
                         "import sys\n"
                         "from paraview.simple import OpenFOAMReader\n"
                         "from paraview import servermanager\n"
                         "r = OpenFOAMReader(FileName=sys.argv[1])\n"
                         "walls = [m for m in r.MeshRegions.Available if m in ('patch/wall', 'wall')][:1]\n"
                         "r.MeshRegions = walls\n"
                         "r.CellArrays = ['fiberWallWear', 'fiberWallLoad']\n"
                         "r.UpdatePipeline(max(r.TimestepValues))\n"
                         "data = servermanager.Fetch(r)\n"
                         "it = data.NewIterator()\n"
                         "it.InitTraversal()\n"
                         "while not it.IsDoneWithTraversal():\n"
                         "    block = it.GetCurrentDataObject()\n"
                         "    a = block.GetCellData().GetArray('fiberWallWear')\n"
                         "    v = [a.GetValue(i) for i in range(a.GetNumberOfTuples())]\n"
                         "    print('region', walls, 'cells', block.GetNumberOfCells(), 'sum %.12e max %.12e' % (sum(v), "
                         "max(v)), 'vector', block.GetCellData().GetArray('fiberWallLoad').GetNumberOfComponents())\n"
                         "    it.GoToNextItem()\n");
    const auto pv = run("pvpython '" + (tmp / "wall.py").string() + "' '" + (dir / "nozzle.foam").string() + "'");
    INFO(pv.output);
    REQUIRE(pv.status == 0);
    const auto cells = pv.output.find(" cells ");
    REQUIRE(cells != std::string::npos);
    CHECK(std::stol(pv.output.substr(cells + 7)) == wall.size);
    double sumRate = 0.0, maxRate = 0.0;
    for (const auto& [f, e] : expected) {
        sumRate += e.wear / vectorArea(mesh, f).norm();
        maxRate = std::max(maxRate, e.wear / vectorArea(mesh, f).norm());
    }
    CHECK(std::stod(pv.output.substr(pv.output.find(" sum ") + 5)) == Approx(sumRate).epsilon(1e-6));
    CHECK(std::stod(pv.output.substr(pv.output.find(" max ") + 5)) == Approx(maxRate).epsilon(1e-6));
    CHECK(pv.output.find("vector 3") != std::string::npos);
}

TEST_CASE("wall tallies that do not fit the mesh or the run are errors naming the frame file, frames without them "
          "a notice",
          "[postproc][nozzle][foam][wall]")
{
    TempDir tmp("wallLoadErrors");
    const auto dir = tmp / "nozzle";
    fnz::test::convergedCase("nozzle", dir);
    const fnz::mesh::PolyMesh mesh = fnz::mesh::readPolyMesh(dir);
    const int inletFace = mesh.patches()[static_cast<std::size_t>(mesh.findPatch("inlet"))].start + 3;
    const Synthetic syn = makeTallies(mesh, {{faceNear(mesh, 1.0e-3), 5e-6, 1e-6, 1e-8, 1.3}});
    const std::string cmd = (fnz::test::binDir() / "fiberPost").string() + " -case '" + dir.string() + "'";

    // Through fiberPost: a face of the inlet in every frame; the message names the first steady frame's file.
    auto frames = syn.frames;
    for (auto& fr : frames) fr.wallFace[5] = inletFace;
    writeCase(dir, frames, "meshFields off;\n");
    const auto bad = run(cmd);
    INFO(bad.output);
    CHECK(bad.status == 1);
    CHECK(bad.output.find("frames/000008.h5: frame 8: wall/face entry 5: mesh face " + std::to_string(inletFace) +
                          " is on patch 'inlet' (type patch)") != std::string::npos);
    CHECK(bad.output.find("expected a face of a wall patch") != std::string::npos);

    // No wall tallies in the frames: a notice, no tables, earlier ones removed.
    fnz::test::writeText(dir / "postProcessing" / "fiberPost" / "wallLoad.csv", "stale\n");
    frames = syn.frames;
    for (auto& fr : frames) {
        fr.wallFace.clear(), fr.wallImpulse.clear(), fr.wallNormalImpulse.clear(), fr.wallTangentialImpulse.clear();
        fr.wallWear.clear(), fr.wallContactTime.clear();
    }
    writeCase(dir, frames, "meshFields off;\n");
    const auto none = run(cmd);
    INFO(none.output);
    CHECK(none.status == 0);
    CHECK(none.output.find("fiberPost: wall loads skipped: the frames of ") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "postProcessing" / "fiberPost" / "wallLoad.csv"));
    CHECK_FALSE(fs::exists(dir / "postProcessing" / "fiberPost" / "wallLoadAxial.csv"));

    // The window's checks directly (WallLoadWindow): internal faces, faces beyond the mesh, repeated faces,
    // another face list, a decreasing or negative tally, mismatched lengths, frames out of order.
    const fnz::nozzle::NozzleGeometry g;
    const auto tally = [&](int k) {
        const auto& fr = syn.frames[static_cast<std::size_t>(k)];
        return fnz::postproc::WallTally{fr.time, fr.wallFace, fr.wallImpulse, fr.wallNormalImpulse,
                                        fr.wallTangentialImpulse, fr.wallWear, fr.wallContactTime};
    };
    const auto firstFails = [&](fnz::postproc::WallTally t, const std::string& part) {
        fnz::postproc::WallLoadWindow w(mesh, g, 10);
        INFO(part);
        CHECK_THROWS_WITH(w.add(t, "F0"), Catch::Contains("F0: ") && Catch::Contains(part));
    };
    auto t = tally(10);
    t.face[0] = 17;
    firstFails(t, "wall/face entry 0: mesh face 17 is an internal face of");
    t = tally(10);
    t.face.back() = mesh.nFaces();
    firstFails(t, "is not a face of the mesh");
    t = tally(10);
    t.face[3] = t.face[2];
    firstFails(t, "wall/face entry 3: mesh face " + std::to_string(t.face[2]) + " does not follow mesh face");
    t = tally(10);
    t.wear.pop_back();
    firstFails(t, "need one entry per wall/face");
    t = tally(10);
    t.contactTime[4] = -1.0;
    firstFails(t, "wall/contactTime of mesh face " + std::to_string(t.face[4]) + " is -1");
    t = tally(10);
    t.impulse[4].x() = std::nan("");
    firstFails(t, "wall/impulse of mesh face " + std::to_string(t.face[4]) + " is not finite");

    const auto laterFails = [&](fnz::postproc::WallTally later, const std::string& part) {
        fnz::postproc::WallLoadWindow w(mesh, g, 10);
        w.add(tally(10), "F0");
        INFO(part);
        CHECK_THROWS_WITH(w.add(later, "F1"), Catch::Contains("F1: ") && Catch::Contains(part));
    };
    const long loadedFace = syn.loaded[0].face;
    const auto entry = static_cast<std::size_t>(loadedFace - syn.faces.front());
    t = tally(12);
    t.normalImpulse[entry] = 0.5 * tally(10).normalImpulse[entry];
    laterFails(t, "wall/normalImpulse of mesh face " + std::to_string(loadedFace) + " decreases from ");
    t = tally(12);
    t.face.pop_back(), t.impulse.pop_back(), t.normalImpulse.pop_back(), t.tangentialImpulse.pop_back();
    t.wear.pop_back(), t.contactTime.pop_back();
    laterFails(t, "differs from that of F0");
    laterFails(tally(9), "does not follow the previous frame's");
    laterFails(tally(10), "does not follow the previous frame's");

    // Two frames are enough; one is not.
    fnz::postproc::WallLoadWindow w(mesh, g, 10);
    w.add(tally(10), "F0");
    CHECK(w.frames() == 1);
    CHECK_THROWS_AS(w.result(20), std::logic_error);
    w.add(tally(12), "F1");
    const auto res = w.result(20);
    CHECK(res.batches == 0);
    CHECK(std::isnan(res.normalLoadStdError));
    CHECK(res.normalLoad == Approx(5e-6).epsilon(1e-9));
}
