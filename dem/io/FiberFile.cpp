#include "FiberFile.h"

#include "Hdf5Handles.h"
#include "InputError.h"
#include "TextFile.h"
#include "PublishedFile.h"
#include "Xdmf.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace fnz::io {

namespace fs = std::filesystem;

namespace {

std::string frameGroup(std::size_t index)
{
    char name[32];
    std::snprintf(name, sizeof name, "/frames/%06zu", index);
    return name;
}

std::vector<double> flatten(const std::vector<Eigen::Vector3d>& v)
{
    std::vector<double> out;
    out.reserve(3 * v.size());
    for (const Eigen::Vector3d& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
    return out;
}

std::vector<Eigen::Vector3d> unflatten(const std::vector<double>& d)
{
    std::vector<Eigen::Vector3d> out(d.size() / 3);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = Eigen::Vector3d(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
    return out;
}

void write3(hid_t g, const std::string& name, const std::vector<Eigen::Vector3d>& v)
{
    const std::vector<double> flat = flatten(v);
    h5::writeDoubles(g, name, flat.data(), v.size(), 3);
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Frame files

std::string frameFileName(std::size_t index)
{
    char name[40];
    std::snprintf(name, sizeof name, "frames/%06zu.h5", index);
    return name;
}

namespace {

// Publishes the frame file at `path`: root attributes format, formatVersion, time, step; groups sphere, fiber, bond.
void publishFrameFile(const fs::path& path, const FiberFrame& fr, std::size_t index, XdmfFrame& info)
{
    const h5::Handle h5 = h5::createMemoryFile("frame " + std::to_string(index));
    const hid_t root = h5.id();
    h5::setStringAttribute(root, "format", fiberFrameFormat);
    h5::setLongAttribute(root, "formatVersion", fiberFileVersion);
    h5::setDoubleAttribute(root, "time", fr.time);
    h5::setLongAttribute(root, "step", fr.step);

    const std::size_t ns = fr.position.size(), nf = fr.fiberId.size();
    std::vector<double> pzpz(ns), fiberPzPz(nf);
    for (std::size_t f = 0; f < nf; ++f) {
        fiberPzPz[f] = fr.orientation[f].z() * fr.orientation[f].z();
        for (long k = fr.firstSphere[f]; k < fr.firstSphere[f] + fr.sphereCount[f]; ++k) pzpz[k] = fiberPzPz[f];
    }
    // Fiber axes for ParaView: ring centroids, one XDMF Mixed polyline (type 2, node count, ids) per fiber.
    std::vector<Eigen::Vector3d> axis;
    std::vector<long> topology;
    std::size_t allRings = 0;
    for (std::size_t f = 0; f < nf; ++f) allRings += static_cast<std::size_t>(fr.sphereCount[f] / fr.spheresPerRing[f]);
    axis.reserve(allRings); // sized up front (doubling would leave up to half unused)
    topology.reserve(allRings + 2 * nf);
    for (std::size_t f = 0; f < nf; ++f) {
        const long m = fr.spheresPerRing[f], rings = fr.sphereCount[f] / m;
        topology.insert(topology.end(), {2, rings});
        for (long ring = 0; ring < rings; ++ring) {
            Eigen::Vector3d c = Eigen::Vector3d::Zero();
            for (long k = 0; k < m; ++k) c += fr.position[fr.firstSphere[f] + ring * m + k];
            topology.push_back(static_cast<long>(axis.size()));
            axis.push_back(c / static_cast<double>(m));
        }
    }
    {
        h5::Handle sphere = h5::createGroup(root, "sphere");
        write3(sphere.id(), "position", fr.position);
        write3(sphere.id(), "velocity", fr.velocity);
        write3(sphere.id(), "angularVelocity", fr.angularVelocity);
        h5::writeLongs(sphere.id(), "fiber", fr.sphereFiber.data(), ns, 1);
        h5::writeDoubles(sphere.id(), "radius", fr.radius.data(), ns, 1);
        h5::writeDoubles(sphere.id(), "pzpz", pzpz.data(), ns, 1);
        if (!fr.sphereContactForce.empty()) write3(sphere.id(), "contactForce", fr.sphereContactForce);
    }
    {
        h5::Handle fiber = h5::createGroup(root, "fiber");
        h5::writeLongs(fiber.id(), "id", fr.fiberId.data(), nf, 1);
        write3(fiber.id(), "centroid", fr.centroid);
        write3(fiber.id(), "orientation", fr.orientation);
        h5::writeInts(fiber.id(), "state", fr.fiberState.data(), nf);
        h5::writeDoubles(fiber.id(), "pzpz", fiberPzPz.data(), nf, 1);
        h5::writeLongs(fiber.id(), "firstSphere", fr.firstSphere.data(), nf, 1);
        h5::writeLongs(fiber.id(), "sphereCount", fr.sphereCount.data(), nf, 1);
        h5::writeInts(fiber.id(), "spheresPerRing", fr.spheresPerRing.data(), nf);
        write3(fiber.id(), "axisPoints", axis);
        h5::writeLongs(fiber.id(), "axisTopology", topology.data(), topology.size(), 1);
        if (!fr.contacts.empty()) {
            h5::writeLongs(fiber.id(), "contacts", fr.contacts.data(), nf, 1);
            h5::writeDoubles(fiber.id(), "maxContactForce", fr.maxContactForce.data(), nf, 1);
            h5::writeDoubles(fiber.id(), "contactForce", fr.contactForce.data(), nf, 1);
            h5::writeDoubles(fiber.id(), "wallForce", fr.wallForce.data(), nf, 1);
        }
    }
    if (!fr.wallFace.empty()) {
        const std::size_t nw = fr.wallFace.size();
        h5::Handle wall = h5::createGroup(root, "wall");
        h5::writeLongs(wall.id(), "face", fr.wallFace.data(), nw, 1);
        write3(wall.id(), "impulse", fr.wallImpulse);
        h5::writeDoubles(wall.id(), "normalImpulse", fr.wallNormalImpulse.data(), nw, 1);
        h5::writeDoubles(wall.id(), "tangentialImpulse", fr.wallTangentialImpulse.data(), nw, 1);
        h5::writeDoubles(wall.id(), "wear", fr.wallWear.data(), nw, 1);
        h5::writeDoubles(wall.id(), "contactTime", fr.wallContactTime.data(), nw, 1);
    }
    {
        h5::Handle bond = h5::createGroup(root, "bond");
        h5::writeLongs(bond.id(), "spheres", fr.bondSpheres.empty() ? nullptr : fr.bondSpheres[0].data(), fr.bondSpheres.size(), 2);
        h5::writeInts(bond.id(), "state", fr.bondState.data(), fr.bondState.size());
    }
    info = {frameFileName(index), fr.time, ns, nf, axis.size(), topology.size(), !fr.sphereContactForce.empty(),
            !fr.contacts.empty()};
    publishFile(path, h5::memoryFileView(root)); // from HDF5's own buffer: no second copy of the frame
}

// The index: format attributes, the run's string attributes, frameCount and the frame files' name pattern;
// per frame its time and the sizes the .xmf needs. (No HDF5 external links to the frame files: h5dump follows
// them, and dumping an index of 1,857 links took 47 s and 1.2 GB.)
void publishIndexFile(const fs::path& path, const std::vector<std::pair<std::string, std::string>>& attributes,
                      const std::vector<XdmfFrame>& frames)
{
    const h5::Handle h5 = h5::createMemoryFile("index");
    const hid_t root = h5.id();
    h5::setStringAttribute(root, "format", fiberFileFormat);
    h5::setLongAttribute(root, "formatVersion", fiberFileVersion);
    h5::setStringAttribute(root, "units", "SI");
    for (const auto& [name, value] : attributes) h5::setStringAttribute(root, name, value);
    h5::setLongAttribute(root, "frameCount", static_cast<long>(frames.size()));
    h5::setStringAttribute(root, "frameFiles", "frames/%06d.h5 (frame k in frames/000000.h5, frames/000001.h5, ...)");
    std::vector<double> time;
    std::vector<long> spheres, fibers, points, topology, contacts;
    for (const XdmfFrame& f : frames) {
        time.push_back(f.time);
        spheres.push_back(static_cast<long>(f.spheres));
        fibers.push_back(static_cast<long>(f.fibers));
        points.push_back(static_cast<long>(f.axisPoints));
        topology.push_back(static_cast<long>(f.topologyLength));
        contacts.push_back((f.sphereContacts ? 1 : 0) + (f.fiberContacts ? 2 : 0));
    }
    h5::Handle table = h5::createGroup(root, "frameTable");
    h5::writeDoubles(table.id(), "time", time.data(), time.size(), 1);
    h5::writeLongs(table.id(), "spheres", spheres.data(), spheres.size(), 1);
    h5::writeLongs(table.id(), "fibers", fibers.data(), fibers.size(), 1);
    h5::writeLongs(table.id(), "axisPoints", points.data(), points.size(), 1);
    h5::writeLongs(table.id(), "axisTopologyLength", topology.data(), topology.size(), 1);
    h5::writeLongs(table.id(), "contactFields", contacts.data(), contacts.size(), 1);
    publishFile(path, h5::memoryFileBytes(root));
}

// Frame files of the run in dir/frames from index `first` on (an earlier run's, or frames after a checkpoint).
void removeFrameFiles(const fs::path& dir, std::size_t first)
{
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir / "frames", ec)) {
        const std::string name = e.path().filename().string();
        const bool frame = name.size() > 3 && name.substr(name.size() - 3) == ".h5" &&
                           name.find_first_not_of("0123456789") == name.size() - 3;
        if (frame && std::stoull(name.substr(0, name.size() - 3)) >= first) fs::remove(e.path(), ec);
    }
    removeStaleParts(dir / "frames");
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Writer

struct FiberFileWriter::Impl {
    fs::path file, dir, xmf;
    std::vector<std::pair<std::string, std::string>> attributes;
    std::vector<XdmfFrame> frames;
    std::size_t framesInIndex = 0, framesInXmf = 0;
    using Clock = std::chrono::steady_clock;
    Clock::time_point indexWritten = Clock::now(), xmfWritten = Clock::now();
    double indexSeconds = 0.0; // how long the last index took to publish

    void publishIndex()
    {
        const auto start = Clock::now();
        publishIndexFile(file, attributes, frames);
        framesInIndex = frames.size();
        indexWritten = Clock::now();
        indexSeconds = std::chrono::duration<double>(indexWritten - start).count();
    }
    void writeXmf()
    {
        publishFile(xmf, xdmfText({frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(framesInIndex)}));
        framesInXmf = framesInIndex;
        xmfWritten = Clock::now();
    }
    // The index and the .xmf of the frames so far, the stale pieces of a killed writer removed.
    void start(std::size_t keepFrames)
    {
        fs::create_directories(dir / "frames");
        removeStaleParts(dir);
        publishIndex();
        removeFrameFiles(dir, keepFrames);
        writeXmf();
    }
};

FiberFileWriter::FiberFileWriter(Impl* impl) : impl_(impl) {}

FiberFileWriter::FiberFileWriter(const fs::path& file, const std::vector<std::pair<std::string, std::string>>& attributes)
    : impl_(new Impl)
{
    try {
        h5::silenceErrorStack();
        impl_->file = file;
        impl_->dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
        impl_->xmf = fs::path(file).replace_extension(".xmf");
        impl_->attributes = attributes;
        impl_->start(0);
    } catch (const std::exception& e) {
        delete impl_;
        throw InputError(file.string() + ": " + e.what());
    }
}

FiberFileWriter::~FiberFileWriter()
{
    try {
        finish();
    } catch (const std::exception&) {
        // The frame files are complete; an index or .xmf behind them is all that is lost.
    }
    delete impl_;
}

void FiberFileWriter::flush()
{
    try {
        if (impl_->framesInIndex != impl_->frames.size()) impl_->publishIndex();
        if (impl_->framesInXmf != impl_->framesInIndex) impl_->writeXmf();
    } catch (const std::exception& e) {
        throw InputError(impl_->file.string() + ": " + e.what());
    }
}

void FiberFileWriter::finish() { flush(); }

std::size_t FiberFileWriter::frameCount() const { return impl_->frames.size(); }

void FiberFileWriter::write(const FiberFrame& fr)
{
    try {
        const std::size_t index = impl_->frames.size();
        XdmfFrame info;
        publishFrameFile(impl_->dir / frameFileName(index), fr, index, info);
        impl_->frames.push_back(info);
        using Clock = Impl::Clock;
        const double sinceIndex = std::chrono::duration<double>(Clock::now() - impl_->indexWritten).count();
        if (sinceIndex >= indexCostShare * impl_->indexSeconds) impl_->publishIndex();
        const std::chrono::duration<double> age = Clock::now() - impl_->xmfWritten;
        if (age.count() >= xmfRefreshSeconds) impl_->writeXmf();
    } catch (const std::exception& e) {
        throw InputError(impl_->file.string() + ": writing frame " + std::to_string(impl_->frames.size()) + ": " + e.what());
    }
}

std::unique_ptr<FiberFileWriter> resumeFiberFile(const fs::path& file,
                                                 const std::vector<std::pair<std::string, std::string>>& attributes,
                                                 std::size_t keepFrames)
{
    h5::silenceErrorStack();
    if (!fs::exists(file)) throw InputError(file.string() + ": missing: the checkpoint continues a run whose frames were here");
    std::vector<XdmfFrame> kept;
    {
        const FiberFileReader reader(file);
        if (reader.version() < 2)
            throw InputError(file.string() + ": format version " + std::to_string(reader.version()) +
                             " (frames inside the file, written by an older fiberDEM) cannot be continued: rerun with "
                             "fiberDEM -fresh to start over");
        if (reader.frameCount() < keepFrames)
            throw InputError(file.string() + ": lists " + std::to_string(reader.frameCount()) +
                             " frames, the checkpoint continues after frame " + std::to_string(keepFrames) +
                             ": rerun with fiberDEM -fresh to start over");
        kept = reader.frameTable(keepFrames);
    }
    const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    for (const XdmfFrame& f : kept)
        if (!fs::is_regular_file(dir / f.file))
            throw InputError((dir / f.file).string() + ": missing: the checkpoint continues a run whose frames were here; "
                             "rerun with fiberDEM -fresh to start over");
    auto* impl = new FiberFileWriter::Impl;
    impl->file = file;
    impl->dir = dir;
    impl->xmf = fs::path(file).replace_extension(".xmf");
    impl->attributes = attributes;
    impl->frames = std::move(kept);
    std::unique_ptr<FiberFileWriter> writer(new FiberFileWriter(impl));
    try {
        impl->start(keepFrames);
    } catch (const std::exception& e) {
        throw InputError(file.string() + ": " + e.what());
    }
    return writer;
}

// ---------------------------------------------------------------------------------------------
// Reader

struct FiberFileReader::Impl {
    fs::path file, dir;
    h5::Handle h5;
    std::size_t frames = 0;
    long version = 0;
};

FiberFileReader::FiberFileReader(const fs::path& file) : impl_(new Impl)
{
    impl_->file = file;
    impl_->dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    try {
        h5::silenceErrorStack();
        if (!fs::exists(file)) throw std::runtime_error("file not found");
        if (H5Fis_hdf5(file.c_str()) <= 0) throw std::runtime_error("not an HDF5 file");
        const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        if (id < 0)
            throw std::runtime_error("HDF5 cannot open it: the file is truncated or damaged (cut short by a full disk, "
                                     "a copy or a crash); rerun fiberDEM for this case");
        impl_->h5 = h5::Handle(id, H5Fclose, "file");
        const hid_t root = impl_->h5.id();
        if (!h5::hasAttribute(root, "format") || h5::stringAttribute(root, "format") != fiberFileFormat)
            throw std::runtime_error(std::string("not a fiber-nozzle fiber file (root attribute 'format' is not '") +
                                     fiberFileFormat + "')");
        impl_->version = h5::longAttribute(root, "formatVersion");
        if (impl_->version > fiberFileVersion)
            throw std::runtime_error("format version " + std::to_string(impl_->version) + " is newer than this reader (" +
                                     std::to_string(fiberFileVersion) + ")");
        impl_->frames = static_cast<std::size_t>(h5::longAttribute(root, "frameCount"));
        // Version 1: a run killed inside a flush could leave frameCount ahead of the frames that reached the
        // disk; the trailing frames whose data do not read back are not visible. (Version 2 lists only
        // published frame files.)
        if (impl_->version == 1)
            while (impl_->frames > 0 && !frameReadable(impl_->frames - 1)) --impl_->frames;
    } catch (const std::exception& e) {
        delete impl_;
        throw InputError(file.string() + ": " + e.what());
    }
}

FiberFileReader::~FiberFileReader() { delete impl_; }

bool FiberFileReader::frameReadable(std::size_t index) const
{
    try {
        readFrame(index, true);
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

std::size_t FiberFileReader::frameCount() const { return impl_->frames; }
long FiberFileReader::version() const { return impl_->version; }

std::vector<XdmfFrame> FiberFileReader::frameTable(std::size_t count) const
{
    try {
        const h5::Handle table = h5::openGroup(impl_->h5.id(), "frameTable");
        const std::vector<double> time = h5::readDoubles(table.id(), "time", 1);
        const std::vector<long> spheres = h5::readLongs(table.id(), "spheres", 1), fibers = h5::readLongs(table.id(), "fibers", 1),
                                points = h5::readLongs(table.id(), "axisPoints", 1),
                                topology = h5::readLongs(table.id(), "axisTopologyLength", 1),
                                contacts = h5::readLongs(table.id(), "contactFields", 1);
        for (std::size_t n : {time.size(), spheres.size(), fibers.size(), points.size(), topology.size(), contacts.size()})
            if (n < count) throw std::runtime_error("frameTable lists " + std::to_string(n) + " frames, expected " + std::to_string(count));
        std::vector<XdmfFrame> out;
        for (std::size_t k = 0; k < count; ++k)
            out.push_back({frameFileName(k), time[k], static_cast<std::size_t>(spheres[k]), static_cast<std::size_t>(fibers[k]),
                           static_cast<std::size_t>(points[k]), static_cast<std::size_t>(topology[k]), (contacts[k] & 1) != 0,
                           (contacts[k] & 2) != 0});
        return out;
    } catch (const std::exception& e) {
        throw InputError(impl_->file.string() + ": " + e.what());
    }
}

std::string FiberFileReader::attribute(const std::string& name) const
{
    try {
        return h5::stringAttribute(impl_->h5.id(), name);
    } catch (const std::exception& e) {
        throw InputError(impl_->file.string() + ": " + e.what());
    }
}

FiberFrame FiberFileReader::frame(std::size_t index, bool withSpheres) const
{
    if (index >= impl_->frames)
        throw InputError(impl_->file.string() + ": frame " + std::to_string(index) + " does not exist (the file has " +
                         std::to_string(impl_->frames) + " frames)");
    try {
        return readFrame(index, withSpheres);
    } catch (const std::exception& e) {
        const std::string where = impl_->version == 1 ? impl_->file.string() : (impl_->dir / frameFileName(index)).string();
        throw InputError(where + ": frame " + std::to_string(index) + ": " + e.what());
    }
}

FiberFrame FiberFileReader::readFrame(std::size_t index, bool withSpheres) const
{
    FiberFrame fr;
    // Version 2: the frame's own file (its root group); version 1: the frame's group in this file.
    h5::Handle frameFile;
    if (impl_->version >= 2) {
        const fs::path path = impl_->dir / frameFileName(index);
        if (!fs::exists(path)) throw std::runtime_error("file not found");
        frameFile = h5::Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "the frame file");
    }
    const h5::Handle group = h5::openGroup(impl_->version >= 2 ? frameFile.id() : impl_->h5.id(),
                                           impl_->version >= 2 ? std::string("/") : frameGroup(index));
    fr.time = h5::doubleAttribute(group.id(), "time");
    fr.step = h5::longAttribute(group.id(), "step");
    const h5::Handle fiber = h5::openGroup(group.id(), "fiber");
    fr.fiberId = h5::readLongs(fiber.id(), "id", 1);
    fr.centroid = unflatten(h5::readDoubles(fiber.id(), "centroid", 3));
    fr.orientation = unflatten(h5::readDoubles(fiber.id(), "orientation", 3));
    fr.fiberState = h5::readInts(fiber.id(), "state");
    fr.firstSphere = h5::readLongs(fiber.id(), "firstSphere", 1);
    fr.sphereCount = h5::readLongs(fiber.id(), "sphereCount", 1);
    fr.spheresPerRing = h5::readInts(fiber.id(), "spheresPerRing");
    if (h5::exists(fiber.id(), "contacts")) {
        fr.contacts = h5::readLongs(fiber.id(), "contacts", 1);
        fr.maxContactForce = h5::readDoubles(fiber.id(), "maxContactForce", 1);
        fr.contactForce = h5::readDoubles(fiber.id(), "contactForce", 1);
        fr.wallForce = h5::readDoubles(fiber.id(), "wallForce", 1);
    }
    if (h5::exists(group.id(), "wall")) {
        const h5::Handle wall = h5::openGroup(group.id(), "wall");
        fr.wallFace = h5::readLongs(wall.id(), "face", 1);
        fr.wallImpulse = unflatten(h5::readDoubles(wall.id(), "impulse", 3));
        fr.wallNormalImpulse = h5::readDoubles(wall.id(), "normalImpulse", 1);
        fr.wallTangentialImpulse = h5::readDoubles(wall.id(), "tangentialImpulse", 1);
        fr.wallWear = h5::readDoubles(wall.id(), "wear", 1);
        fr.wallContactTime = h5::readDoubles(wall.id(), "contactTime", 1);
        const std::size_t nw = fr.wallFace.size();
        if (fr.wallImpulse.size() != nw || fr.wallNormalImpulse.size() != nw || fr.wallTangentialImpulse.size() != nw ||
            fr.wallWear.size() != nw || fr.wallContactTime.size() != nw)
            throw std::runtime_error("group wall: arrays of different lengths");
    }
    if (!withSpheres) return fr;
    const h5::Handle sphere = h5::openGroup(group.id(), "sphere");
    fr.position = unflatten(h5::readDoubles(sphere.id(), "position", 3));
    fr.velocity = unflatten(h5::readDoubles(sphere.id(), "velocity", 3));
    fr.angularVelocity = unflatten(h5::readDoubles(sphere.id(), "angularVelocity", 3));
    fr.sphereFiber = h5::readLongs(sphere.id(), "fiber", 1);
    fr.radius = h5::readDoubles(sphere.id(), "radius", 1);
    if (h5::exists(sphere.id(), "contactForce")) fr.sphereContactForce = unflatten(h5::readDoubles(sphere.id(), "contactForce", 3));
    const h5::Handle bond = h5::openGroup(group.id(), "bond");
    const std::vector<long> pairs = h5::readLongs(bond.id(), "spheres", 2);
    for (std::size_t k = 0; k + 1 < pairs.size(); k += 2) fr.bondSpheres.push_back({pairs[k], pairs[k + 1]});
    fr.bondState = h5::readInts(bond.id(), "state");
    return fr;
}

} // namespace fnz::io
