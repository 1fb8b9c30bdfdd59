#include "runtime/core/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/small_disk.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("srl-atomic-file-" + std::to_string(::getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  // The files of `folder`, temporary ones included.
  static std::vector<std::string> Names(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path folder_;
};

TEST_F(AtomicFileTest, WritesReplaceAndReadBack) {
  const std::string path = (folder_ / "sub/a.txt").string();
  WriteFileAtomically(path, "one");
  WriteFileAtomically(path, "two");
  EXPECT_EQ(ReadFile(path), "two");
  EXPECT_EQ(Names(folder_ / "sub"), std::vector<std::string>{"a.txt"});
}

TEST_F(AtomicFileTest, FailuresNameTheFileAndTheSystemsReason) {
  const std::string missing = (folder_ / "missing.txt").string();
  try {
    ReadFile(missing);
    FAIL() << "read a missing file";
  } catch (const FileError& e) {
    EXPECT_EQ(e.code().value(), ENOENT);
    EXPECT_EQ(e.path(), missing);
    EXPECT_EQ(std::string(e.what()), "cannot read '" + missing + "': No such file or directory");
  }
  WriteFileAtomically((folder_ / "plain").string(), "x");
  const std::string below_a_file = (folder_ / "plain/a.txt").string();
  try {
    WriteFileAtomically(below_a_file, "y");
    FAIL() << "wrote below a regular file";
  } catch (const FileError& e) {
    EXPECT_EQ(e.code().value(), ENOTDIR);
    EXPECT_NE(std::string(e.what()).find("Not a directory"), std::string::npos) << e.what();
  }
  // A directory read as a file is an error, not an empty text.
  EXPECT_THROW(ReadFile(folder_.string()), FileError);
}

TEST_F(AtomicFileTest, FullDiskLeavesTheOldFileAndNoTemporary) {
  srl::testing::SmallDisk disk(folder_ / "disk", 256 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const std::string path = (disk.folder() / "table.md").string();
  WriteFileAtomically(path, "old table\n");
  disk.LeaveFree(0);
  try {
    WriteFileAtomically(path, std::string(64 * 1024, 'n'));
    FAIL() << "wrote 64 KiB on a full disk";
  } catch (const FileError& e) {
    EXPECT_EQ(e.code().value(), ENOSPC);
    EXPECT_EQ(std::string(e.what()), "cannot write '" + path + "': No space left on device");
  }
  EXPECT_EQ(ReadFile(path), "old table\n");
  EXPECT_EQ(Names(disk.folder()), (std::vector<std::string>{"filler", "table.md"}));
  disk.RemoveFiller();
  WriteFileAtomically(path, "new table\n");
  EXPECT_EQ(ReadFile(path), "new table\n");
}

TEST_F(AtomicFileTest, ReadOnlyFileSystemIsNamed) {
  srl::testing::SmallDisk disk(folder_ / "disk", 256 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const std::string path = (disk.folder() / "curve.csv").string();
  WriteFileAtomically(path, "a\n");
  ASSERT_TRUE(disk.SetReadOnly(true));
  try {
    WriteFileAtomically(path, "b\n");
    FAIL() << "wrote on a read-only file system";
  } catch (const FileError& e) {
    EXPECT_EQ(e.code().value(), EROFS);
    EXPECT_EQ(std::string(e.what()), "cannot write '" + path + "': Read-only file system");
  }
  EXPECT_EQ(ReadFile(path), "a\n");
  ASSERT_TRUE(disk.SetReadOnly(false));
}

}  // namespace
}  // namespace srl::runtime
