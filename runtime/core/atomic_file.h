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

/// Appends `text` to `path` (created when missing) whole, retrying on EINTR: for logs, which
/// are read line by line and never replaced.
/// @throws FileError naming `path` and the system's reason.
void AppendToFile(const std::string& path, std::string_view text);

/// Removes the temporary files that killed writers of WriteFileAtomically left in `folder`
/// (".<name>.tmp.<pid>"); the caller must know that no writer of the folder is alive (it holds
/// the folder's lock). Not recursive; a folder that cannot be listed is left as it is.
/// Returns how many were removed.
int RemoveLeftoverTemporaries(const std::string& folder);

/// Reads a whole file; @throws FileError naming the path when it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace srl::runtime
