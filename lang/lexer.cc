#include "lang/lexer.h"

#include <cstdio>
#include <initializer_list>

namespace srl::lang {
namespace {

// Appends rather than chaining operator+ on temporaries (which trips a false -Wrestrict in
// GCC 12).
std::string Concat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view part : parts) out += part;
  return out;
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsIdentifierStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IsIdentifierChar(char c) { return IsIdentifierStart(c) || IsDigit(c); }
bool IsNonAscii(char c) { return static_cast<unsigned char>(c) >= 0x80; }
bool IsControl(char c) {
  unsigned char u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7F;
}
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

TokenKind PunctuationKind(char c) {
  switch (c) {
    case '{':
      return TokenKind::kLeftBrace;
    case '}':
      return TokenKind::kRightBrace;
    case '[':
      return TokenKind::kLeftBracket;
    case ']':
      return TokenKind::kRightBracket;
    case '=':
      return TokenKind::kEquals;
    case ',':
      return TokenKind::kComma;
    case '.':
      return TokenKind::kDot;
    case ':':
      return TokenKind::kColon;
    case '*':
      return TokenKind::kStar;
    case '/':
      return TokenKind::kSlash;
    case '^':
      return TokenKind::kCaret;
    case '%':
      return TokenKind::kPercent;
    default:
      return TokenKind::kError;
  }
}

// Past this many bad tokens the rest are still lexed (as kError) but no longer reported.
constexpr int kMaxReportedErrors = 50;

class Lexer {
 public:
  Lexer(const SourceFile& file, DiagnosticSink& sink)
      : file_(file), text_(file.text()), sink_(sink) {}

  std::vector<Token> Run() {
    while (pos_ < text_.size()) LexOne();
    uint32_t end = static_cast<uint32_t>(text_.size());
    while (end > 0 && (IsSpace(text_[end - 1]) || text_[end - 1] == '\n')) --end;
    tokens_.push_back({TokenKind::kEndOfFile, Range(end, end), text_.substr(end, 0)});
    return std::move(tokens_);
  }

 private:
  SourceRange Range(size_t begin, size_t end) const {
    return {&file_, static_cast<uint32_t>(begin), static_cast<uint32_t>(end)};
  }
  char At(size_t i) const { return i < text_.size() ? text_[i] : '\0'; }
  void Emit(TokenKind kind, size_t begin, size_t end) {
    tokens_.push_back({kind, Range(begin, end), text_.substr(begin, end - begin)});
    pos_ = end;
  }
  void Report(SourceRange range, std::string message) {
    ++errors_;
    if (errors_ <= kMaxReportedErrors) {
      sink_.Error(range, std::move(message));
    } else if (errors_ == kMaxReportedErrors + 1) {
      sink_.Error(range, "too many invalid characters; later ones are not reported");
    }
  }
  // True when a number ends right at the current position, as in `20x20`.
  bool NumberJustBefore() const {
    return !tokens_.empty() && tokens_.back().kind == TokenKind::kNumber &&
           tokens_.back().range.end == pos_;
  }

  void LexOne() {
    char c = text_[pos_];
    if (IsSpace(c)) {
      ++pos_;
    } else if (c == '\n') {
      Emit(TokenKind::kNewline, pos_, pos_ + 1);
    } else if (c == '#') {
      LexComment();
    } else if (c == '"') {
      LexString();
    } else if (IsDigit(c) || ((c == '-' || c == '+') && IsDigit(At(pos_ + 1)))) {
      LexNumber();
    } else if (IsIdentifierStart(c)) {
      LexIdentifier();
    } else if (PunctuationKind(c) != TokenKind::kError) {
      Emit(PunctuationKind(c), pos_, pos_ + 1);
    } else {
      LexBadCharacters();
    }
  }

  void LexComment() {
    size_t end = pos_;
    while (end < text_.size() && text_[end] != '\n') ++end;
    while (end > pos_ + 1 && IsSpace(text_[end - 1])) --end;
    size_t line_end = end;
    while (line_end < text_.size() && text_[line_end] != '\n') ++line_end;
    Emit(TokenKind::kComment, pos_, end);
    pos_ = line_end;
  }

  void LexString() {
    size_t begin = pos_;
    size_t i = pos_ + 1;
    bool ok = true;
    while (true) {
      if (i >= text_.size() || text_[i] == '\n') {
        Report(Range(begin, begin + 1), "unterminated string");
        Emit(TokenKind::kError, begin, i);
        return;
      }
      char c = text_[i];
      if (c == '"') break;
      if (c == '\\') {
        char next = At(i + 1);
        if (next == '"' || next == '\\' || next == 'n' || next == 't') {
          i += 2;
          continue;
        }
        if (next == '\n' || i + 1 >= text_.size()) {
          ++i;  // reported as unterminated on the next round
          continue;
        }
        size_t escape_end = i + 2;
        while (escape_end < text_.size() && (text_[escape_end] & 0xC0) == 0x80) ++escape_end;
        Report(Range(i, escape_end), Concat({"unknown escape '", text_.substr(i, escape_end - i),
                                             "' in string (use \\\" \\\\ \\n or \\t)"}));
        ok = false;
        i = escape_end;
        continue;
      }
      ++i;
    }
    Emit(ok ? TokenKind::kString : TokenKind::kError, begin, i + 1);
  }

  void LexNumber() {
    size_t begin = pos_;
    size_t i = pos_;
    if (text_[i] == '-' || text_[i] == '+') ++i;
    while (IsDigit(At(i))) ++i;
    if (At(i) == '.' && IsDigit(At(i + 1))) {
      ++i;
      while (IsDigit(At(i))) ++i;
    }
    if (At(i) == 'e' || At(i) == 'E') {
      size_t k = i + 1;
      if (At(k) == '-' || At(k) == '+') ++k;
      if (IsDigit(At(k))) {
        i = k;
        while (IsDigit(At(i))) ++i;
      }
    }
    if ((At(i) == '.' && IsDigit(At(i + 1))) || IsDigit(At(i))) {
      // `1.2.3`: take the whole malformed literal as one bad token.
      while (i < text_.size() && (IsIdentifierChar(text_[i]) || text_[i] == '.')) ++i;
      Report(Range(begin, i), Concat({"invalid number '", text_.substr(begin, i - begin), "'"}));
      Emit(TokenKind::kError, begin, i);
      return;
    }
    Emit(TokenKind::kNumber, begin, i);
  }

  void LexIdentifier() {
    size_t end = pos_ + 1;
    while (end < text_.size() && IsIdentifierChar(text_[end])) ++end;
    // `20x20`: right after a number, `x` followed by digits is the dimension separator.
    if (text_[pos_] == 'x' && end > pos_ + 1 && NumberJustBefore()) {
      bool all_digits = true;
      for (size_t i = pos_ + 1; i < end; ++i) all_digits = all_digits && IsDigit(text_[i]);
      if (all_digits) end = pos_ + 1;
    }
    Emit(TokenKind::kIdentifier, pos_, end);
  }

  void LexBadCharacters() {
    size_t begin = pos_;
    char c = text_[pos_];
    size_t end = pos_ + 1;
    std::string message;
    if (IsNonAscii(c)) {
      while (end < text_.size() && IsNonAscii(text_[end])) ++end;
      message = "non-ASCII characters are only allowed in strings and comments";
    } else if (IsControl(c)) {
      while (end < text_.size() && IsControl(text_[end]) && text_[end] != '\n' &&
             !IsSpace(text_[end])) {
        ++end;
      }
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      message = Concat({"unexpected control character ", hex});
    } else {
      message = Concat({"unexpected '", std::string_view(&text_[pos_], 1), "'"});
    }
    Report(Range(begin, end), message);
    Emit(TokenKind::kError, begin, end);
  }

  const SourceFile& file_;
  std::string_view text_;
  DiagnosticSink& sink_;
  size_t pos_ = 0;
  int errors_ = 0;
  std::vector<Token> tokens_;
};

}  // namespace

std::vector<Token> Lex(const SourceFile& file, DiagnosticSink& sink) {
  return Lexer(file, sink).Run();
}

std::string Describe(const Token& token) {
  switch (token.kind) {
    case TokenKind::kIdentifier:
      return Concat({"'", token.text, "'"});
    case TokenKind::kNumber:
      return Concat({"number '", token.text, "'"});
    case TokenKind::kString:
      return "a string";
    case TokenKind::kComment:
      return "a comment";
    case TokenKind::kNewline:
      return "end of line";
    case TokenKind::kEndOfFile:
      return "end of file";
    case TokenKind::kError:
      return "invalid input";
    default:
      return Concat({"'", token.text, "'"});
  }
}

std::string UnescapeString(std::string_view quoted) {
  std::string out;
  if (quoted.size() < 2) return out;
  std::string_view body = quoted.substr(1, quoted.size() - 2);
  out.reserve(body.size());
  for (size_t i = 0; i < body.size(); ++i) {
    char c = body[i];
    if (c == '\\' && i + 1 < body.size()) {
      char next = body[++i];
      out += next == 'n' ? '\n' : next == 't' ? '\t' : next;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace srl::lang
