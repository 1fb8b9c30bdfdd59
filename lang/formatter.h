// The canonical layout of experiment files (`srl fmt`). The rules are in docs/grammar.md.
#pragma once

#include <optional>
#include <string>

#include "lang/ast.h"
#include "lang/diagnostics.h"
#include "lang/source.h"

namespace srl::lang {

/// Prints `file` in the canonical layout: includes, then top-level entries, then blocks, one
/// blank line between groups and between blocks, one entry per line, two spaces of indent
/// per level, comments kept. Idempotent: formatting the parse of the result gives the result.
std::string Format(const ast::File& file);

/// Parses `file` and formats it; nullopt (with the syntax errors in `sink`) if it does not
/// parse.
std::optional<std::string> FormatSource(const SourceFile& file, DiagnosticSink& sink);

}  // namespace srl::lang
