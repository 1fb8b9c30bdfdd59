// Source text kept in memory for the whole run, so that diagnostics can quote lines
// without re-reading files. Ranges are byte offsets; columns are reported in characters.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace srl::lang {

class SourceFile {
 public:
  static SourceFile FromString(std::string name, std::string text);
  /// Reads `path`; on failure returns nullopt and sets *error to a lower-case reason.
  static std::optional<SourceFile> Load(const std::string& path, std::string* error);
  /// Reads `path` but calls the file `name`, in the file and in *error (an include opened at
  /// its canonical path, shown as written).
  static std::optional<SourceFile> LoadAs(const std::string& path, const std::string& name,
                                          std::string* error);

  const std::string& name() const { return name_; }
  std::string_view text() const { return text_; }
  int line_count() const { return static_cast<int>(line_starts_.size()); }

  struct Position {
    int line = 1;    // from 1
    int column = 1;  // from 1, in UTF-8 characters
  };
  Position PositionOf(uint32_t offset) const;
  /// The text of line `line` (from 1) without its newline.
  std::string_view Line(int line) const;

 private:
  std::string name_;
  std::string text_;
  std::vector<uint32_t> line_starts_;
};

/// A half-open byte range [begin, end) in one file. `file` is null for ranges that have no
/// place in any file (e.g. a built-in default).
struct SourceRange {
  const SourceFile* file = nullptr;
  uint32_t begin = 0;
  uint32_t end = 0;

  bool valid() const { return file != nullptr; }
  /// The smallest range covering both (same file assumed).
  static SourceRange Join(const SourceRange& a, const SourceRange& b);
};

/// Owns every SourceFile of a check (the main file, includes, command-line overrides);
/// addresses are stable, so ranges may point into them.
class SourceSet {
 public:
  const SourceFile& Add(SourceFile file);
  /// The file already added under `name`, if any.
  const SourceFile* Find(std::string_view name) const;

 private:
  std::vector<std::unique_ptr<SourceFile>> files_;
};

}  // namespace srl::lang
