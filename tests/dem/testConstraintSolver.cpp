// The constraint solver alone (dem/contact/ConstraintSolver.h): many independent two-body contacts, each with
// its closed-form solution, solved in one problem large enough for the parallel (coloured) sweeps.
#include "ConstraintSolver.h"
#include "Parallel.h"

#include <catch2/catch.hpp>

#include <random>

using namespace fnz;
using Eigen::Vector3d;

namespace {

// M pairs of point bodies (no arms) that approach along z with speed w each and slide along x with relative
// speed s, gap g apart: with drag zeta per body the mobility is 1/zeta. The closed form of the exact Coulomb law:
// a pair whose gap closes within dt (g < 2 w dt) ends the step touching, so each body's normal velocity is +-g/(2 dt)
// and the normal force lambda = zeta (w - g / (2 dt)); tangentially it sticks (both move at s/2) if mu lambda >=
// zeta s / 2, and otherwise slides under mu lambda (relative slip s - 2 mu lambda / zeta).
struct PairProblem {
    std::vector<dem::Matrix6d> mobility;
    std::vector<dem::Vector6d> velocity, expected;
    std::vector<dem::ContactConstraint> constraints;
    int touching = 0, sliding = 0;
};

PairProblem pairProblem(int pairs, double dt, double zeta, double mu)
{
    PairProblem p;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> speed(1e-6, 1e-4), gap(0.0, 1.5e-7), slip(0.0, 2e-4);
    dem::Matrix6d m = dem::Matrix6d::Identity() / zeta;
    p.mobility.assign(static_cast<std::size_t>(2 * pairs), m);
    for (int c = 0; c < pairs; ++c) {
        const double w = speed(rng), g = gap(rng), s = slip(rng);
        dem::Vector6d a = dem::Vector6d::Zero(), b = dem::Vector6d::Zero();
        a[2] = w;
        b[2] = -w;
        b[0] = s;
        p.velocity.push_back(a);
        p.velocity.push_back(b);
        dem::ContactConstraint k;
        k.a = 2 * c;
        k.b = 2 * c + 1;
        k.frame << 0, 0, 1, 1, 0, 0, 0, 1, 0; // rows n = z, t1 = x, t2 = y
        k.gap = g;
        k.friction = mu;
        p.constraints.push_back(k);
        dem::Vector6d ea = a, eb = b;
        if (g < 2.0 * w * dt) {
            ++p.touching;
            const double lambda = zeta * (w - g / (2.0 * dt));
            ea[2] = g / (2.0 * dt);
            eb[2] = -g / (2.0 * dt);
            const double stick = zeta * s / 2.0;
            const double ft = mu * lambda >= stick ? stick : mu * lambda;
            if (mu * lambda < stick) ++p.sliding;
            ea[0] = ft / zeta;
            eb[0] = s - ft / zeta;
        }
        p.expected.push_back(ea);
        p.expected.push_back(eb);
    }
    return p;
}

} // namespace

TEST_CASE("constraint solver: 1,500 two-body contacts reach their closed-form Coulomb solution, the same at one and "
          "two threads",
          "[dem][hard][solver][threads]")
{
    const double dt = 1e-3, zeta = 0.5, mu = 0.5, tolerance = 1e-10;
    dem::ConstraintSettings settings;
    settings.dt = dt;
    settings.tolerance = tolerance;
    settings.maxIterations = 200;
    auto solve = [&](int threads, PairProblem& p, std::vector<dem::ContactLoadPair>& loads) {
        dem::setThreadCount(threads);
        dem::ConstraintSolver solver;
        loads.assign(p.constraints.size(), dem::ContactLoadPair{});
        const dem::ConstraintReport r = solver.solve(p.mobility, p.velocity, p.constraints, loads, settings);
        dem::setThreadCount(1);
        return r;
    };
    PairProblem one = pairProblem(1500, dt, zeta, mu), two = one;
    std::vector<dem::ContactLoadPair> loadsOne, loadsTwo;
    const dem::ConstraintReport r1 = solve(1, one, loadsOne);
    INFO(one.touching << " touching pairs, " << one.sliding << " of them sliding; " << r1.iterations << " sweeps");
    REQUIRE(one.touching > 500);
    REQUIRE(one.sliding > 100);
    REQUIRE(one.touching - one.sliding > 100);
    REQUIRE(r1.converged);
    // The solver's tolerance is a length over the step: velocities within tolerance / dt (twice: two parts).
    double worst = 0.0;
    for (std::size_t k = 0; k < one.velocity.size(); ++k) worst = std::max(worst, (one.velocity[k] - one.expected[k]).norm());
    INFO("largest velocity error " << worst << " m/s against tolerance/dt " << tolerance / dt);
    CHECK(worst <= 2.0 * tolerance / dt);
    CHECK(worst > 0.0); // not a copy of the expectation: an iterative solution
    const dem::ConstraintReport r2 = solve(2, two, loadsTwo);
    CHECK(r2.iterations == r1.iterations);
    CHECK(two.velocity == one.velocity);
    for (std::size_t k = 0; k < loadsOne.size(); ++k) {
        CHECK(loadsTwo[k].force == loadsOne[k].force);
    }
}
