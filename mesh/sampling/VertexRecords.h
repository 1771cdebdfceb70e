// The tet schemes' data (cellPoint, leastSquaresCellPoint) for FlowSampler's queries, one record
// per cell and per point: position, value and gradient contiguous in two cache lines, so that
// interpolating in a tet reads its four vertex records (8 lines) instead of positions, values and
// gradients from five arrays (13 to 15 lines); with the walk's one line per tet this is what a
// located, interpolated query reads.
#pragma once

#include "FieldInterpolator.h"
#include "Scheme.h"
#include "TetDecomposition.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace fnz::mesh {

// A cell centre or a mesh point with the field's value there and (leastSquaresCellPoint) its
// least-squares gradient; copies of TetDecomposition's positions and FieldInterpolator's values.
struct alignas(64) VertexRecord {
    Eigen::Vector3d x;
    Eigen::Vector3d value;
    Eigen::Matrix3d gradient;
};
static_assert(sizeof(VertexRecord) == 128);

class VertexRecords {
public:
    // Empty (no memory) for schemes that interpolate no tet (cell, cellLinear).
    VertexRecords(const TetDecomposition& tets, const FieldInterpolator<Eigen::Vector3d>& field, Scheme scheme);

    bool empty() const { return cells_.empty(); }
    void prefetch(const Tet& t) const;

    // u and L at x in tet t by the tet scheme: the same arithmetic, bit for bit, as
    // FieldInterpolator::value/gradient at TetLocator::location(t, x).
    void interpolate(Scheme s, const Tet& t, const Eigen::Vector3d& x, Eigen::Vector3d& u, Eigen::Matrix3d& gradU) const;

    std::size_t memoryBytes() const { return (cells_.capacity() + points_.capacity()) * sizeof(VertexRecord); }

private:
    std::vector<VertexRecord> cells_, points_;
};

} // namespace fnz::mesh
