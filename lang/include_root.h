// Where `include` may read from: the experiment root (the nearest folder above the main file
// that holds a `.srl-root` file, else the main file's own folder) and the `--include-dir` folders.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace srl::lang {

/// The file that marks a folder as the root of the experiments below it.
inline constexpr char kRootMarker[] = ".srl-root";

/// Folders outside the root that includes may also read (`--include-dir`), as the user gave
/// them; searched in order after the including file's folder.
struct IncludeOptions {
  std::vector<std::string> include_dirs;
};

/// The root of the experiment whose main file is `main_path`, absolute and canonical.
std::filesystem::path ExperimentRoot(const std::string& main_path);

/// Nullopt when `dir` is a usable --include-dir; else the reason, lower case.
std::optional<std::string> IncludeDirError(const std::string& dir);

/// Why an include was refused.
enum class IncludeRefusal {
  kNone,
  kAbsolute,           // "/etc/passwd"
  kLeavesRoot,         // "../../x" past the root
  kSymlinkLeavesRoot,  // inside as written, outside once symbolic links are resolved
  kUnresolvable,       // the path cannot be canonicalised (a symlink loop, no permission)
  kBadCharacter,       // a NUL byte
};

/// Where an include goes: the file to open (canonical), the name diagnostics show for it
/// (the path as written, joined to the including file's name), or why it is refused.
struct IncludeTarget {
  IncludeRefusal refusal = IncludeRefusal::kNone;
  std::string real_path;  // empty when refused
  std::string name;
};

/// Resolves include paths of one experiment and confines them to the root and the include
/// folders. Paths are canonicalised (symlinks resolved) before the component-wise prefix test,
/// and only the canonical path is opened, so no file outside is ever read.
class IncludeResolver {
 public:
  /// `options.include_dirs` must all pass IncludeDirError (others are ignored).
  IncludeResolver(const std::string& main_path, const IncludeOptions& options);

  /// The target of `include "written"` in the file named `including_name`, read from
  /// `including_real`. Candidates, in order: the including file's folder, then each include
  /// folder; the first that exists inside an allowed folder wins. When none exists, the first
  /// candidate inside an allowed folder is returned (opening it reports the missing file), or
  /// the refusal of the first candidate.
  IncludeTarget Resolve(const std::string& including_name, const std::string& including_real,
                        const std::string& written) const;

  /// The root as diagnostics show it: relative to the working directory when inside it.
  std::string RootDisplay() const;
  /// The explanation attached to every refusal.
  std::string RuleNote() const;

 private:
  struct Folder {
    std::filesystem::path canonical;
    std::string shown;  // as given
  };
  bool Allowed(const std::filesystem::path& canonical) const;

  std::filesystem::path root_;
  std::vector<Folder> include_dirs_;
};

/// True if `path` equals `folder` or lies below it, comparing whole components (so /a/bc is
/// not inside /a/b). Both must be canonical.
bool IsInside(const std::filesystem::path& path, const std::filesystem::path& folder);

}  // namespace srl::lang
