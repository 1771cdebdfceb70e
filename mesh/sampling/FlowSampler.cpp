#include "FlowSampler.h"

#include <algorithm>
#include <array>
#include <limits>

namespace fnz::mesh {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
bool needsWeights(Scheme s) { return s == Scheme::cellPoint || s == Scheme::leastSquaresCellPoint; }
}

FlowSampler::FlowSampler(const PolyMesh& mesh, const VolVectorField& U, Scheme scheme)
    : FlowSampler(std::make_shared<const TetLocator>(mesh), mesh, U, scheme)
{
}

FlowSampler::FlowSampler(std::shared_ptr<const TetLocator> locator, const PolyMesh& mesh, const VolVectorField& U,
                         Scheme scheme)
    : locator_(std::move(locator)), field_(mesh, locator_->decomposition(), U), scheme_(scheme),
      vertices_(locator_->decomposition(), field_, scheme)
{
}

FlowSampler::Sample FlowSampler::evaluate(const TetLocation& at, const Eigen::Vector3d& x) const
{
    if (!at.inside()) return {false, -1, Eigen::Vector3d::Constant(nan), Eigen::Matrix3d::Constant(nan)};
    return {true, at.cell, field_.value(scheme_, at, x), field_.gradient(scheme_, at)};
}

FlowSampler::Sample FlowSampler::sample(const Eigen::Vector3d& x, int& hint) const
{
    const int t = locator_->locateTet(x, hint);
    // All the records the interpolation reads load at once: one memory round trip.
    if (t >= 0) {
        if (needsWeights(scheme_)) vertices_.prefetch(locator_->decomposition().tets()[t]);
        else field_.prefetch(scheme_, t, locator_->cellOf(t));
    }
    return evaluate(t, x);
}

void FlowSampler::sample(std::span<const Eigen::Vector3d> x, std::span<int> hints, std::span<Sample> out) const
{
    // Chunks for the stack; prefetch distances as in TetLocator's batch locate.
    constexpr std::size_t chunk = 64, ahead = 8;
    std::array<int, chunk> tet;
    const std::size_t n = std::min({x.size(), hints.size(), out.size()});
    const TetLocator& loc = *locator_;
    for (std::size_t first = 0; first < n; first += chunk) {
        const std::size_t m = std::min(chunk, n - first);
        loc.locateTets(x.subspan(first, m), hints.subspan(first, m), std::span<int>(tet.data(), m));
        // Two stages ahead: the topology of a point's tet, then its field values and geometry.
        for (std::size_t i = 0; i < m; ++i) {
            if (i + ahead < m && tet[i + ahead] >= 0) loc.prefetchTet(tet[i + ahead]);
            if (const std::size_t j = i + ahead / 2; j < m && tet[j] >= 0) {
                if (needsWeights(scheme_)) vertices_.prefetch(loc.decomposition().tets()[tet[j]]);
                else field_.prefetch(scheme_, tet[j], loc.cellOf(tet[j]));
            }
            out[first + i] = evaluate(tet[i], x[first + i]);
        }
    }
}

// A point in tet t (or -1): the tet schemes interpolate the vertex records (what location() and
// the interpolator would compute, bit for bit), the others need only the cell.
FlowSampler::Sample FlowSampler::evaluate(int t, const Eigen::Vector3d& x) const
{
    if (t < 0) return evaluate(TetLocation{}, x);
    if (!needsWeights(scheme_)) return evaluate(TetLocation{t, locator_->cellOf(t), {}, {}}, x);
    const Tet& tet = locator_->decomposition().tets()[t];
    Sample s{true, tet.cell, {}, {}};
    vertices_.interpolate(scheme_, tet, x, s.u, s.gradU);
    return s;
}

ScalarSampler::ScalarSampler(std::shared_ptr<const TetLocator> locator, const PolyMesh& mesh,
                             const VolScalarField& field, Scheme scheme)
    : locator_(std::move(locator)), field_(mesh, locator_->decomposition(), field), scheme_(scheme)
{
}

ScalarSampler::Sample ScalarSampler::evaluate(const TetLocation& at, const Eigen::Vector3d& x) const
{
    if (!at.inside()) return {false, -1, nan, Eigen::Vector3d::Constant(nan)};
    return {true, at.cell, field_.value(scheme_, at, x), field_.gradient(scheme_, at)};
}

} // namespace fnz::mesh
