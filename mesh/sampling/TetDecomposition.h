// Decomposition of polyhedral cells into tetrahedra (cell centre + the triangle fan of each
// face from its base point), the decomposition OpenFOAM's tetIndices/particle tracking use.
#pragma once

#include "PolyMesh.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace fnz::mesh {

// Tet t = (centre of `cell`, points[p[0]], points[p[1]], points[p[2]]), positively oriented
// (16 bytes: what locating and interpolating read once the walk has found the tet).
struct Tet {
    int cell;
    std::array<int, 3> p;
};

// neighbours()[t][k] is the tet across the facet opposite vertex k of tet t (vertex 0 = cell
// centre): [0] lies in the neighbouring cell, or is boundaryFacet(f) for mesh boundary face f;
// [1..3] are tets of the same cell (-1 only if the cell surface is not closed).
using TetNeighbours = std::array<int, 4>;

// OpenFOAM's base point rule (polyMeshTetDecomposition::findSharedBasePoint): the first face
// point from which every fan tet on both sides of face f has positive volume, else the best.
int tetBasePoint(const PolyMesh& mesh, int f);

// Fan triangles of face f from base point `base`, ordered with the face normal.
std::vector<std::array<int, 3>> fanTriangles(std::span<const int> face, int base);

constexpr int boundaryFacet(int face) { return -2 - face; }
constexpr int facetFace(int nb) { return -2 - nb; } // inverse of boundaryFacet, for nb <= -2

class TetDecomposition {
public:
    explicit TetDecomposition(const PolyMesh& mesh);

    const std::vector<Tet>& tets() const { return tets_; }
    // Empty after releaseNeighbours() (TetLocator keeps them in its walk records instead).
    const std::vector<TetNeighbours>& neighbours() const { return neighbours_; }
    void releaseNeighbours() { std::vector<TetNeighbours>().swap(neighbours_); }
    const std::vector<Eigen::Vector3d>& points() const { return points_; }
    const std::vector<Eigen::Vector3d>& cellCentres() const { return centres_; }
    int nCells() const { return static_cast<int>(centres_.size()); }
    // Tets of cell c: [cellTetStart(c), cellTetStart(c+1)).
    int cellTetStart(int c) const { return cellTetStart_[c]; }
    // Position within face f of the fan's base point.
    int faceBase(int f) const { return faceBase_[f]; }

    // Tets with non-positive volume (cells not star-shaped about their centre): 0 for a valid mesh.
    int nInvertedTets() const { return nInverted_; }
    std::size_t memoryBytes() const;

private:
    std::vector<Tet> tets_;
    std::vector<TetNeighbours> neighbours_;
    std::vector<Eigen::Vector3d> points_;
    std::vector<Eigen::Vector3d> centres_;
    std::vector<int> cellTetStart_;
    std::vector<int> faceBase_;
    int nInverted_ = 0;
};

} // namespace fnz::mesh
