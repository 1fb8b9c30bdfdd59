// A small file system that fills up on purpose, for tests of what srl does when the system
// refuses a write: a tmpfs mounted on a fresh folder (which needs root; tests skip without),
// a filler file that leaves just so many bytes free, and a read-only remount.
#pragma once

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

namespace srl::testing {

class SmallDisk {
 public:
  /// Mounts a tmpfs of `bytes` on `folder` (created); mounted() says whether it worked.
  SmallDisk(const std::filesystem::path& folder, size_t bytes) : folder_(folder) {
    std::filesystem::create_directories(folder_);
    if (::geteuid() != 0) {
      why_ = "needs root to mount a tmpfs";
      return;
    }
    const std::string options = "size=" + std::to_string(bytes) + ",mode=0755";
    if (::mount("tmpfs", folder_.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      why_ = std::string("cannot mount a tmpfs: ") + std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(folder_.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(folder_, ec);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  const std::filesystem::path& folder() const { return folder_; }

  /// Bytes that a new file may still take.
  size_t FreeBytes() const {
    struct statvfs info = {};
    if (::statvfs(folder_.c_str(), &info) != 0) return 0;
    return static_cast<size_t>(info.f_bavail) * info.f_frsize;
  }

  /// Writes the filler file so that about `free_bytes` remain free (tmpfs counts whole
  /// pages, so the free space is a multiple of the page size).
  void LeaveFree(size_t free_bytes) {
    const size_t available = FreeBytes();
    size_t fill = available > free_bytes ? available - free_bytes : 0;
    const int fd = ::open(Filler().c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    static const std::string block(1 << 16, 'x');
    while (fd >= 0 && fill > 0) {
      const size_t chunk = std::min(fill, block.size());
      const ssize_t n = ::write(fd, block.data(), chunk);
      if (n <= 0) break;
      fill -= static_cast<size_t>(n);
    }
    if (fd >= 0) ::close(fd);
  }
  /// Deletes the filler: the space is free again.
  void RemoveFiller() {
    std::error_code ec;
    std::filesystem::remove(Filler(), ec);
  }

  /// Remounts read-only (writes fail with EROFS) or writable again.
  bool SetReadOnly(bool read_only) {
    const unsigned long flags = MS_REMOUNT | (read_only ? MS_RDONLY : 0);
    return ::mount("tmpfs", folder_.c_str(), "tmpfs", flags, nullptr) == 0;
  }

 private:
  std::filesystem::path Filler() const { return folder_ / "filler"; }

  std::filesystem::path folder_;
  bool mounted_ = false;
  std::string why_;
};

}  // namespace srl::testing
