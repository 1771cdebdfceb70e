// Contacts and walls through the engine, against closed-form mechanics: a head-on impact of two rigid
// fibers (Hertz duration, peak overlap, restitution with the fibers' reduced mass), the static Hertz
// overlap of fibers pressed on a wall (rigid and elastic), the friction threshold between rolling and
// sliding on a wall, the contact time-step limit and the overlap watchdog.
#include "DemTestSupport.h"
#include "Engine.h"
#include "InputError.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

using Catch::Contains;
using namespace fnz::test;
using Eigen::Vector3d;

namespace {

constexpr double E = 1e9, nu = 0.3;
const double Estar = E / (2.0 * (1.0 - nu * nu)); // identical materials: 1/E* = 2 (1 - nu^2)/E

// Two rigid chains of two spheres (d = 4 um) on the x axis, end spheres 0.02 um apart, closing at 2 v.
std::string impactScene(double v, double restitution, double dt, double endTime)
{
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate 1e-9; }\nfluid { mu 1000; rho 0; }\n"
      << "fibers { model rigid; layout chain; rings 2; ringSpacing 4e-6; sphereDiameter 4e-6; inertia on; "
      << "placement { a { centre (-4.01e-6 0 0); direction (1 0 0); velocity (" << v << " 0 0); }\n"
      << "             b { centre (4.01e-6 0 0); direction (1 0 0); velocity (" << -v << " 0 0); } } }\n"
      << "contacts { youngsModulus " << E << "; poissonRatio " << nu << "; restitution " << restitution
      << "; friction 0.5; maxOverlap 0.3; }\n"
      << "time { endTime " << endTime << "; writeInterval " << endTime << "; deltaT " << dt
      << "; scheme exponentialMidpoint; }\nphysics { drag off; contacts on; }\n";
    return s.str();
}

// One fiber lying along x on the bottom wall of a box (z from -50 um), spheres just touching it.
std::string wallScene(const std::string& model, const std::string& scheme, double endTime)
{
    std::ostringstream s;
    s << "flow { type simpleShear; shearRate 1e-9; }\nfluid { mu 1000; rho 0; }\n"
      << "fibers { model " << model << "; layout chain; rings 5; ringSpacing 4e-6; sphereDiameter 4e-6; "
      << "centre (0 0 -4.8e-5); direction (1 0 0); }\n"
      << "domain { min (-1e-4 -1e-4 -5e-5); max (1e-4 1e-4 5e-5); }\n"
      << "contacts { youngsModulus " << E << "; poissonRatio " << nu << "; friction 0.4; }\n"
      << "time { endTime " << endTime << "; writeInterval " << endTime << "; deltaT auto; scheme " << scheme << "; }\n"
      << "physics { walls on; }\n";
    return s.str();
}

void run(fnz::dem::Engine& e, long steps)
{
    for (long n = 0; n < steps; ++n) e.step();
}

} // namespace

TEST_CASE("head-on impact of two rigid fibers: Hertz duration, peak overlap and restitution", "[dem][contact][walls]")
{
    // One contact between the end spheres; the fibers (mass M = 2 m_s each) are the colliding bodies,
    // so m* = M/2, R* = a/2 and the closing speed is 2 v (testContact has the formulas).
    const double a = 2e-6, ms = 1800.0 * 4.0 / 3.0 * std::numbers::pi * a * a * a;
    const double mstar = ms, Rstar = a / 2.0;
    const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    for (const double e : {1.0, 0.5}) {
        const double v = 0.05, w = 2.0 * v;
        const double peak = std::pow(15.0 * mstar * w * w / (16.0 * Estar * std::sqrt(Rstar)), 0.4);
        const double duration = 2.0 * peak / w * integral;
        const double dt = duration / 2000.0;
        fnz::dem::Engine engine(sceneFromText(impactScene(v, e, dt, 0.04e-6 / w + 2.0 * duration)));
        long touching = 0;
        for (long n = 0; n < engine.plan().steps; ++n) {
            engine.step();
            if (engine.contactStats().touchingPairs > 0) ++touching;
        }
        const double measured = static_cast<double>(touching) * dt;
        const auto& f = engine.store().fibers;
        const double rebound = (f.V[1].x() - f.V[0].x()) / w;
        INFO("e = " << e << ": duration " << measured << " s vs Hertz " << duration << " (undamped), peak overlap "
                    << engine.contactStats().largestOverlap << " m vs " << peak << ", rebound " << rebound);
        if (e == 1.0) {
            // Contact loads are frozen over a step (first order): at 2000 steps per contact the duration
            // and the peak are within ~1e-3 (the count of touching steps adds +-1 step, 5e-4). A 1 %
            // error in E* moves the duration by 0.4 %.
            CHECK(measured == Approx(duration).epsilon(2e-3));
            CHECK(engine.contactStats().largestOverlap == Approx(peak).epsilon(2e-3));
        }
        // Restitution within 2e-3 (same first-order error; a 10 % damping error moves e = 0.5 by 2 %).
        CHECK(rebound == Approx(e).epsilon(2e-3));
        // Momentum is conserved exactly (equal and opposite pair forces).
        CHECK(std::abs(f.V[0].x() + f.V[1].x()) < 1e-12 * v);
    }
}

TEST_CASE("eccentric impact of two rigid fibers: the restitution holds at the contact point, with the fibers' "
          "effective mass there", "[dem][contact]")
{
    // Two parallel chains of 4 spheres (d = 4 um) along x: b's first sphere above a's last, closing along z
    // at v. The contact is eccentric (arm 6 um along x from each centroid), so each fiber's effective mass at
    // the contact point is 1/m = 1/M + r^2/J_yy (M = 4 m_s, J_yy = m_s (80 um^2 + 4 x 0.4 a^2)): 1.5 m_s, not
    // the fiber's 4 m_s. Damping set from the fiber's mass would give another restitution.
    const double a = 2e-6, v = 0.05;
    const double ms = 1800.0 * 4.0 / 3.0 * std::numbers::pi * a * a * a;
    const double M = 4.0 * ms, J = ms * (80e-12 + 4.0 * 0.4 * a * a), arm = 6e-6;
    const double meff = 1.0 / (1.0 / M + arm * arm / J);
    const double mstar = 0.5 * meff, Rstar = a / 2.0;
    const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    const double peak = std::pow(15.0 * mstar * v * v / (16.0 * Estar * std::sqrt(Rstar)), 0.4);
    const double duration = 2.0 * peak / v * integral;
    const double dt = duration / 2000.0;
    for (const double e : {0.5, 0.8}) {
        std::ostringstream s;
        s.precision(17);
        s << "flow { type simpleShear; shearRate 1e-9; }\nfluid { mu 1000; rho 0; }\n"
          << "fibers { model rigid; layout chain; rings 4; ringSpacing 4e-6; sphereDiameter 4e-6; inertia on; "
          << "placement { a { centre (0 0 0); direction (1 0 0); }\n"
          << "             b { centre (12e-6 0 4.01e-6); direction (1 0 0); velocity (0 0 " << -v << "); } } }\n"
          << "contacts { youngsModulus " << E << "; poissonRatio " << nu << "; restitution " << e
          << "; friction 0; maxOverlap 0.3; }\n"
          << "time { endTime " << 0.01e-6 / v + 1.5 * duration << "; writeInterval 1; deltaT " << dt
          << "; scheme exponentialMidpoint; }\nphysics { drag off; contacts on; }\n";
        fnz::dem::Engine engine(sceneFromText(s.str()));
        run(engine, engine.plan().steps);
        REQUIRE(engine.contactStats().touchingPairs == 0); // separated
        // Normal (z) velocities of the two contact spheres: a's last (3), b's first (4).
        const auto& sv = engine.store().spheres.v;
        const double rebound = (sv[4].z() - sv[3].z()) / v;
        INFO("e = " << e << ": rebound at the contact point " << rebound << " (effective mass " << meff / ms << " m_s)");
        CHECK(rebound == Approx(e).epsilon(5e-3));
        // Momentum is conserved exactly; both fibers turn about +y (the pair is point-symmetric), equally.
        const auto& f = engine.store().fibers;
        CHECK(std::abs(M * (f.V[0].z() + f.V[1].z()) + M * v) < 1e-9 * M * v);
        CHECK(f.Omega[0].y() > 0.0);
        CHECK(f.Omega[1].y() == Approx(f.Omega[0].y()).epsilon(1e-9));
    }
}

TEST_CASE("fibers pressed on a wall sink by the static Hertz overlap (rigid and elastic)", "[dem][contact][walls]")
{
    // Every sphere carries F: the wall's reaction is 4/3 E* sqrt(a) delta^1.5 with R* = a (plane), so
    // delta = (3 F / (4 E* sqrt(a)))^(2/3).
    const double a = 2e-6, F = 1e-6;
    const double delta = std::pow(3.0 * F / (4.0 * Estar * std::sqrt(a)), 2.0 / 3.0);
    for (const auto& [model, scheme] : {std::pair{"rigid", "rk4"}, std::pair{"elastic", "bdf2"}}) {
        fnz::dem::Engine engine(sceneFromText(wallScene(model, scheme, 0.05)));
        for (auto& f : engine.externalForce()) f = Vector3d(0, 0, -F);
        run(engine, engine.plan().steps);
        const double zWall = -5e-5;
        double worst = 0.0;
        for (const Vector3d& x : engine.store().spheres.x) worst = std::max(worst, std::abs((a - (x.z() - zWall)) / delta - 1.0));
        INFO(model << ": relative overlap error " << worst << " (delta " << delta << " m)");
        // Converged to the static state (dozens of relaxation times): 1e-6 of delta = 1e-14 m. The elastic
        // fiber's bonds (230 GPa) compress by F/(E A) ~ 1e-7 of the spacing, which is axial and leaves z alone.
        CHECK(worst < 1e-6);
        CHECK(engine.contactStats().wallContacts == 5);
    }
}

TEST_CASE("friction on a wall: a pulled fiber rolls below the Coulomb threshold and slides above it", "[dem][contact][walls]")
{
    // A chain pulled sideways (T per sphere along y) on the wall: friction f at the contact point, an arm
    // r = a - delta/2 below each centre, turns the fiber about its axis against the rotational drag
    // c_r = pi mu d^3 per sphere. Translation: Sp V = T - f; spin: c_r Omega = r f; the contact point moves
    // at V - r Omega. Rolling (no slip) needs f = T / (1 + Sp r^2 / c_r) <= mu F, so the fiber rolls at
    // V = T - f over Sp below T* = mu F (1 + Sp r^2 / c_r) (about 1.75 mu F) and slides at V = (T - mu F)/Sp above.
    const double a = 2e-6, F = 1e-6, mu = 0.4, viscosity = 1000.0;
    const double delta = std::pow(3.0 * F / (4.0 * Estar * std::sqrt(a)), 2.0 / 3.0);
    const double r = a - delta / 2.0;
    const double Sp = 6.0 * std::numbers::pi * viscosity * a, cr = 8.0 * std::numbers::pi * viscosity * a * a * a;
    const double threshold = mu * F * (1.0 + Sp * r * r / cr);
    for (const double ratio : {0.5, 0.97, 1.03, 1.5}) {
        const double T = ratio * threshold;
        fnz::dem::Engine engine(sceneFromText(wallScene("rigid", "rk4", 0.4)));
        for (auto& f : engine.externalForce()) f = Vector3d(0, 0, -F);
        run(engine, engine.plan().steps / 8); // settle on the wall
        for (auto& f : engine.externalForce()) f.y() = T;
        run(engine, engine.plan().steps * 3 / 4);
        const double y0 = engine.store().fibers.centroid[0].y(), t0 = engine.time();
        run(engine, engine.plan().steps / 8);
        const double V = (engine.store().fibers.centroid[0].y() - y0) / (engine.time() - t0);
        const double expected = ratio < 1.0 ? (T - T / (1.0 + Sp * r * r / cr)) / Sp : (T - mu * F) / Sp;
        INFO("T = " << ratio << " T*: V = " << V << " m/s, expected " << expected);
        // Steady state reached (tens of relaxation times of the tangential spring): 1e-6. Near the
        // threshold the two laws differ by 3 %, so the test tells rolling from sliding.
        CHECK(V == Approx(expected).epsilon(1e-6));
    }
}

TEST_CASE("the contact stiffness bounds the step of inertialess scenes", "[dem][contact][timestep]")
{
    // Elastic fibers: the mobility of a sphere is at most 1/Sp (the implicit update answers a point load
    // with less), a sphere pair twice that; k = 2 E* sqrt(R* delta_max), R* = a/2 for a pair.
    std::string text = wallScene("elastic", "bdf2", 0.05);
    text.replace(text.find("physics { walls on; }"), 21, "physics { walls on; contacts on; }");
    const fnz::dem::Engine e(sceneFromText(text));
    const double a = 2e-6, overlap = 0.02 * 2.0 * a, Sp = 6.0 * std::numbers::pi * 1000.0 * a;
    const double kPair = 2.0 * Estar * std::sqrt(0.5 * a * overlap), kWall = 2.0 * Estar * std::sqrt(a * overlap);
    const double rate = std::max(2.0 * kPair, kWall) / Sp;
    bool found = false;
    for (const auto& l : e.plan().limits)
        if (l.term == "contacts c/k") {
            found = true;
            CHECK(l.timeScale == Approx(1.0 / rate).epsilon(1e-12));
            CHECK(l.bounds);
        }
    CHECK(found);
    CHECK(e.deltaT() <= 0.2 * 2.0 / rate);
    // A given step above the limit is refused, naming the term.
    text.replace(text.find("deltaT auto;"), 12, "deltaT 1e-3;");
    CHECK_THROWS_WITH(fnz::dem::Engine(sceneFromText(text)), Contains("contacts c/k") && Contains("time/deltaT"));
}

TEST_CASE("an overlap beyond contacts/maxOverlap stops the run naming step, fiber and term", "[dem][contact][watchdog]")
{
    fnz::dem::Engine engine(sceneFromText(wallScene("rigid", "rk4", 0.05)));
    for (auto& f : engine.externalForce()) f = Vector3d(0, 0, -5e-5); // static overlap 3.3 % of d
    try {
        run(engine, engine.plan().steps);
        FAIL("the run went on");
    } catch (const fnz::dem::NumericalError& err) {
        CHECK_THAT(err.what(), Contains("step") && Contains("fiber 0") && Contains("walls (overlap)") &&
                                   Contains("contacts/maxOverlap"));
    }
}

TEST_CASE("a folding elastic fiber meets itself: its non-adjacent spheres touch and do not pass through", "[dem][contact][elastic]")
{
    // A soft 10-sphere chain along x with its two middle spheres held: the end spheres are pushed up and
    // inwards, so the arms fold over and press against each other (the bending resistance is ~50x below
    // the push). Without self-contact the arms would pass through each other; with it the closest pair of
    // spheres at least two rings apart stays at the Hertz overlap of the push (well below 1 % of d), and it
    // carries load while a fiber alone has no contacts with other fibers.
    const double d = 10e-6, F = 1e-6;
    std::ostringstream s;
    s << "flow { type simpleShear; shearRate 1e-3; }\nfluid { mu 1; rho 0; }\n"
      << "fibers { model elastic; layout chain; rings 10; ringSpacing " << d << "; sphereDiameter " << d
      << "; direction (1 0 0); bonds { youngsModulus 1e5; } }\n"
      << "time { endTime 2e-2; writeInterval 2e-2; deltaT auto; scheme bdf2; }\n"
      << "physics { contacts on; walls off; }\n";
    fnz::dem::Engine e(sceneFromText(s.str()));
    e.fixedSpheres()[4] = e.fixedSpheres()[5] = 1;
    e.externalForce()[0] = F * Vector3d(1.0, 1.0, 0.0).normalized();
    e.externalForce()[9] = F * Vector3d(-1.0, 1.0, 0.0).normalized();
    double closest = 1e300;
    bool selfLoaded = false;
    long contactsWithOthers = 0;
    while (e.stepIndex() < e.plan().steps) {
        e.step();
        const auto& x = e.store().spheres.x;
        for (int i = 0; i < 10; ++i)
            for (int j = i + 2; j < 10; ++j) closest = std::min(closest, (x[i] - x[j]).norm());
        for (const Vector3d& f : e.contactForce()) selfLoaded = selfLoaded || f.norm() > 0.0;
        for (int c : e.contactLaw()->sphereContacts()) contactsWithOthers += c;
    }
    INFO("closest non-adjacent pair " << closest / d << " d, arms' ends at " << e.store().spheres.x[0].transpose() << " and "
                                      << e.store().spheres.x[9].transpose());
    CHECK(selfLoaded);
    CHECK(contactsWithOthers == 0);
    // The arms folded up until the ends met above the middle (pushed inwards, they would cross x = 0).
    CHECK(e.store().spheres.x[0].y() > 3.0 * d);
    CHECK(e.store().spheres.x[0].x() < 0.0);
    CHECK(closest > 0.99 * d);
    CHECK(closest < 1.01 * d);
}
