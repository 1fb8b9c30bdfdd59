// Diagnostics are collected, sorted by location then severity, and rendered once in the
// compiler format: `file:line:col: error: message`, the source line, a caret under the range.
#pragma once

#include <string>
#include <vector>

#include "lang/source.h"

namespace srl::lang {

enum class Severity { kError, kWarning, kNote };

struct Note {
  SourceRange range;  // may be invalid: the note then has no location and no quoted line
  std::string message;
};

struct Diagnostic {
  Severity severity = Severity::kError;
  SourceRange range;
  std::string message;  // lower case, no final period
  std::vector<Note> notes;
};

class DiagnosticSink {
 public:
  /// Adds a diagnostic; the reference stays valid until the next Add (for adding notes).
  Diagnostic& Error(SourceRange range, std::string message);
  Diagnostic& Warning(SourceRange range, std::string message);

  bool has_errors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  /// Diagnostics sorted by (file name, offset, severity), stable for equal keys.
  std::vector<Diagnostic> Sorted() const;

 private:
  std::vector<Diagnostic> diagnostics_;
  int error_count_ = 0;
};

/// Renders one diagnostic with its notes, e.g.
///   f.srl:12:14: error: unknown sensor kind 'camra'
///     sensor cam : camra { fps = 30 }
///                  ^~~~~
///   f.srl:12:14: note: did you mean 'camera'?
std::string Render(const Diagnostic& diagnostic);
/// All diagnostics of the sink, sorted, each rendered.
std::string RenderAll(const DiagnosticSink& sink);

}  // namespace srl::lang
