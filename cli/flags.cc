#include "cli/flags.h"

#include <charconv>
#include <sstream>

#include "lang/spelling.h"

namespace srl::cli {
namespace {

const FlagSpec* FindLong(const std::vector<FlagSpec>& specs, const std::string& name) {
  for (const FlagSpec& spec : specs)
    if (spec.name == name) return &spec;
  return nullptr;
}

const FlagSpec* FindShort(const std::vector<FlagSpec>& specs, char name) {
  for (const FlagSpec& spec : specs)
    if (spec.short_name != 0 && spec.short_name == name) return &spec;
  return nullptr;
}

std::string UnknownFlag(const std::string& written, const std::vector<FlagSpec>& specs) {
  std::string message = "unknown option '" + written + "'";
  std::vector<std::string> names;
  for (const FlagSpec& spec : specs) names.push_back(spec.name);
  const std::string bare = written.substr(written.find_first_not_of('-'));
  if (auto suggestion = lang::ClosestMatch(bare.substr(0, bare.find('=')), names)) {
    message += " (did you mean '--" + *suggestion + "'?)";
  }
  return message;
}

}  // namespace

bool ParsedFlags::Has(const std::string& name) const {
  for (const std::string& s : switches)
    if (s == name) return true;
  for (const auto& [key, value] : values)
    if (key == name) return true;
  return false;
}

std::optional<std::string> ParsedFlags::Value(const std::string& name) const {
  std::optional<std::string> last;
  for (const auto& [key, value] : values)
    if (key == name) last = value;
  return last;
}

std::vector<std::string> ParsedFlags::Values(const std::string& name) const {
  std::vector<std::string> out;
  for (const auto& [key, value] : values)
    if (key == name) out.push_back(value);
  return out;
}

std::optional<ParsedFlags> ParseFlags(const std::vector<std::string>& args,
                                      const std::vector<FlagSpec>& specs, std::string* error) {
  ParsedFlags parsed;
  bool only_positional = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (only_positional || arg.size() < 2 || arg[0] != '-') {
      parsed.positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      only_positional = true;
      continue;
    }
    if (arg == "--help" || arg == "-h") {
      parsed.switches.push_back("help");
      continue;
    }
    const FlagSpec* spec = nullptr;
    std::optional<std::string> inline_value;
    if (arg[1] == '-') {
      const size_t equals = arg.find('=');
      spec = FindLong(specs, arg.substr(2, equals == std::string::npos ? std::string::npos
                                                                       : equals - 2));
      if (equals != std::string::npos) inline_value = arg.substr(equals + 1);
    } else {
      spec = FindShort(specs, arg[1]);
      if (arg.size() > 2) inline_value = arg.substr(2);  // -j4
    }
    if (spec == nullptr) {
      *error = UnknownFlag(arg, specs);
      return std::nullopt;
    }
    if (spec->value_name.empty()) {
      if (inline_value) {
        *error = "option '--" + spec->name + "' takes no value";
        return std::nullopt;
      }
      parsed.switches.push_back(spec->name);
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= args.size()) {
        *error = "option '--" + spec->name + "' needs a value (" + spec->value_name + ")";
        return std::nullopt;
      }
      inline_value = args[++i];
    }
    parsed.values.emplace_back(spec->name, *inline_value);
  }
  return parsed;
}

std::string FlagsHelp(const std::vector<FlagSpec>& specs) {
  std::ostringstream out;
  out << "options:\n";
  for (const FlagSpec& spec : specs) {
    std::string left = "  ";
    left += spec.short_name ? std::string("-") + spec.short_name + ", " : "    ";
    left += "--" + spec.name;
    if (!spec.value_name.empty()) left += " " + spec.value_name;
    out << left;
    out << std::string(left.size() < 30 ? 30 - left.size() : 1, ' ') << spec.help << "\n";
  }
  out << "      --help                  show this help\n";
  return out.str();
}

std::optional<long> ParseCount(const std::string& text) {
  long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || value < 0) return std::nullopt;
  return value;
}

}  // namespace srl::cli
