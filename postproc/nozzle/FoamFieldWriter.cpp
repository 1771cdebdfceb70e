#include "FoamFieldWriter.h"

#include "TextFile.h"

#include <cstdio>
#include <functional>
#include <stdexcept>

namespace fnz::postproc {

namespace {

std::string number(double x)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

std::string symmTensor(const Eigen::Matrix3d& a)
{
    return "(" + number(a(0, 0)) + " " + number(a(0, 1)) + " " + number(a(0, 2)) + " " + number(a(1, 1)) + " " +
           number(a(1, 2)) + " " + number(a(2, 2)) + ")";
}

std::string vector(const Eigen::Vector3d& v)
{
    return "(" + number(v.x()) + " " + number(v.y()) + " " + number(v.z()) + ")";
}

std::string header(const std::filesystem::path& timeDir, const std::string& name, const std::string& cls,
                   const std::string& dimensions, const std::string& note)
{
    if (note.find('"') != std::string::npos) throw std::invalid_argument("write " + name + ": a note may not hold '\"'");
    return "/*--------------------------------*- C++ -*----------------------------------*\\\n"
           "  fiber-nozzle fiberPost                               (OpenFOAM format)\n"
           "\\*---------------------------------------------------------------------------*/\n"
           "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       " +
           cls + ";\n    location    \"" + timeDir.filename().string() + "\";\n    object      " + name +
           ";\n    note        \"" + note + "\";\n}\n\ndimensions      " + dimensions + ";\n\n";
}

const char* footer = "}\n\n// ************************************************************************* //\n";

// `value(c)` formats the value of cell c.
void writeField(const std::filesystem::path& timeDir, const std::string& name, const std::string& cls,
                const std::string& type, const mesh::PolyMesh& mesh, std::size_t size,
                const std::function<std::string(int)>& value, const std::string& note)
{
    if (size != static_cast<std::size_t>(mesh.nCells()))
        throw std::invalid_argument("write " + name + ": " + std::to_string(size) + " values for " +
                                    std::to_string(mesh.nCells()) + " cells");
    std::string t = header(timeDir, name, cls, "[0 0 0 0 0 0 0]", note);
    t.reserve(static_cast<std::size_t>(mesh.nCells()) * (cls == "volScalarField" ? 24 : 140) + 4096);
    t += "internalField   nonuniform List<" + type + ">\n" + std::to_string(mesh.nCells()) + "\n(\n";
    for (int c = 0; c < mesh.nCells(); ++c) t += value(c) + "\n";
    t += ")\n;\n\nboundaryField\n{\n";
    for (const mesh::Patch& p : mesh.patches()) {
        t += "    " + p.name + "\n    {\n";
        if (p.type == "empty") {
            t += "        type            empty;\n    }\n";
            continue;
        }
        t += "        type            calculated;\n        value           nonuniform List<" + type + "> " +
             std::to_string(p.size) + "(";
        for (int k = 0; k < p.size; ++k) t += (k ? " " : "") + value(mesh.owner()[p.start + k]);
        t += ");\n    }\n";
    }
    t += footer;
    foam::writeFileAtomic(timeDir / name, t);
}

// `value(b)` formats the value of boundary face b (mesh face nInternalFaces() + b), `zero(b)` says whether
// it is zero.
void writeBoundaryField(const std::filesystem::path& timeDir, const std::string& name, const std::string& cls,
                        const std::string& type, const std::string& zeroValue, const mesh::PolyMesh& mesh,
                        const std::string& dimensions, std::size_t size, const std::function<std::string(int)>& value,
                        const std::function<bool(int)>& zero, const std::string& note)
{
    const int first = mesh.nInternalFaces();
    if (size != static_cast<std::size_t>(mesh.nFaces() - first))
        throw std::invalid_argument("write " + name + ": " + std::to_string(size) + " values for " +
                                    std::to_string(mesh.nFaces() - first) + " boundary faces");
    std::string t = header(timeDir, name, cls, dimensions, note);
    t += "internalField   uniform " + zeroValue + ";\n\nboundaryField\n{\n";
    for (const mesh::Patch& p : mesh.patches()) {
        t += "    " + p.name + "\n    {\n";
        if (p.type == "empty") {
            t += "        type            empty;\n    }\n";
            continue;
        }
        bool allZero = true;
        for (int k = 0; k < p.size && allZero; ++k) allZero = zero(p.start + k - first);
        t += "        type            calculated;\n";
        if (allZero) {
            t += "        value           uniform " + zeroValue + ";\n    }\n";
            continue;
        }
        t += "        value           nonuniform List<" + type + ">\n" + std::to_string(p.size) + "\n(\n";
        for (int k = 0; k < p.size; ++k) t += value(p.start + k - first) + "\n";
        t += ")\n;\n    }\n";
    }
    t += footer;
    foam::writeFileAtomic(timeDir / name, t);
}

} // namespace

void writeVolScalarField(const std::filesystem::path& timeDir, const std::string& name, const mesh::PolyMesh& mesh,
                         const std::vector<double>& values, const std::string& note)
{
    writeField(timeDir, name, "volScalarField", "scalar", mesh, values.size(),
               [&](int c) { return number(values[c]); }, note);
}

void writeVolSymmTensorField(const std::filesystem::path& timeDir, const std::string& name,
                             const mesh::PolyMesh& mesh, const std::vector<Eigen::Matrix3d>& values,
                             const std::string& note)
{
    writeField(timeDir, name, "volSymmTensorField", "symmTensor", mesh, values.size(),
               [&](int c) { return symmTensor(values[c]); }, note);
}

void writeBoundaryScalarField(const std::filesystem::path& timeDir, const std::string& name,
                              const mesh::PolyMesh& mesh, const std::string& dimensions,
                              const std::vector<double>& boundaryValues, const std::string& note)
{
    writeBoundaryField(timeDir, name, "volScalarField", "scalar", "0", mesh, dimensions, boundaryValues.size(),
                       [&](int b) { return number(boundaryValues[b]); }, [&](int b) { return boundaryValues[b] == 0.0; },
                       note);
}

void writeBoundaryVectorField(const std::filesystem::path& timeDir, const std::string& name,
                              const mesh::PolyMesh& mesh, const std::string& dimensions,
                              const std::vector<Eigen::Vector3d>& boundaryValues, const std::string& note)
{
    writeBoundaryField(timeDir, name, "volVectorField", "vector", "(0 0 0)", mesh, dimensions, boundaryValues.size(),
                       [&](int b) { return vector(boundaryValues[b]); },
                       [&](int b) { return boundaryValues[b].isZero(0.0); }, note);
}

} // namespace fnz::postproc
