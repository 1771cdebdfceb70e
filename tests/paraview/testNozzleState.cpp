// The shipped ParaView state postproc/plots/nozzleState.py loads a nozzle case in pvpython: the
// flow and the DEM fibers together, the section coloured by fiberAzz, tubes for the fibers, and
// the animation stepping through the DEM frames only (the flow held at its converged field); and
// fiberPost's wall field fiberWallWear on the wall patch of nozzle.foam, one value per wall face (the
// short run's wall loads are 0: the values themselves are checked in postprocTests "[wall]").
#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;
using Catch::Contains;
using fnz::test::run;

TEST_CASE("the ParaView state opens the flow and the fibers of a nozzle case together", "[paraview][openfoam]")
{
    if (run("command -v pvpython").status != 0) FAIL("pvpython not installed (apt-get install python3-paraview; ./Allrun -setup does)");
    fnz::test::TempDir tmp("pvstate");
    const fs::path c = tmp / "nozzle";
    fnz::test::copyCase("nozzle", c);
    // A coarse mesh and 0.01 s of DEM (3 frames), then fiberPost's fields.
    const std::string nd = (c / "system/nozzleDict").string(), scene = (c / "constant/fiberCloudProperties").string();
    for (const std::string& set : {"mesh/coreCells -set 4 '" + nd + "'", "mesh/radialCells -set 3 '" + nd + "'",
                                   "mesh/axialAspect -set 3 '" + nd + "'", "time/endTime -set 0.01 '" + scene + "'",
                                   "time/writeInterval -set 0.005 '" + scene + "'"})
        REQUIRE(run("foamDictionary -entry " + set + " > /dev/null").status == 0);
    const auto r = run("cd '" + c.string() + "' && ./Allrun -flowOnly > log.Allrun 2>&1 && fiberDEM -case . > log.fiberDEM 2>&1 && "
                       "fiberPost -case . > log.fiberPost 2>&1 || { tail -n 20 log.*; exit 1; }");
    INFO(r.output);
    REQUIRE(r.status == 0);

    const auto pv = run("pvpython '" + (fnz::test::sourceDir() / "postproc/plots/nozzleState.py").string() + "' '" + c.string() +
                        "' --check");
    INFO(pv.output);
    REQUIRE(pv.status == 0);
    CHECK_THAT(pv.output, Contains("section coloured by fiberAzz") && Contains("fiberCount") && Contains("U)"));
    CHECK_THAT(pv.output, Contains("fibers " + (c / "dem/fibers.xmf").string() + ": 3 frames"));
    // The DEM's times 0, 0.005, 0.01 and not the flow's iteration count.
    CHECK_THAT(pv.output, Contains("animation time steps 3, from 0 to 0.01 s"));
    const auto at = pv.output.find(" s; ");
    REQUIRE(at != std::string::npos);
    CHECK(std::stol(pv.output.substr(at + 4)) > 1000); // ~570 fibers as 8-sided tubes
    const auto cells = pv.output.find("fiberAzz (");
    REQUIRE(cells != std::string::npos);
    CHECK(std::stol(pv.output.substr(cells + 10)) > 0); // section cells that hold fibers

    // fiberPost's fiber-wall fields on the wall patch of nozzle.foam, as ParaView's built-in reader shows
    // them: one value per wall face (the rows of wallLoad.csv), summing to the table's wear rates (ParaView
    // reads 32-bit floats).
    const std::string table = fnz::test::readText(c / "postProcessing/fiberPost/wallLoad.csv");
    std::size_t faces = 0;
    double wearSum = 0.0;
    {
        std::istringstream in(table);
        std::string line;
        std::getline(in, line);
        REQUIRE(line.find(",wearRate,") != std::string::npos);
        const auto column = std::count(line.begin(), line.begin() + static_cast<long>(line.find(",wearRate,")) + 1, ',');
        while (std::getline(in, line)) {
            std::istringstream l(line);
            std::string cell;
            for (long k = 0; k <= column; ++k) std::getline(l, cell, ',');
            wearSum += std::stod(cell);
            ++faces;
        }
    }
    REQUIRE(faces > 0);
    fnz::test::writeText(tmp / "wall.py",
                         "import sys\n"
                         "from paraview.simple import OpenFOAMReader\n"
                         "from paraview import servermanager\n"
                         "r = OpenFOAMReader(FileName=sys.argv[1])\n"
                         "r.MeshRegions = [m for m in r.MeshRegions.Available if m in ('patch/wall', 'wall')][:1]\n"
                         "r.CellArrays = ['fiberWallWear']\n"
                         "r.UpdatePipeline(max(r.TimestepValues))\n"
                         "it = servermanager.Fetch(r).NewIterator()\n"
                         "it.InitTraversal()\n"
                         "block = it.GetCurrentDataObject()\n"
                         "a = block.GetCellData().GetArray('fiberWallWear')\n"
                         "print('wall cells', block.GetNumberOfCells(), 'fiberWallWear sum %.9e' % sum(a.GetValue(i) "
                         "for i in range(a.GetNumberOfTuples())))\n");
    const auto wall = run("pvpython '" + (tmp / "wall.py").string() + "' '" + (c / "nozzle.foam").string() + "'");
    INFO(wall.output);
    REQUIRE(wall.status == 0);
    CHECK_THAT(wall.output, Contains("wall cells " + std::to_string(faces) + " fiberWallWear sum "));
    const auto sum = wall.output.find("fiberWallWear sum ");
    REQUIRE(sum != std::string::npos);
    CHECK(std::stod(wall.output.substr(sum + 18)) == Approx(wearSum).epsilon(1e-6).margin(1e-30));

    // The picture (renderCase): PNG and PDF, coloured by A_zz on fiberPost's regions. Rendering needs
    // an X server (xvfb-run); one that fails to connect ("bad X server connection", seen on loaded
    // shared machines) is retried, any other failure is not.
    fnz::test::CommandResult pic;
    for (int attempt = 0; attempt < 3; ++attempt) {
        pic = run("cd '" + c.string() + "' && bash -c '. \"$FNZ_ROOT/foam-cases/RunFunctions\" && renderCase picture.png'; "
                  "s=$?; cat log.renderNozzle; exit $s");
        if (pic.output.find("bad X server connection") == std::string::npos) break;
    }
    INFO(pic.output);
    CHECK(pic.status == 0);
    CHECK_THAT(pic.output, Contains("coloured by regionAzz") && Contains("picture.pdf"));
    REQUIRE(fs::exists(c / "picture.png"));
    CHECK(fs::file_size(c / "picture.png") > 20000);
    REQUIRE(fs::exists(c / "picture.pdf"));
    CHECK(fnz::test::readText(c / "picture.pdf").rfind("%PDF", 0) == 0);
}
