// HDF5 fiber output of fiberDEM (DESIGN.md section 6): the writer used by the engine and the
// reader used by fiberPost. The schema is documented in dem/README.md.
//
// CONTRACT (fixed before implementation): fiberPost is written against FiberFrame and
// FiberFileReader below. Fields may be added; the ones here keep their names and meaning.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fnz::io {

// One output frame. Per-fiber arrays have one entry per fiber present in the frame (fibers may
// enter and leave the domain, so fiberId is the persistent identity, not the array index).
struct FiberFrame {
    double time = 0.0; // s
    long step = 0;

    std::vector<long> fiberId;
    std::vector<Eigen::Vector3d> centroid;    // m
    std::vector<Eigen::Vector3d> orientation; // unit vector between end-ring centroids
    std::vector<int> fiberState;              // bit 0: bent, bit 1: broken

    // Per-sphere arrays, filled only when requested from the reader.
    std::vector<Eigen::Vector3d> position; // m
    std::vector<Eigen::Vector3d> velocity; // m/s
    std::vector<long> sphereFiber;         // fiberId of each sphere
    std::vector<double> radius;            // m

    // Added after the contract. Fiber topology (always filled): fiber f owns the per-sphere entries
    // [firstSphere[f], firstSphere[f] + sphereCount[f]), in rings of spheresPerRing[f] spheres.
    std::vector<long> firstSphere;
    std::vector<long> sphereCount;
    std::vector<int> spheresPerRing;
    // Filled with the spheres: angular velocity (rad/s) and the bonds, as frame-local sphere indices
    // with their state (0 intact, 1 broken).
    std::vector<Eigen::Vector3d> angularVelocity;
    std::vector<std::array<long, 2>> bondSpheres;
    std::vector<int> bondState;

    // Contacts (scenes with physics/contacts or physics/walls; empty otherwise), one entry per fiber,
    // at the frame's state: touching sphere pairs with other fibers, the largest of those pair forces (N),
    // the magnitude of the summed fiber-fiber contact force (N) and of the summed wall force (N).
    std::vector<long> contacts;
    std::vector<double> maxContactForce;
    std::vector<double> contactForce;
    std::vector<double> wallForce;
    // With the spheres: contact force on each sphere, pairs and walls (N).
    std::vector<Eigen::Vector3d> sphereContactForce;
};

// Writes <case>/dem/fibers.h5 frame by frame, and its ParaView companion fibers.xmf next to it.
// A frame becomes visible to readers only once complete (root attribute frameCount, then a flush).
class FiberFileWriter {
public:
    // Creates (truncates) the file; string attributes go to the root group next to the format ones.
    FiberFileWriter(const std::filesystem::path& file, const std::vector<std::pair<std::string, std::string>>& attributes);
    ~FiberFileWriter();
    FiberFileWriter(const FiberFileWriter&) = delete;
    FiberFileWriter& operator=(const FiberFileWriter&) = delete;

    // The frame must have its per-sphere arrays filled. The .xmf is refreshed at most every
    // xmfRefreshSeconds (it is rewritten whole) and always by finish() and the destructor.
    void write(const FiberFrame& frame);
    void finish();
    static constexpr double xmfRefreshSeconds = 2.0;
    std::size_t frameCount() const;

private:
    struct Impl;
    Impl* impl_;
};

// Restart of a run (dem/README.md, "Checkpoints and restart"): moves <file> aside to <file>.old (unless an
// interrupted earlier restart left one: that is the original), creates <file> afresh and copies the first
// keepFrames complete frames of the old file into it; the .old file is removed once the copy is complete,
// so a kill at any moment loses nothing. Throws fnz::InputError naming the file (and puts it back) if it
// holds fewer complete frames.
std::unique_ptr<FiberFileWriter> resumeFiberFile(const std::filesystem::path& file,
                                                 const std::vector<std::pair<std::string, std::string>>& attributes,
                                                 std::size_t keepFrames);

// Name and version stored in the root attributes "format" and "formatVersion".
inline constexpr const char* fiberFileFormat = "fiber-nozzle fibers";
inline constexpr long fiberFileVersion = 1;

class FiberFileReader {
public:
    // Opens <case>/dem/fibers.h5; throws fnz::InputError naming the file if it is missing,
    // not a fiber-nozzle file, or unreadable. Only complete frames are visible.
    explicit FiberFileReader(const std::filesystem::path& file);
    ~FiberFileReader();
    FiberFileReader(const FiberFileReader&) = delete;
    FiberFileReader& operator=(const FiberFileReader&) = delete;

    std::size_t frameCount() const;
    FiberFrame frame(std::size_t index, bool withSpheres = false) const;
    // A string attribute of the root group, e.g. "scene" (the effective fiberCloudProperties).
    std::string attribute(const std::string& name) const;

private:
    bool frameReadable(std::size_t index) const;
    FiberFrame readFrame(std::size_t index, bool withSpheres) const;
    struct Impl;
    Impl* impl_;
};

} // namespace fnz::io
