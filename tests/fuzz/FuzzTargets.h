// Fuzz targets: each takes arbitrary bytes, must never crash, hang or throw anything but
// fnz::InputError. Used by the libFuzzer harnesses (FNZ_FUZZ=ON, clang) and, on the saved
// corpus, by the regular test suite (fuzzRegressionTests).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace fnz::fuzz {

// OpenFOAM dictionary text -> Dictionary, then every typed look-up on every entry.
int dictionary(const std::uint8_t* data, std::size_t size);

// FoamFile header of arbitrary text (format, class, arch, object, note), then the body's tokens.
int foamHeader(const std::uint8_t* data, std::size_t size);

// One polyMesh file, parsed by the reader its header class names (points, faces in faceList or
// faceCompactList, owner/neighbour, boundary), then put in place of its counterpart in a fixed
// two-cell mesh (FuzzMesh.h) that is assembled, decomposed into tets, located in and sampled.
int polyMeshFile(const std::uint8_t* data, std::size_t size);

// A volVectorField or volScalarField file for the fixed two-cell mesh (uniform, nonuniform,
// N{value}, binary lists), then sampled with every scheme.
int volField(const std::uint8_t* data, std::size_t size);

// A fiberDEM scene (constant/fiberCloudProperties text) validated by dem::parseScene; an accepted
// scene's effective scene text must be accepted again.
int scene(const std::uint8_t* data, std::size_t size);

// A fiberDEM checkpoint (dem/checkpoint) without its trailing checksum, which the target appends: read by
// dem::StateReader and loaded into the engine of a small shear cell (contacts, walls, periodic images),
// which then takes three steps. Only InputError (refused checkpoint) or dem::NumericalError (a loaded
// state that cannot be integrated) may end it.
int checkpoint(const std::uint8_t* data, std::size_t size);

// What `checkpoint` runs, without catching: the number of steps taken after loading (three, or
// 0 for a checkpoint of more than four times the scene's spheres, which is loaded only); throws what the
// checkpoint and the steps throw.
int checkpointSteps(const std::uint8_t* data, std::size_t size);

// A valid checkpoint of that shear cell after `steps` steps, without its checksum: the seed input.
std::string checkpointSeed(int steps);

} // namespace fnz::fuzz
