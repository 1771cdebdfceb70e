// Folgar-Tucker along streamlines (postproc/nozzle/StreamlineFolgarTucker.h) in analytic flows
// whose trajectories and orientation have independent solutions, and the seeding's flux weights.
#include "OutletProfile.h"
#include "StreamlineFolgarTucker.h"
#include "StreamlineSeeding.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

using Eigen::Matrix3d;
using Eigen::Vector3d;
using namespace fnz::postproc;

namespace {

const Matrix3d iso = Matrix3d::Identity() / 3.0;

// Uniaxial extension along z with the flow toward -z above z = 0: u = eps (x/2, y/2, -z).
FlowFn extension(double eps, double cell)
{
    return [=](const Vector3d& x, int&) {
        FlowPoint f;
        f.inside = true;
        f.u = eps * Vector3d(0.5 * x.x(), 0.5 * x.y(), -x.z());
        f.l = eps * Vector3d(0.5, 0.5, -1.0).asDiagonal();
        f.cellSize = cell;
        return f;
    };
}

// Hagen-Poiseuille in a pipe of radius R along z, flowing toward -z with mean speed U: exact
// field, inside for r < R only.
FlowFn poiseuille(double R, double U, double cell)
{
    return [=](const Vector3d& x, int&) {
        FlowPoint f;
        const double r2 = x.x() * x.x() + x.y() * x.y();
        if (r2 >= R * R || x.z() < 0.0) return f;
        f.inside = true;
        f.u = Vector3d(0, 0, -2.0 * U * (1.0 - r2 / (R * R)));
        f.l = Matrix3d::Zero();
        f.l(2, 0) = 4.0 * U * x.x() / (R * R);
        f.l(2, 1) = 4.0 * U * x.y() / (R * R);
        f.cellSize = cell;
        return f;
    };
}

StreamlineParams params(double lambda, double ci, Closure c)
{
    StreamlineParams p;
    p.ft = {lambda, ci, c};
    return p;
}

} // namespace

TEST_CASE("streamline in uniaxial extension: exact trajectory and the constant-L Folgar-Tucker solution",
          "[postproc][streamline]")
{
    const double eps = 3.0, z0 = 2e-3, cell = 1e-4;
    StreamlineParams p = params(shapeFactor(5.67), 0.004, Closure::IBOF);
    p.outletZ = z0 * std::exp(-2.0); // reached at t = 2/eps exactly
    const Vector3d x0(1e-4, -2e-4, z0);
    const StreamlineResult r = integrateStreamline(extension(eps, cell), p, x0, iso);
    REQUIRE(r.status == StreamlineStatus::outlet);
    // The end lies within outletTolerance * cell = 1e-10 m above the plane, where the speed is
    // eps z = 8.1e-4 m/s: a time error of at most 1.2e-7 s (relative 1.9e-7).
    const double tEnd = 2.0 / eps;
    CHECK(r.time == Approx(tEnd).epsilon(2e-7));
    const Vector3d exact(x0.x() * std::exp(0.5 * eps * r.time), x0.y() * std::exp(0.5 * eps * r.time),
                         z0 * std::exp(-eps * r.time));
    // RK4 in the exponential at eps dt <= 0.03 (strain bound): global relative error ~1e-8.
    CHECK((r.end - exact).norm() < 1e-8 * z0);
    // Same flow seen as a constant L over the same residence time, integrated by the tested
    // Folgar-Tucker solver with a much finer step. At strain 0.05 per step RK4 with IBOF errs by
    // ~3e-9 (postproc/studies, folgarTuckerConvergence): 1e-8 bounds it.
    int hint = -1;
    const auto ref = integrateFolgarTucker(p.ft, iso, constantGradient(extension(eps, cell)(x0, hint).l), 0.0, r.time,
                                           1e-4 / eps, r.time);
    CHECK((r.a - ref.a.back()).cwiseAbs().maxCoeff() < 1e-8);
    // Accumulated strain: |gammaDot| = sqrt(3) eps, integrated over the residence time.
    CHECK(r.strain == Approx(std::sqrt(3.0) * eps * r.time).epsilon(1e-12));
    CHECK(r.check.ok());
}

TEST_CASE("streamline in exact Poiseuille flow stays straight and sees constant simple shear",
          "[postproc][streamline]")
{
    const double R = 2e-4, U = 0.02, length = 2e-3, cell = R / 10;
    for (double xi : {0.0, 0.3, 0.7, 0.95}) {
        const double phi = 0.4;
        const Vector3d x0(xi * R * std::cos(phi), xi * R * std::sin(phi), length);
        for (Closure c : {Closure::IBOF, Closure::QUADRATIC}) {
            const StreamlineParams p = params(shapeFactor(10.0), 0.01, c);
            const StreamlineResult r = integrateStreamline(poiseuille(R, U, cell), p, x0, iso);
            INFO("r/R " << xi << " closure " << closureName(c));
            REQUIRE(r.status == StreamlineStatus::outlet);
            const double w = 2.0 * U * (1.0 - xi * xi);
            // Straight: the velocity has no radial component, RK4 reproduces that exactly.
            CHECK((r.end.head<2>() - x0.head<2>()).norm() == 0.0);
            // Stopped within outletTolerance * cell = 2e-11 m of the plane: relative time error
            // below 2e-11 / length = 1e-8.
            CHECK(r.time == Approx(length / w).epsilon(2e-8));
            Matrix3d l = Matrix3d::Zero();
            l(2, 0) = 4.0 * U * x0.x() / (R * R);
            l(2, 1) = 4.0 * U * x0.y() / (R * R);
            const auto ref = integrateFolgarTucker(p.ft, iso, constantGradient(l), 0.0, r.time,
                                                   r.time / 20000.0, r.time);
            // Both are RK4 in constant L (strain per step <= 0.05 here): errors < 1e-8.
            CHECK((r.a - ref.a.back()).cwiseAbs().maxCoeff() < 1e-8);
        }
    }
}

TEST_CASE("streamline failures are reported: seed outside, leaving through a wall, stagnation",
          "[postproc][streamline]")
{
    const StreamlineParams p = params(0.9, 0.01, Closure::IBOF);
    const FlowFn pipe = poiseuille(1e-3, 0.01, 1e-4);
    CHECK(integrateStreamline(pipe, p, Vector3d(2e-3, 0, 1e-3), iso).status == StreamlineStatus::seedOutside);

    // Radial outflow through the wall r = R (no outlet plane crossing).
    const FlowFn outward = [](const Vector3d& x, int&) {
        FlowPoint f;
        f.inside = x.head<2>().norm() < 1e-3;
        f.u = Vector3d(x.x(), x.y(), 0.0) * 10.0;
        f.l = Vector3d(10.0, 10.0, 0.0).asDiagonal();
        f.cellSize = 1e-4;
        return f;
    };
    const StreamlineResult left = integrateStreamline(outward, p, Vector3d(1e-4, 0, 1e-3), iso);
    CHECK(left.status == StreamlineStatus::leftMesh);
    CHECK(left.end.head<2>().norm() < 1e-3);
    CHECK(left.end.head<2>().norm() > 0.999e-3); // it got to the wall before giving up

    const FlowFn still = [](const Vector3d&, int&) {
        FlowPoint f;
        f.inside = true;
        f.cellSize = 1e-4;
        return f;
    };
    CHECK(integrateStreamline(still, p, Vector3d(0, 0, 1e-3), iso).status == StreamlineStatus::stalled);

    StreamlineParams limited = p;
    limited.maxSteps = 10;
    const StreamlineResult slow = integrateStreamline(pipe, limited, Vector3d(0, 0, 1.0 - 1e-9), iso);
    CHECK(slow.status == StreamlineStatus::stalled);
    CHECK(slow.steps == 10);
}

TEST_CASE("a non-finite velocity gradient stops the streamline with a message naming the term",
          "[postproc][streamline]")
{
    const FlowFn broken = [](const Vector3d& x, int&) {
        FlowPoint f;
        f.inside = true;
        f.u = Vector3d(0, 0, -1e-3);
        f.l = Matrix3d::Zero();
        if (x.z() < 0.5e-3) f.l(0, 2) = std::numeric_limits<double>::quiet_NaN();
        f.cellSize = 1e-4;
        return f;
    };
    try {
        integrateStreamline(broken, params(0.9, 0.01, Closure::IBOF), Vector3d(0, 0, 1e-3), iso);
        FAIL("expected an exception");
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        CHECK(m.find("step ") != std::string::npos);
        CHECK(m.find("RK4 stage") != std::string::npos);
        CHECK(m.find("velocity gradient is not finite") != std::string::npos);
    }
}

TEST_CASE("flux-weighted seeds in Poiseuille flow sit at the equal-flux radii", "[postproc][streamline][seeding]")
{
    const double R = 1e-3, U = 0.01;
    const FlowFn pipe = poiseuille(R, U, R / 10);
    FluxSampling sampling;
    sampling.radialSamples = 2000;
    sampling.azimuths = 3;
    const FluxProfile prof = fluxProfile(pipe, 0.5e-3, R, sampling);
    // Trapezoidal rule on 2000 intervals of w r (a cubic in r): relative error ~ 1/n^2 ~ 2.5e-7.
    CHECK(prof.flowRate() == Approx(std::numbers::pi * R * R * U).epsilon(1e-6));
    const int n = 50;
    const auto seeds = fluxWeightedSeeds(pipe, prof, n);
    REQUIRE(seeds.size() == static_cast<std::size_t>(n));
    double weights = 0.0, meanR2 = 0.0;
    for (int k = 0; k < n; ++k) {
        const Seed& s = seeds[k];
        // Q(r)/Q = 1 - (1 - xi^2)^2 for Poiseuille, inverted by hand.
        const double xi = std::sqrt(1.0 - std::sqrt(1.0 - s.fluxFraction));
        // Linear interpolation of the sampled Q(r) on dr = R/2000: radius error < dr^2 scale;
        // 1e-5 R is a bound with margin except next to the wall, where dQ/dr -> 0 amplifies it.
        CHECK(s.x.head<2>().norm() / R == Approx(xi).margin(k + 1 < n ? 1e-5 : 1e-4));
        CHECK(s.x.z() == 0.5e-3);
        CHECK_FALSE(s.movedInward);
        if (k > 0) CHECK(std::remainder(std::atan2(s.x.y(), s.x.x()) - std::atan2(seeds[k - 1].x.y(), seeds[k - 1].x.x()) -
                                           goldenAngle(), 2.0 * std::numbers::pi) == Approx(0.0).margin(1e-9));
        weights += s.weight;
        meanR2 += s.weight * s.x.head<2>().squaredNorm();
    }
    CHECK(weights == Approx(1.0).epsilon(1e-14));
    // Flux-weighted mean of r^2: int r^2 w 2 pi r dr / Q = R^2 / 3. The midpoint rule in q has an
    // O(n^-1.5) error from the sqrt behaviour at the wall: < 2e-3 R^2 for n = 50.
    CHECK(meanR2 == Approx(R * R / 3.0).margin(2e-3 * R * R));
}

TEST_CASE("seeds outside a faceted wall are moved inward and flagged", "[postproc][streamline][seeding]")
{
    const double R = 1e-3;
    const FlowFn pipe = poiseuille(R, 0.01, R / 10);
    // The sampled flux goes to the nominal radius, but the domain ends at 0.97 R.
    const FlowFn faceted = [&](const Vector3d& x, int& h) {
        FlowPoint f = pipe(x, h);
        if (x.head<2>().norm() >= 0.97 * R) f.inside = false;
        return f;
    };
    FluxProfile prof = fluxProfile(pipe, 0.5e-3, R);
    const auto seeds = fluxWeightedSeeds(faceted, prof, 200);
    int moved = 0;
    for (const Seed& s : seeds) {
        int h = -1;
        CHECK(faceted(s.x, h).inside);
        if (s.movedInward) {
            ++moved;
            CHECK(s.x.head<2>().norm() > 0.97 * R - 2.0 * R / 400); // one sample interval inside
        }
    }
    // Seeds beyond 0.97 R: flux fraction 1 - (1 - 0.97^2)^2 -> the last 0.35 % of 200 seeds.
    CHECK(moved == 1);
}

TEST_CASE("outlet bins carry the flow's share of each annulus; the flow-weighted A_zz weights the sampled bins",
          "[postproc][outlet]")
{
    // Poiseuille: Q(xi)/Q = 1 - (1 - xi^2)^2, so the annulus [a, b] carries (1 - a^2)^2 - (1 - b^2)^2.
    const double R = 2e-4;
    const FlowFn pipe = poiseuille(R, 0.01, R / 10);
    FluxSampling sampling;
    sampling.radialSamples = 2000;
    const FluxProfile flux = fluxProfile(pipe, 0.5e-3, R, sampling);
    // Exits at known radii and p_z^2: bin b (of 4) holds b + 2 exits with p_z^2 = 0.9 - 0.1 b +- 0.05.
    std::vector<double> xi, pzz;
    for (int b = 0; b < 4; ++b)
        for (int k = 0; k < b + 2; ++k) {
            xi.push_back(0.25 * b + 0.1);
            pzz.push_back(0.9 - 0.1 * b + (k % 2 ? 0.05 : -0.05));
        }
    xi.push_back(1.02); // at the faceted wall's radius: the last bin
    pzz.push_back(0.6);
    const std::vector<OutletBin> bins = outletBins(xi, pzz, 4, &flux, R);
    REQUIRE(bins.size() == 4);
    double total = 0.0;
    for (int b = 0; b < 4; ++b) {
        const double lo = 0.25 * b, hi = lo + 0.25;
        INFO("bin " << b);
        CHECK(bins[b].xiLo == lo);
        CHECK(bins[b].xiHi == hi);
        CHECK(bins[b].flowFraction == Approx(std::pow(1 - lo * lo, 2) - std::pow(1 - hi * hi, 2)).margin(1e-5));
        total += bins[b].flowFraction;
    }
    CHECK(total == Approx(1.0).margin(1e-12));
    CHECK(bins[0].samples == 2);
    CHECK(bins[3].samples == 6);
    CHECK(bins[1].azz == Approx((0.75 + 0.85 + 0.75) / 3.0).epsilon(1e-12));
    // Bin 1: 3 exits 0.75, 0.85, 0.75: sd sqrt(1/300), SE sd / sqrt(3).
    CHECK(bins[1].stdError == Approx(std::sqrt(1.0 / 300.0 / 3.0)).epsilon(1e-9));
    CHECK(bins[3].azz == Approx((3 * 0.55 + 2 * 0.65 + 0.6) / 6.0).epsilon(1e-12));
    // Bins with at least 4 exits (2 and 3) only: their weighted mean, and the flow of bins 0 and 1 left out.
    const double w2 = bins[2].flowFraction, w3 = bins[3].flowFraction, W = w2 + w3;
    const FlowWeightedAzz r = flowWeightedAzz(bins, 4);
    CHECK(r.azz == Approx((w2 * bins[2].azz + w3 * bins[3].azz) / W).epsilon(1e-12));
    CHECK(r.stdError == Approx(std::hypot(w2 * bins[2].stdError, w3 * bins[3].stdError) / W).epsilon(1e-12));
    CHECK(r.unsampledFlow == Approx(1.0 - W / total).epsilon(1e-12));
    CHECK(r.unsampledFlow == Approx(1.0 - std::pow(1 - 0.25, 2)).margin(1e-5)); // the flow inside xi = 0.5: 1 - (1 - 1/4)^2
    // No bin qualifies: NaN, all of the flow left out; no flux profile: no flow fractions.
    const FlowWeightedAzz none = flowWeightedAzz(bins, 100);
    CHECK(std::isnan(none.azz));
    CHECK(none.unsampledFlow == 1.0);
    for (const OutletBin& b : outletBins(xi, pzz, 4, nullptr, R)) CHECK(b.flowFraction == 0.0);
}
