// OpenFOAM ASCII volume fields written by fiberPost: cell fields (volScalarField, volSymmTensorField:
// FoamFile header, dimensionless internal values and a `calculated` boundaryField with the owner-cell
// values) and boundary fields (volScalarField, volVectorField: internalField uniform 0, every patch
// `calculated` with values per face), which ParaView shows on the patches.
#pragma once

#include "PolyMesh.h"

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace fnz::postproc {

// <timeDir>/<name>; `note` goes into the header. 17 significant digits (values read back exactly).
void writeVolScalarField(const std::filesystem::path& timeDir, const std::string& name, const mesh::PolyMesh& mesh,
                         const std::vector<double>& values, const std::string& note);
// Symmetric tensors in OpenFOAM's component order (xx xy xz yy yz zz); only the upper triangle is used.
void writeVolSymmTensorField(const std::filesystem::path& timeDir, const std::string& name,
                             const mesh::PolyMesh& mesh, const std::vector<Eigen::Matrix3d>& values,
                             const std::string& note);

// Fields that live on the boundary: one value per boundary face (face f at f - nInternalFaces()), the
// internal field uniform zero. A patch whose values are all zero is written `value uniform 0`, empty
// patches `empty`. `dimensions`: OpenFOAM's exponents of kg m s K mol A cd, e.g. "[1 -1 -2 0 0 0 0]" (Pa).
void writeBoundaryScalarField(const std::filesystem::path& timeDir, const std::string& name,
                              const mesh::PolyMesh& mesh, const std::string& dimensions,
                              const std::vector<double>& boundaryValues, const std::string& note);
void writeBoundaryVectorField(const std::filesystem::path& timeDir, const std::string& name,
                              const mesh::PolyMesh& mesh, const std::string& dimensions,
                              const std::vector<Eigen::Vector3d>& boundaryValues, const std::string& note);

} // namespace fnz::postproc
