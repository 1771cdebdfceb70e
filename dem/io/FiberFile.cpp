#include "FiberFile.h"

#include "Hdf5Handles.h"
#include "InputError.h"
#include "TextFile.h"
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
// Writer

struct FiberFileWriter::Impl {
    fs::path file, xmf;
    h5::Handle h5;
    std::vector<XdmfFrame> frames;
    std::size_t framesInXmf = 0;
    std::chrono::steady_clock::time_point xmfWritten = std::chrono::steady_clock::now();

    void writeXmf()
    {
        foam::writeFileAtomic(xmf, xdmfText(file.filename().string(), frames));
        framesInXmf = frames.size();
        xmfWritten = std::chrono::steady_clock::now();
    }
};

FiberFileWriter::FiberFileWriter(const fs::path& file, const std::vector<std::pair<std::string, std::string>>& attributes)
    : impl_(new Impl)
{
    try {
        h5::silenceErrorStack();
        impl_->file = file;
        impl_->xmf = fs::path(file).replace_extension(".xmf");
        fs::create_directories(file.parent_path());
        impl_->h5 = h5::Handle(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "file");
        const hid_t root = impl_->h5.id();
        h5::setStringAttribute(root, "format", fiberFileFormat);
        h5::setLongAttribute(root, "formatVersion", fiberFileVersion);
        h5::setStringAttribute(root, "units", "SI");
        for (const auto& [name, value] : attributes) h5::setStringAttribute(root, name, value);
        h5::setLongAttribute(root, "frameCount", 0);
        h5::createGroup(root, "frames");
        H5Fflush(root, H5F_SCOPE_GLOBAL);
        foam::writeFileAtomic(impl_->xmf, xdmfText(file.filename().string(), {}));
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
        // The frames themselves are already in the .h5; a stale .xmf is all that is lost.
    }
    delete impl_;
}

void FiberFileWriter::finish()
{
    if (impl_->framesInXmf != impl_->frames.size()) impl_->writeXmf();
}

std::size_t FiberFileWriter::frameCount() const { return impl_->frames.size(); }

void FiberFileWriter::write(const FiberFrame& fr)
{
    try {
        const std::size_t index = impl_->frames.size();
        const std::string name = frameGroup(index);
        const hid_t root = impl_->h5.id();
        h5::Handle group = h5::createGroup(root, name);
        h5::setDoubleAttribute(group.id(), "time", fr.time);
        h5::setLongAttribute(group.id(), "step", fr.step);

        const std::size_t ns = fr.position.size(), nf = fr.fiberId.size();
        std::vector<double> pzpz(ns), fiberPzPz(nf);
        for (std::size_t f = 0; f < nf; ++f) {
            fiberPzPz[f] = fr.orientation[f].z() * fr.orientation[f].z();
            for (long k = fr.firstSphere[f]; k < fr.firstSphere[f] + fr.sphereCount[f]; ++k) pzpz[k] = fiberPzPz[f];
        }
        // Fiber axes for ParaView: ring centroids, one XDMF Mixed polyline (type 2, node count, ids) per fiber.
        std::vector<Eigen::Vector3d> axis;
        std::vector<long> topology;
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
            h5::Handle sphere = h5::createGroup(group.id(), "sphere");
            write3(sphere.id(), "position", fr.position);
            write3(sphere.id(), "velocity", fr.velocity);
            write3(sphere.id(), "angularVelocity", fr.angularVelocity);
            h5::writeLongs(sphere.id(), "fiber", fr.sphereFiber.data(), ns, 1);
            h5::writeDoubles(sphere.id(), "radius", fr.radius.data(), ns, 1);
            h5::writeDoubles(sphere.id(), "pzpz", pzpz.data(), ns, 1);
            if (!fr.sphereContactForce.empty()) write3(sphere.id(), "contactForce", fr.sphereContactForce);
        }
        {
            h5::Handle fiber = h5::createGroup(group.id(), "fiber");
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
        {
            h5::Handle bond = h5::createGroup(group.id(), "bond");
            h5::writeLongs(bond.id(), "spheres", fr.bondSpheres.empty() ? nullptr : fr.bondSpheres[0].data(),
                           fr.bondSpheres.size(), 2);
            h5::writeInts(bond.id(), "state", fr.bondState.data(), fr.bondState.size());
        }
        // Publish: the frame counts only once everything above is in the file.
        h5::setLongAttribute(root, "frameCount", static_cast<long>(index + 1));
        if (H5Fflush(root, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("flush failed");
        impl_->frames.push_back({name, fr.time, ns, nf, axis.size(), topology.size(), !fr.sphereContactForce.empty(),
                                 !fr.contacts.empty()});
        const std::chrono::duration<double> age = std::chrono::steady_clock::now() - impl_->xmfWritten;
        if (age.count() >= xmfRefreshSeconds) impl_->writeXmf();
    } catch (const std::exception& e) {
        throw InputError(impl_->file.string() + ": writing frame " + std::to_string(impl_->frames.size()) + ": " + e.what());
    }
}

std::unique_ptr<FiberFileWriter> resumeFiberFile(const fs::path& file,
                                                 const std::vector<std::pair<std::string, std::string>>& attributes,
                                                 std::size_t keepFrames)
{
    fs::path old = file;
    old += ".old";
    std::error_code ec;
    if (!fs::exists(old)) {
        if (!fs::exists(file))
            throw InputError(file.string() + ": missing: the checkpoint continues a run whose frames were here");
        fs::rename(file, old, ec);
        if (ec) throw InputError(file.string() + ": cannot move it aside for the restart: " + ec.message());
    }
    auto restore = [&] {
        fs::remove(file, ec);
        fs::rename(old, file, ec);
    };
    try {
        const FiberFileReader reader(old);
        if (reader.frameCount() < keepFrames)
            throw InputError(file.string() + ": holds " + std::to_string(reader.frameCount()) +
                             " complete frames, the checkpoint continues after frame " + std::to_string(keepFrames) +
                             ": rerun with fiberDEM -fresh to start over");
        auto writer = std::make_unique<FiberFileWriter>(file, attributes);
        for (std::size_t k = 0; k < keepFrames; ++k) writer->write(reader.frame(k, true));
        writer->finish();
        fs::remove(old, ec);
        return writer;
    } catch (...) {
        restore();
        throw;
    }
}

// ---------------------------------------------------------------------------------------------
// Reader

struct FiberFileReader::Impl {
    fs::path file;
    h5::Handle h5;
    std::size_t frames = 0;
};

FiberFileReader::FiberFileReader(const fs::path& file) : impl_(new Impl)
{
    impl_->file = file;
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
        const long version = h5::longAttribute(root, "formatVersion");
        if (version > fiberFileVersion)
            throw std::runtime_error("format version " + std::to_string(version) + " is newer than this reader (" +
                                     std::to_string(fiberFileVersion) + ")");
        impl_->frames = static_cast<std::size_t>(h5::longAttribute(root, "frameCount"));
        // A run killed inside a flush can leave frameCount ahead of the frames that reached the disk:
        // the trailing frames whose data do not read back are not visible.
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
        throw InputError(impl_->file.string() + ": frame " + std::to_string(index) + ": " + e.what());
    }
}

FiberFrame FiberFileReader::readFrame(std::size_t index, bool withSpheres) const
{
    FiberFrame fr;
    const h5::Handle group = h5::openGroup(impl_->h5.id(), frameGroup(index));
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
