// nozzleSummary: after simpleFoam, prints and tabulates what the nozzle flow came to - flow
// rates and their balance, pressure drop against the lubrication estimate, velocities against
// Hagen-Poiseuille in the capillary, mesh quality and solver convergence.
//
// Usage: nozzleSummary [-case DIR] (nozzleSummary -help)
// Writes DIR/postProcessing/nozzleSummary/summary.csv (one header row, one value row).
#include "CommandLine.h"
#include "Dictionary.h"
#include "FoamOutputs.h"
#include "InputError.h"
#include "NozzleGeometry.h"
#include "TextFile.h"
#include "TransportModel.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using namespace fnz::nozzle;

namespace {

fs::path require(const std::optional<fs::path>& p, const fs::path& caseDir, const std::string& what)
{
    if (!p) throw fnz::InputError(fnz::locate(caseDir.string(), 0, "missing " + what + " (has simpleFoam run?)"));
    return *p;
}

// Linear interpolation of column `col` of a raw sample at coordinate `x` in column `xcol`.
double interpolateAt(const std::vector<std::vector<double>>& rows, std::size_t xcol, std::size_t col, double x)
{
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const double x0 = rows[i - 1][xcol], x1 = rows[i][xcol];
        if ((x - x0) * (x - x1) <= 0.0 && x1 != x0)
            return rows[i - 1][col] + (x - x0) / (x1 - x0) * (rows[i][col] - rows[i - 1][col]);
    }
    return std::nan("");
}

} // namespace

int main(int argc, char** argv)
{
    try {
        const fnz::cli::CommandLine cl =
            fnz::cli::CommandLine("nozzleSummary",
                                  "After simpleFoam: prints what the nozzle flow of DIR came to (mesh quality, solver\n"
                                  "convergence, flow rates and their balance, pressure drop against the lubrication estimate,\n"
                                  "capillary velocities against Hagen-Poiseuille) and writes them to\n"
                                  "DIR/postProcessing/nozzleSummary/summary.csv (one header row, one value row).")
                .option("-case", "DIR", "the case directory (default: the current directory)")
                .notes("Reads system/nozzleDict, constant/transportProperties, log.checkMesh, log.simpleFoam and the\n"
                       "function objects' output in postProcessing/. Exit status: 0, 1 bad or missing input, 2 when\n"
                       "checkMesh failed or the solver did not converge.");
        const fnz::cli::Arguments args = cl.parse(argc, argv);
        if (fnz::cli::answerHelpOrVersion(cl, args, std::cout)) return 0;
        const fs::path caseDir = args.textOr("-case", ".");
        const NozzleGeometry g = readNozzleDict(fnz::foam::Dictionary::read(caseDir / "system" / "nozzleDict"));
        // The lubrication estimate takes the Newtonian viscosity, or a shear-thinning melt's zero-shear one.
        const fnz::foam::MeltViscosity melt = fnz::foam::readMeltViscosity(caseDir / "constant" / "transportProperties");
        const double rho = melt.rho, mu = melt.mu0;
        const std::string viscosityNote =
            melt.model == fnz::foam::MeltViscosity::Model::newtonian ? "Newtonian" : "CrossPowerLaw (estimate at zero-shear nu0)";

        const double qIn = -lastRow(require(functionObjectFile(caseDir, "inletFlowRate", "surfaceFieldValue.dat"), caseDir, "inlet flow rate"))[1];
        const double qOut = lastRow(require(functionObjectFile(caseDir, "outletFlowRate", "surfaceFieldValue.dat"), caseDir, "outlet flow rate"))[1];
        const double pIn = lastRow(require(functionObjectFile(caseDir, "inletPressure", "surfaceFieldValue.dat"), caseDir, "inlet pressure"))[1];
        const std::vector<double> minMax = lastRow(require(functionObjectFile(caseDir, "velocityMax", "fieldMinMax.dat"), caseDir, "velocity min/max"));
        // time, field name, min, location(min) x y z, max, location(max) x y z
        const double uMax = minMax.size() > 6 ? minMax[6] : std::nan("");

        const double R = g.outletRadius();
        const double uTheory = 2.0 * g.flowRate / (std::numbers::pi * R * R); // Hagen-Poiseuille centreline
        const auto axis = readTable(require(functionObjectFile(caseDir, "nozzleSampling", "axis_U.xy"), caseDir, "axis sample"));
        const double zProfile = profileHeight(g);
        const double uCentre = -interpolateAt(axis, 2, 5, zProfile);
        const auto profile = readTable(require(functionObjectFile(caseDir, "nozzleSampling", "profile_U.xy"), caseDir, "profile sample"));
        double profileError = 0.0;
        for (const auto& row : profile) {
            const double r2 = row[0] * row[0] + row[1] * row[1];
            profileError = std::max(profileError, std::abs(-row[5] - uTheory * (1.0 - r2 / (R * R))) / uTheory);
        }

        const double dp = rho * pIn;
        const double dpLub = lubricationPressureDrop(g, mu);
        const MeshQuality mq = readCheckMeshLog(caseDir / "log.checkMesh");
        const SolverConvergence sc = readSimpleFoamLog(caseDir / "log.simpleFoam");
        const double imbalance = std::abs(qOut - qIn) / qIn;

        std::printf("Nozzle flow summary (%s)\n", fs::absolute(caseDir).lexically_normal().string().c_str());
        std::printf("  geometry      bore %.4g mm -> outlet %.4g mm, half-angle %.4g deg, length %.4g mm\n",
                    g.boreDiameter * 1e3, g.outletDiameter * 1e3, g.isPipe() ? 0.0 : g.halfAngle, g.totalLength() * 1e3);
        std::printf("  mesh          %ld cells, max non-orthogonality %.3g deg, max skewness %.3g, %s\n", mq.cells,
                    mq.maxNonOrthogonality, mq.maxSkewness, mq.ok ? "checkMesh OK" : "checkMesh FAILED");
        std::printf("  solver        %s after %d iterations; initial residuals", sc.converged ? "converged" : "NOT converged",
                    sc.iterations);
        for (std::size_t i = 0; i < sc.fields.size(); ++i) std::printf(" %s %.2e", sc.fields[i].c_str(), sc.initialResiduals[i]);
        std::printf("\n  flow rate     inlet %.6e m3/s, outlet %.6e m3/s, imbalance %.2e (relative)\n", qIn, qOut, imbalance);
        std::printf("  pressure drop %.4g MPa; lubrication estimate %.4g MPa (%s), ratio %.4f\n", dp * 1e-6, dpLub * 1e-6,
                    viscosityNote.c_str(), dp / dpLub);
        std::printf("  velocity      max %.5g m/s; capillary centreline %.5g m/s vs 2Q/(pi R^2) = %.5g m/s (%+.2f %%)\n", uMax,
                    uCentre, uTheory, 100.0 * (uCentre / uTheory - 1.0));
        std::printf("  profile       max |u - u_HP| / u_HP(0) across the capillary at z = %.4g mm: %.2f %%\n", zProfile * 1e3,
                    100.0 * profileError);

        const fs::path outDir = caseDir / "postProcessing" / "nozzleSummary";
        fs::create_directories(outDir);
        using fnz::foam::formatNumber;
        const std::string csv =
            "flowRateIn,flowRateOut,flowImbalance,pressureDrop,pressureDropLubrication,maxVelocity,centrelineVelocity,"
            "centrelineVelocityTheory,profileError,cells,maxNonOrthogonality,maxSkewness,meshOK,iterations,converged\n" +
            formatNumber(qIn) + "," + formatNumber(qOut) + "," + formatNumber(imbalance) + "," + formatNumber(dp) + "," +
            formatNumber(dpLub) + "," + formatNumber(uMax) + "," + formatNumber(uCentre) + "," + formatNumber(uTheory) + "," +
            formatNumber(profileError) + "," + std::to_string(mq.cells) + "," + formatNumber(mq.maxNonOrthogonality) + "," +
            formatNumber(mq.maxSkewness) + "," + (mq.ok ? "1" : "0") + "," + std::to_string(sc.iterations) + "," +
            (sc.converged ? "1" : "0") + "\n";
        fnz::foam::writeFileAtomic(outDir / "summary.csv", csv);
        return mq.ok && sc.converged ? 0 : 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "nozzleSummary: error: %s\n", e.what());
        return 1;
    }
}
