// Fiber-wall loads on the nozzle wall over a time window (the paper's wall data, for nozzle wear): the
// DEM's per-face tallies, cumulative from the start of the run (dem/io/FiberFile.h, group wall), differenced
// between the first and the last frame of the window into mean loads per mesh-wall face, pressures, an
// Archard wear rate per area and their axial profile with batch-means standard errors. Method:
// postproc/README.md ("Fiber-wall loads").
#pragma once

#include "NozzleGeometry.h"
#include "PolyMesh.h"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace fnz::postproc {

// One frame's tallies (FiberFrame::wallFace...): per mesh face, integrals from the start of the run.
struct WallTally {
    double time = 0.0;                        // s
    std::vector<long> face;                   // mesh face index, increasing
    std::vector<Eigen::Vector3d> impulse;     // N s, force of the fibers on the face
    std::vector<double> normalImpulse;        // N s, its part pressing into the wall
    std::vector<double> tangentialImpulse;    // N s, the magnitude of its tangential part
    std::vector<double> wear;                 // J, integral of F_n |v_slip| dt
    std::vector<double> contactTime;          // s, summed over the spheres pressing on the face
};

// Window means of one face: (last - first) / (t_last - t_first).
struct WallFaceLoad {
    long face = 0;                                   // mesh face
    int patch = 0;                                   // its patch (mesh patch index); local face = face - start
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(); // face centre, m
    double area = 0.0;                               // |S_f|, m2
    Eigen::Vector3d force = Eigen::Vector3d::Zero(); // mean force of the fibers on the face, N
    double normalLoad = 0.0;                         // mean normal force, N
    double tangentialLoad = 0.0;                     // mean magnitude of the tangential force, N
    double wearPower = 0.0;                          // mean F_n |v_slip|, W
    double contactFraction = 0.0;                    // contact time / window: mean number of touching spheres
};

// Equal axial bins over [0, totalLength] by face-centre z: sums over the bin's faces.
struct WallAxialBin {
    double zLo = 0.0, zHi = 0.0;
    std::string section;       // barrel, cone or capillary at the bin's centre
    double radius = 0.0;       // nominal wall radius R(z) at the centre, m
    std::size_t faces = 0;
    double area = 0.0;         // m2
    double normalLoad = 0.0, normalLoadStdError = 0.0; // N (sum over the faces)
    double tangentialLoad = 0.0;                       // N
    double wearPower = 0.0, wearPowerStdError = 0.0;   // W
    double contacts = 0.0;     // mean number of touching spheres
};

struct WallLoads {
    double tFirst = 0.0, tLast = 0.0; // s: the window
    std::size_t frames = 0;           // frames in the window (intervals: frames - 1)
    std::size_t batches = 0;          // batches of the standard errors (0: too few intervals, SE NaN)
    std::vector<WallFaceLoad> faces;  // in the tallies' order
    std::vector<WallAxialBin> axial;
    // The whole wall: sums over the faces, N and W, with batch-means standard errors.
    double normalLoad = 0.0, normalLoadStdError = 0.0, tangentialLoad = 0.0, wearPower = 0.0,
           wearPowerStdError = 0.0;
};

// Whether a patch is part of the wall the DEM tallies: type wall, or named or grouped "wall".
bool isWallPatch(const mesh::Patch& p);

// The window's tallies fed frame by frame in time order (the frames need not be held in memory).
// Checks every frame (the messages start with `where`, naming the frame file): arrays of one length,
// finite values; in the first frame every face a face of a wall patch, increasing; every later frame
// the same faces at a later time, with cumulative tallies that do not decrease.
class WallLoadWindow {
public:
    WallLoadWindow(const mesh::PolyMesh& mesh, const nozzle::NozzleGeometry& g, int axialBins);
    ~WallLoadWindow();
    void add(const WallTally& t, const std::string& where);
    std::size_t frames() const;
    // Needs two frames. Standard errors: batch means over the per-interval rates (SteadyState.h).
    WallLoads result(std::size_t batches) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// wallLoad.csv: face,patch,x,y,z,r,area,normalLoad,tangentialLoad,normalPressure,tangentialPressure,
// wearRate,contactFraction,forceX,forceY,forceZ (m, m2, N, Pa, W/m2).
std::string wallLoadTable(const WallLoads& w, const mesh::PolyMesh& mesh);
// wallLoadAxial.csv: zLo,zHi,section,radius,faces,area,normalLoad,normalLoadPerLength,
// normalLoadPerLengthStdError,tangentialLoadPerLength,normalPressure,wearRate,wearRateStdError,contacts.
std::string wallLoadAxialTable(const WallLoads& w);

} // namespace fnz::postproc
