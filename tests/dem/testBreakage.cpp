// A fiber held aligned in uniaxial extension: the drag tension profile (derived in the test) breaks the
// middle bond when it first exceeds the tensile strength; broken bonds never re-form. The bent flag of a
// broken fiber judges its pieces, not the gap between them.
#include "DemTestSupport.h"
#include "SceneBuilder.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

using namespace fnz::dem;

namespace {

// Spheres at z_k on the extension axis feel f_k = c rate(t) z_k (they barely move: the fiber is stiff
// and centred); the tension across the plane z = 0 holds the spheres above it: T = c rate(t) sum_{z_k>0} z_k,
// shared by the m axial bonds that cross it. With rate(t) = rate t/rampTime, sigma = T/(m A) reaches the
// strength at t_b = rampTime sigma_c m A / (c rate sum z_k).
struct Pull {
    std::string layout;
    int rings;
    int spheresPerRing;
};

std::string pullScene(const Pull& p, double strength, double dt)
{
    std::ostringstream s;
    s.precision(17);
    s << "flow { type uniaxialExtension; extensionRate 100; rampTime 1; }\nfluid { mu 1000; rho 0; }\n"
      << "fibers { model elastic; layout " << p.layout << "; rings " << p.rings << "; ringSpacing 3.5e-6;"
      << " sphereDiameter 3.5e-6; " << (p.layout == "hexagon" ? "ringRadius 1.75e-6;" : "")
      << " direction (0 0 1); bonds { tensileStrength " << strength << "; shearStrength 0; } }\n"
      << "time { endTime 1; writeInterval 1; deltaT " << dt << "; scheme bdf2; }\n";
    return s.str();
}

} // namespace

TEST_CASE("drag tension breaks the middle of a fiber in extension when it exceeds the strength", "[dem][breakage]")
{
    for (const Pull& p : {Pull{"chain", 12, 1}, Pull{"hexagon", 8, 6}}) {
        const double s = 3.5e-6, a = 1.75e-6, rate = 100.0, dt = 1e-4;
        const double c = 3.0 * std::numbers::pi * 1000.0 * 2.0 * a;
        double sumZ = 0.0; // over the spheres above the mid-plane (rings are symmetric about it)
        for (int i = 0; i < p.rings; ++i) sumZ += std::max(0.0, (i - 0.5 * (p.rings - 1)) * s) * p.spheresPerRing;
        const double A = std::numbers::pi * a * a;
        const double strength = 0.5 * c * rate * sumZ / (p.spheresPerRing * A); // reached at t = 0.5 s
        const double tBreak = strength * p.spheresPerRing * A / (c * rate * sumZ);

        Engine e(fnz::test::sceneFromText(pullScene(p, strength, dt)));
        double firstBreak = -1.0;
        std::vector<int> broken;
        while (e.time() < 0.6 && firstBreak < 0.0) {
            e.step();
            for (std::size_t b = 0; b < e.store().bonds.size(); ++b)
                if (e.store().bonds.broken[b]) broken.push_back(static_cast<int>(b));
            if (!broken.empty()) firstBreak = e.time();
        }
        INFO(p.layout << ": expected break at " << tBreak << " s, first break at " << firstBreak << " s");
        // The check runs at the end of each step on the converged state: the break lands in the step
        // that crosses t_b. The axial stretch of E = 230 GPa bonds (strain ~1e-4 at the strength, so
        // the z_k grow by 1e-4) shifts it by ~1e-4 t_b; one step is 2e-4 t_b.
        CHECK(firstBreak >= tBreak - 1e-4 * tBreak);
        CHECK(firstBreak <= tBreak + dt + 1e-4 * tBreak);
        // Where: only the axial bonds across the mid-plane, all of them at once.
        REQUIRE(broken.size() == static_cast<std::size_t>(p.spheresPerRing));
        for (int b : broken) {
            const auto& st = e.store();
            const double zi = st.spheres.x[st.bonds.i[b]].z(), zj = st.spheres.x[st.bonds.j[b]].z();
            CHECK(zi * zj < 0.0);
        }
        CHECK(e.store().fibers.state[0] & fiberBroken);

        // Broken bonds never re-form: run on, the halves separate and the bond stays broken.
        for (int n = 0; n < 100; ++n) e.step();
        for (int b : broken) CHECK(e.store().bonds.broken[b] == 1);
    }
}

TEST_CASE("a broken fiber is flagged bent only when one of its pieces bends", "[dem][breakage]")
{
    // A 12-sphere elastic chain along z; its store copied and posed by hand: the flags come from positions
    // and bond states alone (updateFiberObservables), checked against the geometry set here.
    Engine e(fnz::test::sceneFromText(pullScene(Pull{"chain", 12, 1}, 1e9, 1e-4)));
    const double s = 3.5e-6, tolerance = 0.01;
    ParticleStore store = e.store();
    REQUIRE(store.bonds.size() == 11);
    auto place = [&](const std::vector<Eigen::Vector3d>& x) {
        for (int k = 0; k < 12; ++k) store.spheres.x[k] = x[static_cast<std::size_t>(k)];
        updateFiberObservables(store, tolerance);
        return store.fibers.state[0];
    };
    // Two straight pieces of 6 spheres at a right angle (an L), joined only through the bond between
    // spheres 5 and 6.
    std::vector<Eigen::Vector3d> ell(12);
    for (int k = 0; k < 6; ++k) ell[k] = Eigen::Vector3d(0, 0, k * s);
    for (int k = 6; k < 12; ++k) ell[k] = Eigen::Vector3d((k - 5) * s, 0, 5 * s);
    int broken = -1;
    for (std::size_t b = 0; b < store.bonds.size(); ++b)
        if (std::min(store.bonds.i[b], store.bonds.j[b]) == 5 && std::max(store.bonds.i[b], store.bonds.j[b]) == 6) broken = int(b);
    REQUIRE(broken >= 0);
    // Intact, the L is one bent fiber.
    CHECK(place(ell) == fiberBent);
    // Broken there, it is two straight pieces: broken, not bent.
    store.bonds.broken[static_cast<std::size_t>(broken)] = 1;
    CHECK(place(ell) == fiberBroken);
    // A piece bent by twice the tolerance of its length (its middle sphere off its end-to-end line): bent.
    std::vector<Eigen::Vector3d> kinked = ell;
    kinked[2].x() += 2.0 * tolerance * 5 * s;
    CHECK(place(kinked) == (fiberBroken | fiberBent));
    // Half the tolerance: not.
    kinked[2].x() = ell[2].x() + 0.5 * tolerance * 5 * s;
    CHECK(place(kinked) == fiberBroken);
}
