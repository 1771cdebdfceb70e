// Binary archive of named arrays for fiberDEM checkpoints (dem/checkpoint): exact bytes of every value,
// so a restarted run continues bit for bit. Written to a temporary file, synced and renamed (a kill
// leaves the previous checkpoint or the new one, never half of one); a checksum catches anything else.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace fnz::dem {

struct BondReference;
struct BondStiffness;
struct BondStress;

// Types stored as their bytes: arithmetic values and the fixed-size Eigen types (and aggregates of them)
// that the engine keeps in its arrays. Eigen's types are not formally trivially copyable but hold their
// coefficients inline and nothing else.
template <class T> inline constexpr bool storedAsBytes = std::is_arithmetic_v<T>;
template <> inline constexpr bool storedAsBytes<Eigen::Vector3d> = true;
template <> inline constexpr bool storedAsBytes<Eigen::Quaterniond> = true;
template <> inline constexpr bool storedAsBytes<Eigen::Matrix3d> = true;
template <> inline constexpr bool storedAsBytes<BondReference> = true;
template <> inline constexpr bool storedAsBytes<BondStiffness> = true;
template <> inline constexpr bool storedAsBytes<BondStress> = true;

// Two modes: default-constructed, the archive is kept in memory and save() writes it; constructed with a
// file, every block goes straight to <file>.tmp as it is put (the state is not copied: a checkpoint of a
// million spheres costs no memory beyond a write buffer) and commit() publishes it.
class StateWriter {
public:
    StateWriter() = default;
    // Streamed to <file>.tmp; throws InputError if it cannot be opened.
    explicit StateWriter(const std::filesystem::path& file);
    // A streamed archive never committed leaves no temporary file behind.
    ~StateWriter();
    StateWriter(const StateWriter&) = delete;
    StateWriter& operator=(const StateWriter&) = delete;

    template <class T> void put(const std::string& name, const std::vector<T>& v)
    {
        static_assert(storedAsBytes<T>);
        block(name, sizeof(T), v.size(), v.data());
    }
    template <class T> void putValue(const std::string& name, const T& v)
    {
        static_assert(storedAsBytes<T>);
        block(name, sizeof(T), 1, &v);
    }
    void putText(const std::string& name, const std::string& text) { block(name, 1, text.size(), text.data()); }

    // In-memory archive: writes it to `file` atomically (temporary file, fsync, rename).
    void save(const std::filesystem::path& file) const;
    // Streamed archive: appends the checksum, syncs and renames <file>.tmp to <file>.
    void commit();
    // Bytes of the blocks so far (both modes).
    std::size_t bytes() const { return bytes_; }

private:
    void block(const std::string& name, std::size_t elementSize, std::size_t count, const void* data);
    // Streamed mode: appends bytes to the temporary file through buffer_, updating the checksum.
    void stream(const char* data, std::size_t size);
    void flushBuffer();
    std::string data_; // in memory
    std::size_t bytes_ = 0;
    std::filesystem::path file_; // streamed: the target (empty: in memory)
    int fd_ = -1;
    std::string buffer_;
    std::uint64_t hash_ = 0;
};

// The checksum that ends a checkpoint file: FNV-1a (64 bit) of every byte before it.
std::uint64_t checkpointChecksum(const char* data, std::size_t size);

class StateReader {
public:
    // Throws fnz::InputError naming the file if it is missing, not a checkpoint, truncated or corrupt. The
    // file is checked whole (checksum) but not held in memory: each entry is read from it when asked for, so
    // loading a checkpoint of a million spheres (~0.6 GB) costs no more than the arrays it fills.
    explicit StateReader(const std::filesystem::path& file);
    // The same for the bytes of a checkpoint already in memory (`file` names them in messages).
    StateReader(const std::filesystem::path& file, std::string bytes);
    ~StateReader();
    StateReader(const StateReader&) = delete;
    StateReader& operator=(const StateReader&) = delete;

    bool has(const std::string& name) const { return blocks_.count(name) > 0; }
    template <class T> void get(const std::string& name, std::vector<T>& v) const
    {
        static_assert(storedAsBytes<T>);
        const Block& b = find(name, sizeof(T));
        v.resize(b.count);
        if (b.count > 0) read(b.offset, b.count * sizeof(T), static_cast<void*>(v.data()));
    }
    template <class T> void getValue(const std::string& name, T& v) const
    {
        static_assert(storedAsBytes<T>);
        const Block& b = find(name, sizeof(T));
        if (b.count != 1) fail("entry '" + name + "' holds " + std::to_string(b.count) + " values, expected one");
        if constexpr (std::is_same_v<T, bool>) {
            // A bool's byte other than 0 or 1 is no bool (reading it as one is undefined).
            unsigned char byte = 0;
            read(b.offset, 1, &byte);
            if (byte > 1) fail("entry '" + name + "' holds the byte " + std::to_string(byte) + ", expected 0 or 1 (a flag)");
            v = byte == 1;
        } else {
            read(b.offset, sizeof(T), static_cast<void*>(&v));
        }
    }
    std::string text(const std::string& name) const;
    const std::filesystem::path& file() const { return file_; }
    [[noreturn]] void fail(const std::string& what) const;

private:
    struct Block {
        std::size_t elementSize = 0, count = 0, offset = 0;
    };
    const Block& find(const std::string& name, std::size_t elementSize) const;
    void parse();
    // Copies `size` bytes at `offset` of the checkpoint (the file, or data_) to `to`; fails if they cannot be read.
    void read(std::size_t offset, std::size_t size, void* to) const;
    std::filesystem::path file_;
    int fd_ = -1;           // the file (-1: the bytes are in data_)
    std::size_t size_ = 0;  // bytes of the checkpoint
    std::string data_;
    std::map<std::string, Block> blocks_;
};

// Adapters that let one list of fields serve both directions: a class's fields(self, io) calls
// io("name", member) for every member, with a StateSaver (self const) or a StateLoader.
class StateSaver {
public:
    StateSaver(StateWriter& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
    template <class T> void operator()(const std::string& name, const std::vector<T>& v) const { out_.put(prefix_ + name, v); }
    template <class T>
        requires storedAsBytes<T>
    void operator()(const std::string& name, const T& v) const
    {
        out_.putValue(prefix_ + name, v);
    }

private:
    StateWriter& out_;
    std::string prefix_;
};

class StateLoader {
public:
    StateLoader(const StateReader& in, std::string prefix) : in_(in), prefix_(std::move(prefix)) {}
    template <class T> void operator()(const std::string& name, std::vector<T>& v) const { in_.get(prefix_ + name, v); }
    template <class T>
        requires storedAsBytes<T>
    void operator()(const std::string& name, T& v) const
    {
        in_.getValue(prefix_ + name, v);
    }

private:
    const StateReader& in_;
    std::string prefix_;
};


} // namespace fnz::dem
