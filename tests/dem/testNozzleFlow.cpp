// flow/type foam against Hagen-Poiseuille in the converged pipe case, and sphere-wall contacts against
// the pipe's triangulated wall (Hertz plane contact; the cylinder within the facet sag), and the isotropy
// of random seeding in a thin slab of the mesh.
#include "NozzleTestSupport.h"
#include "DemTestSupport.h"
#include "MeshCases.h"
#include "PolyMesh.h"
#include "ContactCandidates.h"
#include "HertzMindlinLaw.h"
#include "Engine.h"
#include "FoamFlow.h"
#include "SceneParams.h"
#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <numbers>
#include <random>
#include <sstream>

namespace {

using Eigen::Vector3d;
using fnz::test::pipeCase;
using fnz::test::pipeFlowRate;
using fnz::test::pipeRadius;
using fnz::test::writeScene;
namespace fs = std::filesystem;

// The wall triangle whose centroid is nearest height z (m): a corner, its outward unit normal (from its
// corners) and its centroid.
struct Facet {
    Vector3d corner, outward, centroid;
};
Facet facetNear(const fnz::mesh::WallTriangles& wt, double z)
{
    const auto centroidOf = [&](std::size_t t) {
        return Vector3d((wt.points[wt.triangles[t][0]] + wt.points[wt.triangles[t][1]] + wt.points[wt.triangles[t][2]]) / 3.0);
    };
    std::size_t pick = 0;
    for (std::size_t t = 0; t < wt.triangles.size(); ++t)
        if (std::abs(centroidOf(t).z() - z) < std::abs(centroidOf(pick).z() - z)) pick = t;
    const auto& tri = wt.triangles[pick];
    const Vector3d p0 = wt.points[tri[0]], p1 = wt.points[tri[1]], p2 = wt.points[tri[2]];
    return {p0, (p1 - p0).cross(p2 - p0).normalized(), centroidOf(pick)};
}

} // namespace

TEST_CASE("a fiber on the axis of Poiseuille flow moves with the centreline speed 2Q/(pi R^2)", "[dem][foam]")
{
    fnz::test::TempDir tmp("demFoamAxis");
    const fs::path dir = pipeCase(tmp);
    writeScene(dir, R"(
flow { type foam; }
fluid { mu 1000; rho 0; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 20e-6; centre (0 0 1.5e-3); direction (0 0 1); }
time { endTime 0.01; writeInterval 0.01; deltaT auto; scheme midpoint; maxStrainPerStep 0.05; }
)");
    fnz::dem::Engine engine(fnz::dem::readScene(dir));
    const Vector3d start = engine.store().fibers.centroid[0];
    while (engine.stepIndex() < engine.plan().steps) engine.step();
    const double speed = -(engine.store().fibers.centroid[0].z() - start.z()) / engine.time();
    const double centreline = 2.0 * pipeFlowRate / (std::numbers::pi * pipeRadius * pipeRadius);
    // nozzleSummary measures the sampled capillary centreline 0.27 % below 2Q/(pi R^2) (mesh/README.md,
    // 0.3 % sampler error on this mesh); the fiber's spheres all sit on the axis of the developed flow, so
    // the fiber moves at that speed: 1 % both ways is three times the measured error.
    CHECK(speed / centreline == Approx(1.0).margin(0.01));
    // On the axis the flow has no transverse component and no spin: the fiber stays on the axis, aligned.
    CHECK(std::hypot(engine.store().fibers.centroid[0].x(), engine.store().fibers.centroid[0].y()) < 1e-3 * pipeRadius);
    CHECK(std::abs(engine.store().fibers.p[0].z()) > 1.0 - 1e-9);
    // The auto step respects the flow-crossing limit of the sampled field.
    bool crossing = false;
    for (const auto& l : engine.plan().limits) crossing = crossing || l.term.find("flow crossing") != std::string::npos;
    CHECK(crossing);
}

TEST_CASE("a sphere pressed against the cylindrical mesh wall gets the Hertz force of a plane contact", "[dem][foam][walls]")
{
    fnz::test::TempDir tmp("demFoamWall");
    const fs::path dir = pipeCase(tmp);
    const fnz::dem::FoamField field(fnz::dem::FoamFlowSettings{dir});
    const double E = 1e9, nu = 0.3, a = 10e-6;
    fnz::dem::ContactSettings settings;
    settings.fiber = {E, nu, 0.5, 0.67, 0.0};
    settings.wall = settings.fiber;
    settings.maxOverlap = 0.5; // the law stops beyond it; this test presses 0.1 d and more
    settings.skin = 0.2;
    fnz::dem::ContactCandidates candidates(fnz::dem::Domain{}, settings.skin * 2.0 * a, false, 0, false, &field.wall());
    fnz::dem::HertzMindlinLaw law(settings);
    // Hertz sphere-plane (the plane is rigid in the pair's E*: 1/E* = 2 (1 - nu^2)/E for two bodies of the
    // same material, the wall's material being the fiber's here): F = 4/3 E* sqrt(a) delta^1.5.
    const double Estar = E / (2.0 * (1.0 - nu * nu));
    auto hertz = [&](double delta) { return 4.0 / 3.0 * Estar * std::sqrt(a) * std::pow(delta, 1.5); };
    auto force = [&](const Vector3d& x) {
        std::vector<Vector3d> xs{x}, v{Vector3d::Zero()}, w{Vector3d::Zero()}, F(1), T(1);
        std::vector<double> r{a}, m{1e-12};
        std::vector<int> fiber{0};
        std::vector<long> id{0};
        law.beforeRebuild(candidates);
        candidates.rebuild(xs, r, fiber, {});
        law.afterRebuild(candidates);
        fnz::dem::ContactInputs in;
        in.x = xs;
        in.radius = r;
        in.fiber = fiber;
        in.fiberId = id;
        in.v = v;
        in.omega = w;
        in.mass = m;
        in.dt = 1e-6;
        law.evaluate(candidates, in, nullptr, F, T);
        return F[0];
    };
    const double delta = 2e-6;

    // 1. Against one facet: the sphere on the inward normal of a wall triangle's centroid (the triangle's
    //    plane computed here from its corners), half-way along the pipe.
    const fnz::mesh::WallTriangles& wt = field.wall().triangles();
    const auto [p0, outward, centroid] = facetNear(wt, 1e-3); // half-way along the pipe
    const Vector3d onFacet = force(centroid - outward * (a - delta));
    // The kernel's only force at rest is the elastic Hertz force (no damping, no tangential spring yet).
    CHECK(onFacet.norm() == Approx(hertz(delta)).epsilon(1e-9));
    CHECK((onFacet.normalized() + outward).norm() < 1e-9); // pushes into the fluid

    // 2. Against the cylinder: the sphere overlaps the circle r = R by delta at the facet's angle; the facets
    //    are chords, inside the circle by at most the sag s = R (1 - cos(pi/n)) (n wall points on a ring),
    //    so the facet overlap is between delta and delta + s.
    int ring = 0;
    for (const Vector3d& p : wt.points) ring += std::abs(p.z() - p0.z()) < 1e-9 ? 1 : 0;
    REQUIRE(ring >= 8);
    const double sag = pipeRadius * (1.0 - std::cos(std::numbers::pi / ring));
    const Vector3d radial = Vector3d(centroid.x(), centroid.y(), 0.0).normalized();
    const Vector3d x = radial * (pipeRadius - a + delta) + Vector3d(0.0, 0.0, centroid.z());
    const double onCylinder = force(x).norm();
    CHECK(onCylinder >= hertz(delta) * (1.0 - 1e-9));
    CHECK(onCylinder <= hertz(delta + sag) * (1.0 + 1e-9));
}

TEST_CASE("a sphere gliding along the mesh wall keeps the lists; one approaching it makes them stale", "[dem][foam][walls]")
{
    // A sphere on the inward normal through a wall facet's centroid, a gap of 3 skins from the facet's plane
    // (no wall candidate), glides along the pipe (axially uniform mesh: the facets at that angle are one
    // plane) 10 times its wall budget of 2.5 skins: its distance is queried again and the lists stay valid.
    // Then it approaches the wall: not stale while the gap stays above half a skin (the budget's
    // guarantee), stale once the sphere has moved past it.
    fnz::test::TempDir tmp("demFoamWallGlide");
    const fs::path dir = pipeCase(tmp);
    const fnz::dem::FoamField field(fnz::dem::FoamFlowSettings{dir});
    const double a = 10e-6, skin = 8e-6;
    fnz::dem::ContactCandidates candidates(fnz::dem::Domain{}, skin, false, 0, false, &field.wall());
    const Facet f = facetNear(field.wall().triangles(), 0.5e-3);
    const Vector3d outward = f.outward;
    REQUIRE(std::abs(outward.z()) < 1e-9); // a facet of the cylinder
    const auto atGap = [&](double gap, double z) {
        Vector3d x = f.centroid - outward * (a + gap);
        x.z() = z;
        return x;
    };
    std::vector<Vector3d> x{atGap(3.0 * skin, 0.5e-3)};
    const std::vector<double> r{a};
    const std::vector<int> fiber{0};
    candidates.rebuild(x, r, fiber, {});
    REQUIRE(candidates.wallSphere().empty());
    const double budget = 2.5 * skin, glide = 10.0 * budget;
    const int steps = 100;
    for (int k = 1; k <= steps; ++k) {
        // Carried by a flow along the wall (its own motion affine: no pair term).
        const std::vector<Vector3d> u{Vector3d(0.0, 0.0, glide / steps / 1e-3)};
        candidates.advanceAffine(u, {}, 1e-3);
        x[0] = atGap(3.0 * skin, 0.5e-3 + glide * k / steps);
        INFO("glide step " << k);
        REQUIRE_FALSE(candidates.stale(x));
    }
    // The approach, from new lists at the glide's end (a query there), recorded as the flow's motion too,
    // so that only the wall budget can stale the lists.
    const double z = x[0].z();
    fnz::dem::ContactCandidates approach(fnz::dem::Domain{}, skin, false, 0, false, &field.wall());
    approach.rebuild(x, r, fiber, {});
    const auto moveTo = [&](const Vector3d& to) {
        const std::vector<Vector3d> u{(to - x[0]) / 1e-3};
        approach.advanceAffine(u, {}, 1e-3);
        x[0] = to;
    };
    moveTo(atGap(0.55 * skin, z)); // moved 2.45 skins toward the wall since the query
    CHECK_FALSE(approach.stale(x));
    moveTo(atGap(0.45 * skin, z)); // 2.55 skins: past the budget, and within a skin of the wall
    CHECK(approach.stale(x));
}

TEST_CASE("random seeding in a slab about one fiber length thick is isotropic", "[dem][foam][seeding]")
{
    fnz::test::TempDir tmp("demFoamSeedIso");
    const fs::path dir = pipeCase(tmp);
    // 600 chain fibers 40 um long (d = 5 um) in a slab 50 um (1.25 lengths) thick, 7.5 % by volume: dilute,
    // so the packing itself does not order them. The fiber length is a fifth of the bore radius, so the wall
    // barely restricts radial orientations (an independent Monte Carlo of the geometric exclusion, spheres
    // inside R - 1.01 a, gives A_zz 0.342 and A_xx = A_yy 0.329); the old test of every sphere against the
    // slab gave A_zz 0.25 in the same estimate.
    constexpr long count = 600;
    writeScene(dir, R"(
flow { type foam; }
fluid { mu 1000; rho 0; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 5e-6; count 600; seeding random; seed 7;
         region (1e-3 1.05e-3); }
time { endTime 0.01; writeInterval 0.01; deltaT auto; scheme midpoint; maxStrainPerStep 0.05; }
)");
    const fnz::dem::Engine engine(fnz::dem::readScene(dir));
    const auto& p = engine.store().fibers.p;
    REQUIRE(static_cast<long>(p.size()) == count);
    Vector3d diagonal = Vector3d::Zero();
    for (const Vector3d& q : p) diagonal += q.cwiseProduct(q);
    diagonal /= static_cast<double>(count);
    // For isotropic p each p_i^2 has mean 1/3 and standard deviation sqrt(1/5 - 1/9) = sqrt(4/45): four
    // standard errors of the mean of N fibers (0.049) hold the sampling error and the wall's 0.009.
    const double tolerance = 4.0 * std::sqrt(4.0 / 45.0) / std::sqrt(static_cast<double>(count));
    for (int i = 0; i < 3; ++i) CHECK(diagonal[i] == Approx(1.0 / 3.0).margin(tolerance));
    CHECK(diagonal.sum() == Approx(1.0).margin(1e-12));
}

TEST_CASE("fluid/viscosity transportModel: the drag takes the melt's viscosity at the sampled shear rate of "
          "power-law pipe flow", "[dem][foam][viscosity]")
{
    // The pipe mesh with the developed flow of a power-law fluid (index p, stress K gammaDot^p) written into
    // it: u_z(r) = -Uc (1 - (r/R)^((p+1)/p)), gammaDot(r) = Uc (p+1)/p r^(1/p) / R^((p+1)/p) (Bird, Armstrong
    // & Hassager, Dynamics of Polymeric Liquids, vol. 1, 1987). The melt is CrossPowerLaw with nuInf 0 and
    // (m gammaDot)^n >> 1, which is that power-law fluid with p = 1 - n (it shear-thins: viscosity 12x
    // lower at r = 0.9 R than at 0.3 R). The drag coefficient of each sphere, Sp = 3 pi mu d at Re = 0, is
    // compared with the melt's viscosity at the analytic shear rate of its radius, on the pipe's mesh (6
    // radial cells) and on one twice as fine: the difference is the sampled gradient's, and it shrinks.
    fnz::test::TempDir tmp("demPowerLawPipe");
    const double rho = 1200.0, nu0 = 0.8333333333, m = 10.0, n = 0.7, p = 1.0 - n;
    const double R = pipeRadius, Uc = pipeFlowRate / (std::numbers::pi * R * R) * (3.0 * p + 1.0) / (p + 1.0);
    auto gammaDot = [&](double r) { return Uc * (p + 1.0) / p * std::pow(r, 1.0 / p) / std::pow(R, (p + 1.0) / p); };
    auto velocity = [&](const Vector3d& x) {
        const double r = std::min(std::hypot(x.x(), x.y()), R);
        return Vector3d(0.0, 0.0, -Uc * (1.0 - std::pow(r / R, (p + 1.0) / p)));
    };
    const double d = 8e-6;
    const std::vector<double> radii{0.3, 0.5, 0.7, 0.9};
    std::ostringstream placement;
    for (std::size_t i = 0; i < radii.size(); ++i) {
        const double angle = 2.0 * static_cast<double>(i);
        placement << "f" << i << " { centre (" << radii[i] * R * std::cos(angle) << " " << radii[i] * R * std::sin(angle)
                  << " 1e-3); direction (0 0 1); } ";
    }
    const std::string fibers = "fibers { model rigid; layout chain; rings 3; ringSpacing " + std::to_string(d) +
                               "; sphereDiameter " + std::to_string(d) + "; placement { " + placement.str() + "} }\n";
    const std::string rest = "time { endTime 0.001; writeInterval 0.001; deltaT 1e-4; scheme midpoint; }\n";
    const std::string flow = "flow { type foam; time \"0.5\"; }\n";
    // Relative error of the drag's viscosity at each placed radius, on the pipe meshed with `refine` times
    // the cells across.
    auto errors = [&](int refine) {
        const fs::path dir = tmp / ("pipe" + std::to_string(refine));
        fnz::test::convergedCase("pipe", dir);
        if (refine > 1) {
            const std::string dict = (dir / "system/nozzleDict").string();
            fnz::test::runIn(dir, "foamDictionary -entry mesh/coreCells -set " + std::to_string(10 * refine) + " " + dict +
                                      " && foamDictionary -entry mesh/radialCells -set " + std::to_string(6 * refine) +
                                      " " + dict + " && " + (fnz::test::binDir() / "nozzleMesh").string() + " && blockMesh");
        }
        const fnz::mesh::PolyMesh mesh = fnz::mesh::readPolyMesh(dir);
        std::vector<Vector3d> internal;
        for (const Vector3d& c : mesh.cellCentres()) internal.push_back(velocity(c));
        std::vector<fnz::test::PatchValues> patches;
        for (const fnz::mesh::Patch& patch : mesh.patches()) {
            fnz::test::PatchValues values{patch.name, "fixedValue", {}};
            for (int f = patch.start; f < patch.start + patch.size; ++f) values.values.push_back(velocity(mesh.faceCentres()[f]));
            patches.push_back(values);
        }
        fnz::test::writeVectorField(dir / "0.5" / "U", "U", internal, patches);
        fnz::test::writeText(dir / "constant" / "transportProperties",
                             "transportModel CrossPowerLaw;\nrho [1 -3 0 0 0 0 0] 1200;\nCrossPowerLawCoeffs\n{\n"
                             "    nu0 [0 2 -1 0 0 0 0] 0.8333333333;\n    nuInf [0 2 -1 0 0 0 0] 0;\n"
                             "    m [0 0 1 0 0 0 0] 10;\n    n [0 0 0 0 0 0 0] 0.7;\n}\n");
        writeScene(dir, flow + "fluid { viscosity transportModel; rho 0; }\n" + fibers + rest);
        const fnz::dem::Engine engine(fnz::dem::readScene(dir));
        REQUIRE(engine.scene().fluid.melt);
        CHECK(engine.scene().fluid.mu == Approx(rho * nu0).epsilon(1e-12)); // the zero-shear scale
        const auto& s = engine.store().spheres;
        std::vector<double> worst(radii.size(), 0.0), mu(radii.size(), 0.0);
        for (std::size_t k = 0; k < s.size(); ++k) {
            const double r = std::hypot(s.x[k].x(), s.x[k].y());
            const double expected = rho * nu0 / (1.0 + std::pow(m * gammaDot(r), n));
            const std::size_t i = static_cast<std::size_t>(s.fiber[k]);
            mu[i] = engine.dragCoefficient()[k] / (3.0 * std::numbers::pi * d);
            worst[i] = std::max(worst[i], std::abs(mu[i] / expected - 1.0));
        }
        CHECK(mu.front() / mu.back() > 10.0); // the test sees the shear thinning, not a constant
        return worst;
    };
    const std::vector<double> coarse = errors(1), fine = errors(2);
    for (std::size_t i = 0; i < radii.size(); ++i) {
        INFO("r/R " << radii[i] << ": viscosity error " << coarse[i] << " (6 radial cells), " << fine[i] << " (12)");
        // Measured at r/R 0.3, 0.5, 0.7, 0.9: 8.9, 4.7, 1.0, 0.19 % on 6 radial cells (gammaDot ~ r^3.3 curves
        // over a cell; the interpolated gradient overestimates it, so mu comes out low), 2.4, 1.0, 0.16, 0.20 %
        // on 12: second order (4x) where the curvature dominates; near the wall, where the melt is thinnest
        // and the fibers meet it, 0.2 % on either mesh.
        CHECK(fine[i] < 0.03);
        if (radii[i] <= 0.7) CHECK(fine[i] < 0.6 * coarse[i]);
        if (radii[i] >= 0.9) CHECK(coarse[i] < 0.01);
    }

    // The choice is named and checked: no fluid/mu beside it, and only with a flow case to read it from.
    const fs::path dir = tmp / "pipe1";
    writeScene(dir, flow + "fluid { viscosity transportModel; mu 1000; rho 0; }\n" + fibers + rest);
    CHECK_THROWS_WITH(fnz::dem::readScene(dir), Catch::Contains("fluid/mu") && Catch::Contains("transportProperties"));
    CHECK_THROWS_WITH(fnz::test::sceneFromText("flow { type simpleShear; shearRate 1; }\nfluid { viscosity transportModel; "
                                               "rho 0; }\nfibers { model rigid; aspectRatio 5; direction (1 0 0); }\n" + rest),
                      Catch::Contains("fluid/viscosity") && Catch::Contains("not foam"));
}

TEST_CASE("fiber-wall loads per wall face: a fiber pressed on the pipe wall and carried along it by the flow",
          "[dem][foam][walls]")
{
    // A two-sphere fiber along z lies on a facet of the pipe wall, each sphere pushed into it by F along the
    // facet's normal. Inertialess and frictionless, nothing else pushes radially (the flow is axial), so the
    // wall carries 2 F at every step, no tangential load, and the fiber slides with the flow: over a window
    // the faces' normal impulse is 2 F t and their wear integral (F_n times sliding speed) 2 F times the
    // fiber's axial travel. F L is 10x the shear's torque on the fiber (mu gammaDot L^3 at the wall), which
    // would tilt it off the wall. Both contact laws: hard (the solved fiber velocity slides) and Hertz-Mindlin
    // (the spheres' velocities).
    fnz::test::TempDir tmp("demWallLoads");
    const fs::path dir = pipeCase(tmp);
    const fnz::dem::FoamField field(fnz::dem::FoamFlowSettings{dir});
    const Facet facet = facetNear(field.wall().triangles(), 1.2e-3);
    const Vector3d outward = facet.outward;
    const double d = 8e-6, a = 0.5 * d, F = 1e-3;
    const Vector3d start = facet.centroid - outward * (a * 1.01);
    auto sum = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); };
    // The fiber on the facet, run to endTime with `contacts` (the contacts sub-dictionary's entries), pushed by F.
    auto pressedFiber = [&](double endTime, const std::string& contacts) {
        std::ostringstream s;
        s.precision(17);
        s << "flow { type foam; }\nfluid { mu 1000; rho 0; }\n"
          << "fibers { model rigid; layout chain; rings 2; ringSpacing " << d << "; sphereDiameter " << d << "; centre ("
          << start.x() << " " << start.y() << " " << start.z() << "); direction (0 0 1); }\n"
          << "time { endTime " << endTime << "; writeInterval " << endTime
          << "; deltaT auto; scheme midpoint; maxStrainPerStep 0.01; }\n"
          << "physics { contacts off; walls on; }\ncontacts { " << contacts << " }\n";
        writeScene(dir, s.str());
        auto engine = std::make_unique<fnz::dem::Engine>(fnz::dem::readScene(dir));
        for (auto& f : engine->externalForce()) f = F * outward;
        return engine;
    };
    for (const std::string law : {"hard", "hertzMindlin"}) {
        const auto run = pressedFiber(0.02, "model " + law + "; friction 0;" + (law == "hard" ? "" : " youngsModulus 1e11;"));
        fnz::dem::Engine& engine = *run;
        const long settle = engine.plan().steps / 4;
        double normal0 = 0.0, tangential0 = 0.0, wear0 = 0.0, time0 = 0.0, z0 = 0.0, t0 = 0.0;
        while (engine.stepIndex() < engine.plan().steps) {
            if (engine.stepIndex() == settle) {
                const fnz::dem::WallLoadTally& w = engine.wallLoads();
                normal0 = sum(w.normalImpulse), tangential0 = sum(w.tangentialImpulse), wear0 = sum(w.wear);
                time0 = sum(w.contactTime), z0 = engine.store().fibers.centroid[0].z(), t0 = engine.time();
            }
            engine.step();
        }
        const fnz::dem::WallLoadTally& w = engine.wallLoads();
        REQUIRE(w.face.size() == static_cast<std::size_t>(field.mesh().patches()[static_cast<std::size_t>(
                                     field.mesh().findPatch("wall") >= 0 ? field.mesh().findPatch("wall") : 0)].size));
        const double window = engine.time() - t0, travel = std::abs(engine.store().fibers.centroid[0].z() - z0);
        INFO(law << ": window " << window << " s, travel " << travel << " m, normal impulse " << sum(w.normalImpulse) - normal0
                 << " N s, wear " << sum(w.wear) - wear0 << " J");
        REQUIRE(travel > 2.0 * d); // the fiber did slide along the wall
        CHECK((sum(w.normalImpulse) - normal0) / (2.0 * F * window) == Approx(1.0).margin(1e-3));
        CHECK((sum(w.tangentialImpulse) - tangential0) < 1e-9 * (sum(w.normalImpulse) - normal0));
        CHECK((sum(w.contactTime) - time0) / (2.0 * window) == Approx(1.0).margin(1e-9)); // both spheres touching
        CHECK((sum(w.wear) - wear0) / (2.0 * F * travel) == Approx(1.0).margin(0.01));
        Vector3d total = Vector3d::Zero();
        for (const Vector3d& impulse : w.impulse) total += impulse;
        CHECK(total.dot(outward) / sum(w.normalImpulse) == Approx(1.0).margin(1e-3)); // pressed along the facet normal
    }

    // With friction 0.5 (hard contacts) the same fiber sticks: the flow's drag on it, Sp sum_k u(x_k) (half
    // of mu F), is what the wall holds: the net tangential force on the wall. (The summed magnitudes are
    // larger: the shear's torque on the fiber is held by a couple of opposite tangential loads.) It creeps
    // by the solver's tolerance, no more.
    const auto stuck = pressedFiber(0.005, "model hard; friction 0.5;");
    fnz::dem::Engine& engine = *stuck;
    for (int n = 0; n < 5; ++n) engine.step();
    const fnz::dem::WallLoadTally& w0 = engine.wallLoads();
    const double tangential0 = sum(w0.tangentialImpulse), wear0 = sum(w0.wear), t0 = engine.time();
    const std::vector<Vector3d> w0Impulse = w0.impulse;
    const Vector3d x0 = engine.store().fibers.centroid[0];
    Vector3d drag = Vector3d::Zero();
    for (std::size_t k = 0; k < 2; ++k)
        drag += 3.0 * std::numbers::pi * 1000.0 * d * field.sampler().sample(engine.store().spheres.x[k]).u;
    while (engine.stepIndex() < engine.plan().steps) engine.step();
    const fnz::dem::WallLoadTally& w = engine.wallLoads();
    const double window = engine.time() - t0;
    Vector3d held = Vector3d::Zero();
    for (std::size_t e = 0; e < w.impulse.size(); ++e) held += w.impulse[e] - w0Impulse[e];
    held = (held - held.dot(outward) * outward) / window;
    const double travel = (engine.store().fibers.centroid[0] - x0).norm();
    INFO("stuck: travel " << travel << " m, net tangential load " << held.transpose() << " N, drag " << drag.transpose()
                          << " N, summed magnitudes " << (sum(w.tangentialImpulse) - tangential0) / window << " N");
    CHECK(travel < 0.1 * d);
    CHECK((held - drag).norm() / drag.norm() < 0.02);
    CHECK((sum(w.wear) - wear0) <= 1.05 * 2.0 * F * travel); // at most the normal load times the creep
}

TEST_CASE("lists go stale for a sphere come near the mesh wall, not for one gliding along it", "[dem][foam][walls][neighbors]")
{
    // A sphere 1.5 skins off a wall facet (no wall candidate) moves 1.2 skins: towards the wall (now within
    // the skin of it: stale by the wall) or along the pipe (still 1.5 skins off: stale by its motion, 2 e >
    // the skin, and by nothing else).
    fnz::test::TempDir tmp("demFoamStaleWall");
    const fs::path dir = pipeCase(tmp);
    const fnz::dem::FoamField field(fnz::dem::FoamFlowSettings{dir});
    const double a = 10e-6, skin = 4e-6;
    const Facet f = facetNear(field.wall().triangles(), 1e-3);
    const std::vector<Vector3d> x{f.centroid - f.outward * (a + 1.5 * skin)};
    const std::vector<double> r{a};
    const std::vector<int> fiber{0};
    for (const auto& [move, cause] : {std::pair{Vector3d(1.2 * skin * f.outward), fnz::dem::StaleCause::meshWall},
                                      std::pair{Vector3d(0.0, 0.0, 1.2 * skin), fnz::dem::StaleCause::motion}}) {
        fnz::dem::ContactCandidates candidates(fnz::dem::Domain{}, skin, false, 0, false, &field.wall());
        candidates.rebuild(x, r, fiber, {});
        REQUIRE(candidates.wallSphere().empty());
        INFO("move " << move.transpose());
        CHECK(!candidates.staleAfter(x, std::vector<Vector3d>{0.4 * move}, {}, {})); // 2 e = 0.96 skin
        CHECK(candidates.staleAfter(x, std::vector<Vector3d>{move}, {}, {}));
        CHECK(candidates.staleCause() == cause);
    }
}

TEST_CASE("in the pipe's sampled Poiseuille flow the contact lists miss no touching pair", "[dem][foam][neighbors]")
{
    // 200 pairs of spheres (a = 5 um, skin 2 um) between r = 0.12 and 0.19 mm (shear rates near the wall's),
    // each pair's second sphere just outside the cutoff in a random direction, move with the sampled flow
    // (the mesh's non-linear interpolant) plus a random jitter of 0.5 % of the skin per step, 0.01 strain
    // per step at the field's largest |L|. At every step every touching pair (brute force) must be listed;
    // the lists are rebuilt only when stale() says so.
    fnz::test::TempDir tmp("demFoamListsPoiseuille");
    const fs::path dir = pipeCase(tmp);
    const fnz::dem::FoamField field(fnz::dem::FoamFlowSettings{dir});
    const double a = 5e-6, skin = 2e-6, G = field.maxGradient(), H = field.maxShrinkRate(), dt = 0.01 / G;
    INFO("largest |L| " << G << " 1/s, largest shrink rate " << H << " 1/s");
    // Hagen-Poiseuille: gammaDot_wall = 4 Q/(pi R^3), shrink rate half of it; the interpolant's corners may
    // exceed it a little.
    const double wall = 4.0 * pipeFlowRate / (std::numbers::pi * std::pow(pipeRadius, 3));
    CHECK(G >= wall);
    CHECK(G <= 1.5 * wall);
    CHECK(H / G == Approx(0.5).margin(0.05));
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::vector<Vector3d> x;
    const auto randomDirection = [&] {
        const double cz = 2.0 * u01(rng) - 1.0, phi = 2.0 * std::numbers::pi * u01(rng), s = std::sqrt(1.0 - cz * cz);
        return Vector3d(s * std::cos(phi), s * std::sin(phi), cz);
    };
    for (int k = 0; k < 200; ++k) {
        const double r = 0.12e-3 + 0.07e-3 * u01(rng), phi = 2.0 * std::numbers::pi * u01(rng);
        const Vector3d p(r * std::cos(phi), r * std::sin(phi), 0.6e-3 + 0.4e-3 * u01(rng));
        x.push_back(p);
        x.push_back(p + (2.0 * a + skin) * 1.001 * randomDirection());
    }
    const std::vector<double> radius(x.size(), a);
    std::vector<int> fiber(x.size());
    std::iota(fiber.begin(), fiber.end(), 0);
    fnz::dem::ContactCandidates c(fnz::dem::Domain{}, skin, true, 0, false, &field.wall());
    c.rebuild(x, radius, fiber, {});
    const auto listed = [&](int i, int j) {
        const fnz::dem::PairList& p = c.pairs();
        for (int e = p.incidentStart[i]; e < p.incidentStart[i + 1]; ++e)
            if (std::minmax(p.i[p.incident[e]], p.j[p.incident[e]]) == std::minmax(i, j)) return true;
        return false;
    };
    long builds = 1, touching = 0;
    const int steps = 300;
    for (int step = 0; step < steps; ++step) {
        if (c.stale(x)) {
            c.rebuild(x, radius, fiber, {});
            ++builds;
        }
        for (std::size_t i = 0; i < x.size(); ++i)
            for (std::size_t j = i + 1; j < x.size(); ++j)
                if ((x[j] - x[i]).norm() < 2.0 * a) {
                    ++touching;
                    INFO("step " << step << ", pair " << i << " " << j);
                    REQUIRE(listed(int(i), int(j)));
                }
        std::vector<Vector3d> flow(x.size());
        for (std::size_t k = 0; k < x.size(); ++k) {
            const fnz::mesh::FlowSampler::Sample s = field.sampler().sample(x[k]);
            REQUIRE(s.inside);
            flow[k] = s.u;
        }
        c.advanceAffine(flow, {G * dt, H * dt}, dt);
        for (std::size_t k = 0; k < x.size(); ++k) x[k] += dt * flow[k] + 0.005 * skin * randomDirection();
    }
    INFO(builds << " builds in " << steps << " steps, " << touching << " touching pair-steps");
    CHECK(touching > 100);
    // The distance bound lasts until h (2 a + skin) = skin less the jitter's share: h = 1/6 at 0.005 a step,
    // 33 steps without jitter (measured: 11 builds). The displacement bound alone, g (2 a)/(1 - g) = skin,
    // would last 17 steps: 18 builds.
    CHECK(builds <= 13);
}
