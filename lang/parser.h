// The recursive-descent parser of the experiment language: tokens -> syntax tree. The grammar
// is written down in docs/grammar.md.
#pragma once

#include <optional>
#include <vector>

#include "lang/ast.h"
#include "lang/diagnostics.h"
#include "lang/source.h"
#include "lang/token.h"

namespace srl::lang {

/// Blocks and lists nest at most this deep.
inline constexpr int kMaxNesting = 32;

/// Builds the tree of `file` from its `tokens` (as returned by Lex). Reports every syntax
/// error to `sink`, recovering at the next line that starts with a word or at a closing
/// brace, and returns nullopt if there was any (including kError tokens from the lexer).
/// Comments are attached to the nearest node for the formatter. `file` must outlive the tree.
std::optional<ast::File> Parse(const SourceFile& file, const std::vector<Token>& tokens,
                               DiagnosticSink& sink);

/// Lex + Parse.
std::optional<ast::File> ParseFile(const SourceFile& file, DiagnosticSink& sink);

}  // namespace srl::lang
