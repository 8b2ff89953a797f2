#pragma once
#include <filesystem>
#include <string>

namespace marssim::core {

/// Writes `text` to `path` through `path`.partial and a rename, so that a reader
/// (a resumed sweep, a report, a user's script) sees the old file or the whole
/// new one, never half of it. Throws InputError naming the file on failure.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace marssim::core
