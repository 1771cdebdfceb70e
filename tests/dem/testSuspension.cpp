// Suspension machinery: the Verlet neighbour list against brute force (periodic and not), random
// seeding (count, no overlap, reproducibility, isotropy, the packing error), whole fibers across periodic
// boundaries, contacts through them, fibers inserted and removed mid-run without disturbing the others
// (contact histories follow their spheres), the same results for any thread count, and the approach to
// the hard-contact limit as the contact modulus grows; spatial sorting (Morton order, the fibers' state and
// contact histories carried over).
#include "DemTestSupport.h"
#include "Engine.h"
#include "Flow.h"
#include "InputError.h"
#include "ContactCandidates.h"
#include "NeighborList.h"
#include "Parallel.h"
#include "Seeding.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

using Catch::Contains;
using namespace fnz::test;
using Eigen::Vector3d;

namespace {

// One step dt of simple shear v_x = gammaDot z moving the spheres exactly with the flow (no motion relative
// to it), recorded in the lists' affine tracking with its strains (|L| = gammaDot, shrink rate gammaDot/2).
void shearAffinely(fnz::dem::ContactCandidates& c, std::vector<Vector3d>& x, double gammaDot, double dt)
{
    std::vector<Vector3d> flow(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) flow[k] = Vector3d(gammaDot * x[k].z(), 0, 0);
    c.advanceAffine(flow, {gammaDot * dt, 0.5 * gammaDot * dt}, dt);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] += dt * flow[k];
}

std::string suspension(double volumeFraction, unsigned seed, const Vector3d& box, const std::string& extra = "",
                       const std::string& time = "endTime 0.01; writeInterval 0.01; deltaT auto;")
{
    std::ostringstream s;
    s.precision(17);
    s << "flow { type simpleShear; shearRate 10; }\nfluid { mu 1000; rho 0; }\n"
      << "fibers { model rigid; aspectRatio 5.67; volumeFraction " << volumeFraction << "; seed " << seed << "; }\n"
      << "domain { min (0 0 " << -box.z() / 2 << "); max (" << box.x() << " " << box.y() << " " << box.z() / 2 << "); }\n"
      << "contacts { youngsModulus 1e9; maxOverlap 0.2; }\n"
      << "time { " << time << " }\nphysics { contacts on; walls on; periodic on; }\n"
      << extra;
    return s.str();
}

} // namespace

TEST_CASE("the neighbour list finds every pair within the cutoff, with its periodic image", "[dem][neighbors]")
{
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const bool periodic : {false, true}) {
        fnz::dem::Domain d;
        d.box = true;
        d.lo = Vector3d(0, 0, -1e-5);
        d.hi = Vector3d(3e-5, 2.2e-5, 1e-5);
        d.periodic = periodic;
        const std::size_t n = 900;
        std::vector<Vector3d> x(n);
        std::vector<double> radius(n);
        std::vector<int> fiber(n);
        for (std::size_t k = 0; k < n; ++k) {
            // Unwrapped coordinates up to half a box outside (fibers straddle the faces).
            x[k] = Vector3d(d.lo.x() + (1.5 * u(rng) - 0.25) * 3e-5, d.lo.y() + (1.5 * u(rng) - 0.25) * 2.2e-5,
                            d.lo.z() + u(rng) * 2e-5);
            radius[k] = 1e-6 * (0.5 + u(rng));
            fiber[k] = static_cast<int>(k / 3);
        }
        const double skin = 0.4e-6;
        fnz::dem::NeighborList list(d, skin);
        list.build(x, radius, fiber);
        const fnz::dem::PairList& p = list.pairs();
        std::map<std::pair<int, int>, Vector3d> expected;
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j) {
                if (fiber[i] == fiber[j]) continue;
                const Vector3d dij = d.minimumImage(x[j] - x[i]);
                if (dij.norm() < radius[i] + radius[j] + skin) expected[{int(i), int(j)}] = dij;
            }
        INFO((periodic ? "periodic" : "bounded") << ": " << p.size() << " pairs, brute force " << expected.size());
        REQUIRE(p.size() == expected.size());
        CHECK(p.shift.size() == (periodic ? p.size() : 0)); // lattice vectors only where there are images
        for (std::size_t k = 0; k < p.size(); ++k) {
            const auto it = expected.find({p.i[k], p.j[k]});
            REQUIRE(it != expected.end());
            CHECK((x[p.j[k]] - x[p.i[k]] + p.shiftOf(k) - it->second).norm() < 1e-18);
            if (k > 0) CHECK(fnz::dem::PairList::key(p.i[k - 1], p.j[k - 1]) < fnz::dem::PairList::key(p.i[k], p.j[k]));
        }
        // Every pair is listed under both of its spheres.
        for (std::size_t s = 0; s < n; ++s)
            for (int e = p.incidentStart[s]; e < p.incidentStart[s + 1]; ++e)
                CHECK((p.i[p.incident[e]] == int(s) || p.j[p.incident[e]] == int(s)));
        CHECK(p.incident.size() == 2 * p.size());
        // The cell scratch freed (before output) and built again: the same pairs from fresh scratch, and the
        // memory count keeps the scratch a build needs.
        const std::vector<int> pi = p.i, pj = p.j;
        const std::size_t counted = list.memoryBytes();
        list.releaseScratch();
        CHECK(list.memoryBytes() == counted);
        for (Vector3d& xk : x) xk.x() += 1e-9; // moved a little: a rebuild from new positions
        list.build(x, radius, fiber);
        CHECK(list.pairs().i == pi);
        CHECK(list.pairs().j == pj);
    }
}

TEST_CASE("seeding: the target fraction without overlaps, reproducible from the seed", "[dem][seeding]")
{
    const Vector3d box(1.2e-4, 1.2e-4, 1.2e-4);
    const fnz::dem::Engine a(sceneFromText(suspension(0.1158, 7, box)));
    const auto& s = a.store();
    const fnz::dem::FiberLayout& l = a.scene().fibers.layout;
    const double target = 0.1158 * box.prod() / fnz::dem::fiberEnvelopeVolume(l);
    CHECK(std::abs(double(s.fibers.size()) - target) <= 0.5);
    CHECK(a.seeding().volumeFraction == Approx(double(s.fibers.size()) * fnz::dem::fiberEnvelopeVolume(l) / box.prod()));
    // No two spheres of different fibers closer than a contact distance (periodic images included),
    // every sphere between the walls.
    const double d = l.sphereDiameter;
    double closest = 1.0;
    for (std::size_t i = 0; i < s.spheres.size(); ++i) {
        CHECK(s.spheres.x[i].z() - 0.5 * d >= -box.z() / 2);
        CHECK(s.spheres.x[i].z() + 0.5 * d <= box.z() / 2);
        for (std::size_t j = i + 1; j < s.spheres.size(); ++j)
            if (s.spheres.fiber[i] != s.spheres.fiber[j])
                closest = std::min(closest, a.scene().domain.minimumImage(s.spheres.x[j] - s.spheres.x[i]).norm());
    }
    CHECK(closest >= d);
    // The same seed gives the same suspension; another seed another one.
    const fnz::dem::Engine b(sceneFromText(suspension(0.1158, 7, box)));
    const fnz::dem::Engine c(sceneFromText(suspension(0.1158, 8, box)));
    CHECK(b.store().spheres.x == s.spheres.x);
    CHECK(c.store().spheres.x != s.spheres.x);
}

TEST_CASE("seeding: isotropic orientations, 20 % reachable, a clear error when the fraction cannot be packed", "[dem][seeding]")
{
    // Fibers farther than half a length from the z faces are not constrained by them: their <pp> is I/3
    // within 4.5 standard errors (SE of a diagonal component sqrt(4/45/N), off-diagonal sqrt(1/15/N)).
    const Vector3d box(2e-4, 2e-4, 4e-4);
    const fnz::dem::Engine e(sceneFromText(suspension(0.2, 11, box)));
    const auto& f = e.store().fibers;
    const double half = 0.5 * e.scene().fibers.layout.length();
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    int n = 0;
    for (std::size_t k = 0; k < f.size(); ++k)
        if (std::abs(f.centroid[k].z()) < box.z() / 2 - half) {
            A += f.p[k] * f.p[k].transpose();
            ++n;
        }
    A /= n;
    INFO(n << " fibers, A = " << A);
    CHECK(e.seeding().volumeFraction == Approx(0.2).epsilon(2e-3));
    REQUIRE(n > 1000);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            CHECK(std::abs(A(i, j) - (i == j ? 1.0 / 3.0 : 0.0)) < 4.5 * std::sqrt((i == j ? 4.0 / 45.0 : 1.0 / 15.0) / n));
    try {
        const fnz::dem::Engine dense(sceneFromText(suspension(0.55, 1, Vector3d(1e-4, 1e-4, 1e-4))));
        FAIL("packed 55 %");
    } catch (const fnz::InputError& err) {
        CHECK_THAT(err.what(), Contains("fibers/volumeFraction") && Contains("0.55") && Contains("could not be packed") &&
                                   Contains("volume fraction 0."));
    }
}

TEST_CASE("fibers crossing a periodic boundary stay whole and touch through it", "[dem][periodic]")
{
    // Two parallel chains along y, 1 % of d overlapping across the face x = 0, against the same pair in the
    // middle of the box: the same contact forces.
    auto scene = [](double xa, double xb, double za = 0.0) {
        std::ostringstream s;
        s.precision(17);
        s << "flow { type simpleShear; shearRate 1; }\nfluid { mu 1000; rho 0; }\n"
          << "fibers { model rigid; layout chain; rings 4; ringSpacing 4e-6; sphereDiameter 4e-6;\n"
          << "  placement { a { centre (" << xa << " 3e-5 " << za << "); direction (0 1 0); } b { centre (" << xb
          << " 3e-5 0); direction (0 1 0); } } }\n"
          << "domain { min (0 0 -3e-5); max (6e-5 6e-5 3e-5); }\n"
          << "contacts { sortInterval 0; }\n" // the comparison is sphere by sphere, in placement order
          << "time { endTime 1; writeInterval 1; deltaT auto; }\nphysics { contacts on; periodic on; }\n";
        return s.str();
    };
    const double gap = 4e-6 * 0.99;
    fnz::dem::Engine across(sceneFromText(scene(6e-5 - gap / 2, gap / 2)));
    fnz::dem::Engine inside(sceneFromText(scene(3e-5 - gap / 2, 3e-5 + gap / 2)));
    across.step();
    inside.step();
    REQUIRE(inside.contactStats().touchingPairs == 4);
    CHECK(across.contactStats().touchingPairs == 4);
    for (std::size_t k = 0; k < 8; ++k) CHECK((across.contactForce()[k] - inside.contactForce()[k]).norm() < 1e-12 * inside.contactForce()[k].norm());

    // A fiber carried across x = Lx by the shear (at z = 20 um, 20 um/s) comes back whole at x = 0.
    fnz::dem::Engine drift(sceneFromText(scene(5.5e-5, 2.5e-5, 2e-5)));
    bool wrapped = false;
    double worst = 0.0; // largest change of a neighbour distance along the fiber, m
    for (long n = 0; n < drift.plan().steps; ++n) { // 1 s: 20 um
        drift.step();
        const auto& s = drift.store().spheres;
        for (int k = 0; k + 1 < 4; ++k) worst = std::max(worst, std::abs((s.x[k + 1] - s.x[k]).norm() - 4e-6));
        wrapped = wrapped || drift.store().fibers.centroid[0].x() < 3e-5;
    }
    CHECK(wrapped);
    CHECK(worst < 1e-15);
}

TEST_CASE("fibers inserted and removed mid-run leave the others and their contact histories untouched", "[dem][store]")
{
    // A and B are pressed across each other while the shear slides them (a tangential spring with history);
    // C stays far away. Removing C (listed first, so A and B are renumbered) or inserting it later must give
    // A and B exactly the motion of a run without C.
    auto scene = [](bool withC) {
        std::ostringstream s;
        s << "flow { type simpleShear; shearRate 10; }\nfluid { mu 1000; rho 0; }\n"
          << "fibers { model rigid; layout chain; rings 5; ringSpacing 4e-6; sphereDiameter 4e-6; placement {\n"
          << (withC ? "  c { centre (0 0 1e-4); direction (1 0 0); }\n" : "")
          << "  a { centre (0 0 2.001e-6); direction (1 0 0); }\n  b { centre (0 0 -2.001e-6); direction (0 1 0); } } }\n"
          << "contacts { friction 0.5; sortInterval 0; }\n" // compared sphere by sphere, in placement order
          << "time { endTime 0.05; writeInterval 0.05; deltaT auto; }\nphysics { contacts on; }\n";
        return s.str();
    };
    auto press = [](fnz::dem::Engine& e, int a, int b) {
        const auto& f = e.store().fibers;
        for (auto& F : e.externalForce()) F.setZero();
        for (int k = 0; k < 5; ++k) {
            e.externalForce()[f.firstSphere[a] + k] = Vector3d(0, 0, -2e-7);
            e.externalForce()[f.firstSphere[b] + k] = Vector3d(0, 0, 2e-7);
        }
    };
    fnz::dem::Engine reference(sceneFromText(scene(false)));
    fnz::dem::Engine removed(sceneFromText(scene(true)));
    fnz::dem::Engine inserted(sceneFromText(scene(false)));
    press(reference, 0, 1);
    press(removed, 1, 2);
    press(inserted, 0, 1);
    const long steps = reference.plan().steps, half = steps / 2;
    long touching = 0;
    for (long n = 0; n < steps; ++n) {
        if (n == half) {
            removed.removeFibers({0});
            press(removed, 0, 1);
            const int c = inserted.insertFiber(Vector3d(0, 0, 1e-4), Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), Vector3d::UnitX()));
            CHECK(c == 2);
            inserted.externalForce()[inserted.store().fibers.firstSphere[c]].setZero();
            touching += reference.contactStats().touchingPairs;
        }
        reference.step();
        removed.step();
        inserted.step();
    }
    REQUIRE(touching > 0); // the history mattered at the moment of the change
    CHECK(removed.store().fibers.id == std::vector<long>{1, 2});
    CHECK(inserted.store().fibers.id == std::vector<long>{0, 1, 2});
    for (int k = 0; k < 10; ++k) {
        CHECK(removed.store().spheres.x[k] == reference.store().spheres.x[k]);
        CHECK(inserted.store().spheres.x[k] == reference.store().spheres.x[k]);
    }
}

TEST_CASE("the spatial order is the Morton order of the points' bounding box", "[dem][store][sort]")
{
    // Points on a 4 x 4 x 4 lattice of cubes (shuffled): Morton order visits x fastest within each 2 x 2 x 2
    // block, the blocks in the same order. The expected keys interleave the lattice bits by a loop,
    // independently of the bit tricks of spatialOrder.
    std::vector<Vector3d> points;
    std::vector<std::array<int, 3>> cell;
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) cell.push_back({x, y, z});
    std::mt19937 rng(3);
    std::shuffle(cell.begin(), cell.end(), rng);
    for (const auto& c : cell) points.emplace_back(1e-5 * c[0], 1e-5 * c[1] - 1e-4, 1e-5 * c[2] + 2e-5);
    auto key = [](const std::array<int, 3>& c) {
        long k = 0;
        for (int bit = 0; bit < 2; ++bit)
            for (int a = 0; a < 3; ++a) k |= long((c[a] >> bit) & 1) << (3 * bit + a);
        return k;
    };
    const std::vector<int> order = fnz::dem::spatialOrder(points);
    REQUIRE(order.size() == 64);
    for (std::size_t n = 0; n < order.size(); ++n) CHECK(key(cell[order[n]]) == long(n));
    // The grid is cubic: points spread along z alone are in z order, whatever tiny differences in x and y.
    const std::vector<Vector3d> column{Vector3d(1e-12, 0, 3e-5), Vector3d(0, 0, 1e-5), Vector3d(2e-12, 1e-12, 0), Vector3d(0, 0, 2e-5)};
    CHECK(fnz::dem::spatialOrder(column) == std::vector<int>{2, 1, 3, 0});
    CHECK(fnz::dem::spatialOrder({}).empty());
    CHECK(fnz::dem::spatialOrder({Vector3d(1, 2, 3), Vector3d(1, 2, 3)}) == std::vector<int>{0, 1}); // ties: by index
}

TEST_CASE("a spatial sort keeps every fiber's spheres, bonds and state with it", "[dem][store][sort]")
{
    // Elastic hexagon fibers (bonds) seeded at random: after the sort the fibers are in Morton order of their
    // centroids, and each (by id) has the same spheres, the same bonded pairs and its own state.
    fnz::dem::Engine e(sceneFromText("flow { type simpleShear; shearRate 10; }\nfluid { mu 1000; rho 0; }\n"
                                     "fibers { model elastic; aspectRatio 5.67; volumeFraction 0.05; seed 3; }\n"
                                     "domain { min (0 0 -3e-5); max (1e-4 1e-4 3e-5); }\n"
                                     "contacts { youngsModulus 1e9; maxOverlap 0.2; sortInterval 0; }\n"
                                     "time { endTime 1e-3; writeInterval 1e-3; deltaT auto; }\n"
                                     "physics { contacts on; walls on; periodic on; }\n"));
    e.step();
    const fnz::dem::ParticleStore before = e.store();
    REQUIRE(before.fibers.size() > 20);
    REQUIRE(before.bonds.size() > 0);
    REQUIRE(e.sortFibers());
    CHECK_FALSE(e.sortFibers()); // already in order
    const fnz::dem::ParticleStore& after = e.store();
    REQUIRE(after.fibers.size() == before.fibers.size());
    REQUIRE(after.spheres.size() == before.spheres.size());
    REQUIRE(after.bonds.size() == before.bonds.size());
    CHECK(fnz::dem::spatialOrder(after.fibers.centroid) == [&] {
        std::vector<int> identity(after.fibers.size());
        std::iota(identity.begin(), identity.end(), 0);
        return identity;
    }());
    std::map<long, int> was;
    for (std::size_t n = 0; n < before.fibers.size(); ++n) was[before.fibers.id[n]] = int(n);
    bool moved = false, same = true;
    int next = 0, nextBond = 0;
    for (std::size_t n = 0; n < after.fibers.size(); ++n) {
        const int m = was.at(after.fibers.id[n]);
        moved = moved || m != int(n);
        same = same && after.fibers.firstSphere[n] == next && after.fibers.firstBond[n] == nextBond &&
               after.fibers.sphereCount[n] == before.fibers.sphereCount[m] && after.fibers.bondCount[n] == before.fibers.bondCount[m] &&
               after.fibers.centroid[n] == before.fibers.centroid[m] && after.fibers.p[n] == before.fibers.p[m];
        for (int k = 0; k < after.fibers.sphereCount[n]; ++k) {
            const int a = after.fibers.firstSphere[n] + k, b = before.fibers.firstSphere[m] + k;
            same = same && after.spheres.x[a] == before.spheres.x[b] && after.spheres.v[a] == before.spheres.v[b] &&
                   after.spheres.bodyOffset[a] == before.spheres.bodyOffset[b] && after.spheres.fiber[a] == int(n);
        }
        for (int k = 0; k < after.fibers.bondCount[n]; ++k) {
            // The same bonded pair of positions, the bond inside its fiber's range.
            const int a = after.fibers.firstBond[n] + k, b = before.fibers.firstBond[m] + k;
            same = same && after.spheres.x[after.bonds.i[a]] == before.spheres.x[before.bonds.i[b]] &&
                   after.spheres.x[after.bonds.j[a]] == before.spheres.x[before.bonds.j[b]] &&
                   after.spheres.fiber[after.bonds.i[a]] == int(n) && after.spheres.fiber[after.bonds.j[a]] == int(n);
        }
        next += after.fibers.sphereCount[n];
        nextBond += after.fibers.bondCount[n];
    }
    CHECK(moved);
    CHECK(same);
    // And it steps on from there (lists rebuilt for the new indices).
    e.step();
    CHECK(e.contactStats().touchingPairs >= 0);
}

TEST_CASE("a spatial sort mid-run leaves the fibers' motion and their contact histories unchanged", "[dem][store][sort]")
{
    // A and B are pressed across each other while the shear slides them; the sort puts B (lower) first, so
    // the pair's spheres swap order: the tangential spring (Hertz-Mindlin) or the warm-start load (hard) must
    // be carried over reversed. The run must match one without the sort (the hard law's warm start, which
    // changes the solver's work only: testHardContacts, "a spatial sort of a pressed stack").
    auto scene = [](const std::string& contacts) {
        std::ostringstream s;
        s << "flow { type simpleShear; shearRate 10; }\nfluid { mu 1000; rho 0; }\n"
          << "fibers { model rigid; layout chain; rings 5; ringSpacing 4e-6; sphereDiameter 4e-6; placement {\n"
          << "  a { centre (0 0 2.001e-6); direction (1 0 0); }\n  b { centre (0 0 -2.001e-6); direction (0 1 0); } } }\n"
          << "contacts { " << contacts << " }\n"
          << "time { endTime 0.05; writeInterval 0.05; deltaT auto; }\nphysics { contacts on; }\n";
        return s.str();
    };
    auto press = [](fnz::dem::Engine& e) {
        const auto& f = e.store().fibers;
        for (std::size_t n = 0; n < f.size(); ++n)
            for (int k = 0; k < 5; ++k)
                e.externalForce()[f.firstSphere[n] + k] = Vector3d(0, 0, f.id[n] == 0 ? -2e-7 : 2e-7);
    };
    for (const std::string contacts : {"friction 0.5; sortInterval 0;", "model hard; friction 0.5; sortInterval 0;"}) {
        INFO(contacts);
        fnz::dem::Engine reference(sceneFromText(scene(contacts)));
        fnz::dem::Engine sorted(sceneFromText(scene(contacts)));
        press(reference);
        press(sorted);
        const long steps = reference.plan().steps, half = steps / 2;
        long touching = 0;
        for (long n = 0; n < steps; ++n) {
            if (n == half) {
                touching = reference.contactStats().touchingPairs;
                REQUIRE(sorted.sortFibers());
                CHECK(sorted.store().fibers.id == std::vector<long>{1, 0});
                press(sorted);
            }
            reference.step();
            sorted.step();
        }
        REQUIRE(touching > 0); // the history mattered at the moment of the sort
        // Fiber a (id 0) is second after the sort.
        double worst = 0.0, travel = 0.0;
        for (int k = 0; k < 10; ++k) {
            const int r = k, s = (k + 5) % 10;
            worst = std::max(worst, (sorted.store().spheres.x[s] - reference.store().spheres.x[r]).norm());
            travel = std::max(travel, reference.store().spheres.x[r].norm());
        }
        CHECK(worst <= 1e-12 * travel);
    }
}

TEST_CASE("a suspension gives the same result for any thread count", "[dem][threads]")
{
    const Vector3d box(1.6e-4, 1.6e-4, 1.2e-4);
    const std::string text = suspension(0.1158, 5, box, "", "endTime 0.004; writeInterval 0.004; deltaT auto;");
    auto runWith = [&](int threads) {
        fnz::dem::setThreadCount(threads);
        fnz::dem::Engine e(sceneFromText(text));
        for (long n = 0; n < e.plan().steps; ++n) e.step();
        return e.store().spheres.x;
    };
    const std::vector<Vector3d> one = runWith(1), two = runWith(2);
    fnz::dem::setThreadCount(1);
    CHECK(one.size() > 10000); // large enough for every phase to run in parallel
    CHECK(one == two);
}

TEST_CASE("two fibers meeting in shear approach the hard-contact limit as the contact modulus grows", "[dem][contact][modulus]")
{
    // Fiber a (z = +1.75 um) overtakes fiber b (z = -1.75 um) in the shear and they pass over each other.
    // The encounter displaces them (the z gap grows) and turns them; with Hertz contacts the overlap falls
    // as E^(-2/3) (force-limited contacts), and so should the difference from the hard-contact limit.
    // This is why a softened contact modulus is acceptable for orientation statistics.
    auto encounter = [](double modulus) {
        std::ostringstream s;
        s.precision(17);
        // maxOverlap: 4x the overlap these contacts reach (2 % of d at 3 GPa, measured), so dt scales as E^(-2/3).
        s << "flow { type simpleShear; shearRate 10; }\nfluid { mu 1000; rho 0; }\n"
          << "fibers { model rigid; aspectRatio 5.67; placement { a { centre (0 0 1.75e-6); direction (1 0 0.3); }\n"
          << "  b { centre (4.5e-5 0 -1.75e-6); direction (1 0.2 -0.3); } } }\n"
          << "time { endTime 3; writeInterval 3; deltaT auto; scheme euler; }\n";
        if (modulus > 0.0)
            s << "contacts { youngsModulus " << modulus << "; friction 0.67; maxOverlap "
              << 0.08 * std::pow(3e9 / modulus, 2.0 / 3.0) << "; }\nphysics { contacts on; }\n";
        fnz::dem::Engine e(sceneFromText(s.str()));
        for (long n = 0; n < e.plan().steps; ++n) e.step();
        const auto& f = e.store().fibers;
        struct Result {
            double gap;
            Vector3d pa, pb;
            double overlap;
        };
        return Result{f.centroid[0].z() - f.centroid[1].z(), f.p[0], f.p[1], e.contactStats().largestOverlap};
    };
    const auto free = encounter(0.0);
    const auto soft = encounter(3e8), mid = encounter(3e9), stiff = encounter(3e10);
    auto distance = [](const auto& x, const auto& y) {
        return std::abs(x.gap - y.gap) / 7e-6 + std::min((x.pa - y.pa).norm(), (x.pa + y.pa).norm()) +
               std::min((x.pb - y.pb).norm(), (x.pb + y.pb).norm());
    };
    INFO("gap after: free " << free.gap << ", E 0.3/3/30 GPa " << soft.gap << " " << mid.gap << " " << stiff.gap
                             << " m; largest overlaps " << soft.overlap << " " << mid.overlap << " " << stiff.overlap
                             << " m; distances to the stiffest: " << distance(soft, stiff) << " " << distance(mid, stiff)
                             << ", contacts' effect " << distance(free, stiff));
    // The encounter matters: the contacts change the outcome by O(1).
    CHECK(distance(free, stiff) > 0.2);
    // Overlaps fall as E^(-2/3) (4.6x per decade; 3.5 to 6 allows for the changed encounter).
    CHECK(soft.overlap / mid.overlap == Approx(4.6).margin(1.2));
    CHECK(mid.overlap / stiff.overlap == Approx(4.6).margin(1.2));
    // The outcome converges: each decade of modulus brings it several times closer to the hard limit,
    // and at 3 GPa (overlap ~2 % of d) it is within a few % of the contacts' whole effect.
    CHECK(distance(soft, stiff) > 2.0 * distance(mid, stiff));
    CHECK(distance(mid, stiff) < 0.05 * distance(free, stiff));
}

TEST_CASE("contact lists extended by entering spheres and cut by leaving ones miss no touching pair", "[dem][neighbors]")
{
    // Spheres in simple shear with a random non-affine jitter; every few steps spheres enter (placed just
    // outside contact of a listed sphere) and others leave. The lists are rebuilt only when stale() says so,
    // never for an entry or an exit: at every step each touching pair (brute force) must be a candidate, and
    // after each entry the new spheres' pairs must be exactly those within the cutoff of the listed spheres'
    // reference positions (their positions at the build moved on by the recorded shear, tracked here).
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    fnz::dem::Domain d; // unbounded, no periodic images
    const double a = 1e-6, skin = 0.4e-6, gammaDot = 10.0, dt = 2e-3, jitter = 0.02e-6;
    std::vector<Vector3d> x, atBuild, affine;
    std::vector<double> radius;
    std::vector<int> fiber;
    std::vector<unsigned char> entered; // entered since the last build
    int fibers = 0;
    auto add = [&](const Vector3d& p) {
        x.push_back(p);
        atBuild.push_back(p);
        affine.push_back(Vector3d::Zero());
        radius.push_back(a);
        fiber.push_back(fibers++);
        entered.push_back(1);
    };
    for (int k = 0; k < 400; ++k) add(Vector3d(u(rng), u(rng), u(rng)) * 2.4e-5);
    fnz::dem::ContactCandidates c(d, skin, true, 0, true);
    auto rebuild = [&] {
        c.rebuild(x, radius, fiber, {});
        atBuild = x;
        affine.assign(x.size(), Vector3d::Zero());
        entered.assign(x.size(), 0);
    };
    rebuild();
    auto listed = [&](int i, int j) {
        const fnz::dem::PairList& p = c.pairs();
        if (i > j) std::swap(i, j);
        for (int e = p.incidentStart[i]; e < p.incidentStart[i + 1]; ++e)
            if (p.i[p.incident[e]] == i && p.j[p.incident[e]] == j) return true;
        return false;
    };
    long builds = 1, entries = 0, exits = 0, touching = 0, touchingEntered = 0, entryPairs = 0;
    for (int step = 0; step < 600; ++step) {
        if (c.stale(x)) {
            rebuild();
            ++builds;
        }
        // Every touching pair is a candidate.
        for (std::size_t i = 0; i < x.size(); ++i)
            for (std::size_t j = i + 1; j < x.size(); ++j)
                if ((x[j] - x[i]).norm() < radius[i] + radius[j]) {
                    ++touching;
                    if (entered[i] || entered[j]) ++touchingEntered;
                    INFO("step " << step << ", pair " << i << " " << j);
                    REQUIRE(listed(int(i), int(j)));
                }
        // The motion: the shear (its affine part recorded) and a jitter; touching spheres may overlap (no
        // contact law here), which only makes more pairs to check.
        std::vector<Vector3d> flow(x.size());
        for (std::size_t k = 0; k < x.size(); ++k) flow[k] = Vector3d(gammaDot * x[k].z(), 0, 0);
        c.advanceAffine(flow, {gammaDot * dt, 0.5 * gammaDot * dt}, dt); // simple shear shrinks at gammaDot/2
        for (std::size_t k = 0; k < x.size(); ++k) {
            affine[k] += dt * flow[k];
            x[k] += dt * flow[k] + jitter * Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        }
        if (step % 7 == 3) {
            // An exit: a random sphere goes (the others keep their order).
            const std::size_t gone = static_cast<std::size_t>(u(rng) * static_cast<double>(x.size()));
            std::vector<int> map(x.size());
            for (std::size_t k = 0, next = 0; k < x.size(); ++k) map[k] = k == gone ? -1 : int(next++);
            c.remap(map);
            for (auto* v : {&x, &atBuild, &affine}) v->erase(v->begin() + static_cast<long>(gone));
            radius.erase(radius.begin() + static_cast<long>(gone));
            fiber.erase(fiber.begin() + static_cast<long>(gone));
            entered.erase(entered.begin() + static_cast<long>(gone));
            ++exits;
        }
        if (step % 5 == 1 && !c.stale(x)) {
            // An entry of two spheres, each 2a + skin/2 from a listed sphere.
            const std::size_t first = x.size();
            for (int e = 0; e < 2; ++e) {
                const std::size_t near = static_cast<std::size_t>(u(rng) * static_cast<double>(first));
                const Vector3d dir(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
                add(x[near] + (2 * a + 0.5 * skin) * dir.normalized());
            }
            c.addSpheres(x, radius, fiber, {});
            ++entries;
            REQUIRE(c.listedSpheres() == x.size());
            for (std::size_t k = first; k < x.size(); ++k)
                for (std::size_t j = 0; j < k; ++j) {
                    const Vector3d reference = j < first ? Vector3d(atBuild[j] + affine[j]) : x[j];
                    const bool within = (x[k] - reference).norm() < radius[j] + radius[k] + skin;
                    INFO("entry " << entries << ": new sphere " << k << ", sphere " << j);
                    CHECK(listed(int(j), int(k)) == within);
                    entryPairs += within;
                }
        }
    }
    INFO(builds << " builds, " << entries << " entries, " << exits << " exits, " << touching << " touching pairs checked ("
                << touchingEntered << " with an entered sphere)");
    CHECK(entries > 50);
    CHECK(exits > 50);
    CHECK(entryPairs > 50);
    CHECK(touchingEntered > 20);
    CHECK(builds < 600 / 3); // the lists outlive entries and exits
}

TEST_CASE("a stale verdict names its cause: no lists, the flow's strain or the motion relative to it", "[dem][neighbors]")
{
    // Two spheres of radius a, skin 0.43 a, simple shear (strains g = gammaDot t of |L| and h = g/2 of the
    // shrink rate). ContactCandidates::staleAfter: stale when 2 e + min(g (2 a + 4 e), 2 e* g + h (2 a + skin))
    // exceeds the skin, e the largest motion relative to the flow, e* its largest since the build.
    using fnz::dem::StaleCause;
    const double a = 1e-6, skin = 0.43e-6, gammaDot = 10.0, dt = 1e-3;
    std::vector<Vector3d> x{Vector3d(0, 0, 0), Vector3d(0, 0, 3e-6)};
    const std::vector<double> radius{a, a};
    const std::vector<int> fiber{0, 1};
    fnz::dem::ContactCandidates c(fnz::dem::Domain{}, skin, true, 0, true);
    REQUIRE(c.stale(x));
    CHECK(c.staleCause() == StaleCause::unbuilt);
    const std::vector<Vector3d> start = x;

    // 1. Motion with the flow only (e = 0): the distance bound h (2 a + skin) > skin, g > 0.354, after 36
    //    steps of 0.01 (the displacement bound alone, 2 a g > skin, would say 22).
    c.rebuild(x, radius, fiber, {});
    int steps = 0;
    while (!c.stale(x) && steps < 100) {
        shearAffinely(c, x, gammaDot, dt);
        ++steps;
    }
    CHECK(steps == 36);
    CHECK(c.staleCause() == StaleCause::strain);

    // 2. No flow, one sphere moving 0.01 um a step: stale once 2 e > skin, e = 0.215 um: after 22 steps.
    x = start;
    c.rebuild(x, radius, fiber, {});
    steps = 0;
    while (!c.stale(x) && steps < 100) {
        c.advanceAffine(std::vector<Vector3d>(x.size(), Vector3d::Zero()), {}, dt);
        x[0].x() += 0.01e-6;
        ++steps;
    }
    CHECK(steps == 22);
    CHECK(c.staleCause() == StaleCause::motion);

    // 3. Both: the larger part names it. Strain 0.26 with a motion of 0.05 um: 2 e = 0.1 um against the
    //    distance bound's 2 e g + h (2 a + skin) = 0.342 um (total 0.442): by strain; strain 0.05 with e =
    //    0.18 um: 0.36 against 0.079 um (0.439): by motion. Without the motion neither is stale.
    for (const auto& [strain, motion, cause] :
         {std::tuple{0.26, 0.05e-6, StaleCause::strain}, std::tuple{0.05, 0.18e-6, StaleCause::motion}}) {
        x = start;
        c.rebuild(x, radius, fiber, {});
        const std::vector<Vector3d> none(x.size(), Vector3d::Zero());
        std::vector<Vector3d> move = none;
        move[1] = Vector3d(0, motion, 0);
        const fnz::dem::FlowStrain step{strain, 0.5 * strain};
        INFO("strain " << strain << ", motion " << motion);
        CHECK(c.staleAfter(x, move, none, step));
        CHECK(c.staleCause() == cause);
        CHECK(!c.staleAfter(x, none, none, step));
    }

    // 4. A sphere the lists were not told of.
    c.rebuild(x, radius, fiber, {});
    x.push_back(Vector3d(1e-5, 0, 0));
    CHECK(c.stale(x));
    CHECK(c.staleCause() == StaleCause::unbuilt);
}

TEST_CASE("in simple shear the lists last until an unlisted pair could just touch, and none does", "[dem][neighbors]")
{
    // Pairs of spheres (radius a, skin 0.4 a) whose centres start just outside the cutoff 2 a + skin, in 2,000
    // directions spread over the sphere, carried by the shear exactly (no motion relative to it): none may
    // come within 2 a before stale() says so, and the lists should not go stale much earlier than one does.
    // Simple shear deforms by F = [[1, g], [0, 1]] in the x-z plane: the shortest |F r| is s_min(g) |r|,
    // s_min^2 = 1 + g^2/2 - g sqrt(1 + g^2/4). The distance bound goes stale at h = g/2 = skin/(2 a + skin)
    // (g = 0.333; first at g = 0.34 in steps of 0.01), where the closest pair is 2.4 a s_min(0.34) = 2.026 a:
    // 6.6 % of the skin from touching (the displacement bound alone, at g = 0.2, would leave 2.17 a: 43 %).
    const double a = 1e-6, skin = 0.4e-6, gammaDot = 10.0, dt = 1e-3;
    std::vector<Vector3d> x;
    const std::vector<double> radius(4000, a);
    std::vector<int> fiber(4000);
    std::iota(fiber.begin(), fiber.end(), 0);
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < 2000; ++k) {
        const double cz = 1.0 - (k + 0.5) / 1000.0, s = std::sqrt(1.0 - cz * cz);
        const Vector3d dir(s * std::cos(golden * k), s * std::sin(golden * k), cz);
        const Vector3d base(k * 1e-4, 0.0, 0.0); // pairs far apart from each other
        x.push_back(base);
        x.push_back(base + (2.0 * a + skin) * (1.0 + 1e-9) * dir);
    }
    fnz::dem::ContactCandidates c(fnz::dem::Domain{}, skin, true, 0, true);
    c.rebuild(x, radius, fiber, {});
    REQUIRE(c.pairs().size() == 0);
    double closest = 0.0;
    int steps = 0;
    for (;; ++steps) {
        closest = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < x.size(); k += 2) closest = std::min(closest, (x[k + 1] - x[k]).norm());
        if (c.stale(x)) break;
        REQUIRE(closest > 2.0 * a); // not stale, so nothing may touch
        shearAffinely(c, x, gammaDot, dt);
    }
    INFO("stale after " << steps << " steps; closest pair " << closest / a << " a");
    CHECK(steps == 34); // h = 0.17 > 0.4/2.4 first at g = 0.34
    CHECK(c.staleCause() == fnz::dem::StaleCause::strain);
    CHECK((closest - 2.0 * a) / skin == Approx(0.066).margin(0.02));
}

TEST_CASE("the shrink rate bounds how fast a flow shortens any line element", "[dem][neighbors]")
{
    // d|r|/dt / |r| = r.L r / |r|^2 = r.D r / |r|^2 >= -shrinkRate(L) for every r, with equality along D's
    // eigenvector of the lowest eigenvalue: closed forms for the basic flows, and random gradients
    // against the smallest r.L r over many random directions.
    using fnz::dem::shrinkRate;
    Eigen::Matrix3d shear = Eigen::Matrix3d::Zero();
    shear(0, 2) = 7.0; // v_x = 7 z
    CHECK(shrinkRate(shear) == Approx(3.5).epsilon(1e-14));
    CHECK(shrinkRate(Vector3d(-1.0, -1.0, 2.0).asDiagonal().toDenseMatrix()) == Approx(1.0).epsilon(1e-14)); // uniaxial, rate 2
    CHECK(shrinkRate(Vector3d(3.0, -3.0, 0.0).asDiagonal().toDenseMatrix()) == Approx(3.0).epsilon(1e-14));  // planar
    Eigen::Matrix3d spin = Eigen::Matrix3d::Zero();
    spin(0, 1) = 2.0;
    spin(1, 0) = -2.0;
    CHECK(shrinkRate(spin) == 0.0); // rotation shortens nothing
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n01;
    for (int trial = 0; trial < 50; ++trial) {
        Eigen::Matrix3d l;
        for (int k = 0; k < 9; ++k) l(k / 3, k % 3) = n01(rng);
        l -= l.trace() / 3.0 * Eigen::Matrix3d::Identity(); // incompressible
        const double s = shrinkRate(l);
        double fastest = 0.0;
        for (int k = 0; k < 20000; ++k) {
            const Vector3d r = Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
            fastest = std::max(fastest, -r.dot(l * r));
        }
        INFO("trial " << trial << ": shrink rate " << s << ", fastest sampled " << fastest);
        CHECK(fastest <= s * (1.0 + 1e-12));
        CHECK(fastest >= 0.99 * s);
        CHECK(s <= l.norm());
        CHECK(s <= std::sqrt(2.0 / 3.0) * (0.5 * (l + l.transpose())).norm() * (1.0 + 1e-12));
    }
}
