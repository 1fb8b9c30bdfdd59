// Command-line flags of one subcommand: `--name value`, `--name=value`, switches, `-j N`,
// repeated flags (`--set a=1 --set b=2`) and positional arguments.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace srl::cli {

struct FlagSpec {
  std::string name;        // without dashes: "set", "quiet"
  std::string value_name;  // empty for a switch; e.g. "KEY=VALUE"
  std::string help;
  char short_name = 0;     // e.g. 'j'
};

struct ParsedFlags {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> values;  // in command-line order
  std::vector<std::string> switches;

  bool Has(const std::string& name) const;
  /// The last value given for `name`, if any.
  std::optional<std::string> Value(const std::string& name) const;
  std::vector<std::string> Values(const std::string& name) const;
};

/// Parses `args`; on a bad flag returns nullopt and sets *error (with a "did you mean" when a
/// flag name is close to a known one). `--help`/`-h` is always accepted as a switch "help".
std::optional<ParsedFlags> ParseFlags(const std::vector<std::string>& args,
                                      const std::vector<FlagSpec>& specs, std::string* error);

/// The options section of a help text.
std::string FlagsHelp(const std::vector<FlagSpec>& specs);

/// Parses a non-negative integer flag value; nullopt when it is not one.
std::optional<long> ParseCount(const std::string& text);

}  // namespace srl::cli
