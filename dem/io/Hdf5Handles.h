// Thin RAII helpers over the HDF5 C API used by the fiber file writer and reader (HDF5 stays inside
// dem/io). Every failure throws std::runtime_error with the object name; callers add the file name.
#pragma once

#include <hdf5.h>

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace fnz::io::h5 {

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle() = default;
    Handle(hid_t id, Closer close, const std::string& what);
    ~Handle();
    Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
    Handle& operator=(Handle&& o) noexcept;
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    hid_t id() const { return id_; }

private:
    hid_t id_ = -1;
    Closer close_ = nullptr;
};

void silenceErrorStack();

// A file held in memory only (HDF5's core driver without backing store), to be published whole
// (PublishedFile.h), and its bytes: a copy (H5Fget_file_image), or a view of the driver's own buffer, valid
// until the file is closed or written again (no copy: a frame of a million spheres is ~130 MB). The view
// differs from the copy in the superblock's consistency flags only (the copy clears "open for writing"),
// which HDF5 reads from version 3 superblocks alone; the files written here have version 0 superblocks.
Handle createMemoryFile(const std::string& name);
std::string memoryFileBytes(hid_t file);
std::string_view memoryFileView(hid_t file);

Handle createGroup(hid_t parent, const std::string& name);
Handle openGroup(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& name);

// Row-major datasets of `rows` x `cols` values (cols = 1: one-dimensional).
void writeDoubles(hid_t group, const std::string& name, const double* data, std::size_t rows, std::size_t cols);
void writeLongs(hid_t group, const std::string& name, const long* data, std::size_t rows, std::size_t cols);
void writeInts(hid_t group, const std::string& name, const int* data, std::size_t rows);
std::vector<double> readDoubles(hid_t group, const std::string& name, std::size_t cols);
std::vector<long> readLongs(hid_t group, const std::string& name, std::size_t cols);
std::vector<int> readInts(hid_t group, const std::string& name);

void setStringAttribute(hid_t object, const std::string& name, const std::string& value);
void setDoubleAttribute(hid_t object, const std::string& name, double value);
void setLongAttribute(hid_t object, const std::string& name, long value);
bool hasAttribute(hid_t object, const std::string& name);
std::string stringAttribute(hid_t object, const std::string& name);
double doubleAttribute(hid_t object, const std::string& name);
long longAttribute(hid_t object, const std::string& name);

} // namespace fnz::io::h5
