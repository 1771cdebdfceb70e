// Reading every frame of a run's dem/fibers.h5 and requiring two runs' frames to be equal exactly (restart
// tests: an interrupted and continued run against an uninterrupted one). Header-only: tests that include
// it link fnz_fiberio.
#pragma once

#include "FiberFile.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <vector>

namespace fnz::test {

inline std::vector<io::FiberFrame> allFrames(const std::filesystem::path& caseDir)
{
    const io::FiberFileReader reader(caseDir / "dem/fibers.h5");
    std::vector<io::FiberFrame> out;
    for (std::size_t k = 0; k < reader.frameCount(); ++k) out.push_back(reader.frame(k, true));
    return out;
}

inline void requireSameFrames(const std::vector<io::FiberFrame>& got, const std::vector<io::FiberFrame>& expected)
{
    REQUIRE(got.size() == expected.size());
    for (std::size_t k = 0; k < got.size(); ++k) {
        INFO("frame " << k);
        CHECK(got[k].time == expected[k].time);
        CHECK(got[k].step == expected[k].step);
        CHECK(got[k].fiberId == expected[k].fiberId);
        CHECK(got[k].position == expected[k].position);
        CHECK(got[k].velocity == expected[k].velocity);
        CHECK(got[k].angularVelocity == expected[k].angularVelocity);
        CHECK(got[k].orientation == expected[k].orientation);
        CHECK(got[k].contacts == expected[k].contacts);
        CHECK(got[k].contactForce == expected[k].contactForce);
        CHECK(got[k].wallForce == expected[k].wallForce);
        CHECK(got[k].sphereContactForce == expected[k].sphereContactForce);
        CHECK(got[k].bondState == expected[k].bondState);
    }
}

} // namespace fnz::test
