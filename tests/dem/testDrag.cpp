// Drag on spheres: Schiller-Naumann against the drag-coefficient form of the correlation, and the exact
// integration of drag in the inertial scheme (terminal velocity approached as 1 - e^{-t Sp/m}).
#include "DemTestSupport.h"
#include "Drag.h"
#include "RigidFiber.h"

#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <random>
#include <numbers>
#include <sstream>

using namespace fnz::dem;

TEST_CASE("Schiller-Naumann drag equals 1/2 rho Cd A |w| w with Cd = 24/Re (1 + 0.15 Re^0.687)", "[dem][drag]")
{
    const FluidParams water{1e-3, 1000.0, std::nullopt};
    const double d = 1e-4;
    for (const double speed : {1e-9, 1e-3, 1e-2, 0.1, 1.0, 5.0, 50.0}) {
        const Eigen::Vector3d slip(0.0, speed, 0.0);
        const double Re = water.rho * speed * d / water.mu;
        const double Cd = Re <= 1000.0 ? 24.0 / Re * (1.0 + 0.15 * std::pow(Re, 0.687)) : 0.44;
        const double expected = 0.5 * water.rho * Cd * std::numbers::pi * d * d / 4.0 * speed * speed;
        const DragSuSp drag = schillerNaumannDrag(water, d, slip);
        INFO("Re " << Re);
        CHECK(drag.Su.norm() == 0.0);
        CHECK(drag.Sp * speed == Approx(expected).epsilon(1e-12));
    }
    // Stokes limit and the rotational coefficient 8 pi mu a^3.
    CHECK(schillerNaumannDrag(water, d, Eigen::Vector3d::Zero()).Sp == Approx(3.0 * std::numbers::pi * 1e-3 * d).epsilon(1e-15));
    CHECK(rotationalDragCoefficient(water, d) == Approx(8.0 * std::numbers::pi * 1e-3 * std::pow(d / 2, 3)).epsilon(1e-15));
}

TEST_CASE("the inertial schemes integrate drag exactly, at any step", "[dem][drag][inertia]")
{
    // Two spheres along y at z = 0 (zero fluid velocity in v_x = gammaDot z) pushed along y by the same
    // force F from rest: v(t) = (F/Sp)(1 - exp(-t Sp/m)). Steps of 0.3 and 5 relaxation times. The
    // elastic pair gets a soft bond (explicit in the inertial scheme; it carries no load here).
    const double d = 3.5e-6, mu = 1e-3, rho = 1800.0;
    const double m = rho * std::numbers::pi * d * d * d / 6.0, Sp = 3.0 * std::numbers::pi * mu * d;
    const double tau = m / Sp, F = 1e-12;
    for (const std::string model : {"rigid", "elastic"})
        for (const double steps : {0.3, 5.0}) {
            std::ostringstream s;
            s.precision(17);
            s << "flow { type simpleShear; shearRate 1e-3; }\nfluid { mu " << mu << "; rho 0; }\n"
              << "fibers { model " << model << "; layout chain; rings 2; ringSpacing " << d << "; sphereDiameter " << d
              << "; density " << rho << "; inertia on; direction (0 1 0); "
              << (model == "elastic" ? "bonds { youngsModulus 1e3; }" : "") << " }\n"
              << "time { endTime " << 20 * steps * tau << "; writeInterval " << 20 * steps * tau << "; deltaT "
              << steps * tau << "; }\n";
            Engine e(fnz::test::sceneFromText(s.str()));
            e.externalForce()[0] = e.externalForce()[1] = Eigen::Vector3d(0.0, F, 0.0);
            double worst = 0.0;
            for (long n = 0; n < e.plan().steps; ++n) {
                e.step();
                const double v = F / Sp * -std::expm1(-e.time() / tau);
                for (int k = 0; k < 2; ++k) worst = std::max(worst, std::abs(e.store().spheres.v[k].y() - v) / (F / Sp));
            }
            INFO(model << ", dt = " << steps << " relaxation times: largest error " << worst << " of F/Sp");
            // Exact for constant forcing: round-off only (1e-12 of the terminal velocity).
            CHECK(worst < 1e-12);
        }
}

TEST_CASE("the drag of inertialess rigid fibers takes the slip of the step they moved with", "[dem][drag]")
{
    // A two-sphere fiber along y at z = 0 (zero fluid velocity in v_x = gammaDot z) pushed along y by F on
    // each sphere, at a Reynolds number near 1: the terminal velocity solves F = 3 pi mu d v (1 + 0.15
    // Re^0.687), Re = rho v d / mu. The store's velocities of inertialess rigid fibers are refreshed only for
    // output; drag taken from them stays at the start's zero slip (Stokes), 13 % too fast here.
    const double d = 1e-4, mu = 1e-3, rho = 1000.0, F = 1e-8;
    auto residual = [&](double v) {
        const double Re = rho * v * d / mu;
        return 3.0 * std::numbers::pi * mu * d * v * (1.0 + 0.15 * std::pow(Re, 0.687)) - F;
    };
    double lo = 0.0, hi = F / (3.0 * std::numbers::pi * mu * d);
    for (int i = 0; i < 200; ++i) (residual(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
    const double terminal = 0.5 * (lo + hi), stokes = F / (3.0 * std::numbers::pi * mu * d);
    REQUIRE(stokes / terminal > 1.1);
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate 1e-3; }\nfluid { mu " << mu << "; rho " << rho << "; }\n"
      << "fibers { model rigid; layout chain; rings 2; ringSpacing " << d << "; sphereDiameter " << d
      << "; direction (0 1 0); }\ntime { endTime 0.03; writeInterval 0.03; deltaT 1e-3; scheme rk4; }\n";
    Engine e(fnz::test::sceneFromText(s.str()));
    e.externalForce()[0] = e.externalForce()[1] = Eigen::Vector3d(0.0, F, 0.0);
    double y = 0.0, speed = 0.0;
    for (long n = 0; n < e.plan().steps; ++n) {
        e.step();
        speed = (e.store().fibers.centroid[0].y() - y) / e.deltaT();
        y = e.store().fibers.centroid[0].y();
    }
    INFO("speed " << speed << " m/s, terminal " << terminal << ", Stokes " << stokes);
    // The fixed point of v_{n+1} = F / Sp(v_n) contracts by ~0.09 per step: converged to round-off in 30.
    CHECK(speed / terminal == Approx(1.0).margin(1e-9));
}

TEST_CASE("a rigid fiber's mobility by 3x3 blocks is the inverse of its drag resistance", "[dem][drag]")
{
    // Random clusters with unequal drag coefficients (so the first moment m about the centroid is not zero and
    // the blocks couple), with and without rotational drag: rigidMobility against Eigen's full-pivot LU inverse
    // and against an LDLT solve.
    std::mt19937 rng(7);
    // Sphere coefficients of 3.5 um spheres in 1000 Pa s: 6 pi mu a ~ 0.066 N s/m, 8 pi mu a^3 ~ 1.1e-12 N m s,
    // each scaled by 0.5-2; three or more spheres (two alone spin freely about their axis without rotational drag).
    std::uniform_real_distribution<double> coord(-3e-5, 3e-5), scale(0.5, 2.0);
    for (int trial = 0; trial < 20; ++trial) {
        const int count = 3 + trial % 8;
        std::vector<Eigen::Vector3d> r(static_cast<std::size_t>(count)), u(r.size(), Eigen::Vector3d::Zero()), w = u;
        std::vector<double> sp(r.size()), cr(r.size());
        for (std::size_t k = 0; k < r.size(); ++k) {
            r[k] = Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
            sp[k] = 0.066 * scale(rng);
            cr[k] = trial % 2 == 0 ? 0.0 : 1.1e-12 * scale(rng);
        }
        const fnz::dem::RigidResistance res = fnz::dem::rigidResistance(r, u, w, sp, cr);
        REQUIRE_FALSE(res.A.topRightCorner<3, 3>().isZero()); // the coupled case
        const fnz::dem::Matrix6d M = fnz::dem::rigidMobility(res);
        const fnz::dem::Matrix6d reference = res.A.fullPivLu().inverse();
        CHECK((M - reference).norm() <= 1e-10 * reference.norm());
        // A load (N, N m) gives the velocity an LDLT solve of the resistance gives (inertialessMotion uses M).
        fnz::dem::Vector6d load;
        load << 1e-6, -2e-6, 0.5e-6, 3e-11, -1e-11, 2e-11;
        const fnz::dem::Vector6d v = res.A.ldlt().solve(load);
        CHECK((M * load - v).norm() <= 1e-10 * v.norm());
        CHECK((M - M.transpose()).norm() == 0.0);
    }
}
