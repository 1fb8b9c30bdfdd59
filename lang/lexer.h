// The hand-written lexer of the experiment language: source text -> tokens.
#pragma once

#include <vector>

#include "lang/diagnostics.h"
#include "lang/source.h"
#include "lang/token.h"

namespace srl::lang {

/// Splits `file` into tokens, ending with one kEndOfFile token. Spaces, tabs and carriage
/// returns separate tokens; newlines and comments are tokens. Bad input is reported to `sink`
/// and becomes a kError token, and lexing goes on. Token ranges point into `file`, which must
/// outlive the tokens.
std::vector<Token> Lex(const SourceFile& file, DiagnosticSink& sink);

}  // namespace srl::lang
