#include "TextFile.h"

#include "InputError.h"

#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fnz {

std::string locate(const std::string& file, int line, const std::string& message)
{
    if (line > 0) return file + ":" + std::to_string(line) + ": " + message;
    return file + ": " + message;
}

} // namespace fnz

namespace fnz::foam {

namespace fs = std::filesystem;

namespace {

// Whether `path` is a regular file; a missing file is not one, a path that cannot be looked up (a name
// too long, a directory on the way without search permission, a symlink loop) is refused naming it.
bool regularFile(const fs::path& path)
{
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (status.type() == fs::file_type::not_found) return false;
    if (ec) throw InputError(locate(path.string(), 0, "cannot look up the file: " + ec.message()));
    return fs::is_regular_file(status);
}

} // namespace

std::optional<fs::path> findFoamFile(const fs::path& path)
{
    if (regularFile(path)) return path;
    fs::path gz = path;
    gz += ".gz";
    if (regularFile(gz)) return gz;
    return std::nullopt;
}

namespace {

bool hasGzipMagic(const std::string& bytes)
{
    return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
           static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string inflateGzip(const std::string& compressed, const fs::path& path)
{
    z_stream zs{};
    if (inflateInit2(&zs, 15 + 32) != Z_OK) // 15 window bits, +32: detect gzip/zlib header
        throw InputError(locate(path.string(), 0, "cannot initialise zlib"));
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
    zs.avail_in = static_cast<uInt>(compressed.size());
    std::string out;
    std::string chunk(1 << 20, '\0');
    int status = Z_OK;
    while (status == Z_OK) {
        zs.next_out = reinterpret_cast<Bytef*>(chunk.data());
        zs.avail_out = static_cast<uInt>(chunk.size());
        status = inflate(&zs, Z_NO_FLUSH);
        if (status != Z_OK && status != Z_STREAM_END) break;
        out.append(chunk.data(), chunk.size() - zs.avail_out);
        if (status == Z_OK && zs.avail_in == 0) {
            status = Z_BUF_ERROR; // input ended before the end of the gzip stream
            break;
        }
    }
    inflateEnd(&zs);
    if (status != Z_STREAM_END)
        throw InputError(locate(path.string(), 0,
                                "corrupt or truncated gzip data (expected a complete .gz stream)"));
    return out;
}

} // namespace

std::string readFile(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(locate(path.string(), 0, "cannot open file for reading"));
    std::ostringstream buffer;
    buffer << in.rdbuf();
    std::string bytes = std::move(buffer).str();
    if (hasGzipMagic(bytes)) return inflateGzip(bytes, path);
    return bytes;
}

void writeFileAtomic(const fs::path& path, const std::string& text)
{
    fs::path tmp = path;
    tmp += ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw InputError(locate(tmp.string(), 0, "cannot open file for writing"));
        out << text;
        out.flush();
        if (!out) throw InputError(locate(tmp.string(), 0, "write failed (disk full?)"));
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp);
        throw InputError(locate(path.string(), 0, "cannot rename temporary file: " + ec.message()));
    }
}

} // namespace fnz::foam
