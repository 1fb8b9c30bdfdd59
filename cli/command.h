// The subcommands of `srl`: one table of name, summary, help and function, like ninja's tools.
#pragma once

#include <iosfwd>
#include <span>
#include <string>
#include <vector>

namespace srl::cli {

/// Exit codes (docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;  // one or more runs failed at run time
inline constexpr int kExitBadInput = 2;   // bad flags or experiment files; nothing ran
inline constexpr int kExitInternal = 3;   // a broken contract: a bug
/// The system refused an operation (a file could not be written or read: disk full, no
/// permission, read-only file system; memory ran out). Nothing is recorded as failed.
inline constexpr int kExitEnvironmentFault = 4;
inline constexpr int kExitInterrupted = 130;

struct Invocation {
  std::vector<std::string> args;  // after the subcommand name
  std::ostream& out;
  std::ostream& err;
  bool out_is_terminal = false;
  bool err_is_terminal = false;
};

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const Invocation&);
};

/// Every subcommand, in the order `srl --help` lists them.
std::span<const Command> Commands();

int RunCheck(const Invocation& invocation);
int RunFmt(const Invocation& invocation);
int RunGraph(const Invocation& invocation);
int RunRun(const Invocation& invocation);
int RunSimulate(const Invocation& invocation);
int RunBatch(const Invocation& invocation);

}  // namespace srl::cli
