// Tokens of the experiment language. The lexer keeps comments and newlines as tokens so the
// parser can attach comments to nodes for the formatter.
#pragma once

#include <string>
#include <string_view>

#include "lang/source.h"

namespace srl::lang {

enum class TokenKind {
  kIdentifier,    // [A-Za-z_][A-Za-z0-9_]*
  kNumber,        // -1, 0.5, 1e-6
  kString,        // "..." with the quotes; escapes \" \\ \n \t
  kComment,       // '#' to the end of the line, '#' included, newline excluded
  kLeftBrace,     // {
  kRightBrace,    // }
  kLeftBracket,   // [
  kRightBracket,  // ]
  kEquals,        // =
  kComma,         // ,
  kDot,           // .
  kColon,         // :
  kStar,          // *
  kSlash,         // /
  kCaret,         // ^
  kPercent,       // %
  kNewline,       // \n
  kError,         // bad input; the lexer has already reported it
  kEndOfFile,     // always the last token, empty
};

struct Token {
  TokenKind kind = TokenKind::kEndOfFile;
  SourceRange range;
  std::string_view text;  // into the SourceFile's text
};

/// A short description for messages: "'{'", "identifier 'mass'", "end of file".
std::string Describe(const Token& token);

/// The value of a string token's text (quotes included), escapes resolved.
std::string UnescapeString(std::string_view quoted);

}  // namespace srl::lang
