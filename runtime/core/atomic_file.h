// Writing result files so that a crash never leaves one half-written: write a temporary
// file beside the target, flush it to disk, then rename it over the target.
#pragma once

#include <string>
#include <string_view>
#include <system_error>

namespace srl::runtime {

/// The system refused an operation on a file: disk full, no permission, read-only file
/// system, I/O error. A fault of the environment, not of the computation: what() is
/// "cannot <action> '<path>': <the system's reason>", code() the errno.
class FileError : public std::system_error {
 public:
  FileError(int error_number, const std::string& action, const std::string& path);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Replaces `path` with `contents` atomically (temporary file, fsync, rename, fsync of the
/// folder). Creates missing parent folders. On failure the temporary file is removed and
/// `path` is left as it was.
/// @throws FileError naming `path` and the system's reason.
void WriteFileAtomically(const std::string& path, std::string_view contents);

/// Reads a whole file; @throws FileError naming the path when it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace srl::runtime
