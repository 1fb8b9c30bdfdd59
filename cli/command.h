// The subcommands of `srl`: one table of name, summary, help, flags and function, like
// ninja's tools; the flags are parsed once for all of them (RunCommand).
#pragma once

#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "cli/flags.h"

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

/// How many files (positional arguments) a command takes.
enum class Files { kExactlyOne, kAtLeastOne };

struct Command {
  const char* name;
  const char* summary;  // its line in `srl --help`
  const char* help;     // usage, description and examples; the options follow (FlagsHelp)
  std::vector<FlagSpec> flags;
  Files files;
  const char* files_error;      // "srl NAME: error: <this>" when the files do not fit
  bool help_after_files_error;  // and then the help text
  /// The command itself, given flags that parsed, without --help, with its files.
  int (*run)(const Invocation&, const ParsedFlags&);
};

/// Every subcommand, in the order `srl --help` lists them.
std::span<const Command> Commands();

/// Parses `command`'s flags from the invocation; prints the error (exit code 2) for bad flags
/// or files that do not fit, the help for --help (0), and otherwise runs the command.
int RunCommand(const Command& command, const Invocation& invocation);

int RunCheck(const Invocation& invocation, const ParsedFlags& flags);
int RunFmt(const Invocation& invocation, const ParsedFlags& flags);
int RunGraph(const Invocation& invocation, const ParsedFlags& flags);
int RunRun(const Invocation& invocation, const ParsedFlags& flags);
int RunSimulate(const Invocation& invocation, const ParsedFlags& flags);
int RunBatch(const Invocation& invocation, const ParsedFlags& flags);

}  // namespace srl::cli
