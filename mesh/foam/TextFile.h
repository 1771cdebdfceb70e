// Reading whole files into memory, transparently decompressing OpenFOAM's `writeCompression on` (.gz).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace fnz::foam {

// Path of `path` or of `path.gz`, whichever exists (plain file first); nullopt if neither does. Throws
// InputError naming the path if it cannot be looked up (a file name too long, no search permission).
std::optional<std::filesystem::path> findFoamFile(const std::filesystem::path& path);

// Whole content of a file (gzip-compressed files are inflated). Throws InputError naming the
// file when it cannot be opened or is a corrupt/truncated gzip stream.
std::string readFile(const std::filesystem::path& path);

// Write `text` to `path` atomically: written to a temporary sibling and renamed over `path`,
// so a reader never sees a half-written file. Throws InputError on I/O failure.
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

} // namespace fnz::foam
