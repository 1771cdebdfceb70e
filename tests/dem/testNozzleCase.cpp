// Nozzle-scene runs of fiberDEM in the converged pipe case: outlet removal and dem/exits.csv, the fiber
// balance inserted = inside + exited + lost at every output (with inflow), the lost-sphere report, and
// bad input (no mesh, a seed outside the mesh, an unknown scheme) naming file and entry.
#include "NozzleTestSupport.h"
#include "FiberFile.h"
#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using fnz::test::pipeCase;
using fnz::test::pipeFlowRate;
using fnz::test::pipeRadius;
using fnz::test::writeScene;

fnz::test::CommandResult fiberDEM(const fs::path& dir)
{
    return fnz::test::run("'" + (fnz::test::binDir() / "fiberDEM").string() + "' -case '" + dir.string() + "'");
}

std::vector<std::vector<double>> readCsv(const fs::path& file, std::string& header)
{
    std::ifstream in(file);
    std::getline(in, header);
    std::vector<std::vector<double>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::istringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
        rows.push_back(row);
    }
    return rows;
}

const std::string fluidAndTime = R"(
fluid { mu 1000; rho 0; }
physics { contacts on; walls on; }
contacts { youngsModulus 1e8; maxOverlap 0.5; }
)";

} // namespace

TEST_CASE("fibers passing the outlet plane are removed and recorded in dem/exits.csv", "[dem][foam][outlet]")
{
    fnz::test::TempDir tmp("demFoamOutlet");
    const fs::path dir = pipeCase(tmp);
    // Three fibers on the axis (they stay there, moving at the centreline speed u_c = 0.0382 m/s): the ones
    // at 0.3 mm and 0.6 mm pass z = 0 at about 7.9 ms and 15.7 ms, the one at 1.5 mm is still 0.35 mm above
    // the outlet at the end (30 ms).
    writeScene(dir, R"(
flow { type foam; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 20e-6;
         placement { a { centre (0 0 0.3e-3); direction (0 0 1); } b { centre (0 0 0.6e-3); direction (0 0 1); }
                     c { centre (0 0 1.5e-3); direction (0 0 1); } } }
time { endTime 0.03; writeInterval 0.005; deltaT auto; scheme midpoint; maxStrainPerStep 0.05; }
)" + fluidAndTime);
    const fnz::test::CommandResult r = fiberDEM(dir);
    INFO(r.output);
    REQUIRE(r.status == 0);
    std::string header;
    const auto exits = readCsv(dir / "dem" / "exits.csv", header);
    // The contract of fiberPost (postproc/README.md), plus the wall force at exit.
    CHECK(header.rfind("time,fiber,x,y,z,px,py,pz,bending,contacts,maxContactForce", 0) == 0);
    REQUIRE(exits.size() == 2);
    const double uc = 2.0 * pipeFlowRate / (std::numbers::pi * pipeRadius * pipeRadius);
    std::map<long, std::vector<double>> byFiber;
    for (const auto& row : exits) byFiber[std::lround(row[1])] = row;
    REQUIRE(byFiber.count(0) == 1);
    REQUIRE(byFiber.count(1) == 1);
    for (const auto& [fiber, z0] : std::vector<std::pair<long, double>>{{0, 0.3e-3}, {1, 0.6e-3}}) {
        const auto& row = byFiber[fiber];
        // Exit time z0/u_c (1 % of the speed, as the centreline test, plus one step of 2e-4 s at most).
        CHECK(std::abs(row[0] - z0 / uc) < 0.01 * z0 / uc + 2e-4);
        CHECK(row[4] < 0.0);                        // the centroid has passed the outlet plane
        CHECK(row[4] > -uc * 2e-4 * 1.01);          // by less than one step's travel
        CHECK(std::abs(std::abs(row[7]) - 1.0) < 1e-9); // still aligned with the axis
        CHECK(row[8] == Approx(0.0).margin(1e-9));  // rigid fibers do not bend
    }
    // Every frame holds exactly the fibers inside; balance.csv agrees.
    const auto balance = readCsv(dir / "dem" / "balance.csv", header);
    CHECK(header == "time,inserted,inside,exited,lost");
    fnz::io::FiberFileReader reader(dir / "dem" / "fibers.h5");
    REQUIRE(reader.frameCount() == balance.size());
    for (std::size_t k = 0; k < balance.size(); ++k) {
        const auto& b = balance[k];
        CHECK(b[1] == b[2] + b[3] + b[4]);
        CHECK(b[1] == 3);
        CHECK(static_cast<double>(reader.frame(k).fiberId.size()) == b[2]);
        CHECK(reader.frame(k).time == Approx(b[0]).epsilon(1e-9));
    }
    CHECK(balance.back()[3] == 2);
}

TEST_CASE("a fiber broken on its way out is one exit row with its broken bonds", "[dem][foam][outlet][breakage]")
{
    fnz::test::TempDir tmp("demFoamBrokenExit");
    const fs::path dir = pipeCase(tmp);
    // An elastic 8-sphere chain tilted across the shear half-way to the wall, weak enough (1 kPa) that its
    // rotation's bending breaks bonds on the way to the outlet (0.3 mm below, ~10 ms at 0.029 m/s).
    writeScene(dir, R"(
flow { type foam; }
fibers { model elastic; layout chain; aspectRatio 5.67; diameter 20e-6; centre (1e-4 0 0.3e-3); direction (1 0 1);
         bonds { tensileStrength 1e3; } }
time { endTime 0.03; writeInterval 0.03; deltaT auto; scheme bdf2; maxStrainPerStep 0.05; }
)" + fluidAndTime);
    const fnz::test::CommandResult r = fiberDEM(dir);
    INFO(r.output);
    REQUIRE(r.status == 0);
    std::string header;
    const auto exits = readCsv(dir / "dem" / "exits.csv", header);
    CHECK(header == "time,fiber,x,y,z,px,py,pz,bending,contacts,maxContactForce,wallForce,brokenBonds");
    REQUIRE(exits.size() == 1);
    REQUIRE(exits[0].size() == 13);
    // The run's count of breakage events (the summary's "broken bonds N", counted as each bond breaks) is
    // the exit row's count of the fiber's broken bonds: the only fiber, nothing breaks after it has left.
    const std::size_t at = r.output.find("broken bonds ");
    REQUIRE(at != std::string::npos);
    const long events = std::stol(r.output.substr(at + 13));
    CHECK(events >= 1);
    CHECK(events <= 7);
    CHECK(exits[0][12] == static_cast<double>(events));
}

TEST_CASE("with inflow the fiber balance holds at every output", "[dem][foam][inflow]")
{
    fnz::test::TempDir tmp("demFoamInflow");
    const fs::path dir = pipeCase(tmp);
    // Random seeding in the upper half of the pipe at 5 %, inflow at the top, 40 ms (the slab's fibers move
    // ~1.5 mm at the centreline speed): fibers are inserted, leave through the outlet and none is lost.
    writeScene(dir, R"(
flow { type foam; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 20e-6; volumeFraction 0.05; seed 3; inflow on;
         region (1e-3 2e-3); }
time { endTime 0.04; writeInterval 0.004; deltaT auto; scheme midpoint; maxStrainPerStep 0.05; }
)" + fluidAndTime);
    const fnz::test::CommandResult r = fiberDEM(dir);
    INFO(r.output);
    REQUIRE(r.status == 0);
    std::string header;
    const auto balance = readCsv(dir / "dem" / "balance.csv", header);
    fnz::io::FiberFileReader reader(dir / "dem" / "fibers.h5");
    REQUIRE(reader.frameCount() == balance.size());
    REQUIRE(balance.size() == 11);
    for (std::size_t k = 0; k < balance.size(); ++k) {
        const auto& b = balance[k];
        INFO("frame " << k);
        CHECK(b[1] == b[2] + b[3] + b[4]);
        CHECK(static_cast<double>(reader.frame(k).fiberId.size()) == b[2]);
    }
    const auto& last = balance.back();
    // Fibers per second through a section at fraction phi: phi Q / V_f, V_f = pi/4 d^2 L of the chain. Its
    // layout (dem/README.md, closed form with rotational drag): n = 8 spheres of diameter d at spacing
    // s = d sqrt(2 (r_e^2 - 1)/(n^2 - 1)), L = (n - 1) s + d. Inserted over 40 ms: that rate, within the
    // integer rounding of the accumulator, or up to 20 % less when the slab is momentarily full.
    const double initial = balance.front()[1];
    const double d = 20e-6, re = 5.67, n = 8.0;
    const double Vf = 0.25 * std::numbers::pi * d * d * ((n - 1.0) * d * std::sqrt(2.0 * (re * re - 1.0) / (n * n - 1.0)) + d);
    const double expected = 0.05 * pipeFlowRate / Vf * 0.04;
    CHECK(last[1] - initial >= 0.8 * expected - 1.0);
    CHECK(last[1] - initial <= expected + 1.0);
    CHECK(last[3] > 0);
    CHECK(last[4] == 0);
    std::string exitsHeader;
    CHECK(readCsv(dir / "dem" / "exits.csv", exitsHeader).size() == static_cast<std::size_t>(last[3]));
    // The summary's list builds by cause add up to its builds (one process: no restart).
    std::smatch builds, causes;
    REQUIRE(std::regex_search(r.output, builds, std::regex(R"(contacts: (\d+) neighbour-list builds)")));
    REQUIRE(std::regex_search(r.output, causes,
                              std::regex(R"(list builds of this process by cause: (\d+) the flow's strain, (\d+) motion )"
                                         R"(relative to the flow, (\d+) near the mesh wall, (\d+) no lists)")));
    long sum = 0;
    for (int k = 1; k <= 4; ++k) sum += std::stol(causes[k]);
    CHECK(sum == std::stol(builds[1]));
    // No lists: one build after every spatial sort that changed the order; the first (of the random seeding,
    // at step 0) is also the first build.
    std::smatch sorts;
    REQUIRE(std::regex_search(r.output, sorts, std::regex(R"(spatial sorts of this process \(every 50 steps, contacts/sortInterval\): (\d+) changed)")));
    CHECK(std::stol(sorts[1]) >= 2);
    CHECK(std::stol(causes[4]) == std::stol(sorts[1]));
}

TEST_CASE("a sphere leaving the mesh through the wall stops the run past the lost tolerance", "[dem][foam][lost]")
{
    fnz::test::TempDir tmp("demFoamLost");
    const fs::path dir = pipeCase(tmp);
    // Walls off: a fiber near the wall, tilted with its lower end towards the wall, turns with the shear
    // towards the transverse direction (Jeffery) and its lower end crosses r = R (centroid 48 um from the
    // wall, half-length 80 um). With lostTolerance 0 the first lost fiber stops the run.
    writeScene(dir, R"(
flow { type foam; }
fluid { mu 1000; rho 0; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 20e-6; centre (152e-6 0 1.5e-3); direction (-0.342 0 0.940); }
time { endTime 0.1; writeInterval 0.01; deltaT auto; scheme midpoint; maxStrainPerStep 0.05; }
physics { lostTolerance 0; }
)");
    const fnz::test::CommandResult r = fiberDEM(dir);
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("term 'walls (sphere left the mesh)'") != std::string::npos);
    CHECK(r.output.find("fiber 0") != std::string::npos);
    CHECK(r.output.find("1 of 1 inserted fibers lost") != std::string::npos);
    std::string header;
    const auto balance = readCsv(dir / "dem" / "balance.csv", header);
    REQUIRE(!balance.empty());
    CHECK(balance.back()[4] == 1);
    CHECK(balance.back()[1] == balance.back()[2] + balance.back()[3] + balance.back()[4]);
}

TEST_CASE("bad nozzle input names the file and the entry", "[dem][foam][errors]")
{
    fnz::test::TempDir tmp("demFoamErrors");
    const std::string rest = R"(
fluid { mu 1000; rho 0; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 20e-6; centre (0 0 1e-3); direction (0 0 1); }
time { endTime 0.001; writeInterval 0.001; deltaT auto; }
)";
    SECTION("a case without a mesh")
    {
        const fs::path dir = tmp / "noMesh";
        writeScene(dir, "flow { type foam; }" + rest);
        const fnz::test::CommandResult r = fiberDEM(dir);
        CHECK(r.status == 1);
        CHECK(r.output.find("fiberCloudProperties") != std::string::npos);
        CHECK(r.output.find("flow/type") != std::string::npos);
        CHECK(r.output.find("has no mesh (constant/polyMesh)") != std::string::npos);
    }
    SECTION("flow/case naming a directory without a mesh")
    {
        const fs::path dir = tmp / "otherCase";
        writeScene(dir, "flow { type foam; case \"../nowhere\"; }" + rest);
        const fnz::test::CommandResult r = fiberDEM(dir);
        CHECK(r.status == 1);
        CHECK(r.output.find("flow/case") != std::string::npos);
        CHECK(r.output.find("nowhere") != std::string::npos);
    }
    const fs::path pipe = pipeCase(tmp);
    SECTION("an unknown interpolation scheme")
    {
        writeScene(pipe, "flow { type foam; scheme cubic; }" + rest);
        const fnz::test::CommandResult r = fiberDEM(pipe);
        CHECK(r.status == 1);
        CHECK(r.output.find("fiberCloudProperties") != std::string::npos);
        CHECK(r.output.find("flow/scheme") != std::string::npos);
        CHECK(r.output.find("'cubic'") != std::string::npos);
        CHECK(r.output.find("leastSquaresCellPoint") != std::string::npos);
    }
    SECTION("a fiber placed outside the mesh")
    {
        writeScene(pipe, R"(
flow { type foam; }
fluid { mu 1000; rho 0; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 20e-6; centre (0 0 3e-3); direction (0 0 1); }
time { endTime 0.001; writeInterval 0.001; deltaT auto; }
)");
        const fnz::test::CommandResult r = fiberDEM(pipe);
        CHECK(r.status == 1);
        CHECK(r.output.find("fiberCloudProperties") != std::string::npos);
        CHECK(r.output.find("fibers/centre") != std::string::npos);
        CHECK(r.output.find("outside the mesh") != std::string::npos);
    }
    SECTION("a seeding region outside the mesh")
    {
        writeScene(pipe, R"(
flow { type foam; }
fluid { mu 1000; rho 0; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 20e-6; volumeFraction 0.01; region (1e-3 3e-3); }
time { endTime 0.001; writeInterval 0.001; deltaT auto; }
)");
        const fnz::test::CommandResult r = fiberDEM(pipe);
        CHECK(r.status == 1);
        CHECK(r.output.find("fibers/region") != std::string::npos);
        CHECK(r.output.find("outside the mesh") != std::string::npos);
    }
}
