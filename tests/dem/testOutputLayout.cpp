// The output layout of format version 2 (dem/README.md, "Output"; issue 14, item 4): an index dem/fibers.h5
// and one HDF5 file per frame, every file published whole; the index lists only published frames; files of
// format version 1 (frames inside fibers.h5, written here with the HDF5 C API as dem/README.md documented
// them) are still read.
#include "CaseRunner.h"
#include "DemTestSupport.h"
#include "FiberFile.h"
#include "Hdf5Handles.h"
#include "InputError.h"
#include "PublishedFile.h"
#include "TestSupport.h"

#include <catch2/catch.hpp>
#include <hdf5.h>

#include <filesystem>
#include <set>
#include <sstream>

using Catch::Contains;
using namespace fnz::test;
namespace fs = std::filesystem;

namespace {

std::set<std::string> filesIn(const fs::path& dir)
{
    std::set<std::string> out;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
    return out;
}

fnz::io::FiberFrame oneFiberFrame(double time, long step)
{
    fnz::io::FiberFrame f;
    f.time = time;
    f.step = step;
    f.fiberId = {7};
    f.centroid = {Eigen::Vector3d(1, 2, 3)};
    f.orientation = {Eigen::Vector3d(0, 0, 1)};
    f.fiberState = {0};
    f.firstSphere = {0};
    f.sphereCount = {2};
    f.spheresPerRing = {1};
    f.position = {Eigen::Vector3d(1, 2, 2.5), Eigen::Vector3d(1, 2, 3.5 + time)};
    f.velocity = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1)};
    f.angularVelocity = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    f.radius = {0.5, 0.5};
    f.sphereFiber = {7, 7};
    return f;
}

} // namespace

TEST_CASE("a run writes an index and one HDF5 file per frame, which h5dump and ParaView's companion use",
          "[dem][output][layout]")
{
    TempDir dir("fiber-layout");
    const fs::path c = dir / "case";
    writeText(c / "constant/fiberCloudProperties",
              shearScene("rigid", 5.04, 10.0, Eigen::Vector3d(1, 0, 0), 0.4, "", "writeInterval 0.1;", "mu 1000; rho 0;"));
    std::ostringstream log;
    fnz::dem::runCase(c, log);
    CHECK(filesIn(c / "dem") == std::set<std::string>{"checkpoint", "effectiveProperties", "fibers.h5", "fibers.xmf", "frames"});
    CHECK(filesIn(c / "dem/frames") ==
          std::set<std::string>{"000000.h5", "000001.h5", "000002.h5", "000003.h5", "000004.h5"});
    const fnz::io::FiberFileReader reader(c / "dem/fibers.h5");
    CHECK(reader.version() == 2);
    CHECK(reader.frameCount() == 5);
    // The index and each frame file are HDF5 files h5dump reads; the frame file holds the frame's datasets.
    CHECK(run("h5dump '" + (c / "dem/fibers.h5").string() + "' > /dev/null").status == 0);
    const CommandResult count = run("h5dump -a /frameCount '" + (c / "dem/fibers.h5").string() + "'");
    CHECK_THAT(count.output, Contains("(0): 5"));
    const CommandResult times = run("h5dump -d /frameTable/time '" + (c / "dem/fibers.h5").string() + "'");
    CHECK_THAT(times.output, Contains("(0): 0, 0.1, 0.2, 0.3, 0.4"));
    const CommandResult frame = run("h5dump -a /time -d /fiber/orientation '" + (c / "dem/frames/000003.h5").string() + "'");
    INFO(frame.output);
    CHECK(frame.status == 0);
    CHECK_THAT(frame.output, Contains("(0): 0.3") && Contains("DATASPACE  SIMPLE { ( 1, 3 ) / ( 1, 3 ) }"));
    const fnz::io::FiberFrame f3 = reader.frame(3);
    CHECK(f3.time == Approx(0.3).margin(1e-12));
    // The .xmf points into the frame files.
    const std::string xmf = readText(c / "dem/fibers.xmf");
    CHECK_THAT(xmf, Contains(">frames/000004.h5:/sphere/position</DataItem>") &&
                        Contains(">frames/000000.h5:/fiber/axisTopology</DataItem>"));
    CHECK(xmf.find("frames/000005.h5") == std::string::npos);
}

TEST_CASE("the index lists only published frames; a restart keeps the frame files up to the checkpoint",
          "[dem][output][layout]")
{
    TempDir dir("fiber-index");
    const fs::path h5 = dir / "dem/fibers.h5";
    {
        fnz::io::FiberFileWriter w(h5, {{"scene", "test"}});
        for (long k = 0; k < 40; ++k) w.write(oneFiberFrame(0.1 * double(k), k));
        // Read while the writer runs: every listed frame is complete; flush lists them all.
        const fnz::io::FiberFileReader during(h5);
        CHECK(during.frameCount() <= 40);
        for (std::size_t k = 0; k < during.frameCount(); ++k) CHECK(during.frame(k, true).position.size() == 2);
        w.flush();
        CHECK(fnz::io::FiberFileReader(h5).frameCount() == 40);
        CHECK(fnz::io::FiberFileReader(h5).attribute("scene") == "test");
    }
    CHECK(filesIn(dir / "dem/frames").size() == 40);
    // Continued after frame 25: the first 25 stay (the same files), the later ones go.
    const auto before = fs::last_write_time(dir / "dem/frames/000024.h5");
    {
        auto w = fnz::io::resumeFiberFile(h5, {{"scene", "test again"}}, 25);
        CHECK(w->frameCount() == 25);
        CHECK(filesIn(dir / "dem/frames").size() == 25);
        CHECK(fs::last_write_time(dir / "dem/frames/000024.h5") == before);
        w->write(oneFiberFrame(2.5, 25));
    }
    const fnz::io::FiberFileReader after(h5);
    CHECK(after.frameCount() == 26);
    CHECK(after.attribute("scene") == "test again");
    CHECK(after.frame(24).time == Approx(2.4).margin(1e-12));
    CHECK(after.frame(25).time == 2.5);
    CHECK(filesIn(dir / "dem") == std::set<std::string>{"fibers.h5", "fibers.xmf", "frames"});
    // A missing kept frame file and a checkpoint beyond the listed frames are refused, naming the file.
    CHECK_THROWS_WITH(fnz::io::resumeFiberFile(h5, {}, 30), Contains(h5.string()) && Contains("lists 26 frames"));
    fs::remove(dir / "dem/frames/000003.h5");
    CHECK_THROWS_WITH(fnz::io::resumeFiberFile(h5, {}, 10), Contains("frames/000003.h5: missing"));
    // A fresh writer removes the frame files of the earlier run.
    fnz::io::FiberFileWriter fresh(h5, {});
    CHECK(filesIn(dir / "dem/frames").empty());
    CHECK(fnz::io::FiberFileReader(h5).frameCount() == 0);
}

TEST_CASE("an in-memory HDF5 file is published from HDF5's own buffer, byte for byte its file image",
          "[dem][output][layout]")
{
    // The view of the core driver's buffer (no copy) against the image HDF5 copies out (H5Fget_file_image),
    // for a file past several of the driver's 1 MB increments; and the published file reads back. The two
    // differ in one field only: the copy clears the superblock's file consistency flags (bytes 20-23 of a
    // version 0 superblock), which the live buffer keeps at "open for writing"; HDF5 reads those flags from
    // version 3 superblocks only, and the frames' superblock is version 0.
    namespace h5 = fnz::io::h5;
    TempDir dir("fiber-memory-view");
    std::vector<double> values(700000);
    for (std::size_t k = 0; k < values.size(); ++k) values[k] = 0.5 * static_cast<double>(k);
    const h5::Handle file = h5::createMemoryFile("view test");
    h5::writeDoubles(file.id(), "values", values.data(), values.size() / 2, 2);
    const std::string copy = h5::memoryFileBytes(file.id());
    const std::string_view view = h5::memoryFileView(file.id());
    REQUIRE(copy.size() > (std::size_t(5) << 20));
    CHECK(view.size() == copy.size());
    CHECK(view.substr(0, 8) == std::string_view("\x89HDF\r\n\x1a\n", 8));
    CHECK(view[8] == 0); // superblock version 0
    CHECK(view.substr(0, 20) == std::string_view(copy).substr(0, 20));
    CHECK(view.substr(24) == std::string_view(copy).substr(24));
    fnz::io::publishFile(dir / "view.h5", view);
    const h5::Handle back(H5Fopen((dir / "view.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "view.h5");
    CHECK(h5::readDoubles(back.id(), "values", 2) == values);
}

TEST_CASE("files are published whole: replaced in one piece, no temporary left", "[dem][output][layout]")
{
    TempDir dir("fiber-publish");
    const fs::path f = dir / "file.txt";
    fnz::io::publishFile(f, "first version\n");
    CHECK(readText(f) == "first version\n");
    fnz::io::publishFile(f, std::string(std::size_t(3) << 20, 'x')); // larger than one write() may take
    CHECK(fs::file_size(f) == std::uintmax_t(3) << 20);
    fnz::io::publishFile(f, "");
    CHECK(fs::file_size(f) == 0);
    CHECK(filesIn(dir.path()) == std::set<std::string>{"file.txt"});
    writeText(dir / "file.txt.part123", "left by a killed writer");
    writeText(dir / "other.h5", "kept");
    fnz::io::removeStaleParts(dir.path());
    CHECK(filesIn(dir.path()) == std::set<std::string>{"file.txt", "other.h5"});
    CHECK_THROWS_WITH(fnz::io::publishFile(dir / "no/such/dir/file", "x"), Contains("cannot write") && Contains("no/such/dir/file"));
}

namespace {

// A fibers.h5 of format version 1 as dem/README.md documented it: frames as groups /frames/NNNNNN of one file.
void writeVersion1(const fs::path& file, int frames)
{
    const hid_t h5 = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(h5 >= 0);
    auto attrLong = [](hid_t o, const char* name, long v) {
        const hid_t sp = H5Screate(H5S_SCALAR);
        const hid_t a = H5Acreate2(o, name, H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_LONG, &v);
        H5Aclose(a);
        H5Sclose(sp);
    };
    auto attrString = [](hid_t o, const char* name, const std::string& v) {
        const hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, v.size());
        const hid_t sp = H5Screate(H5S_SCALAR);
        const hid_t a = H5Acreate2(o, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, type, v.data());
        H5Aclose(a);
        H5Sclose(sp);
        H5Tclose(type);
    };
    auto data = [](hid_t g, const char* name, hid_t type, hid_t mem, const void* v, hsize_t rows, hsize_t cols) {
        const hsize_t dims[2] = {rows, cols};
        const hid_t sp = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
        const hid_t d = H5Dcreate2(g, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
        H5Dclose(d);
        H5Sclose(sp);
    };
    attrString(h5, "format", "fiber-nozzle fibers");
    attrLong(h5, "formatVersion", 1);
    attrString(h5, "scene", "version 1 scene");
    attrLong(h5, "frameCount", frames);
    H5Gclose(H5Gcreate2(h5, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    for (int k = 0; k < frames; ++k) {
        const std::string name = "/frames/00000" + std::to_string(k);
        const hid_t g = H5Gcreate2(h5, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        const hid_t ta = H5Screate(H5S_SCALAR);
        const double t = 0.5 * k;
        const hid_t at = H5Acreate2(g, "time", H5T_IEEE_F64LE, ta, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(at, H5T_NATIVE_DOUBLE, &t);
        H5Aclose(at);
        H5Sclose(ta);
        attrLong(g, "step", 10L * k);
        const hid_t fiber = H5Gcreate2(g, "fiber", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        const long id = 3, first = 0, count = 2;
        const int state = 0, perRing = 1;
        const double c[3] = {0, 0, double(k)}, p[3] = {1, 0, 0};
        data(fiber, "id", H5T_STD_I64LE, H5T_NATIVE_LONG, &id, 1, 1);
        data(fiber, "centroid", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, c, 1, 3);
        data(fiber, "orientation", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, p, 1, 3);
        data(fiber, "state", H5T_STD_I32LE, H5T_NATIVE_INT, &state, 1, 1);
        data(fiber, "firstSphere", H5T_STD_I64LE, H5T_NATIVE_LONG, &first, 1, 1);
        data(fiber, "sphereCount", H5T_STD_I64LE, H5T_NATIVE_LONG, &count, 1, 1);
        data(fiber, "spheresPerRing", H5T_STD_I32LE, H5T_NATIVE_INT, &perRing, 1, 1);
        H5Gclose(fiber);
        const hid_t sphere = H5Gcreate2(g, "sphere", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        const double x[6] = {-0.5, 0, double(k), 0.5, 0, double(k)}, zero[6] = {}, r[2] = {0.25, 0.25};
        const long owner[2] = {3, 3};
        data(sphere, "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x, 2, 3);
        data(sphere, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, zero, 2, 3);
        data(sphere, "angularVelocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, zero, 2, 3);
        data(sphere, "fiber", H5T_STD_I64LE, H5T_NATIVE_LONG, owner, 2, 1);
        data(sphere, "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, r, 2, 1);
        H5Gclose(sphere);
        const hid_t bond = H5Gcreate2(g, "bond", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        data(bond, "spheres", H5T_STD_I64LE, H5T_NATIVE_LONG, nullptr, 0, 2);
        data(bond, "state", H5T_STD_I32LE, H5T_NATIVE_INT, nullptr, 0, 1);
        H5Gclose(bond);
        H5Gclose(g);
    }
    H5Fclose(h5);
}

} // namespace

TEST_CASE("fibers.h5 of format version 1 is still read; a restart from it is refused", "[dem][output][layout]")
{
    TempDir dir("fiber-version1");
    const fs::path h5 = dir / "dem/fibers.h5";
    fs::create_directories(h5.parent_path());
    writeVersion1(h5, 3);
    const fnz::io::FiberFileReader reader(h5);
    CHECK(reader.version() == 1);
    REQUIRE(reader.frameCount() == 3);
    CHECK(reader.attribute("scene") == "version 1 scene");
    const fnz::io::FiberFrame f = reader.frame(2);
    CHECK(f.time == 1.0);
    CHECK(f.step == 20);
    CHECK(f.fiberId == std::vector<long>{3});
    CHECK(f.centroid[0] == Eigen::Vector3d(0, 0, 2));
    const fnz::io::FiberFrame spheres = reader.frame(1, true);
    REQUIRE(spheres.position.size() == 2);
    CHECK(spheres.position[1] == Eigen::Vector3d(0.5, 0, 1));
    CHECK(spheres.radius == std::vector<double>{0.25, 0.25});
    CHECK_THROWS_WITH(fnz::io::resumeFiberFile(h5, {}, 2), Contains("format version 1") && Contains("-fresh"));
    CHECK(fnz::io::FiberFileReader(h5).frameCount() == 3); // left as it was
}
