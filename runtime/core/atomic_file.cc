#include "runtime/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>

namespace srl::runtime {
namespace {

void SyncFolder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // best effort: some file systems do not allow it
  ::fsync(fd);
  ::close(fd);
}

// Removes the temporary file and reports the first error, which later calls must not
// overwrite: errno is saved before anything else runs.
[[noreturn]] void Abandon(int error_number, const std::string& temporary, const std::string& path,
                          const char* action) {
  ::unlink(temporary.c_str());
  throw FileError(error_number, action, path);
}

}  // namespace

FileError::FileError(int error_number, const std::string& action, const std::string& path)
    : std::system_error(error_number, std::generic_category(),
                        "cannot " + action + " '" + path + "'"),
      path_(path) {}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.parent_path();
  if (!folder.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) throw FileError(ec.value(), "create folder", folder.string());
  }
  // The temporary name carries the process id so that concurrent writers never share one.
  std::string temporary_name = ".";
  temporary_name.append(target.filename().string()).append(".tmp.");
  temporary_name.append(std::to_string(::getpid()));
  const std::string temporary = (folder / temporary_name).string();
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(errno, "write", path);
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      Abandon(error, temporary, path, "write");
    }
    written += static_cast<size_t>(n);
  }
  // A full disk may only show here, when the data reach it (delayed allocation, NFS).
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    Abandon(error, temporary, path, "write");
  }
  if (::close(fd) != 0) Abandon(errno, temporary, path, "write");
  if (::rename(temporary.c_str(), path.c_str()) != 0) Abandon(errno, temporary, path, "replace");
  SyncFolder(folder);
}

void AppendToFile(const std::string& path, std::string_view text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(errno, "write", path);
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw FileError(error, "write", path);
    }
    written += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) throw FileError(errno, "write", path);
}

int RemoveLeftoverTemporaries(const std::string& folder) {
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos &&
        std::filesystem::remove(entry.path(), ec)) {
      ++removed;
    }
  }
  return removed;
}

std::string ReadFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(errno, "read", path);
  std::string text;
  struct stat info = {};
  if (::fstat(fd, &info) == 0 && info.st_size > 0) text.reserve(static_cast<size_t>(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      throw FileError(error, "read", path);  // an I/O error must not pass for a short file
    }
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace srl::runtime
