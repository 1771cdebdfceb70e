// The walk's record of a tet, one cache line: barycentric weights 1..3 as a float affine map and
// the four neighbour tets. The weights (weight 0 = 1 - the others) decide the sign of each weight
// when an a-priori rounding bound allows; the rare uncertain cases go to ExactTetTest. A walk step
// reads this line only.
#pragma once

#include "TetDecomposition.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace fnz::mesh {

// Weights 1..3 of a tet at x: w[k] = c[0][k] dx + c[1][k] dy + c[2][k] dz + c[3][k], (dx, dy, dz)
// = x - origin, lane k = weight k + 1 (weight 0, of the cell centre, is 1 - w[0] - w[1] - w[2]).
// All NaN for tets that are inverted or too ill-conditioned for the bound, so every query in them
// is uncertain. nb = TetDecomposition::neighbours() of the tet.
struct alignas(64) FilterTet {
    float c[4][3];
    TetNeighbours nb;
};
static_assert(sizeof(FilterTet) == 64);

class TetFilter {
public:
    static constexpr int inside = -1;   // x is strictly inside the tet
    static constexpr int uncertain = 4; // no weight certainly negative, some too close to 0

    // Needs d.neighbours() (not yet released).
    explicit TetFilter(const TetDecomposition& d);

    // inside, uncertain, or a facet 0..3 whose weight is certainly negative (the most negative).
    // x must be inside the box (inBox).
    int classify(int t, const Eigen::Vector3d& x) const
    {
        const FilterTet& r = tets_[static_cast<std::size_t>(t)];
        const float d0 = static_cast<float>(x.x() - origin_.x());
        const float d1 = static_cast<float>(x.y() - origin_.y());
        const float d2 = static_cast<float>(x.z() - origin_.z());
        // Error bound of weight k = 1..3: the stored numbers and d are within 2^-24 (relative) of
        // their double values (3 errors) and the evaluation rounds 6 times, each error below
        // 2^-24 |c_k|_1 dn (|c_k[3]| <= 3 |c_k|_1 reach, see the constructor); 2^-19 is 3.5x the
        // sum and also covers the bound's own rounding and the double inverse's error
        // (conditioning checked at build). Weight 0 = 1 - w1 - w2 - w3 carries their three errors
        // and three roundings below 2^-24 (1 + |w1| + |w2| + |w3|) each: 2^-21 of that sum covers
        // them and the rounding of the bound.
        const float dn = std::max({std::abs(d0), std::abs(d1), std::abs(d2)}) + 3.0f * reach_;
        float w[4], m[4];
        for (int k = 0; k < 3; ++k) {
            w[k + 1] = r.c[0][k] * d0 + r.c[1][k] * d1 + r.c[2][k] * d2 + r.c[3][k];
            m[k + 1] = (boundFactor * dn) * (std::abs(r.c[0][k]) + std::abs(r.c[1][k]) + std::abs(r.c[2][k]));
        }
        w[0] = 1.0f - w[1] - w[2] - w[3];
        m[0] = (m[1] + m[2] + m[3]) * (1.0f + 0x1p-20f) +
               0x1p-21f * (1.0f + std::abs(w[1]) + std::abs(w[2]) + std::abs(w[3]));
        int worst = inside;
        float mostNegative = 0.0f;
        bool unsure = false;
        for (int k = 0; k < 4; ++k) {
            const bool negative = w[k] < -m[k];
            if (negative && w[k] < mostNegative) mostNegative = w[k], worst = k;
            unsure |= !negative && !(w[k] > m[k]); // also NaN
        }
        return worst != inside ? worst : (unsure ? uncertain : inside);
    }
    // The tet across facet k of tet t (TetDecomposition::neighbours()), from the same cache line.
    int neighbour(int t, int k) const { return tets_[static_cast<std::size_t>(t)].nb[k]; }

    // False when x lies outside the closed bounding box of the mesh (then in no tet).
    bool inBox(const Eigen::Vector3d& x) const { return (x - origin_).cwiseAbs().maxCoeff() <= halfSize_; }

    void prefetch(int t) const { __builtin_prefetch(&tets_[static_cast<std::size_t>(t)]); }
    std::size_t memoryBytes() const { return tets_.capacity() * sizeof(FilterTet); }
    // Tets always deferred to the exact test (inverted or ill-conditioned).
    int nUnfiltered() const { return nUnfiltered_; }

private:
    static constexpr float boundFactor = 0x1p-19f;
    std::vector<FilterTet> tets_;
    Eigen::Vector3d origin_;
    double halfSize_ = 0.0; // max |p - origin|_inf over the mesh points and cell centres
    float reach_ = 0.0f;    // the same rounded up to a float
    int nUnfiltered_ = 0;
};

} // namespace fnz::mesh
