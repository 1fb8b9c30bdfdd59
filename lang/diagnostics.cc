#include "lang/diagnostics.h"

#include <algorithm>
#include <tuple>

namespace srl::lang {
namespace {

bool IsContinuationByte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

const char* SeverityName(Severity severity) {
  switch (severity) {
    case Severity::kError:
      return "error";
    case Severity::kWarning:
      return "warning";
    case Severity::kNote:
      return "note";
  }
  return "error";
}

// Longer lines are quoted as a window around the range, so a huge one-line file cannot blow
// up the output.
constexpr size_t kMaxQuotedBytes = 240;
constexpr size_t kContextBeforeBytes = 80;

// `file:line:col: severity: message`, the quoted line and the caret line.
void RenderLocated(const SourceRange& range, Severity severity, const std::string& message,
                   std::string* out, bool quote = true) {
  const SourceFile& file = *range.file;
  std::string_view text = file.text();
  SourceFile::Position position = file.PositionOf(range.begin);
  *out += file.name() + ":" + std::to_string(position.line) + ":" +
          std::to_string(position.column) + ": " + SeverityName(severity) + ": " + message + "\n";
  if (!quote) return;
  std::string_view line = file.Line(position.line);
  size_t line_begin = static_cast<size_t>(line.data() - text.data());
  size_t line_end = line_begin + line.size();
  size_t begin = std::clamp<size_t>(range.begin, line_begin, line_end);
  size_t end = std::clamp<size_t>(range.end, begin, line_end);
  size_t shown_begin = line_begin;
  size_t shown_end = line_end;
  if (line.size() > kMaxQuotedBytes) {
    shown_begin =
        begin > line_begin + kContextBeforeBytes ? begin - kContextBeforeBytes : line_begin;
    while (shown_begin > line_begin && IsContinuationByte(text[shown_begin])) --shown_begin;
    shown_end = std::min(line_end, shown_begin + kMaxQuotedBytes);
    while (shown_end < line_end && IsContinuationByte(text[shown_end])) ++shown_end;
  }
  std::string_view prefix = shown_begin > line_begin ? "..." : "";
  *out += "  ";
  *out += prefix;
  *out += text.substr(shown_begin, shown_end - shown_begin);
  if (shown_end < line_end) *out += "...";
  *out += "\n  ";
  *out += std::string(prefix.size(), ' ');
  // Indentation: one column per character before the range, tabs kept so carets line up.
  for (size_t i = shown_begin; i < begin; ++i) {
    char c = text[i];
    if (c == '\t') {
      *out += '\t';
    } else if (!IsContinuationByte(c)) {
      *out += ' ';
    }
  }
  *out += '^';
  bool first = true;
  for (size_t i = begin; i < std::min(end, shown_end); ++i) {
    if (IsContinuationByte(text[i])) continue;
    if (!first) *out += '~';
    first = false;
  }
  *out += "\n";
}

}  // namespace

Diagnostic& DiagnosticSink::Error(SourceRange range, std::string message) {
  ++error_count_;
  diagnostics_.push_back({Severity::kError, range, std::move(message), {}});
  return diagnostics_.back();
}

Diagnostic& DiagnosticSink::Warning(SourceRange range, std::string message) {
  diagnostics_.push_back({Severity::kWarning, range, std::move(message), {}});
  return diagnostics_.back();
}

std::vector<Diagnostic> DiagnosticSink::Sorted() const {
  std::vector<Diagnostic> sorted = diagnostics_;
  auto key = [](const Diagnostic& d) {
    static const std::string kNoFile;
    const std::string& name = d.range.valid() ? d.range.file->name() : kNoFile;
    return std::tie(name, d.range.begin, d.severity);
  };
  std::stable_sort(sorted.begin(), sorted.end(),
                   [&](const Diagnostic& a, const Diagnostic& b) { return key(a) < key(b); });
  return sorted;
}

std::string Render(const Diagnostic& diagnostic) {
  std::string out;
  if (diagnostic.range.valid()) {
    RenderLocated(diagnostic.range, diagnostic.severity, diagnostic.message, &out);
  } else {
    out +=
        std::string("srl: ") + SeverityName(diagnostic.severity) + ": " + diagnostic.message + "\n";
  }
  for (const Note& note : diagnostic.notes) {
    if (note.range.valid()) {
      // A note at the diagnostic's own range ("did you mean ...") does not quote it twice.
      const bool same = note.range.file == diagnostic.range.file &&
                        note.range.begin == diagnostic.range.begin &&
                        note.range.end == diagnostic.range.end;
      RenderLocated(note.range, Severity::kNote, note.message, &out, !same);
    } else {
      out += "note: " + note.message + "\n";
    }
  }
  return out;
}

std::string RenderAll(const DiagnosticSink& sink) {
  std::string out;
  for (const Diagnostic& diagnostic : sink.Sorted()) out += Render(diagnostic);
  return out;
}

}  // namespace srl::lang
