#include "lang/include_root.h"

#include <system_error>

#include "lang/str_cat.h"

namespace srl::lang {
namespace {

namespace fs = std::filesystem;

// "/a/b/" and "/a/b" name one folder; the prefix test compares components, so drop the
// empty last one.
fs::path WithoutTrailingSeparator(fs::path path) {
  if (!path.has_filename() && path.has_parent_path() && path != path.root_path())
    return path.parent_path();
  return path;
}

}  // namespace

bool IsInside(const fs::path& path, const fs::path& folder) {
  const fs::path inner = WithoutTrailingSeparator(path), outer = WithoutTrailingSeparator(folder);
  auto p = inner.begin();
  for (auto f = outer.begin(); f != outer.end(); ++f, ++p) {
    if (p == inner.end() || *p != *f) return false;
  }
  return true;
}

fs::path ExperimentRoot(const std::string& main_path) {
  std::error_code ec;
  const fs::path folder = fs::absolute(fs::path(main_path), ec).parent_path();
  fs::path start = fs::weakly_canonical(folder, ec);
  if (ec) start = folder.lexically_normal();
  start = WithoutTrailingSeparator(start);
  for (fs::path p = start;; p = p.parent_path()) {
    if (fs::exists(p / kRootMarker, ec)) return p;
    if (p == p.root_path() || !p.has_parent_path()) break;
  }
  return start;
}

std::optional<std::string> IncludeDirError(const std::string& dir) {
  std::error_code ec;
  if (dir.empty()) return std::string("--include-dir needs a folder name");
  if (fs::is_directory(dir, ec)) return std::nullopt;
  if (fs::exists(dir, ec)) return StrCat("--include-dir '", dir, "' is not a folder");
  return StrCat("--include-dir '", dir, "': no such folder");
}

IncludeResolver::IncludeResolver(const std::string& main_path, const IncludeOptions& options)
    : root_(ExperimentRoot(main_path)) {
  for (const std::string& dir : options.include_dirs) {
    if (IncludeDirError(dir)) continue;
    std::error_code ec;
    const fs::path canonical = fs::canonical(dir, ec);
    if (!ec) include_dirs_.push_back({WithoutTrailingSeparator(canonical), dir});
  }
}

bool IncludeResolver::Allowed(const fs::path& canonical) const {
  if (IsInside(canonical, root_)) return true;
  for (const Folder& folder : include_dirs_)
    if (IsInside(canonical, folder.canonical)) return true;
  return false;
}

IncludeTarget IncludeResolver::Resolve(const std::string& including_name,
                                       const std::string& including_real,
                                       const std::string& written) const {
  const fs::path relative(written);
  const std::string shown =
      (fs::path(including_name).parent_path() / relative).lexically_normal().string();
  if (written.find('\0') != std::string::npos) return {IncludeRefusal::kBadCharacter, "", written};
  if (relative.is_absolute() || relative.has_root_name() || relative.has_root_directory())
    return {IncludeRefusal::kAbsolute, "", written};
  struct Candidate {
    fs::path real;  // not normalised: `..` after a symlink must be resolved as the OS would
    std::string name;
  };
  std::error_code ec;
  const fs::path including_folder = fs::absolute(including_real, ec).parent_path();
  std::vector<Candidate> candidates = {{including_folder / relative, shown}};
  for (const Folder& folder : include_dirs_) {
    candidates.push_back(
        {folder.canonical / relative, (fs::path(folder.shown) / relative).lexically_normal()});
  }
  std::optional<IncludeTarget> first_allowed;
  IncludeRefusal first_refusal = IncludeRefusal::kLeavesRoot;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const fs::path canonical = fs::weakly_canonical(candidates[i].real, ec);
    if (ec || !Allowed(canonical)) {
      // Lexically inside but canonically outside: a symbolic link leads out.
      if (i == 0 && ec) first_refusal = IncludeRefusal::kUnresolvable;
      if (i == 0 && !ec && Allowed(candidates[i].real.lexically_normal()))
        first_refusal = IncludeRefusal::kSymlinkLeavesRoot;
      continue;
    }
    IncludeTarget target{IncludeRefusal::kNone, canonical.string(), candidates[i].name};
    if (fs::exists(canonical, ec)) return target;
    if (!first_allowed) first_allowed = target;
  }
  if (first_allowed) return *first_allowed;
  return {first_refusal, "", written};
}

std::string IncludeResolver::RootDisplay() const {
  std::error_code ec;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  if (!ec && IsInside(root_, cwd)) {
    const fs::path relative = root_.lexically_relative(cwd);
    if (!relative.empty()) return relative.string();
  }
  return root_.string();
}

std::string IncludeResolver::RuleNote() const {
  return StrCat(
      "an include names a file by a relative path that stays inside the experiment "
      "root '",
      RootDisplay(), "' (the nearest folder above the main file that holds a ", kRootMarker,
      " file, else the main file's folder) or inside a folder given with "
      "--include-dir");
}

}  // namespace srl::lang
