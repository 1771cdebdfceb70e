// Hard contacts (contacts/model hard): rigid fibers against a plane wall (rest under a push, rolling and
// sliding under a pull, against closed-form resistance), the convexified friction cone's drift against the
// exact law, soft Hertz contacts converging to the hard result as the modulus grows, a dense sheared packing
// (no penetration, no work done by the contacts), periodic images, the nozzle's cone wall, restart, threads,
// the time-step plan and bad input.
#include "DemTestSupport.h"
#include "Engine.h"
#include "FoamFlow.h"
#include "HardContactLaw.h"
#include "InputError.h"
#include "Seeding.h"
#include "NozzleTestSupport.h"
#include "Parallel.h"
#include "StateArchive.h"
#include "TestSupport.h"
#include "WallSurface.h"
#include "ContactCandidates.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

using Catch::Contains;
using namespace fnz::test;
using Eigen::Vector3d;
namespace dem = fnz::dem;
namespace fs = std::filesystem;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double a = 2e-6, d = 2.0 * a, viscosity = 1000.0;
constexpr double zWall = -5e-5; // the bottom wall
const double Sp = 6.0 * pi * viscosity * a, cr = 8.0 * pi * viscosity * a * a * a;

// One chain of 5 spheres (d = 4 um) along x, `gap` above the bottom wall of a box z in [-50, 50] um.
std::string wallScene(double gap, double shearRate, const std::string& time, const std::string& contacts = "friction 0.4;")
{
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate " << shearRate << "; }\nfluid { mu " << viscosity << "; rho 0; }\n"
      << "fibers { model rigid; layout chain; rings 5; ringSpacing 4e-6; sphereDiameter 4e-6; "
      << "centre (0 0 " << zWall + a + gap << "); direction (1 0 0); }\n"
      << "domain { min (-1e-4 -1e-4 -5e-5); max (1e-4 1e-4 5e-5); }\n"
      << "contacts { model hard; " << contacts << " }\n"
      << "time { " << time << " }\nphysics { walls on; }\n";
    return s.str();
}

std::string number(double x)
{
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}

void run(dem::Engine& e, long steps)
{
    for (long n = 0; n < steps; ++n) e.step();
}

// Gap of every sphere to the bottom wall: the largest deviation from `target`, m.
double worstGap(const dem::Engine& e, double target)
{
    double worst = 0.0;
    for (const Vector3d& x : e.store().spheres.x) worst = std::max(worst, std::abs(x.z() - a - zWall - target));
    return worst;
}

// A small sheared suspension between walls, periodic in x and y (foam-cases/shearCell, smaller).
[[maybe_unused]] std::string cell(double fraction, const std::string& contacts, const std::string& time, unsigned seed = 3)
{
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate 10; }\nfluid { mu 1000; rho 0; }\n"
      << "fibers { model rigid; aspectRatio 5.67; volumeFraction " << fraction << "; seed " << seed << "; }\n"
      << "domain { min (0 0 -3e-05); max (1e-04 1e-04 3e-05); }\n"
      << "contacts { model hard; " << contacts << " }\n"
      << "time { " << time << " }\nphysics { contacts on; walls on; periodic on; }\n";
    return s.str();
}

} // namespace

TEST_CASE("hard contacts: a fiber pushed into a wall comes to rest on it with the wall force equal to the push, "
          "at 0.01 strain per step",
          "[dem][hard][walls]")
{
    // The chain starts 1 um (a quarter diameter, beyond the skin) above the wall and is pushed down with F per
    // sphere: free, it would move F dt / Sp = 26 um in one step (0.01 s, 0.01 strain at 1 1/s).
    const double F = 1e-4, tolerance = 1e-3;
    dem::Engine e(sceneFromText(wallScene(1e-6, 1.0, "endTime 0.2; writeInterval 0.2; deltaT auto;")));
    CHECK(e.deltaT() == Approx(0.01).epsilon(1e-12)); // the flow's 0.01 strain, not a contact time scale
    for (auto& f : e.externalForce()) f = Vector3d(0, 0, -F);
    for (int n = 0; n < 20; ++n) {
        e.step();
        INFO("step " << n + 1);
        // Stopped at contact in the first step and held there: every gap within the tolerance of zero.
        CHECK(worstGap(e, 0.0) <= tolerance * d);
    }
    // At rest normal to the wall; the wall carries the push (the fiber rolls slowly with the 1 1/s shear).
    const dem::Vector6d V = e.constrainedVelocity()[0];
    CHECK(std::abs(V[2]) * e.deltaT() <= tolerance * d);
    const auto c = e.fiberContactFields();
    INFO("wall force " << c.wallForce[0] << " N, push " << 5 * F << " N");
    CHECK(c.wallForce[0] == Approx(5.0 * F).epsilon(1e-6));
    CHECK(e.contactStats().wallContacts == 5);
}

TEST_CASE("hard contacts: external loads exist only once set, and a checkpoint carries them", "[dem][hard][walls][restart]")
{
    // A scene without external loads keeps no arrays for them (nor the summed loads, which a constraint law
    // does not read): four Vector3d arrays fewer. Set, they push the chain onto the wall; a run continued from a
    // checkpoint keeps pushing without being told again: the wall carries the push, 5 F, at the end.
    const double F = 1e-4;
    const std::string scene = wallScene(1e-6, 1.0, "endTime 0.2; writeInterval 0.2; deltaT auto;");
    dem::Engine plain(sceneFromText(scene)), pushed(sceneFromText(scene));
    const std::size_t before = pushed.memoryUse().engine;
    for (auto& f : pushed.externalForce()) f = Vector3d(0, 0, -F);
    const std::size_t spheres = pushed.store().spheres.size(), vectors = 4 * sizeof(Vector3d) * spheres;
    INFO("engine arrays without loads " << plain.memoryUse().engine << " B, with " << pushed.memoryUse().engine << " B");
    CHECK(plain.memoryUse().engine == before);
    CHECK(pushed.memoryUse().engine - before >= vectors);
    CHECK(pushed.memoryUse().engine - before <= vectors + 4 * sizeof(Vector3d) * 16); // growth room of 16
    run(pushed, 5);
    TempDir dir("dem-external-loads");
    dem::StateWriter state;
    pushed.saveState(state);
    state.save(dir / "checkpoint");
    dem::Engine resumed(sceneFromText(scene));
    resumed.loadState(dem::StateReader(dir / "checkpoint"));
    run(resumed, 15);
    run(pushed, 15);
    CHECK(resumed.fiberContactFields().wallForce[0] == Approx(5.0 * F).epsilon(1e-6));
    CHECK(resumed.store().spheres.x == pushed.store().spheres.x);
    // Without the loads the chain lifts off with the shear: no wall force.
    run(plain, 20);
    CHECK(plain.fiberContactFields().wallForce[0] == 0.0);
}

TEST_CASE("hard contacts: a chain pushed down a stack moves the chain below a gap it closes within the step",
          "[dem][hard]")
{
    // Three chains along x stacked in z in a still melt: A on top, 0.01 d above B, which is 0.1 d above C. A is
    // pushed down by F with F dt / zeta = 0.6 d (zeta = 5 Sp, the chain's translational drag). At the free
    // motion only A moves, so B and C look apart (0.1 d, more than the screen's margin): the gap B-C is no
    // constraint at first, and A's contact then pushes B through it unless the solved motion is checked against
    // the gaps left out. Exact: all three end the step touching, moving together,
    // 3 dC + 2 g_BC + g_AB = F dt / zeta, so C moves by (0.6 - 0.2 - 0.01) d / 3 = 0.13 d in the first step.
    const double dt = 1e-3, zeta = 5.0 * Sp, F = 0.6 * d * zeta / dt;
    const double zC = 0.0, zB = zC + 1.1 * d, zA = zB + 1.01 * d;
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate 1e-9; }\nfluid { mu " << viscosity << "; rho 0; }\n"
      << "fibers { model rigid; layout chain; rings 5; ringSpacing 4e-6; sphereDiameter 4e-6; placement {\n"
      << "  A { centre (0 0 " << zA << "); direction (1 0 0); }\n  B { centre (0 0 " << zB << "); direction (1 0 0); }\n"
      << "  C { centre (0 0 " << zC << "); direction (1 0 0); }\n} }\n"
      << "contacts { model hard; friction 0.4; }\ntime { endTime 0.01; writeInterval 0.01; deltaT " << dt << "; }\n"
      << "physics { contacts on; }\n";
    dem::Engine e(sceneFromText(s.str()));
    const dem::FiberArrays& f = e.store().fibers;
    REQUIRE(f.size() == 3);
    for (int k = f.firstSphere[0]; k < f.firstSphere[0] + f.sphereCount[0]; ++k) e.externalForce()[static_cast<std::size_t>(k)] = Vector3d(0, 0, -F / 5.0);
    // The chains' heights, bottom (C) first (the spatial sort may renumber them; the stack keeps its order).
    auto heights = [&]() {
        std::vector<double> z(f.centroid.size());
        for (std::size_t n = 0; n < z.size(); ++n) z[n] = f.centroid[n].z();
        std::sort(z.begin(), z.end());
        return z;
    };
    e.step();
    const std::vector<double> z1 = heights();
    const double tolerance = e.scene().contacts.tolerance * d;
    INFO("displacements A " << (zA - z1[2]) / d << " d, B " << (zB - z1[1]) / d << " d, C " << (zC - z1[0]) / d << " d");
    CHECK(zC - z1[0] == Approx(0.13 * d).margin(3.0 * tolerance));
    CHECK(zB - z1[1] == Approx(0.23 * d).margin(3.0 * tolerance));
    CHECK(zA - z1[2] == Approx(0.24 * d).margin(3.0 * tolerance));
    // The five sphere pairs B-C joined the solve after it (the screen had left them out).
    const auto& law = dynamic_cast<const dem::HardContactLaw&>(*e.contactLaw());
    CHECK(law.stats().joined == 5);
    // Moving together on: each step moves all three by F dt / (3 zeta) = 0.2 d, without penetration.
    e.step();
    const std::vector<double> z2 = heights();
    for (int n = 0; n < 3; ++n) CHECK(z1[n] - z2[n] == Approx(0.2 * d).margin(3.0 * tolerance));
    CHECK(e.contactLaw()->largestOverlap().overlap <= tolerance);
}

TEST_CASE("hard contacts: a spatial sort of a pressed stack carries the warm start over, reversed with its pairs",
          "[dem][hard][sort]")
{
    // Four chains along x stacked sphere on sphere on the bottom wall and pressed into it, listed top first:
    // the sort (Morton order, bottom first) reverses every pair. Resting, the warm-started solves need few
    // sweeps; a warm start lost or carried with the wrong sign would need about as many as a cold start.
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate 1; }\nfluid { mu " << viscosity << "; rho 0; }\n"
      << "fibers { model rigid; layout chain; rings 5; ringSpacing 4e-6; sphereDiameter 4e-6; placement {\n";
    for (int k = 3; k >= 0; --k)
        s << "  f" << k << " { centre (0 0 " << zWall + a + k * d * 1.0001 << "); direction (1 0 0); }\n";
    s << "} }\ndomain { min (-1e-4 -1e-4 -5e-5); max (1e-4 1e-4 5e-5); }\n"
      << "contacts { model hard; friction 0.4; sortInterval 0; }\ntime { endTime 0.4; writeInterval 0.4; deltaT auto; }\n"
      << "physics { contacts on; walls on; }\n";
    dem::Engine reference(sceneFromText(s.str())), sorted(sceneFromText(s.str()));
    const auto solves = [](const dem::Engine& e) { return dynamic_cast<const dem::HardContactLaw&>(*e.contactLaw()).stats(); };
    std::vector<long> sweeps[2];
    long coldStart = 0;
    for (int n = 0; n < 30; ++n) {
        if (n == 20) {
            REQUIRE(sorted.sortFibers());
            CHECK(sorted.store().fibers.id == std::vector<long>{3, 2, 1, 0});
        }
        int which = 0;
        for (dem::Engine* e : {&reference, &sorted}) {
            for (auto& f : e->externalForce()) f = Vector3d(0, 0, -1e-4);
            const long before = solves(*e).iterations;
            e->step();
            if (n == 0) coldStart = solves(*e).iterations - before;
            if (n >= 20) sweeps[which].push_back(solves(*e).iterations - before);
            ++which;
        }
    }
    INFO("sweeps of the first (cold) solve " << coldStart);
    REQUIRE(coldStart >= 5); // the warm start matters here
    CHECK(reference.contactStats().touchingPairs == 15);
    CHECK(sorted.contactStats().touchingPairs == 15);
    for (std::size_t n = 0; n < sweeps[0].size(); ++n) {
        INFO("step " << n + 21 << " after the sort: " << sweeps[1][n] << " sweeps, without it " << sweeps[0][n]);
        CHECK(sweeps[1][n] <= sweeps[0][n] + 1);
        CHECK(2 * sweeps[1][n] < coldStart);
    }
}

TEST_CASE("hard contacts: a fiber pulled along a wall rolls below the Coulomb threshold and slides above it",
          "[dem][hard][walls]")
{
    // The chain pressed with F and pulled sideways with T per sphere (testContactScenes has the soft version):
    // friction f at the contact point, a below each centre, spins the fiber about its axis against c_r; the
    // contact point moves at V - a Omega. Rolling needs f = T / (1 + Sp a^2/c_r) <= mu F, so it rolls at
    // V = (T - f)/Sp below T* = mu F (1 + Sp a^2/c_r) = 1.75 mu F and slides at V = (T - mu F)/Sp above.
    // The flow is all but still (1e-9 1/s) so that only the pull drives the fiber; the step is 0.01 s.
    const double F = 1e-6, mu = 0.4;
    const double threshold = mu * F * (1.0 + Sp * a * a / cr);
    for (const double tolerance : {1e-3, 1e-7})
        for (const double ratio : {0.5, 0.97, 1.03, 1.5}) {
            const double T = ratio * threshold;
            dem::Engine e(sceneFromText(wallScene(0.0, 1e-9, "endTime 0.4; writeInterval 0.4; deltaT 0.01;",
                                                  "friction 0.4; tolerance " + number(tolerance) + ";")));
            for (auto& f : e.externalForce()) f = Vector3d(0, T, -F);
            run(e, 10);
            const double y0 = e.store().fibers.centroid[0].y(), t0 = e.time();
            run(e, 20);
            const double V = (e.store().fibers.centroid[0].y() - y0) / (e.time() - t0);
            const double expected = ratio < 1.0 ? (T - T / (1.0 + Sp * a * a / cr)) / Sp : (T - mu * F) / Sp;
            INFO("tolerance " << tolerance << ", T = " << ratio << " T*: V = " << V << " m/s, expected " << expected);
            // The solver's promise: no motion over a step off by more than the tolerance (4 nm at 1e-3 of d,
            // i.e. 4e-7 m/s over 0.01 s, about the slip speed just above the threshold). Converged tightly
            // (1e-7 of d: 4e-11 m/s), the exact law: near the threshold rolling and sliding differ by 3 %.
            CHECK(std::abs(V - expected) * e.deltaT() <= tolerance * d);
            if (tolerance < 1e-6) CHECK(V == Approx(expected).epsilon(1e-5));
            CHECK(worstGap(e, 0.0) <= tolerance * d);
        }
}

TEST_CASE("hard contacts: the convexified friction cone lifts a sliding fiber by dt mu v_slip, the exact law does not",
          "[dem][hard][walls]")
{
    // Anitescu's convex relaxation (frictionCone convex) replaces g + dt v_n >= 0 by g + dt v_n >= dt mu |v_t|
    // at a sliding contact: every step the fiber ends dt mu v_slip above the wall, v_slip = (T - T*)/Sp the
    // slip speed of the contact point (the normal force stays F: the fiber does not move normal to the wall).
    const double F = 1e-6, mu = 0.4, dt = 0.01;
    const double threshold = mu * F * (1.0 + Sp * a * a / cr), T = 1.5 * threshold;
    const double slip = (T - threshold) / Sp;
    for (const char* cone : {"exact", "convex"}) {
        dem::Engine e(sceneFromText(wallScene(0.0, 1e-9, "endTime 0.4; writeInterval 0.4; deltaT 0.01;",
                                              std::string("friction 0.4; frictionCone ") + cone + ";")));
        for (auto& f : e.externalForce()) f = Vector3d(0, T, -F);
        run(e, 20);
        const double lift = dt * mu * slip; // 0.009 sphere diameters
        INFO(cone << ": gap " << e.store().spheres.x[0].z() - a - zWall << " m, convexified lift " << lift << " m");
        if (std::string(cone) == "exact") CHECK(worstGap(e, 0.0) <= 1e-3 * d);
        else CHECK(worstGap(e, lift) <= 1e-3 * lift);
    }
}

TEST_CASE("hard contacts: two fibers crossing in shear, soft Hertz contacts converge to the hard result as E grows",
          "[dem][hard][modulus]")
{
    // Fiber a (z = +1.75 um) overtakes fiber b (z = -1.75 um) in the shear and they pass over each other
    // (testSuspension's encounter). Soft runs step at the contact time scale (euler, auto); the hard run at
    // 0.001 strain per step (rk4), so that neither time error enters the comparison at this level.
    auto encounter = [](const std::string& contacts, const std::string& time) {
        std::ostringstream s;
        s.precision(17);
        s << "flow { type simpleShear; shearRate 10; }\nfluid { mu 1000; rho 0; }\n"
          << "fibers { model rigid; aspectRatio 5.67; placement { a { centre (0 0 1.75e-6); direction (1 0 0.3); }\n"
          << "  b { centre (4.5e-5 0 -1.75e-6); direction (1 0.2 -0.3); } } }\n"
          << "time { endTime 3; writeInterval 3; deltaT auto; " << time << " }\n";
        if (!contacts.empty()) s << "contacts { " << contacts << " }\nphysics { contacts on; }\n";
        dem::Engine e(sceneFromText(s.str()));
        run(e, e.plan().steps);
        const auto& f = e.store().fibers;
        struct Result {
            double gap;
            Vector3d pa, pb;
            double overlap;
        };
        return Result{f.centroid[0].z() - f.centroid[1].z(), f.p[0], f.p[1], e.contactStats().largestOverlap};
    };
    auto distance = [](const auto& x, const auto& y) {
        return std::abs(x.gap - y.gap) / 7e-6 + std::min((x.pa - y.pa).norm(), (x.pa + y.pa).norm()) +
               std::min((x.pb - y.pb).norm(), (x.pb + y.pb).norm());
    };
    const auto free = encounter("", "scheme rk4;");
    const auto hard = encounter("model hard; friction 0.67; tolerance 1e-4;", "scheme rk4; maxStrainPerStep 0.001;");
    std::vector<double> moduli{1e8, 1e9, 1e10, 1e11}, distances;
    std::ostringstream report;
    for (const double E : moduli) {
        // maxOverlap: 4x the overlap these contacts reach (2 % of d at 3 GPa), so dt scales as E^(-2/3).
        const double maxOverlap = std::min(0.5, 0.08 * std::pow(3e9 / E, 2.0 / 3.0));
        const auto soft = encounter("youngsModulus " + number(E) + "; friction 0.67; maxOverlap " + number(maxOverlap) + ";",
                                    "scheme euler;");
        distances.push_back(distance(soft, hard));
        report << "E " << E << ": distance to hard " << distances.back() << ", overlap " << soft.overlap / 3.5e-6 << " d; ";
    }
    INFO(report.str() << "contacts' whole effect " << distance(free, hard) << ", hard overlap " << hard.overlap / 3.5e-6 << " d");
    CHECK(distance(free, hard) > 0.2); // the encounter matters
    // Rate (measured 2026-12-20: 0.0333, 0.0119, 0.00285, 0.000645 for 1e8 .. 1e11 Pa): once the overlap is
    // a few % of d (E >= 1e9 Pa) the distance falls as the overlap, E^(-2/3) (4.6x per decade; measured 4.2
    // and 4.4); at 1e8 Pa (overlap 0.16 d) more slowly. At 1e11 Pa the soft outcome is within 0.1 % of the
    // contacts' whole effect of the hard one.
    CHECK(distances[0] / distances[1] > 2.0);
    for (std::size_t k = 1; k + 1 < distances.size(); ++k) CHECK(distances[k] / distances[k + 1] == Approx(4.6).margin(1.0));
    CHECK(distances.back() < 0.002 * distance(free, hard));
}

namespace {

// A random packing compressed to 30 %: random sequential addition stops near 24 % at aspect ratio 5.67 in
// this box (seeding's error), so a 22 % packing is compressed along the periodic axes x and y in 10 stages:
// the box and the fiber centroids scale by 1.5 % (overlaps up to (1 - s) L/2, 0.12 d), the hard contacts
// push the overlaps out in 3 steps without flow, and the next stage starts from there. Chains (equivalent
// aspect ratio 5.67), so that a placement (centre and direction) reproduces a fiber exactly.
std::string densePacking(const std::string& contacts, double shearRate = 10.0)
{
    constexpr int stages = 10;
    const double scale = std::pow(0.22 / 0.30, 1.0 / (2.0 * stages));
    const Vector3d lo(0, 0, -6e-5), hi(1e-4, 1e-4, 6e-5);
    const std::string fibers = "model rigid; layout chain; aspectRatio 5.67; diameter 7e-6;";
    const auto xy = [](double s) { return Eigen::Matrix3d(Eigen::Vector3d(s, s, 1.0).asDiagonal()); };
    auto box = [&](double s) {
        std::ostringstream b;
        b.precision(17);
        b << "domain { min (" << (xy(s) * lo).transpose() << "); max (" << (xy(s) * hi).transpose() << "); }\n";
        return b.str();
    };
    auto placements = [&](const dem::FiberArrays& f, double s) {
        std::ostringstream p;
        p.precision(17);
        p << "fibers { " << fibers << " placement {\n";
        for (std::size_t n = 0; n < f.size(); ++n)
            p << "  f" << n << " { centre (" << (xy(s) * f.centroid[n]).transpose() << "); direction (" << f.p[n].transpose() << "); }\n";
        p << "} }\n";
        return p.str();
    };
    const std::string still = "flow { type simpleShear; shearRate 1e-9; }\nfluid { mu 1000; rho 0; }\n";
    const std::string relax = "contacts { model hard; maxOverlap 0.5; friction 0; }\n"
                              "time { endTime 1; writeInterval 1; deltaT 1e-3; }\nphysics { contacts on; walls on; periodic on; }\n";
    double size = std::pow(scale, -stages);
    auto engine = std::make_unique<dem::Engine>(sceneFromText(
        still + "fibers { " + fibers + " volumeFraction 0.22; seed 5; }\n" + box(size) +
        "contacts { model hard; }\ntime { endTime 1; writeInterval 1; deltaT 1e-3; }\nphysics { periodic on; walls on; }\n"));
    for (int stage = 0; stage < stages; ++stage) {
        size *= scale;
        engine = std::make_unique<dem::Engine>(sceneFromText(still + placements(engine->store().fibers, scale) + box(size) + relax));
        run(*engine, 3);
    }
    std::ostringstream s;
    s << "flow { type simpleShear; shearRate " << shearRate << "; }\nfluid { mu 1000; rho 0; }\n"
      << placements(engine->store().fibers, 1.0) << box(1.0) << "contacts { model hard; " << contacts << " }\n"
      << "time { endTime 0.1; writeInterval 0.1; deltaT auto; }\nphysics { contacts on; walls on; periodic on; }\n";
    return s.str();
}

// Power of each contact's load on the relative motion of its two sides (velocities of the last solve), W,
// and the part a penetration correction may add: lambda_n max(0, -g)/dt.
struct ContactPower {
    double power = 0.0, correction = 0.0, bound = 0.0;
};
std::vector<ContactPower> contactPowers(const dem::Engine& e)
{
    const auto& law = dynamic_cast<const dem::HardContactLaw&>(*e.contactLaw());
    const auto& U = e.constrainedVelocity();
    std::vector<ContactPower> out;
    const double dt = e.deltaT(), tolerance = e.scene().contacts.tolerance * e.scene().fibers.layout.sphereDiameter;
    for (std::size_t k = 0; k < law.constraints().size(); ++k) {
        const dem::ContactConstraint& c = law.constraints()[k];
        const dem::ContactLoadPair& l = law.loads()[k];
        auto point = [&](int body, const Vector3d& r) {
            return body < 0 ? c.surfaceVelocity : Vector3d(U[body].head<3>() + U[body].tail<3>().cross(r));
        };
        auto spin = [&](int body) { return body < 0 ? Vector3d(Vector3d::Zero()) : Vector3d(U[body].tail<3>()); };
        ContactPower p;
        p.power = l.force.dot(point(c.b, c.rb) - point(c.a, c.ra)) + l.torque.dot(spin(c.b) - spin(c.a));
        const double normal = l.force.dot(c.frame.row(0).transpose());
        p.correction = normal * std::max(0.0, -c.gap) / dt;
        // The solver's convergence bounds each part of a contact's local law by the tolerance over the step: the
        // end gap |g + dt v_n| (normal), the sticking slip dt |v_t| and the rolling dt R |omega_rel|; so the
        // residual power is at most (lambda_n + |lambda_t| + |tau| / R) tolerance / dt.
        const double tangential = (l.force - normal * c.frame.row(0).transpose()).norm();
        p.bound = (std::abs(normal) + tangential + l.torque.norm() / std::max(c.rollingRadius, 1e-300)) * tolerance / dt;
        out.push_back(p);
    }
    return out;
}

} // namespace

TEST_CASE("hard contacts: a 30 % packing sheared by one strain never penetrates beyond the tolerance, and its "
          "contacts do no positive work",
          "[dem][hard][packing]")
{
    dem::Engine e(sceneFromText(densePacking("friction 0.67;")));
    const double d = e.scene().fibers.layout.sphereDiameter, tolerance = e.scene().contacts.tolerance;
    const double fraction =
        static_cast<double>(e.store().fibers.size()) * dem::fiberEnvelopeVolume(e.scene().fibers.layout) / (1e-4 * 1e-4 * 1.2e-4);
    INFO("volume fraction " << fraction << " (" << e.store().fibers.size() << " fibers)");
    REQUIRE(fraction == Approx(0.3).margin(0.01));
    const long steps = std::lround(1.0 / (10.0 * e.deltaT())); // one strain at 10 1/s
    double worst = 0.0, dissipated = 0.0, worstPower = -1.0;
    long loaded = 0;
    for (long n = 0; n < steps; ++n) {
        e.step();
        worst = std::max(worst, e.contactLaw()->largestOverlap().overlap);
        for (const ContactPower& p : contactPowers(e)) {
            // Friction and closing gaps dissipate; only the correction of a penetration (<= tolerance) and the
            // solver's residual may feed power in.
            worstPower = std::max(worstPower, (p.power - p.correction) / std::max(p.bound, 1e-300));
            dissipated -= p.power;
            loaded += p.power != 0.0 ? 1 : 0;
        }
    }
    INFO("largest overlap after the first step " << worst / d << " d over " << steps << " steps; " << loaded
                                                   << " loaded contact-steps, dissipated " << dissipated
                                                   << " W in total; largest (power - correction)/residual bound " << worstPower);
    CHECK(worst <= tolerance * d);
    CHECK(worstPower <= 1.0);
    CHECK(loaded > 1000); // a contact-heavy packing
    CHECK(dissipated > 0.0);
}

TEST_CASE("lubrication: two fibers pushed end to end close their gap as the sphere-sphere squeeze film predicts",
          "[dem][hard][lubrication]")
{
    // Chains of two spheres (a = 2 um) on the x axis, end spheres h0 = 1 um apart (the cutoff 0.25 d), each
    // fiber pushed towards the other with f per sphere. Reynolds' squeeze film between the end spheres,
    // F = 6 pi mu a*^2 w (1/h - 1/h_c) (a* = a/2, w the closing speed), resists; each fiber's drag is N Sp times
    // its speed w/2, so N f = (N Sp/2 + c(h)) w and the gap closes from h0 to h1 in
    //   t = [(N Sp/2 - k/h_c)(h0 - h1) + k ln(h0/h1)] / (N f),  k = 6 pi mu a*^2,
    // twice as long as without lubrication here. The damping is taken at the gap of the step's start (first
    // order in dt): the error halves with the step.
    const double f = 1e-7, N = 2.0, h0 = 1e-6, h1 = 5e-8, hc = 0.25 * d;
    const double k = 6.0 * pi * viscosity * 0.25 * a * a;
    const double analytic = ((N * Sp / 2.0 - k / hc) * (h0 - h1) + k * std::log(h0 / h1)) / (N * f);
    const double dry = N * Sp / 2.0 * (h0 - h1) / (N * f);
    auto closing = [&](double dt, bool lubrication) {
        std::ostringstream s;
        s.precision(17);
        s << "flow { type simpleShear; shearRate 1e-9; }\nfluid { mu " << viscosity << "; rho 0; }\n"
          << "fibers { model rigid; layout chain; rings 2; ringSpacing 4e-6; sphereDiameter 4e-6; placement {\n"
          << "  a { centre (" << -(4e-6 + h0 / 2) << " 0 0); direction (1 0 0); }\n"
          << "  b { centre (" << 4e-6 + h0 / 2 << " 0 0); direction (1 0 0); } } }\n"
          << "contacts { model hard; friction 0; }\n"
          << (lubrication ? "interactions { lubrication on; cutoff 0.25; minGap 0.005; }\n" : "")
          << "time { endTime 2; writeInterval 2; deltaT " << dt << "; }\nphysics { contacts on; }\n";
        dem::Engine e(sceneFromText(s.str()));
        for (int n = 0; n < 4; ++n) e.externalForce()[n] = Vector3d(n < 2 ? f : -f, 0, 0);
        auto gap = [&] { return e.store().spheres.x[2].x() - e.store().spheres.x[1].x() - d; };
        double previous = gap(), t = 0.0;
        while (gap() > h1 && e.time() < 2.0) {
            previous = gap();
            t = e.time();
            e.step();
        }
        return t + dt * (previous - h1) / (previous - gap()); // the crossing, interpolated
    };
    const double coarse = closing(2e-3, true), fine = closing(1e-3, true), dryRun = closing(1e-3, false);
    INFO("closing time " << coarse << " s (dt 2 ms), " << fine << " s (1 ms), analytic " << analytic << " s; without "
                         << "lubrication " << dryRun << " s, analytic " << dry << " s");
    CHECK(dryRun == Approx(dry).epsilon(1e-6)); // no lubrication, no other interaction before contact
    CHECK(analytic > 1.8 * dry);
    CHECK(fine == Approx(analytic).epsilon(5e-3));
    // First order: halving the step halves the error (within 20 %).
    CHECK((coarse - analytic) / (fine - analytic) == Approx(2.0).epsilon(0.2));
}

TEST_CASE("hard contacts: two fibers pushed towards each other through the periodic boundary stop at contact",
          "[dem][hard][periodic]")
{
    // Chains along x at the two x faces of a periodic box (100 um): a (centre x = 7 um) pushed -x, b (centre
    // x = 93 um) pushed +x; their end spheres meet through the boundary (x = 0 = 100 um), 2 um apart at first.
    const double f = 1e-6, L = 1e-4;
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate 1e-9; }\nfluid { mu 1000; rho 0; }\n"
      << "fibers { model rigid; layout chain; rings 3; ringSpacing 4e-6; sphereDiameter 4e-6; placement {\n"
      << "  a { centre (7e-6 0 0); direction (1 0 0); }  b { centre (93e-6 0 0); direction (1 0 0); } } }\n"
      << "domain { min (0 -5e-5 -5e-5); max (" << L << " 5e-5 5e-5); }\n"
      << "contacts { model hard; friction 0.5; }\n"
      << "time { endTime 0.1; writeInterval 0.1; deltaT 0.005; }\nphysics { contacts on; periodic on; }\n";
    dem::Engine e(sceneFromText(s.str()));
    for (int k = 0; k < 6; ++k) e.externalForce()[k] = Vector3d(k < 3 ? -f : f, 0, 0);
    run(e, 20);
    const auto& x = e.store().spheres.x;
    // a's first sphere and b's last, through the boundary (minimum image along x).
    double gap = x[0].x() - x[5].x() + L - d;
    gap -= L * std::round(gap / L);
    INFO("gap through the boundary " << gap / d << " d");
    CHECK(std::abs(gap) <= 1e-3 * d);
    CHECK(e.contactStats().touchingPairs == 1);
    // At rest, each fiber holding the other's push: the contact force is 3 f on each, equal and opposite.
    CHECK(e.contactForce()[0].x() == Approx(3.0 * f).epsilon(1e-6));
    CHECK(e.contactForce()[5].x() == Approx(-3.0 * f).epsilon(1e-6));
    for (const auto& U : e.constrainedVelocity()) CHECK(U.head<3>().norm() * e.deltaT() <= 1e-3 * d);
}

TEST_CASE("hard contacts: a fiber pressed into the nozzle's cone wall rests on it and is not lost", "[dem][hard][foam]")
{
    // The default nozzle (foam-cases/nozzle, converged): a chain lying on the cone's wall generator at
    // z = 1.2 mm (radius 0.2 mm + (z - 0.6 mm) tan 30 deg there), 2 um off the wall, pressed outwards along the
    // wall normal with F per sphere, 1e3 x the drag of the slow flow near the wall. The mesh wall is faceted: the
    // chain rests at a sphere radius from the facets, within the tolerance, and carries F per sphere.
    TempDir tmp("demHardCone");
    const fs::path dir = tmp / "nozzle";
    convergedCase("nozzle", dir);
    const double a30 = pi / 6.0, zc = 1.2e-3, rw = 0.2e-3 + (zc - 0.6e-3) * std::tan(a30);
    const double ac = 10e-6, F = 1e-3;
    const Vector3d outward(std::cos(a30), 0.0, -std::sin(a30)), along(std::sin(a30), 0.0, std::cos(a30));
    const Vector3d centre = Vector3d(rw, 0.0, zc) - outward * (ac + 2e-6);
    std::ostringstream s;
    s.precision(17);
    s << "flow { type foam; }\nfluid { mu 1000; rho 0; }\n"
      << "fibers { model rigid; layout chain; rings 4; ringSpacing 20e-6; sphereDiameter 20e-6; centre ("
      << centre.transpose() << "); direction (" << along.transpose() << "); }\n"
      << "contacts { model hard; friction 0.5; }\n"
      << "time { endTime 0.01; writeInterval 0.01; deltaT 1e-4; scheme midpoint; }\nphysics { walls on; lostTolerance 0; }\n";
    writeScene(dir, s.str());
    dem::Engine e(dem::readScene(dir));
    for (auto& f : e.externalForce()) f = F * outward;
    run(e, 50);
    const auto& field = *e.scene().flow.foam();
    double worst = 0.0;
    for (const Vector3d& x : e.store().spheres.x) worst = std::max(worst, std::abs(field.wall().closest(x).distance - ac));
    const auto c = e.fiberContactFields();
    INFO("largest |distance to the wall - a| " << worst / (2 * ac) << " d; wall force " << c.wallForce[0] << " N vs " << 4 * F);
    CHECK(worst <= 1e-3 * 2.0 * ac);
    CHECK(e.store().fibers.size() == 1);
    CHECK(c.wallForce[0] == Approx(4.0 * F).epsilon(2e-2)); // the flow's drag on the fiber, < 1 % of F, shares the load
    CHECK(e.contactStats().wallContacts == 4);
}

namespace {

// Every array that later steps read, compared exactly.
void requireSameRun(const dem::Engine& one, const dem::Engine& other)
{
    CHECK(one.stepIndex() == other.stepIndex());
    CHECK(one.store().spheres.x == other.store().spheres.x);
    CHECK(one.store().fibers.centroid == other.store().fibers.centroid);
    CHECK(one.store().fibers.contactEvents == other.store().fibers.contactEvents);
    CHECK(one.store().fibers.maxContactForce == other.store().fibers.maxContactForce);
    CHECK(one.contactForce() == other.contactForce());
    CHECK(one.contactTorque() == other.contactTorque());
    CHECK(one.constrainedVelocity() == other.constrainedVelocity());
}

std::string denseCell(const std::string& contacts)
{
    static const std::string base = densePacking("friction 0.67;");
    std::string s = base;
    s.replace(s.find("friction 0.67;"), 14, contacts);
    return s;
}

} // namespace

TEST_CASE("hard contacts: a run continues bit for bit from a checkpoint (warm start included) and gives the same "
          "result at one and two threads",
          "[dem][hard][restart][threads]")
{
    const dem::SceneParams scene = sceneFromText(denseCell("friction 0.67; rollingFriction 0.05;"));
    dem::Engine whole(scene);
    for (int n = 0; n < 24; ++n) whole.step();
    REQUIRE(whole.contactStats().touchingPairs > 100);
    SECTION("restart: saved after 12 steps, loaded into a new engine")
    {
        TempDir dir("demHardRestart");
        dem::Engine first(scene);
        for (int n = 0; n < 12; ++n) first.step();
        dem::StateWriter out;
        first.saveState(out);
        out.save(dir / "checkpoint");
        dem::Engine resumed(scene);
        resumed.loadState(dem::StateReader(dir / "checkpoint"));
        for (int n = 12; n < 24; ++n) resumed.step();
        requireSameRun(whole, resumed);
        // The solver statistics continue too (the warm start is part of what makes the sweeps the same).
        const auto& law = dynamic_cast<const dem::HardContactLaw&>(*resumed.contactLaw());
        const auto& reference = dynamic_cast<const dem::HardContactLaw&>(*whole.contactLaw());
        CHECK(law.stats().solves == reference.stats().solves);
        CHECK(law.stats().iterations == reference.stats().iterations);
    }
    SECTION("two threads")
    {
        // (The solver's parallel sweeps need more constraints than this cell has: testConstraintSolver.cpp.)
        dem::setThreadCount(2);
        dem::Engine two(scene);
        for (int n = 0; n < 24; ++n) two.step();
        dem::setThreadCount(1);
        requireSameRun(whole, two);
    }
}

TEST_CASE("hard contacts: the step comes from the flow, and a step the solver cannot converge stops the run naming "
          "the step, the fibers, the residual and the entry",
          "[dem][hard][timestep][errors]")
{
    dem::Engine e(sceneFromText(denseCell("friction 0.67;")));
    // 0.01 strain at 10 1/s; the constraints are listed but bound nothing.
    CHECK(e.deltaT() == Approx(1e-3).epsilon(1e-12));
    CHECK(e.plan().governing == "flow");
    bool listed = false;
    for (const auto& l : e.plan().limits)
        if (l.term == "contacts (hard constraints)") listed = !l.bounds && l.treatment == "constraints";
    CHECK(listed);
    // One sweep cannot solve a dense packing to 1e-6 d, even in 16 parts of the step.
    dem::Engine capped(sceneFromText(denseCell("friction 0.67; maxIterations 1; tolerance 1e-6;")));
    try {
        run(capped, 5);
        FAIL("the run went on");
    } catch (const dem::NumericalError& err) {
        CHECK_THAT(err.what(), Contains("step 1") && Contains("contacts (hard constraints)") && Contains("did not converge") &&
                                   Contains("residual") && Contains("with fiber") && Contains("contacts/maxIterations"));
    }
}

TEST_CASE("hard contacts: bad contact entries are refused naming the file and the entry", "[dem][hard][scene][errors]")
{
    const std::string good = wallScene(0.0, 1.0, "endTime 0.1; writeInterval 0.1; deltaT auto;");
    CHECK_NOTHROW(sceneFromText(good));
    const std::vector<std::pair<std::pair<std::string, std::string>, std::vector<std::string>>> table = {
        {{"model hard;", "model stiff;"}, {"contacts/model", "stiff", "hertzMindlin, hard"}},
        {{"model hard;", "model hard; tolerance 0;"}, {"contacts/tolerance", "more than 0 and less than 0.5"}},
        {{"model hard;", "model hard; tolerance 0.5;"}, {"contacts/tolerance", "less than 0.5"}},
        {{"model hard;", "model hard; maxIterations 0;"}, {"contacts/maxIterations", "1 to 1e8"}},
        {{"model hard;", "model hard; maxIterations 2.5;"}, {"contacts/maxIterations", "whole number"}},
        {{"model hard;", "model hard; youngsModulus 1e9;"}, {"contacts/youngsModulus", "not used by contacts/model hard"}},
        {{"model hard;", "model hard; frictionCone round;"}, {"contacts/frictionCone", "exact, convex"}},
        {{"model hard;", "model hard; maxOverlap 1e-4;"}, {"contacts/maxOverlap", "must exceed contacts/tolerance"}},
        {{"model rigid;", "model elastic; rotationalDrag on;"}, {"contacts/model", "rigid fibers", "hertzMindlin"}},
        {{"layout chain;", "layout chain; inertia on;"}, {"contacts/model", "inertia", "hertzMindlin"}},
        {{"physics { walls on; }", "physics { walls on; }\ninteractions { lubrication on; }"},
         {"interactions/lubrication", "physics/contacts on"}},
    };
    for (const auto& [edit, pieces] : table) {
        std::string text = good;
        REQUIRE(text.find(edit.first) != std::string::npos);
        text.replace(text.find(edit.first), edit.first.size(), edit.second);
        INFO("replacing '" << edit.first << "' by '" << edit.second << "'");
        try {
            sceneFromText(text);
            FAIL("accepted");
        } catch (const fnz::InputError& err) {
            CHECK_THAT(err.what(), Contains("fiberCloudProperties"));
            for (const std::string& piece : pieces) CHECK_THAT(err.what(), Contains(piece));
        }
    }
    // A soft scene rejects the hard entries the same way.
    std::string soft = good;
    soft.replace(soft.find("model hard;"), 11, "tolerance 1e-3;");
    CHECK_THROWS_WITH(sceneFromText(soft), Contains("contacts/tolerance") && Contains("not used by contacts/model hertzMindlin"));
}

TEST_CASE("hard contacts: a step redone in parts moves the fibers by their motion only (no periodic wrap inside a step)",
          "[dem][hard][periodic][substeps]")
{
    // A solver capped at a few sweeps redoes many steps of the dense packing in parts; fibers straddling
    // the periodic faces are moved back into the box only between steps, so no sphere jumps by a box length
    // within one (which the watchdog would stop as runaway motion, and which shifted the restored positions
    // against their lists before).
    dem::Engine e(sceneFromText(denseCell("friction 0.3; maxIterations 30; sortInterval 0;"))); // sphere by sphere
    double worst = 0.0;
    for (int n = 0; n < 300; ++n) {
        const std::vector<Vector3d> before = e.store().spheres.x;
        REQUIRE_NOTHROW(e.step());
        // Displacement in the step, to the nearest periodic image (the wrap between steps moves fibers by whole
        // box lengths); the step itself moves spheres by ~0.01 strain x 60 um.
        for (std::size_t k = 0; k < before.size(); ++k)
            worst = std::max(worst, e.scene().domain.minimumImage(e.store().spheres.x[k] - before[k]).norm());
    }
    INFO("steps in parts " << e.contactStats().substeppedSteps << ", largest " << e.contactStats().largestParts << " parts");
    CHECK(e.contactStats().substeppedSteps >= 5);
    CHECK(worst < 0.25 * d);
}

TEST_CASE("mesh wall: a sphere past the open end of the wall is outside the domain, not inside the wall",
          "[dem][hard][walls]")
{
    // An open tube of radius R along z in [0, L] (the capillary ending at the outlet), triangles facing out
    // of the fluid. A sphere through the tube's side is beyond the wall (negative distance); one past the
    // outlet's rim, slightly outside R, is at its distance from the rim (it stopped the default nozzle as a
    // 1.7-diameter "penetration" before).
    const double R = 2e-4, L = 4e-4, r = 7e-6;
    constexpr int sides = 48;
    fnz::mesh::WallTriangles t;
    for (int ring = 0; ring < 2; ++ring)
        for (int k = 0; k < sides; ++k) {
            const double phi = 2.0 * pi * k / sides;
            t.points.emplace_back(R * std::cos(phi), R * std::sin(phi), ring * L);
        }
    for (int k = 0; k < sides; ++k) {
        const int a = k, b = (k + 1) % sides, c = sides + k, e = sides + (k + 1) % sides;
        // (b - a) x (c - a) points outward (away from the axis).
        t.triangles.push_back({a, b, c});
        t.triangles.push_back({b, e, c});
        t.face.push_back(k);
        t.face.push_back(k);
    }
    const fnz::mesh::WallSurface surface(t);
    dem::Domain domain;
    dem::ContactCandidates candidates(domain, 0.4 * 2.0 * r, false, 0, false, &surface);
    const double mid = pi / sides; // the middle of a facet
    const auto at = [&](double rho, double z) { return Vector3d(rho * std::cos(mid), rho * std::sin(mid), z); };
    const std::vector<Vector3d> x{at(R + 0.5 * r, 0.5 * L),          // through the side, centre beyond it
                                  Vector3d(R + 0.2 * r, 0, -0.8 * r), // past the rim at z = 0 (a vertex), outside R
                                  at(R - 0.5 * r, 0.5 * L)};          // inside, touching the side
    const std::vector<double> radius(3, r);
    const std::vector<int> fiber{0, 1, 2};
    candidates.rebuild(x, radius, fiber, {});
    std::vector<double> distance(3, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t w = 0; w < candidates.wallSphere().size(); ++w) {
        const int k = candidates.wallSphere()[w];
        double dist = 0.0;
        candidates.wallPlane(w, x[static_cast<std::size_t>(k)], {}, dist);
        distance[static_cast<std::size_t>(k)] = dist;
    }
    const double chord = R * std::cos(pi / sides); // the facets' distance from the axis
    CHECK(distance[0] == Approx(chord - (R + 0.5 * r)).margin(1e-3 * r));
    CHECK(distance[1] == Approx(std::hypot(0.2 * r, 0.8 * r)).margin(1e-3 * r));
    CHECK(distance[2] == Approx(chord - (R - 0.5 * r)).margin(1e-3 * r));
}

TEST_CASE("lubrication: a sheared cell with walls keeps every contact and wall within the tolerance", "[dem][hard][lubrication]")
{
    // Dampers are appended after the contacts and walls; a contact built in a slot that held a damper the
    // step before must not inherit its damping (it would be solved as a damper, not as a constraint: a fiber
    // then sank into the wall by ~0.005 d per step).
    dem::Engine e(sceneFromText(cell(0.2, "friction 0.3;", "endTime 0.05; writeInterval 0.05; deltaT auto;") +
                                "interactions { lubrication on; cutoff 0.25; minGap 0.005; }\n"));
    run(e, 50);
    const auto& law = dynamic_cast<const dem::HardContactLaw&>(*e.contactLaw());
    INFO("largest penetration " << law.stats().largestPenetration / (2.0 * e.store().spheres.radius[0]) << " d, wall contacts "
                                << e.contactStats().wallContacts);
    CHECK(law.stats().largestPenetration <= 1.05e-3 * 2.0 * e.store().spheres.radius[0]);
}
