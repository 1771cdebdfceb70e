// HDF5 fiber output of fiberDEM: the writer used by the engine and the reader used by fiberPost. The
// layout and schema are documented in dem/README.md ("Output").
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

struct XdmfFrame;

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

    // Fiber-wall loads on the flow mesh's wall (flow foam with walls; empty otherwise), summed from the start
    // of the run to this frame, per wall face (group "wall"): the mesh face index, the impulse the fibers
    // exerted on it (N s), its normal and tangential parts (N s), the wear integral of normal force times
    // sliding speed (J) and the contact time (s, summed over touching spheres). Differences between two
    // frames over their time difference are the window's mean loads.
    std::vector<long> wallFace;
    std::vector<Eigen::Vector3d> wallImpulse;
    std::vector<double> wallNormalImpulse, wallTangentialImpulse, wallWear, wallContactTime;
};

// Writes <case>/dem/fibers.h5 (the index) and one HDF5 file per frame, <case>/dem/frames/000000.h5, ...,
// with the ParaView companion fibers.xmf next to the index (layout in dem/README.md, "Output"). Every file is
// built in memory and published whole (PublishedFile.h): a kill at any moment leaves only complete files,
// and the index and the .xmf list only frames whose files are complete.
class FiberFileWriter {
public:
    // Starts a run: publishes an index without frames (string attributes go to its root group next to the
    // format ones), then removes the frame files of an earlier run.
    FiberFileWriter(const std::filesystem::path& file, const std::vector<std::pair<std::string, std::string>>& attributes);
    ~FiberFileWriter();
    FiberFileWriter(const FiberFileWriter&) = delete;
    FiberFileWriter& operator=(const FiberFileWriter&) = delete;

    // The frame must have its per-sphere arrays filled. Its file is published at once; the index is
    // republished when that costs at most 1/indexCostShare of the time since it was last published, the .xmf
    // at most every xmfRefreshSeconds; flush() and finish() publish both.
    void write(const FiberFrame& frame);
    void flush();
    void finish();
    static constexpr double xmfRefreshSeconds = 2.0;
    static constexpr double indexCostShare = 20.0;
    std::size_t frameCount() const; // frames whose files are published

private:
    friend std::unique_ptr<FiberFileWriter> resumeFiberFile(const std::filesystem::path&,
                                                            const std::vector<std::pair<std::string, std::string>>&,
                                                            std::size_t);
    struct Impl;
    FiberFileWriter(Impl* impl);
    Impl* impl_;
};

// Restart of a run (dem/README.md, "Checkpoints and restart"): the first keepFrames frames of the run in
// <file> are kept in place, the index and the .xmf republished with them, and later frame files removed.
// Throws fnz::InputError naming the file if it lists fewer frames, a kept frame file is missing, or it is of
// format version 1 (frames inside fibers.h5: rerun with -fresh).
std::unique_ptr<FiberFileWriter> resumeFiberFile(const std::filesystem::path& file,
                                                 const std::vector<std::pair<std::string, std::string>>& attributes,
                                                 std::size_t keepFrames);

// Name and version stored in the root attributes "format" and "formatVersion" of the index; frame files
// carry fiberFrameFormat. Version 1: frames were groups /frames/NNNNNN of fibers.h5 (still read).
inline constexpr const char* fiberFileFormat = "fiber-nozzle fibers";
inline constexpr const char* fiberFrameFormat = "fiber-nozzle frame";
inline constexpr long fiberFileVersion = 2;
// The file of frame `index`, relative to the index's directory: "frames/000000.h5".
std::string frameFileName(std::size_t index);

class FiberFileReader {
public:
    // Opens <case>/dem/fibers.h5; throws fnz::InputError naming the file if it is missing,
    // not a fiber-nozzle file, or unreadable. Only the frames the index lists are visible.
    explicit FiberFileReader(const std::filesystem::path& file);
    ~FiberFileReader();
    FiberFileReader(const FiberFileReader&) = delete;
    FiberFileReader& operator=(const FiberFileReader&) = delete;

    std::size_t frameCount() const;
    long version() const; // formatVersion of the file
    FiberFrame frame(std::size_t index, bool withSpheres = false) const;
    // A string attribute of the root group, e.g. "scene" (the effective fiberCloudProperties).
    std::string attribute(const std::string& name) const;

private:
    friend std::unique_ptr<FiberFileWriter> resumeFiberFile(const std::filesystem::path&,
                                                            const std::vector<std::pair<std::string, std::string>>&,
                                                            std::size_t);
    std::vector<XdmfFrame> frameTable(std::size_t count) const; // version 2: what the .xmf needs of the first frames
    bool frameReadable(std::size_t index) const;
    FiberFrame readFrame(std::size_t index, bool withSpheres) const;
    struct Impl;
    Impl* impl_;
};

} // namespace fnz::io
