// Per-fiber table of one DEM frame for fiber-level analysis (the paper's Fig. 14): position in the
// nozzle, orientation, state, bending, size, and contact fields whenever the frame carries them.
#pragma once

#include "FiberFile.h"
#include "FiberMeasures.h"
#include "NozzleGeometry.h"

#include <string>
#include <vector>

namespace fnz::postproc {

struct FiberColumn {
    std::string name;
    std::vector<double> values; // one per fiber of the frame
};

// Per-fiber contact fields of the frame type, when it has them (members detected at compile
// time), at the frame's state (dem/io/FiberFile.h):
//   contacts         touching sphere pairs with other fibers
//   maxContactForce  largest of those pair forces, N
//   contactForce     magnitude of the summed fiber-fiber contact force, N
//   wallForce        magnitude of the summed wall force, N
// A member that is present but not filled (not one entry per fiber) gives no column.
template <class Frame> std::vector<FiberColumn> optionalFiberColumns(const Frame& frame)
{
    std::vector<FiberColumn> out;
    const auto add = [&](const char* name, const auto& values) {
        if (values.size() != frame.fiberId.size() || values.empty()) return;
        FiberColumn c{name, {}};
        for (const auto& v : values) c.values.push_back(static_cast<double>(v));
        out.push_back(std::move(c));
    };
    if constexpr (requires { frame.contacts.size(); }) add("contacts", frame.contacts);
    if constexpr (requires { frame.maxContactForce.size(); }) add("maxContactForce", frame.maxContactForce);
    if constexpr (requires { frame.contactForce.size(); }) add("contactForce", frame.contactForce);
    if constexpr (requires { frame.wallForce.size(); }) add("wallForce", frame.wallForce);
    return out;
}

// CSV header + one row per fiber: time,fiber,x,y,z,r,rOverR,vx,vy,vz,px,py,pz,pzpz,bent,broken,
// bending,length,diameter,volume[,extra columns].
std::string fiberTable(const io::FiberFrame& frame, const std::vector<FiberMeasure>& measures,
                       const nozzle::NozzleGeometry& g, const std::vector<FiberColumn>& extra);

} // namespace fnz::postproc
