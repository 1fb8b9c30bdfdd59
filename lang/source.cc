#include "lang/source.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace srl::lang {
namespace {

// Larger files are refused: offsets are 32-bit and no experiment is anywhere near this size.
constexpr uintmax_t kMaxFileBytes = 4u << 20;

std::vector<uint32_t> LineStarts(std::string_view text) {
  std::vector<uint32_t> starts = {0};
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') starts.push_back(static_cast<uint32_t>(i + 1));
  }
  return starts;
}

std::string LowerFirst(std::string s) {
  if (!s.empty() && s[0] >= 'A' && s[0] <= 'Z') s[0] = static_cast<char>(s[0] - 'A' + 'a');
  return s;
}

}  // namespace

SourceFile SourceFile::FromString(std::string name, std::string text) {
  SourceFile file;
  file.name_ = std::move(name);
  file.text_ = std::move(text);
  file.line_starts_ = LineStarts(file.text_);
  return file;
}

std::optional<SourceFile> SourceFile::Load(const std::string& path, std::string* error) {
  return LoadAs(path, path, error);
}

std::optional<SourceFile> SourceFile::LoadAs(const std::string& path, const std::string& name,
                                             std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    *error = "'" + name + "' is a directory";
    return std::nullopt;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    *error = "cannot open '" + name + "': " + LowerFirst(std::strerror(errno));
    return std::nullopt;
  }
  std::string text;
  char buffer[65536];
  bool too_large = false;
  while (true) {
    size_t n = std::fread(buffer, 1, sizeof buffer, f);
    if (n == 0) break;
    if (text.size() + n > kMaxFileBytes) {
      too_large = true;
      break;
    }
    text.append(buffer, n);
  }
  bool read_failed = std::ferror(f) != 0;
  std::fclose(f);
  if (too_large) {
    *error = "'" + name + "' is larger than 4 MiB; experiment files must be smaller";
    return std::nullopt;
  }
  if (read_failed) {
    *error = "cannot read '" + name + "'";
    return std::nullopt;
  }
  return FromString(name, std::move(text));
}

SourceFile::Position SourceFile::PositionOf(uint32_t offset) const {
  offset = std::min<uint32_t>(offset, static_cast<uint32_t>(text_.size()));
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  int line = static_cast<int>(it - line_starts_.begin());  // >= 1: line_starts_[0] == 0
  uint32_t start = line_starts_[line - 1];
  int column = 1;
  for (uint32_t i = start; i < offset; ++i) {
    // Count UTF-8 lead bytes (and stray bytes), not continuation bytes.
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  }
  return {line, column};
}

std::string_view SourceFile::Line(int line) const {
  if (line < 1 || line > line_count()) return {};
  uint32_t begin = line_starts_[line - 1];
  uint32_t end = line < line_count() ? line_starts_[line] - 1 : static_cast<uint32_t>(text_.size());
  std::string_view result(text_.data() + begin, end - begin);
  if (!result.empty() && result.back() == '\r') result.remove_suffix(1);
  return result;
}

SourceRange SourceRange::Join(const SourceRange& a, const SourceRange& b) {
  if (!a.valid()) return b;
  if (!b.valid()) return a;
  return {a.file, std::min(a.begin, b.begin), std::max(a.end, b.end)};
}

const SourceFile& SourceSet::Add(SourceFile file) {
  files_.push_back(std::make_unique<SourceFile>(std::move(file)));
  return *files_.back();
}

const SourceFile* SourceSet::Find(std::string_view name) const {
  for (const auto& file : files_) {
    if (file->name() == name) return file.get();
  }
  return nullptr;
}

}  // namespace srl::lang
