// `srl run -j` when the system stops one of its workers: each fault is named as `srl batch`
// names it (the worker's report through --status-fd), not as an exit code to look up.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "runtime/core/atomic_file.h"
#include "tests/small_disk.h"

namespace {

namespace fs = std::filesystem;
using srl::runtime::ReadFile;

struct Result {
  int exit_code = -1;
  std::string err;
};

class RunFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() /
               ("srl-run-faults-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override {
    disk_.reset();
    fs::remove_all(scratch_);
  }

  // `srl ARGS` from the repository root (the working directory), stderr kept.
  Result Srl(const std::string& args) {
    const fs::path err = scratch_ / "stderr";
    const std::string command =
        std::string(SRL_BINARY) + " " + args + " >/dev/null 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status),
            ReadFile(err.string())};
  }

  fs::path scratch_;
  std::unique_ptr<srl::testing::SmallDisk> disk_;
};

// The pid of the worker of `run` under `out` (its command line names both), or -1.
pid_t WorkerOf(const std::string& run, const std::string& out) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string pid = entry.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline", std::ios::binary);
    std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char& c : line) c = c == '\0' ? ' ' : c;
    if (line.find("--run " + run + " ") != std::string::npos &&
        line.find("--out " + out + " ") != std::string::npos &&
        line.find("--status-fd") != std::string::npos) {
      return static_cast<pid_t>(std::stol(pid));
    }
  }
  return -1;
}

TEST_F(RunFaultTest, FullDiskIsNamedWithTheFileAndTheSystemsReason) {
  disk_ = std::make_unique<srl::testing::SmallDisk>(scratch_ / "disk", 1 << 20);
  if (!disk_->mounted()) GTEST_SKIP() << disk_->why();
  disk_->LeaveFree(8 << 10);
  const std::string out = (scratch_ / "disk/out").string();
  const Result r = Srl("run experiments/tiny/pendulum_state.srl --quiet -j 2 --out " + out);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("srl run: error: tiny_pendulum_state/seed-0 stopped: cannot write '" + out),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("exit code 4, see"), std::string::npos) << r.err;
  // Space back: the same command completes the runs.
  disk_->RemoveFiller();
  const Result again = Srl("run experiments/tiny/pendulum_state.srl --quiet -j 2 --out " + out);
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST_F(RunFaultTest, KilledWorkerIsNamedAsKilledAndItsRunResumes) {
  const std::string out = (scratch_ / "out").string();
  const std::string args = "run experiments/tiny/pendulum_state.srl --quiet -j 2 --set "
                           "experiment.iterations=40 --out " + out;
  const fs::path err = scratch_ / "stderr";
  const pid_t parent = fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    const std::string command = std::string(SRL_BINARY) + " " + args + " >/dev/null 2>" +
                                err.string() + " </dev/null";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  pid_t worker = -1;
  for (int i = 0; i < 6000 && worker < 0; ++i) {  // poll; a bound, not a timing assertion
    worker = WorkerOf("tiny_pendulum_state/seed-1", out);
    if (worker < 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(worker, 0) << "no worker of seed-1 appeared";
  kill(worker, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(parent, &status, 0), parent);
  const std::string text = ReadFile(err.string());
  EXPECT_EQ(WEXITSTATUS(status), 4) << text;
  EXPECT_NE(text.find("srl run: error: tiny_pendulum_state/seed-1 stopped: worker killed by "
                      "signal 9 (Killed)"),
            std::string::npos)
      << text;
  const Result again = Srl(args);
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

}  // namespace
