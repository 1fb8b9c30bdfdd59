// Writing result files so that a crash never leaves one half-written: write a temporary
// file beside the target, flush it to disk, then rename it over the target.
#pragma once

#include <string>
#include <string_view>

namespace srl::runtime {

/// Replaces `path` with `contents` atomically (temporary file, fsync, rename, fsync of the
/// folder). Creates missing parent folders.
/// @throws std::runtime_error naming the path and the system's reason on failure.
void WriteFileAtomically(const std::string& path, std::string_view contents);

/// Reads a whole file; @throws std::runtime_error naming the path when it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace srl::runtime
