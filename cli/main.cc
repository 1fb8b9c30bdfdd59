// `srl`: the only place that catches exceptions and picks an exit code.
#include <unistd.h>

#include <csignal>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "cli/command.h"
#include "lang/spelling.h"
#include "runtime/kinds/catalog.h"
#include "srl/build_info.h"

namespace srl::cli {
namespace {

void PrintUsage(std::ostream& out) {
  out << "usage: srl COMMAND [options] [FILE...]\n\n"
         "Reinforcement learning from high-dimensional sensor data: experiments described\n"
         "in .srl files, learned with NP-REPS on autoencoder features.\n\ncommands:\n";
  for (const Command& command : Commands()) {
    std::string name = command.name;
    out << "  " << name << std::string(name.size() < 10 ? 10 - name.size() : 1, ' ')
        << command.summary << "\n";
  }
  out << "\n'srl COMMAND --help' shows a command's options and examples.\n"
         "'srl --version' prints the version and build.\n";
}

void PrintVersion(std::ostream& out) {
  out << "srl " << build_info::kVersion << " (" << build_info::kGitRevision << ", "
      << build_info::kBuildType << ", " << build_info::kCompiler << ")\n";
}

extern "C" void OnInterrupt(int) {
  // Results are written atomically, so stopping here never leaves a half-written file.
  _exit(kExitInterrupted);
}

int Main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    PrintUsage(std::cerr);
    return kExitBadInput;
  }
  const std::string name = args.front();
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(std::cout);
    return kExitOk;
  }
  if (name == "--version") {
    PrintVersion(std::cout);
    return kExitOk;
  }
  std::vector<std::string> names;
  for (const Command& command : Commands()) {
    if (name == command.name) {
      Invocation invocation{std::vector<std::string>(args.begin() + 1, args.end()), std::cout,
                            std::cerr, isatty(STDOUT_FILENO) == 1, isatty(STDERR_FILENO) == 1};
      return RunCommand(command, invocation);
    }
    names.push_back(command.name);
  }
  std::cerr << "srl: error: unknown command '" << name << "'\n";
  if (auto suggestion = lang::ClosestMatch(name, names)) {
    std::cerr << "srl: note: did you mean '" << *suggestion << "'?\n";
  }
  std::cerr << "run 'srl --help' for the list of commands\n";
  return kExitBadInput;
}

}  // namespace
}  // namespace srl::cli

int main(int argc, char** argv) {
  std::signal(SIGINT, srl::cli::OnInterrupt);
  std::signal(SIGTERM, srl::cli::OnInterrupt);
  try {
    srl::runtime::InstallComponentKinds();
    return srl::cli::Main(argc, argv);
  } catch (const std::system_error& e) {
    // A file the system refused (disk full, permissions): the message names it and the reason.
    std::cerr << "srl: error: " << e.what() << "\n";
    return srl::cli::kExitEnvironmentFault;
  } catch (const std::bad_alloc&) {
    std::cerr << "srl: error: out of memory\n";
    return srl::cli::kExitEnvironmentFault;
  } catch (const std::exception& e) {
    std::cerr << "srl: internal error: " << e.what() << "\n";
    return srl::cli::kExitInternal;
  }
}
