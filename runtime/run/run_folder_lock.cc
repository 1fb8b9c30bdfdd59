#include "runtime/run/run_folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <system_error>

#include "runtime/core/atomic_file.h"

namespace srl::runtime {

RunFolderLock::RunFolderLock(const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw FileError(ec.value(), "create folder", folder);
  const std::string path = (std::filesystem::path(folder) / "run.lock").string();
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileError(errno, "open", path);
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    close(fd_);
    fd_ = -1;
    throw std::system_error(error, std::generic_category(),
                            folder + " is being run by another process (" + path + " is held)");
  }
}

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace srl::runtime
