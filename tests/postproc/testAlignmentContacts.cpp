// Per-fiber alignment against contacts (postproc/nozzle/AlignmentContacts.h): the bins on hand-made
// frames, and the three standard errors against the analytic error of the mean for samples that
// are independent, that belong to persistent fibers, and that share a per-frame fluctuation.
#include "AlignmentContacts.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

using namespace fnz::postproc;
using Eigen::Vector3d;

namespace {

const fnz::nozzle::NozzleGeometry g; // default nozzle: 1.85 -> 0.4 mm, top at ~4.856 mm
const double top = g.totalLength();
// The whole nozzle and its outer half in r/R (xi >= 0.5), as NozzleRegions makes them.
const std::vector<NozzleRegion> regions{{"nozzle", "section", 0.0, top, 0.0, 1.0},
                                        {"nozzle/r0.5-1", "section", 0.0, top, 0.5, 1.0}};

// A fiber in the barrel at r/R = xi with deviation 1 - p_z^2 = d exactly.
ContactSample fiber(long id, double xi, double d, long contacts = 0, double force = 0.0, double maxForce = 0.0,
                    double wall = 0.0)
{
    const double z = 4e-3, r = xi * g.radiusAt(z);
    return {id, Vector3d(r, 0.0, z), Vector3d(std::sqrt(d), 0.0, std::sqrt(1.0 - d)), contacts, force, maxForce, wall};
}

std::vector<const AlignmentBin*> select(const std::vector<AlignmentBin>& bins, const std::string& region,
                                        const std::string& variable)
{
    std::vector<const AlignmentBin*> out;
    for (const AlignmentBin& b : bins)
        if (b.region == region && b.variable == variable) out.push_back(&b);
    return out;
}

} // namespace

TEST_CASE("alignment vs contacts: count bins, log force bins, the zero bin, wall rows, regions",
          "[postproc][alignment]")
{
    // Four frames; forces 1e-9 .. 1e-6 N (three decades, forceBins 3: one decade per bin).
    std::vector<ContactFrame> frames(4);
    for (int k = 0; k < 4; ++k) {
        auto& f = frames[k].fibers;
        f.push_back(fiber(1, 0.2, 0.1));                                 // no contact
        f.push_back(fiber(2, 0.8, 0.3, 1, 2e-9, 3e-9));                 // first decade
        f.push_back(fiber(3, 0.8, 0.5, 2, 5e-8, 5e-8, 1e-7));           // second decade, on the wall
        f.push_back(fiber(4, 0.2, 0.7, 7, k == 0 ? 1e-9 : 1e-6, 1e-6)); // smallest / largest force; >= maxCount
    }
    frames[3].fibers.push_back(fiber(5, 0.9, 0.9, 3, 2e-7, 2e-7, 3e-7)); // third decade, once
    const std::vector<AlignmentBin> bins = alignmentContacts(regions, g, frames, {3, 3, 20});

    // Counts: bins 0, 1, 2, [3, inf); fiber 4 (7 contacts) and fiber 5 (3) share the last.
    const auto count = select(bins, "nozzle", "contacts");
    REQUIRE(count.size() == 4);
    CHECK(count[0]->lo == 0.0);
    CHECK(count[0]->hi == 1.0);
    CHECK(count[3]->lo == 3.0);
    CHECK(std::isinf(count[3]->hi));
    CHECK(count[0]->samples == 4);
    CHECK(count[0]->fibers == 1);
    CHECK(count[0]->meanDeviation == Approx(0.1).epsilon(1e-12));
    CHECK(count[3]->samples == 5);
    CHECK(count[3]->fibers == 2);
    CHECK(count[3]->meanDeviation == Approx((4 * 0.7 + 0.9) / 5).epsilon(1e-12));
    CHECK(count[3]->meanValue == Approx((4 * 7 + 3) / 5.0).epsilon(1e-12));
    CHECK(count[0]->batches == 2); // 4 frames: at most frames / 2 batches

    // contactForce: zero bin, then edges 1e-9, 1e-8, 1e-7, 1e-6 (the observed extremes).
    const auto force = select(bins, "nozzle", "contactForce");
    REQUIRE(force.size() == 4);
    CHECK(force[0]->lo == 0.0);
    CHECK(force[0]->hi == 0.0);
    CHECK(force[0]->samples == 4);
    for (int k = 1; k <= 3; ++k) {
        CHECK(force[k]->lo == Approx(std::pow(10.0, -10 + k)).epsilon(1e-12));
        CHECK(force[k]->hi == Approx(std::pow(10.0, -9 + k)).epsilon(1e-12));
    }
    CHECK(force[1]->samples == 5); // fiber 2 x 4 and fiber 4 at 1e-9 (the lowest edge, inclusive)
    CHECK(force[2]->samples == 4); // fiber 3
    CHECK(force[3]->samples == 4); // fiber 4 at 1e-6 (the largest, inclusive) x 3, fiber 5
    CHECK(force[1]->meanDeviation == Approx((4 * 0.3 + 0.7) / 5).epsilon(1e-12));
    CHECK(force[3]->meanDeviation == Approx((3 * 0.7 + 0.9) / 4).epsilon(1e-12));
    CHECK(force[3]->meanValue == Approx((3e-6 + 2e-7) / 4).epsilon(1e-12));
    // maxContactForce has its own range: 3e-9 .. 1e-6.
    const auto maxForce = select(bins, "nozzle", "maxContactForce");
    REQUIRE(maxForce.size() == 4);
    CHECK(maxForce[1]->lo == Approx(3e-9).epsilon(1e-12));
    CHECK(maxForce[3]->hi == Approx(1e-6).epsilon(1e-12));

    // Walls: the zero bin and the touching fibers (3 at 1e-7 x 4, 5 at 3e-7 once).
    const auto wall = select(bins, "nozzle", "wallForce");
    REQUIRE(wall.size() == 2);
    CHECK(wall[0]->samples == 12);
    CHECK(wall[1]->samples == 5);
    CHECK(wall[1]->lo == Approx(1e-7).epsilon(1e-12));
    CHECK(wall[1]->hi == Approx(3e-7).epsilon(1e-12));
    CHECK(wall[1]->meanValue == Approx(7e-7 / 5).epsilon(1e-12));
    CHECK(wall[1]->meanDeviation == Approx((4 * 0.5 + 0.9) / 5).epsilon(1e-12));

    // The outer half holds fibers 2, 3, 5 only: an empty bin has NaN means.
    const auto outer = select(bins, "nozzle/r0.5-1", "contacts");
    CHECK(outer[0]->samples == 0);
    CHECK(std::isnan(outer[0]->meanDeviation));
    CHECK(outer[1]->samples == 4);
    CHECK(outer[3]->samples == 1);
    CHECK(outer[3]->meanDeviation == Approx(0.9).epsilon(1e-12));

    // Table: the header and one row per bin.
    const std::string csv = alignmentContactsTable(bins);
    CHECK(csv.rfind("region,variable,binLo,binHi,samples,fibers,meanValue,valueStdError,meanDeviation,"
                    "deviationStdError,fiberStdError,naiveStdError,batches\n",
                    0) == 0);
    CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == bins.size() + 1);
}

TEST_CASE("alignment vs contacts: no positive force, few frames, bad values", "[postproc][alignment]")
{
    std::vector<ContactFrame> frames(3);
    for (int k = 0; k < 3; ++k) frames[k].fibers = {fiber(k, 0.2, 0.2), fiber(10 + k, 0.3, 0.4)};
    const auto bins = alignmentContacts(regions, g, frames, {});
    const auto force = select(bins, "nozzle", "contactForce");
    REQUIRE(force.size() == 1); // only the zero bin
    CHECK(force[0]->samples == 6);
    CHECK(select(bins, "nozzle", "wallForce").size() == 1);
    CHECK(select(bins, "nozzle", "contacts").size() == 7); // 0..5 and >= 6 (the default maxCount)
    // Three frames are too few for batches; six distinct fibers still give the per-fiber error:
    // deviations 0.2 x 3 and 0.4 x 3, mean 0.3, sum (d - 0.3)^2 = 0.06: sqrt(6/5 * 0.06) / 6.
    CHECK(force[0]->batches == 0);
    CHECK(std::isnan(force[0]->deviationStdError));
    CHECK(force[0]->fiberStdError == Approx(std::sqrt(1.2 * 0.06) / 6).epsilon(1e-12));
    CHECK(force[0]->naiveStdError == Approx(std::sqrt(0.06 / 5 / 6)).epsilon(1e-12));

    frames[1].fibers[1].contactForce = -1e-9;
    CHECK_THROWS_AS(alignmentContacts(regions, g, frames, {}), std::invalid_argument);
    frames[1].fibers[1].contactForce = std::nan("");
    CHECK_THROWS_AS(alignmentContacts(regions, g, frames, {}), std::invalid_argument);
    frames[1].fibers[1].contactForce = 0.0;
    CHECK_THROWS_AS(alignmentContacts(regions, g, frames, {0, 8, 20}), std::invalid_argument);
}

namespace {

// 40 frames of 500 fibers, all without contacts (one bin); deviation = base + noise.
// persistent: the same 500 fibers keep their deviations in every frame; else new fibers each frame.
// frameSd: a per-frame offset shared by the frame's fibers.
struct Scenario {
    bool persistent = false;
    double frameSd = 0.0;
};

AlignmentBin zeroBin(const Scenario& sc, double noiseHalfWidth, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-noiseHalfWidth, noiseHalfWidth);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<double> fixed(500);
    for (double& d : fixed) d = 0.5 + u(rng);
    std::vector<ContactFrame> frames(40);
    for (int k = 0; k < 40; ++k) {
        const double offset = sc.frameSd * n(rng);
        for (int f = 0; f < 500; ++f)
            frames[k].fibers.push_back(
                fiber(sc.persistent ? f : 500 * k + f, 0.3, (sc.persistent ? fixed[f] : 0.5 + u(rng)) + offset));
    }
    const std::vector<AlignmentBin> bins = alignmentContacts({regions[0]}, g, frames, {6, 8, 20});
    return *select(bins, "nozzle", "contacts")[0];
}

} // namespace

TEST_CASE("alignment vs contacts: standard errors against the analytic error of the mean", "[postproc][alignment]")
{
    const double h = 0.15, sd = h / std::sqrt(3.0); // uniform noise on [-h, h]
    SECTION("independent samples: all three errors are sd / sqrt(n)")
    {
        const AlignmentBin b = zeroBin({}, h, 3);
        const double se = sd / std::sqrt(20000.0);
        REQUIRE(b.samples == 20000);
        CHECK(b.meanDeviation == Approx(0.5).margin(4.5 * se));
        CHECK(b.batches == 20);
        // 20 batches: the estimate scatters by 1/sqrt(2 x 19) = 16 %; 20000 fibers or samples: 0.3 %.
        CHECK(b.deviationStdError > 0.6 * se);
        CHECK(b.deviationStdError < 1.5 * se);
        CHECK(b.fiberStdError == Approx(se).epsilon(0.02));
        CHECK(b.naiveStdError == Approx(se).epsilon(0.02));
    }
    SECTION("persistent fibers: only the per-fiber error sees that 40 frames hold 500 fibers")
    {
        const AlignmentBin b = zeroBin({true, 0.0}, h, 4);
        const double se = sd / std::sqrt(500.0); // the fibers are the independent units
        REQUIRE(b.samples == 20000);
        REQUIRE(b.fibers == 500);
        CHECK(b.meanDeviation == Approx(0.5).margin(4.5 * se));
        // 500 clusters: the estimate scatters by sqrt(0.8 / 500) / 2 = 2 % (uniform: kurtosis 1.8).
        CHECK(b.fiberStdError == Approx(se).epsilon(0.1));
        CHECK(b.naiveStdError == Approx(se / std::sqrt(40.0)).epsilon(0.1)); // sqrt(frames) too small
        CHECK(b.deviationStdError < 1e-9);                                   // every batch holds the same fibers
    }
    SECTION("a per-frame fluctuation: only batch means see it")
    {
        const double frameSd = 0.06; // the true error is ~13 x the naive one
        const AlignmentBin b = zeroBin({false, frameSd}, h, 5);
        const double se = std::sqrt(frameSd * frameSd / 40.0 + sd * sd / 20000.0);
        CHECK(b.meanDeviation == Approx(0.5).margin(4.5 * se));
        CHECK(b.deviationStdError > 0.6 * se);
        CHECK(b.deviationStdError < 1.5 * se);
        CHECK(b.fiberStdError < 0.15 * se);
        CHECK(b.naiveStdError < 0.15 * se);
    }
}
