#include "StateArchive.h"

#include "InputError.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace fnz::dem {

namespace fs = std::filesystem;

namespace {

// File layout: magic, then blocks (u32 name length, name, u64 element size, u64 count, bytes), then the
// FNV-1a 64-bit hash of everything before it.
constexpr char magic[8] = {'F', 'N', 'Z', 'C', 'K', 'P', 'T', '1'};

template <class T> void append(std::string& out, T v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

constexpr std::uint64_t checksumStart = 0xcbf29ce484222325ull;
constexpr std::size_t writeBuffer = std::size_t(1) << 20; // bytes buffered before a write
constexpr std::size_t readChunk = std::size_t(1) << 20;   // bytes read at a time for the checksum

// FNV-1a continued over more bytes.
std::uint64_t checksumMore(std::uint64_t h, const char* data, std::size_t n)
{
    for (std::size_t k = 0; k < n; ++k) {
        h ^= static_cast<unsigned char>(data[k]);
        h *= 0x100000001b3ull;
    }
    return h;
}

fs::path temporary(const fs::path& file)
{
    fs::path tmp = file;
    tmp += ".tmp";
    return tmp;
}

int openTemporary(const fs::path& tmp)
{
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) throw InputError(locate(tmp.string(), 0, "cannot open the checkpoint for writing"));
    return fd;
}

// Writes all of data to fd; closes fd and throws naming tmp on failure.
void writeAll(int fd, const fs::path& tmp, const char* data, std::size_t size)
{
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            ::close(fd);
            throw InputError(locate(tmp.string(), 0, "checkpoint write failed (disk full?)"));
        }
        done += static_cast<std::size_t>(n);
    }
}

// Syncs and closes fd, then renames tmp to file.
void publish(int fd, const fs::path& tmp, const fs::path& file)
{
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!synced) throw InputError(locate(tmp.string(), 0, "checkpoint could not be synced to disk"));
    std::error_code ec;
    fs::rename(tmp, file, ec);
    if (ec) throw InputError(locate(file.string(), 0, "cannot rename the new checkpoint into place: " + ec.message()));
}

} // namespace

std::uint64_t checkpointChecksum(const char* data, std::size_t n) { return checksumMore(checksumStart, data, n); }

StateWriter::StateWriter(const fs::path& file) : file_(file), hash_(checksumStart)
{
    fd_ = openTemporary(temporary(file_));
    buffer_.reserve(writeBuffer);
    stream(magic, sizeof magic);
}

StateWriter::~StateWriter()
{
    if (fd_ < 0) return;
    ::close(fd_);
    std::error_code ec;
    fs::remove(temporary(file_), ec);
}

void StateWriter::flushBuffer()
{
    writeAll(fd_, temporary(file_), buffer_.data(), buffer_.size());
    buffer_.clear();
}

void StateWriter::stream(const char* data, std::size_t size)
{
    if (fd_ < 0) throw InputError(locate(file_.string(), 0, "checkpoint written after it was committed"));
    hash_ = checksumMore(hash_, data, size);
    if (buffer_.size() + size > writeBuffer) flushBuffer();
    if (size >= writeBuffer) writeAll(fd_, temporary(file_), data, size);
    else buffer_.append(data, size);
}

void StateWriter::block(const std::string& name, std::size_t elementSize, std::size_t count, const void* data)
{
    std::string head;
    append(head, static_cast<std::uint32_t>(name.size()));
    head += name;
    append(head, static_cast<std::uint64_t>(elementSize));
    append(head, static_cast<std::uint64_t>(count));
    bytes_ += head.size() + elementSize * count;
    if (file_.empty()) {
        data_ += head;
        if (count > 0) data_.append(static_cast<const char*>(data), elementSize * count);
        return;
    }
    stream(head.data(), head.size());
    if (count > 0) stream(static_cast<const char*>(data), elementSize * count);
}

void StateWriter::commit()
{
    if (file_.empty() || fd_ < 0) throw InputError(locate(file_.string(), 0, "commit of a checkpoint that is not streamed"));
    std::string tail;
    append(tail, hash_);
    buffer_ += tail;
    flushBuffer();
    const int fd = fd_;
    fd_ = -1;
    publish(fd, temporary(file_), file_);
}

void StateWriter::save(const fs::path& file) const
{
    // magic, blocks, checksum: written from the archive without another copy of it.
    const fs::path tmp = temporary(file);
    const int fd = openTemporary(tmp);
    std::string tail;
    append(tail, checksumMore(checksumMore(checksumStart, magic, sizeof magic), data_.data(), data_.size()));
    writeAll(fd, tmp, magic, sizeof magic);
    writeAll(fd, tmp, data_.data(), data_.size());
    writeAll(fd, tmp, tail.data(), tail.size());
    publish(fd, tmp, file);
}

StateReader::StateReader(const fs::path& file) : file_(file)
{
    fd_ = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) fail("cannot open the checkpoint");
    try {
        const off_t end = ::lseek(fd_, 0, SEEK_END);
        if (end < 0) fail("cannot read the checkpoint's size");
        size_ = static_cast<std::size_t>(end);
        parse();
    } catch (...) {
        ::close(fd_);
        fd_ = -1;
        throw;
    }
}

StateReader::StateReader(const fs::path& file, std::string bytes) : file_(file), size_(bytes.size()), data_(std::move(bytes))
{
    parse();
}

StateReader::~StateReader()
{
    if (fd_ >= 0) ::close(fd_);
}

void StateReader::read(std::size_t offset, std::size_t size, void* to) const
{
    if (offset > size_ || size > size_ - offset) fail("read past the end of the checkpoint");
    if (fd_ < 0) {
        if (size > 0) std::memcpy(to, data_.data() + offset, size);
        return;
    }
    char* out = static_cast<char*>(to);
    while (size > 0) {
        const ssize_t n = ::pread(fd_, out, size, static_cast<off_t>(offset));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail("cannot read the checkpoint (changed or removed while it was read?)");
        out += n;
        offset += static_cast<std::size_t>(n);
        size -= static_cast<std::size_t>(n);
    }
}

void StateReader::parse()
{
    const std::size_t hashSize = sizeof(std::uint64_t);
    char head[sizeof magic];
    if (size_ < sizeof magic + hashSize) fail("not a fiberDEM checkpoint (or truncated before its header)");
    read(0, sizeof magic, head);
    if (std::memcmp(head, magic, sizeof magic) != 0) fail("not a fiberDEM checkpoint (or truncated before its header)");
    std::uint64_t stored = 0;
    const std::size_t end = size_ - hashSize;
    read(end, hashSize, &stored);
    // The checksum over everything before it, a chunk at a time.
    std::uint64_t hash = checksumStart;
    std::string chunk(std::min(end, readChunk), '\0');
    for (std::size_t at = 0; at < end; at += chunk.size()) {
        const std::size_t n = std::min(chunk.size(), end - at);
        read(at, n, chunk.data());
        hash = checksumMore(hash, chunk.data(), n);
    }
    if (hash != stored) fail("checksum mismatch: the checkpoint is truncated or corrupt");
    std::size_t at = sizeof magic;
    auto take = [&](auto& v) {
        if (at + sizeof v > end) fail("truncated block header");
        read(at, sizeof v, &v);
        at += sizeof v;
    };
    while (at < end) {
        std::uint32_t length = 0;
        take(length);
        if (length > end - at) fail("truncated block name");
        std::string name(length, '\0');
        read(at, length, name.data());
        at += length;
        std::uint64_t elementSize = 0, count = 0;
        take(elementSize);
        take(count);
        if (elementSize == 0 || count > (end - at) / elementSize) fail("block '" + name + "' runs past the end");
        blocks_[name] = {elementSize, count, at};
        at += elementSize * count;
    }
}

void StateReader::fail(const std::string& what) const { throw InputError(locate(file_.string(), 0, what)); }

const StateReader::Block& StateReader::find(const std::string& name, std::size_t elementSize) const
{
    const auto it = blocks_.find(name);
    if (it == blocks_.end()) fail("entry '" + name + "' is missing (written by another version of fiberDEM?)");
    if (it->second.elementSize != elementSize)
        fail("entry '" + name + "' has " + std::to_string(it->second.elementSize) + "-byte values, expected " +
             std::to_string(elementSize));
    return it->second;
}

std::string StateReader::text(const std::string& name) const
{
    const Block& b = find(name, 1);
    std::string out(b.count, '\0');
    read(b.offset, b.count, out.data());
    return out;
}

} // namespace fnz::dem
