#include "Hdf5Handles.h"

#include <stdexcept>

namespace fnz::io::h5 {

Handle::Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close)
{
    if (id_ < 0) throw std::runtime_error("HDF5 could not open or create " + what);
}

Handle::~Handle()
{
    if (id_ >= 0) close_(id_);
}

Handle& Handle::operator=(Handle&& o) noexcept
{
    if (this != &o) {
        if (id_ >= 0) close_(id_);
        id_ = o.id_;
        close_ = o.close_;
        o.id_ = -1;
    }
    return *this;
}

void silenceErrorStack() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle createMemoryFile(const std::string& name)
{
    Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
    if (H5Pset_fapl_core(access.id(), 1 << 20, 0) < 0) throw std::runtime_error("HDF5 cannot use its core driver");
    return Handle(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id()), H5Fclose, "in-memory file " + name);
}

std::string memoryFileBytes(hid_t file)
{
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5 cannot flush the in-memory file");
    const ssize_t size = H5Fget_file_image(file, nullptr, 0);
    if (size < 0) throw std::runtime_error("HDF5 cannot give the in-memory file's image");
    std::string bytes(static_cast<std::size_t>(size), '\0');
    if (H5Fget_file_image(file, bytes.data(), bytes.size()) != size) throw std::runtime_error("HDF5 gave a short file image");
    return bytes;
}

std::string_view memoryFileView(hid_t file)
{
    // After a flush the core driver's buffer holds the whole file, at least up to its end of allocation, which
    // is the image's length (H5Fget_file_image without a buffer); H5Fget_vfd_handle of a core file gives the
    // address of the buffer's pointer.
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5 cannot flush the in-memory file");
    const ssize_t size = H5Fget_file_image(file, nullptr, 0);
    if (size < 0) throw std::runtime_error("HDF5 cannot give the in-memory file's size");
    void* handle = nullptr;
    if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) < 0 || handle == nullptr)
        throw std::runtime_error("HDF5 cannot give the in-memory file's buffer");
    const char* data = *static_cast<const char* const*>(handle);
    if (data == nullptr && size > 0) throw std::runtime_error("HDF5 gave no buffer for the in-memory file");
    return {data, static_cast<std::size_t>(size)};
}

Handle createGroup(hid_t parent, const std::string& name)
{
    return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group '" + name + "'");
}

Handle openGroup(hid_t parent, const std::string& name)
{
    return Handle(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose, "group '" + name + "'");
}

bool exists(hid_t parent, const std::string& name) { return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0; }

namespace {

void writeRaw(hid_t group, const std::string& name, hid_t fileType, hid_t memType, const void* data, std::size_t rows,
              std::size_t cols)
{
    const std::array<hsize_t, 2> dims{rows, cols};
    Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims.data(), nullptr), H5Sclose, "dataspace of '" + name + "'");
    Handle set(H5Dcreate2(group, name.c_str(), fileType, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
               "dataset '" + name + "'");
    if (rows > 0 && H5Dwrite(set.id(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        throw std::runtime_error("HDF5 could not write dataset '" + name + "'");
}

template <class T> std::vector<T> readRaw(hid_t group, const std::string& name, hid_t memType, std::size_t cols)
{
    Handle set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, "dataset '" + name + "'");
    Handle space(H5Dget_space(set.id()), H5Sclose, "dataspace of '" + name + "'");
    std::array<hsize_t, 2> dims{0, 1};
    const int rank = H5Sget_simple_extent_ndims(space.id());
    if (rank < 1 || rank > 2) throw std::runtime_error("dataset '" + name + "' has rank " + std::to_string(rank));
    H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
    if ((rank == 1 ? 1 : dims[1]) != cols)
        throw std::runtime_error("dataset '" + name + "' has " + std::to_string(rank == 1 ? 1 : dims[1]) +
                                 " columns, expected " + std::to_string(cols));
    std::vector<T> out(dims[0] * cols);
    if (!out.empty() && H5Dread(set.id(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
        throw std::runtime_error("HDF5 could not read dataset '" + name + "'");
    return out;
}

} // namespace

void writeDoubles(hid_t g, const std::string& n, const double* d, std::size_t rows, std::size_t cols)
{
    writeRaw(g, n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d, rows, cols);
}
void writeLongs(hid_t g, const std::string& n, const long* d, std::size_t rows, std::size_t cols)
{
    writeRaw(g, n, H5T_STD_I64LE, H5T_NATIVE_LONG, d, rows, cols);
}
void writeInts(hid_t g, const std::string& n, const int* d, std::size_t rows)
{
    writeRaw(g, n, H5T_STD_I32LE, H5T_NATIVE_INT, d, rows, 1);
}
std::vector<double> readDoubles(hid_t g, const std::string& n, std::size_t cols) { return readRaw<double>(g, n, H5T_NATIVE_DOUBLE, cols); }
std::vector<long> readLongs(hid_t g, const std::string& n, std::size_t cols) { return readRaw<long>(g, n, H5T_NATIVE_LONG, cols); }
std::vector<int> readInts(hid_t g, const std::string& n) { return readRaw<int>(g, n, H5T_NATIVE_INT, 1); }

namespace {

void setAttribute(hid_t object, const std::string& name, hid_t fileType, hid_t memType, const void* value)
{
    if (H5Aexists(object, name.c_str()) > 0) H5Adelete(object, name.c_str());
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "attribute space");
    Handle attr(H5Acreate2(object, name.c_str(), fileType, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                "attribute '" + name + "'");
    if (H5Awrite(attr.id(), memType, value) < 0) throw std::runtime_error("HDF5 could not write attribute '" + name + "'");
}

} // namespace

void setStringAttribute(hid_t object, const std::string& name, const std::string& value)
{
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
    H5Tset_size(type.id(), value.empty() ? 1 : value.size());
    H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
    const std::string padded = value.empty() ? std::string(1, '\0') : value;
    setAttribute(object, name, type.id(), type.id(), padded.data());
}

void setDoubleAttribute(hid_t o, const std::string& n, double v) { setAttribute(o, n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v); }
void setLongAttribute(hid_t o, const std::string& n, long v) { setAttribute(o, n, H5T_STD_I64LE, H5T_NATIVE_LONG, &v); }

bool hasAttribute(hid_t object, const std::string& name) { return H5Aexists(object, name.c_str()) > 0; }

std::string stringAttribute(hid_t object, const std::string& name)
{
    Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute '" + name + "'");
    Handle type(H5Aget_type(attr.id()), H5Tclose, "type of attribute '" + name + "'");
    if (H5Tget_class(type.id()) != H5T_STRING) throw std::runtime_error("attribute '" + name + "' is not a string");
    if (H5Tis_variable_str(type.id()) > 0) {
        char* text = nullptr;
        Handle mem(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
        H5Tset_size(mem.id(), H5T_VARIABLE);
        if (H5Aread(attr.id(), mem.id(), &text) < 0) throw std::runtime_error("cannot read attribute '" + name + "'");
        std::string out = text ? text : "";
        H5free_memory(text);
        return out;
    }
    std::string out(H5Tget_size(type.id()), '\0');
    if (H5Aread(attr.id(), type.id(), out.data()) < 0) throw std::runtime_error("cannot read attribute '" + name + "'");
    out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
    return out;
}

double doubleAttribute(hid_t object, const std::string& name)
{
    Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute '" + name + "'");
    double v = 0.0;
    if (H5Aread(attr.id(), H5T_NATIVE_DOUBLE, &v) < 0) throw std::runtime_error("cannot read attribute '" + name + "'");
    return v;
}

long longAttribute(hid_t object, const std::string& name)
{
    Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute '" + name + "'");
    long v = 0;
    if (H5Aread(attr.id(), H5T_NATIVE_LONG, &v) < 0) throw std::runtime_error("cannot read attribute '" + name + "'");
    return v;
}

} // namespace fnz::io::h5
