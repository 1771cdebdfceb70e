#include "TetDecomposition.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>

namespace fnz::mesh {

namespace {

double orient(const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
    return (a - o).dot((b - o).cross(c - o));
}

} // namespace

// "Positive" means above 1e-12 of the cube of the face-to-centre distance, i.e. not degenerate.
int tetBasePoint(const PolyMesh& mesh, int f)
{
    const auto v = mesh.face(f);
    const int n = static_cast<int>(v.size());
    if (n == 3) return 0;
    const auto& x = mesh.points();
    const Eigen::Vector3d& co = mesh.cellCentres()[mesh.owner()[f]];
    const bool internal = f < mesh.nInternalFaces();
    const Eigen::Vector3d cn = internal ? mesh.cellCentres()[mesh.neighbour()[f]] : co;
    double best = -1e300;
    int bestBase = 0;
    for (int b = 0; b < n; ++b) {
        double worst = 1e300;
        for (int i = 1; i + 1 < n; ++i) {
            const Eigen::Vector3d& p0 = x[v[b]];
            const Eigen::Vector3d& p1 = x[v[(b + i) % n]];
            const Eigen::Vector3d& p2 = x[v[(b + i + 1) % n]];
            const double scaleO = std::pow((p0 - co).norm(), 3);
            worst = std::min(worst, orient(co, p0, p1, p2) / scaleO);
            if (internal) worst = std::min(worst, -orient(cn, p0, p1, p2) / std::pow((p0 - cn).norm(), 3));
        }
        if (worst > 1e-12) return b;
        if (worst > best) best = worst, bestBase = b;
    }
    return bestBase;
}

std::vector<std::array<int, 3>> fanTriangles(std::span<const int> v, int b)
{
    const int n = static_cast<int>(v.size());
    std::vector<std::array<int, 3>> tris;
    for (int i = 1; i + 1 < n; ++i) tris.push_back({v[b], v[(b + i) % n], v[(b + i + 1) % n]});
    return tris;
}

TetDecomposition::TetDecomposition(const PolyMesh& mesh) : points_(mesh.points()), centres_(mesh.cellCentres())
{
    const int nF = mesh.nFaces();
    faceBase_.resize(static_cast<std::size_t>(nF));
    std::size_t nTets = 0;
    for (int f = 0; f < nF; ++f) {
        faceBase_[f] = tetBasePoint(mesh, f);
        nTets += (mesh.face(f).size() - 2) * (f < mesh.nInternalFaces() ? 2 : 1);
    }
    tets_.reserve(nTets);

    // Tets cell by cell, face by face in cellFaces order; remember where each face side starts.
    std::vector<int> ownerStart(static_cast<std::size_t>(nF), -1), neighbourStart(static_cast<std::size_t>(nF), -1);
    cellTetStart_.assign(static_cast<std::size_t>(mesh.nCells()) + 1, 0);
    for (int c = 0; c < mesh.nCells(); ++c) {
        for (int f : mesh.cellFaces(c)) {
            const bool own = mesh.owner()[f] == c;
            (own ? ownerStart : neighbourStart)[f] = static_cast<int>(tets_.size());
            for (const auto& t : fanTriangles(mesh.face(f), faceBase_[f])) {
                Tet tet{c, own ? t : std::array<int, 3>{t[0], t[2], t[1]}};
                if (orient(centres_[c], points_[tet.p[0]], points_[tet.p[1]], points_[tet.p[2]]) <= 0.0) ++nInverted_;
                tets_.push_back(tet);
            }
        }
        cellTetStart_[c + 1] = static_cast<int>(tets_.size());
    }

    // Across the mesh face (facet opposite the centre): same fan triangle, other side.
    neighbours_.assign(tets_.size(), TetNeighbours{-1, -1, -1, -1});
    for (int f = 0; f < nF; ++f) {
        const int nTri = static_cast<int>(mesh.face(f).size()) - 2;
        for (int i = 0; i < nTri; ++i) {
            if (f < mesh.nInternalFaces()) {
                neighbours_[ownerStart[f] + i][0] = neighbourStart[f] + i;
                neighbours_[neighbourStart[f] + i][0] = ownerStart[f] + i;
            } else {
                neighbours_[ownerStart[f] + i][0] = boundaryFacet(f);
            }
        }
    }

    // Inside a cell: facets (centre, edge) pair up by their edge.
    struct EdgeUse {
        std::uint64_t key;
        int tet;
        int vertex; // tet vertex opposite the facet (1..3)
    };
    std::vector<EdgeUse> uses;
    for (int c = 0; c < mesh.nCells(); ++c) {
        uses.clear();
        for (int t = cellTetStart_[c]; t < cellTetStart_[c + 1]; ++t)
            for (int k = 1; k <= 3; ++k) {
                const int a = tets_[t].p[k % 3], b = tets_[t].p[(k + 1) % 3];
                const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
                uses.push_back({(hi << 32) | lo, t, k});
            }
        std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) { return x.key < y.key; });
        for (std::size_t i = 0; i < uses.size(); ++i) {
            const bool pairPrev = i > 0 && uses[i - 1].key == uses[i].key;
            const bool pairNext = i + 1 < uses.size() && uses[i + 1].key == uses[i].key;
            if (pairNext && !pairPrev && !(i + 2 < uses.size() && uses[i + 2].key == uses[i].key)) {
                neighbours_[uses[i].tet][uses[i].vertex] = uses[i + 1].tet;
                neighbours_[uses[i + 1].tet][uses[i + 1].vertex] = uses[i].tet;
            }
        }
    }
}

std::size_t TetDecomposition::memoryBytes() const
{
    return tets_.capacity() * sizeof(Tet) + neighbours_.capacity() * sizeof(TetNeighbours) + (points_.capacity() + centres_.capacity()) * sizeof(Eigen::Vector3d) +
           (cellTetStart_.capacity() + faceBase_.capacity()) * sizeof(int);
}

} // namespace fnz::mesh
