// One process at a time in a run's folder. Two `srl run`s (or a run and a batch) started on
// the same output folder would otherwise run the same seed side by side and overwrite each
// other's checkpoint and records; the second now stops before it writes anything.
#pragma once

#include <string>

namespace srl::runtime {

/// Holds `<folder>/run.lock` (an flock, released when the holder ends however it ends) for
/// its lifetime; the folder is created if needed. Not inherited by child processes.
class RunFolderLock {
 public:
  /// @throws FileError when the folder or the lock file cannot be made, and a
  /// std::system_error (EWOULDBLOCK) naming the folder when another process holds the lock.
  explicit RunFolderLock(const std::string& folder);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace srl::runtime
