// Settings of the nozzle analyses (fiberPost -case DIR with flow/type foam, and streamlineFT):
// system/nozzleDict (geometry), the optional system/fiberPostDict, the scene and the command line.
#pragma once

#include "AlignmentContacts.h"
#include "ElasticFibers.h"
#include "NozzleGeometry.h"
#include "NozzleRegions.h"
#include "StreamlineModel.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace fnz::postproc {

class Options;

struct NozzleSettings {
    nozzle::NozzleGeometry geometry;
    double aspectRatio = 0.0;
    std::string aspectRatioSource;
    std::optional<double> volumeFraction; // for Phan-Thien Ci
    double ci = 0.0;
    std::string ciSource; // "given" or "Phan-Thien(ar, phi)"
    Closure closure = Closure::IBOF;
    std::string flowTime = "latestTime";
    FoamFlowSchemes schemes;
    StreamlineModelSettings streamline; // line.ft is filled by resolveModel
    RegionSettings regions;
    std::size_t histogramBins = 20;
    std::optional<double> steadyStart; // s; none: detected (MSER-5)
    std::size_t batches = 20;
    bool meshFields = true;
    std::optional<double> fiberVolume; // m3; none: each fiber's envelope from its spheres
    AlignmentContactSettings alignment; // batches: steadyState/batches
    int wallAxialBins = 40;             // wallLoad/axialBins: equal bins along z of wallLoadAxial.csv
    ElasticSettings elastic;            // fragments/lengthBins; batches: steadyState/batches
};

// Reads <case>/system/nozzleDict (required), <case>/system/fiberPostDict and
// <case>/constant/fiberCloudProperties (both optional; unknown fiberPostDict entries are errors).
// Aspect ratio and Ci are resolved later (resolveModel), after command-line overrides.
struct NozzleInputs {
    NozzleSettings settings;
    std::optional<double> aspectRatio, ci; // from fiberPostDict
    std::optional<double> sceneAspectRatio, sceneVolumeFraction;
    std::filesystem::path dictFile, sceneFile;
};
NozzleInputs readNozzleInputs(const std::filesystem::path& caseDir);

// Options of `fiberPost -case DIR streamlineFT`, overriding fiberPostDict and the scene.
void applyStreamlineOptions(NozzleInputs& in, const Options& o);

// Fills aspectRatio, ci (given, or Phan-Thien from the volume fraction) and the Folgar-Tucker
// parameters; throws InputError naming every place a missing value can be given.
NozzleSettings resolveModel(NozzleInputs in);

// True when <case>/constant/fiberCloudProperties says flow { type foam; }.
bool sceneUsesFoamFlow(const std::filesystem::path& caseDir);

} // namespace fnz::postproc
