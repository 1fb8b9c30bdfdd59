#include "lang/parser.h"

#include <charconv>
#include <cmath>

#include "lang/lexer.h"

namespace srl::lang {
namespace {

using ast::Comments;

// Past this many syntax errors the rest of the file is not worth reading.
constexpr int kMaxErrors = 50;

bool IsTrivia(TokenKind kind) { return kind == TokenKind::kNewline || kind == TokenKind::kComment; }

ast::Identifier MakeIdentifier(const Token& token) {
  return {std::string(token.text), token.range};
}

ast::Comment MakeComment(const Token& token) {
  return {std::string(token.text.substr(1)), token.range};
}

// Empty when `tokens` ends with kEndOfFile (the parser then reads them in place), else a copy
// with one appended.
std::vector<Token> CopyIfNoEndOfFile(const SourceFile& file, const std::vector<Token>& tokens) {
  if (!tokens.empty() && tokens.back().kind == TokenKind::kEndOfFile) return {};
  std::vector<Token> copy = tokens;
  uint32_t end = static_cast<uint32_t>(file.text().size());
  copy.push_back({TokenKind::kEndOfFile, {&file, end, end}, {}});
  return copy;
}

class Parser {
 public:
  Parser(const SourceFile& file, const std::vector<Token>& tokens, DiagnosticSink& sink)
      : file_(file),
        owned_(CopyIfNoEndOfFile(file, tokens)),
        tokens_(owned_.empty() ? tokens : owned_),
        sink_(sink) {
    next_significant_.resize(tokens_.size());
    size_t next = tokens_.size() - 1;
    for (size_t i = tokens_.size(); i-- > 0;) {
      if (!IsTrivia(tokens_[i].kind)) next = i;
      next_significant_[i] = next;
      if (tokens_[i].kind == TokenKind::kError) had_error_ = true;
    }
  }

  std::optional<ast::File> Run();

 private:
  // Token access. `pos_` indexes all tokens (trivia included); Peek skips trivia without
  // consuming it, Take consumes it (collecting comments into pending_) and one more token.
  size_t Significant(size_t i) const { return next_significant_[std::min(i, tokens_.size() - 1)]; }
  size_t PeekIndex(int n = 0) const {
    size_t i = Significant(pos_);
    for (int k = 0; k < n; ++k) i = Significant(i + 1);
    return i;
  }
  const Token& Peek(int n = 0) const { return tokens_[PeekIndex(n)]; }
  bool PeekIs(TokenKind kind, int n = 0) const { return Peek(n).kind == kind; }
  size_t IndexOf(const Token& token) const { return static_cast<size_t>(&token - tokens_.data()); }
  void SkipTrivia() {
    while (IsTrivia(tokens_[pos_].kind)) {
      if (tokens_[pos_].kind == TokenKind::kComment) pending_.push_back(MakeComment(tokens_[pos_]));
      ++pos_;
    }
  }
  const Token& Take() {
    SkipTrivia();
    const Token& token = tokens_[pos_];
    if (token.kind != TokenKind::kEndOfFile) ++pos_;
    last_ = IndexOf(token);
    return token;
  }
  bool AtLineStart(size_t index) const {
    return index == 0 || tokens_[index - 1].kind == TokenKind::kNewline;
  }
  bool NewlineBetween(size_t from, size_t to) const {
    for (size_t i = from + 1; i < to; ++i) {
      if (tokens_[i].kind == TokenKind::kNewline) return true;
    }
    return false;
  }
  // Where to point when `next` is not what should follow token `prev`: at `next` when it is
  // on the same line, else just after `prev`.
  SourceRange AfterOrAt(size_t prev, const Token& next) const {
    if (!NewlineBetween(prev, IndexOf(next))) return next.range;
    const SourceRange& r = tokens_[prev].range;
    return {r.file, r.end, r.end};
  }

  // Comments.
  void TakeLeading(Comments* comments) {
    SkipTrivia();
    for (auto& comment : pending_) comments->leading.push_back(std::move(comment));
    pending_.clear();
  }
  void TakeTrailing(Comments* comments) {
    if (tokens_[pos_].kind == TokenKind::kComment)
      comments->trailing = MakeComment(tokens_[pos_++]);
    // Comments met inside the node move above it.
    for (auto& comment : pending_) comments->leading.push_back(std::move(comment));
    pending_.clear();
  }

  // Errors. A kError token was reported by the lexer already, so it adds no message.
  Diagnostic* Fail(const Token& at, SourceRange range, std::string message) {
    had_error_ = true;
    if (at.kind == TokenKind::kError) return nullptr;
    Diagnostic* diagnostic = &sink_.Error(range, std::move(message));
    if (++error_count_ == kMaxErrors) {
      fatal_ = true;
      sink_.Error(range, "too many syntax errors; the rest of the file is not parsed");
      diagnostic = nullptr;  // the reference above is no longer stable
    }
    return diagnostic;
  }
  Diagnostic* Fail(const Token& at, std::string message) {
    return Fail(at, at.range, std::move(message));
  }
  void Recover(size_t start);
  bool EnterNesting(const Token& at);

  // Statements.
  bool ParseTopLevelStatement(ast::File* file);
  bool ParseInclude(ast::Include* include);
  bool ParseEntry(ast::Entry* entry);
  bool ParseBlock(ast::Block* block);
  bool ParseBlockHeader(ast::Block* block);
  bool ParseBlockStatement(ast::Block* block);
  // Values.
  // `entry` names the key in messages; null for a list item.
  bool ParseValue(ast::Value* value, const ast::Entry* entry);
  bool ParseList(ast::List* list);
  bool ParseListEnd(const Token& open, bool* done);
  bool ParseNumberValue(ast::Value* value);
  bool ParseDims(ast::Number first, ast::Value* value);
  bool ParseUnit(ast::Unit* unit);
  bool ParseUnitFactor(char op, ast::Unit* unit);
  bool ParseNumber(const Token& token, ast::Number* number);
  bool StartsStatement(size_t index) const;

  const SourceFile& file_;
  std::vector<Token> owned_;  // only when the caller's tokens lack the end-of-file token
  const std::vector<Token>& tokens_;
  std::vector<size_t> next_significant_;
  DiagnosticSink& sink_;
  size_t pos_ = 0;
  size_t last_ = 0;
  int depth_ = 0;
  int error_count_ = 0;
  bool had_error_ = false;
  bool fatal_ = false;  // stop parsing: nesting too deep or too many errors
  std::vector<ast::Comment> pending_;
};

std::optional<ast::File> Parser::Run() {
  ast::File file;
  file.source = &file_;
  while (!fatal_) {
    SkipTrivia();
    const Token& token = Peek();
    if (token.kind == TokenKind::kEndOfFile) break;
    size_t start = pos_;
    if (!ParseTopLevelStatement(&file) && !fatal_) Recover(start);
  }
  SkipTrivia();
  file.closing_comments = std::move(pending_);
  if (had_error_) return std::nullopt;
  return file;
}

// Skips to the next place a statement can start: a line that begins with a word, or a closing
// brace, outside any bracket opened after the error. Always moves past the statement's first
// token, so the statement loops cannot spin.
void Parser::Recover(size_t start) {
  if (Significant(pos_) == Significant(start)) {
    pos_ = Significant(start);
    if (tokens_[pos_].kind != TokenKind::kEndOfFile) ++pos_;
  }
  int braces = 0;
  int brackets = 0;
  while (true) {
    size_t i = Significant(pos_);
    const Token& token = tokens_[i];
    TokenKind kind = token.kind;
    if (kind == TokenKind::kEndOfFile) break;
    if (kind == TokenKind::kRightBrace && braces == 0) break;
    if (kind == TokenKind::kIdentifier && braces == 0 && brackets == 0 && AtLineStart(i)) break;
    if (kind == TokenKind::kLeftBrace) ++braces;
    if (kind == TokenKind::kRightBrace) --braces;
    if (kind == TokenKind::kLeftBracket) ++brackets;
    if (kind == TokenKind::kRightBracket && brackets > 0) --brackets;
    pos_ = i + 1;
  }
  pos_ = Significant(pos_);
  pending_.clear();
}

bool Parser::EnterNesting(const Token& at) {
  if (depth_ >= kMaxNesting) {
    Fail(at, "blocks and lists are nested too deeply (at most " + std::to_string(kMaxNesting) +
                 " levels)");
    fatal_ = true;
    return false;
  }
  ++depth_;
  return true;
}

bool Parser::ParseTopLevelStatement(ast::File* file) {
  const Token& token = Peek();
  if (token.kind == TokenKind::kIdentifier) {
    TokenKind next = Peek(1).kind;
    if (next == TokenKind::kEquals || next == TokenKind::kDot) {
      ast::Entry entry;
      if (!ParseEntry(&entry)) return false;
      file->entries.push_back(std::move(entry));
      return true;
    }
    if (token.text == "include") {
      ast::Include include;
      if (!ParseInclude(&include)) return false;
      file->includes.push_back(std::move(include));
      return true;
    }
    ast::Block block;
    if (!ParseBlock(&block)) return false;
    file->blocks.push_back(std::move(block));
    return true;
  }
  if (token.kind == TokenKind::kRightBrace) {
    Fail(token, "unexpected '}' (no block is open here)");
  } else if (token.kind == TokenKind::kEquals) {
    Fail(token, "expected a key before '='");
  } else {
    Fail(token, "expected a block, an entry or 'include', found " + Describe(token));
  }
  return false;
}

bool Parser::ParseInclude(ast::Include* include) {
  TakeLeading(&include->comments);
  const Token& keyword = Take();
  const Token& path = Peek();
  if (path.kind != TokenKind::kString) {
    Fail(path, AfterOrAt(last_, path), "expected a file name in double quotes after 'include'");
    return false;
  }
  Take();
  include->path = {UnescapeString(path.text), path.range};
  include->range = SourceRange::Join(keyword.range, path.range);
  TakeTrailing(&include->comments);
  return true;
}

bool Parser::ParseEntry(ast::Entry* entry) {
  TakeLeading(&entry->comments);
  entry->path.push_back(MakeIdentifier(Take()));
  while (PeekIs(TokenKind::kDot)) {
    Take();
    const Token& key = Peek();
    if (key.kind != TokenKind::kIdentifier) {
      Fail(key, AfterOrAt(last_, key), "expected a key after '.'");
      return false;
    }
    entry->path.push_back(MakeIdentifier(Take()));
  }
  const Token& equals = Peek();
  if (equals.kind != TokenKind::kEquals) {
    Fail(equals, AfterOrAt(last_, equals), "expected '=' after key '" + entry->DottedPath() + "'");
    return false;
  }
  Take();
  if (!ParseValue(&entry->value, entry)) return false;
  entry->range = SourceRange::Join(entry->path.front().range, entry->value.range());
  TakeTrailing(&entry->comments);
  return true;
}

bool Parser::ParseBlock(ast::Block* block) {
  TakeLeading(&block->comments);
  if (!ParseBlockHeader(block)) return false;
  const Token& open = Take();  // '{', checked by the header
  std::string title = block->keyword.text + (block->name ? " " + block->name->text : "");
  for (auto& comment : pending_) block->comments.leading.push_back(std::move(comment));
  pending_.clear();
  if (!EnterNesting(open)) return false;
  bool ok = true;
  while (!fatal_) {
    SkipTrivia();
    const Token& token = Peek();
    if (token.kind == TokenKind::kRightBrace) {
      block->closing_comments = std::move(pending_);
      pending_.clear();
      block->range = SourceRange::Join(block->keyword.range, Take().range);
      TakeTrailing(&block->comments);
      break;
    }
    if (token.kind == TokenKind::kEndOfFile) {
      if (Diagnostic* d = Fail(token, "expected '}' to close block '" + title + "'")) {
        d->notes.push_back({open.range, "block '" + title + "' opened here"});
      }
      ok = false;
      break;
    }
    size_t start = pos_;
    if (!ParseBlockStatement(block) && !fatal_) Recover(start);
  }
  --depth_;
  return ok && !fatal_;
}

bool Parser::ParseBlockHeader(ast::Block* block) {
  block->keyword = MakeIdentifier(Take());
  if (PeekIs(TokenKind::kIdentifier)) {
    block->name = MakeIdentifier(Take());
    if (PeekIs(TokenKind::kColon)) {
      Take();
      const Token& type = Peek();
      if (type.kind != TokenKind::kIdentifier) {
        Fail(type, AfterOrAt(last_, type), "expected a type name after ':'");
        return false;
      }
      block->type = MakeIdentifier(Take());
    }
  } else if (PeekIs(TokenKind::kColon)) {
    Fail(Peek(), "expected a block name before ':'");
    return false;
  }
  const Token& open = Peek();
  if (open.kind != TokenKind::kLeftBrace) {
    Fail(open, AfterOrAt(last_, open),
         "expected '{' after '" + std::string(tokens_[last_].text) + "'");
    return false;
  }
  return true;
}

bool Parser::ParseBlockStatement(ast::Block* block) {
  const Token& token = Peek();
  if (token.kind == TokenKind::kIdentifier) {
    const Token& next = Peek(1);
    if (next.kind == TokenKind::kEquals || next.kind == TokenKind::kDot) {
      ast::Entry entry;
      if (!ParseEntry(&entry)) return false;
      block->entries.push_back(std::move(entry));
      return true;
    }
    bool header = next.kind == TokenKind::kLeftBrace || next.kind == TokenKind::kColon ||
                  (next.kind == TokenKind::kIdentifier &&
                   (PeekIs(TokenKind::kLeftBrace, 2) || PeekIs(TokenKind::kColon, 2)));
    if (header) {
      ast::Block nested;
      if (!ParseBlock(&nested)) return false;
      block->blocks.push_back(std::move(nested));
      return true;
    }
    Fail(next, AfterOrAt(IndexOf(token), next),
         "expected '=' after key '" + std::string(token.text) + "'");
    return false;
  }
  if (token.kind == TokenKind::kEquals) {
    Fail(token, "expected a key before '='");
  } else {
    Fail(token, "expected a key or '}', found " + Describe(token));
  }
  return false;
}

bool Parser::ParseValue(ast::Value* value, const ast::Entry* entry) {
  const Token& token = Peek();
  switch (token.kind) {
    case TokenKind::kString:
      Take();
      value->node = ast::String{UnescapeString(token.text), token.range};
      return true;
    case TokenKind::kNumber:
      return ParseNumberValue(value);
    case TokenKind::kLeftBracket: {
      ast::List list;
      if (!ParseList(&list)) return false;
      value->node = std::move(list);
      return true;
    }
    case TokenKind::kIdentifier: {
      TokenKind next = Peek(1).kind;
      if (next != TokenKind::kEquals && next != TokenKind::kDot) {
        Take();
        value->node = ast::Symbol{std::string(token.text), token.range};
        return true;
      }
      break;  // the next entry's key: the value is missing
    }
    default:
      break;
  }
  Fail(token, AfterOrAt(last_, token),
       entry ? "expected a value for key '" + entry->DottedPath() + "'"
             : std::string("expected a value in list"));
  return false;
}

bool Parser::ParseList(ast::List* list) {
  const Token& open = Take();
  if (!EnterNesting(open)) return false;
  bool done = false;
  bool ok = true;
  while (ok && !done) {
    if (PeekIs(TokenKind::kRightBracket)) break;
    const Token& token = Peek();
    bool next_key = token.kind == TokenKind::kIdentifier &&
                    (PeekIs(TokenKind::kEquals, 1) || PeekIs(TokenKind::kDot, 1));
    if (next_key || token.kind == TokenKind::kRightBrace || token.kind == TokenKind::kEndOfFile) {
      ok = ParseListEnd(open, &done);
      break;
    }
    ast::Value item;
    ok = ParseValue(&item, nullptr);
    if (ok) {
      list->items.push_back(std::move(item));
      ok = ParseListEnd(open, &done);
    }
  }
  --depth_;
  if (!ok) return false;
  list->range = SourceRange::Join(open.range, Take().range);  // ']'
  return true;
}

// After a list item: ',' (more may follow), ']' (the end, not consumed) or an error.
bool Parser::ParseListEnd(const Token& open, bool* done) {
  const Token& token = Peek();
  if (token.kind == TokenKind::kComma) {
    Take();
    return true;
  }
  if (token.kind == TokenKind::kRightBracket) {
    *done = true;
    return true;
  }
  bool same_line = !NewlineBetween(last_, IndexOf(token));
  bool starts_value = token.kind == TokenKind::kNumber || token.kind == TokenKind::kString ||
                      token.kind == TokenKind::kLeftBracket ||
                      (token.kind == TokenKind::kIdentifier && !PeekIs(TokenKind::kEquals, 1) &&
                       !PeekIs(TokenKind::kDot, 1));
  if (same_line && starts_value) {
    Fail(token, "expected ',' between list items");
  } else if (Diagnostic* d = Fail(token, AfterOrAt(last_, token), "expected ']' to close list")) {
    d->notes.push_back({open.range, "list opened here"});
  }
  return false;
}

bool Parser::ParseNumberValue(ast::Value* value) {
  ast::Number number;
  if (!ParseNumber(Take(), &number)) return false;
  const Token& next = Peek();
  if (next.kind == TokenKind::kIdentifier && next.text == "x" && !StartsStatement(IndexOf(next))) {
    return ParseDims(std::move(number), value);
  }
  ast::Quantity quantity;
  quantity.range = number.range;
  if (next.kind == TokenKind::kPercent) {
    Take();
    ast::Unit unit;
    unit.factors.push_back({'*', {"%", next.range}, 1});
    unit.range = next.range;
    quantity.unit = std::move(unit);
  } else if (next.kind == TokenKind::kIdentifier && !StartsStatement(IndexOf(next))) {
    ast::Unit unit;
    if (!ParseUnit(&unit)) return false;
    quantity.unit = std::move(unit);
  } else if (next.kind == TokenKind::kStar || next.kind == TokenKind::kSlash ||
             next.kind == TokenKind::kCaret) {
    Fail(next, "expected a unit before '" + std::string(next.text) + "'");
    return false;
  }
  if (quantity.unit) quantity.range = SourceRange::Join(number.range, quantity.unit->range);
  quantity.number = std::move(number);
  value->node = std::move(quantity);
  return true;
}

bool Parser::ParseDims(ast::Number first, ast::Value* value) {
  ast::Dims dims;
  dims.range = first.range;
  dims.extents.push_back(std::move(first));
  while (PeekIs(TokenKind::kIdentifier) && Peek().text == "x" && !StartsStatement(PeekIndex())) {
    Take();
    const Token& extent = Peek();
    if (extent.kind != TokenKind::kNumber) {
      Fail(extent, AfterOrAt(last_, extent), "expected a number after 'x' in dimensions");
      return false;
    }
    ast::Number number;
    if (!ParseNumber(Take(), &number)) return false;
    dims.range = SourceRange::Join(dims.range, number.range);
    dims.extents.push_back(std::move(number));
  }
  value->node = std::move(dims);
  return true;
}

// A word after a number is its unit, unless it begins the next statement: an entry
// (`mass =`, `world.dt =`), a block (`encoder {`, `sensor cam : camera`, and `encoder vae {`
// when `encoder vae` is on one line) or an include (`include "base.srl"`).
bool Parser::StartsStatement(size_t index) const {
  size_t next = Significant(index + 1);
  TokenKind kind = tokens_[next].kind;
  if (kind == TokenKind::kEquals || kind == TokenKind::kDot || kind == TokenKind::kLeftBrace ||
      kind == TokenKind::kColon) {
    return true;
  }
  if (kind == TokenKind::kString) return tokens_[index].text == "include";
  if (kind == TokenKind::kIdentifier && !NewlineBetween(index, next)) {
    TokenKind after = tokens_[Significant(next + 1)].kind;
    return after == TokenKind::kLeftBrace || after == TokenKind::kColon;
  }
  return false;
}

bool Parser::ParseUnit(ast::Unit* unit) {
  if (!ParseUnitFactor('*', unit)) return false;
  while (PeekIs(TokenKind::kStar) || PeekIs(TokenKind::kSlash)) {
    char op = Take().text[0];
    const Token& factor = Peek();
    if (factor.kind != TokenKind::kIdentifier || factor.text == "x" ||
        StartsStatement(IndexOf(factor))) {
      Fail(factor, AfterOrAt(last_, factor), std::string("expected a unit after '") + op + "'");
      return false;
    }
    if (!ParseUnitFactor(op, unit)) return false;
  }
  return true;
}

bool Parser::ParseUnitFactor(char op, ast::Unit* unit) {
  const Token& name = Take();
  ast::Unit::Factor factor{op, MakeIdentifier(name), 1};
  SourceRange end = name.range;
  if (PeekIs(TokenKind::kCaret)) {
    Take();
    const Token& exponent = Peek();
    std::string_view text = exponent.text;
    bool integer =
        exponent.kind == TokenKind::kNumber && text.find_first_of(".eE") == std::string_view::npos;
    if (!integer) {
      Fail(exponent, AfterOrAt(last_, exponent), "expected an integer exponent after '^'");
      return false;
    }
    Take();
    if (!text.empty() && text[0] == '+') text.remove_prefix(1);
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), factor.exponent);
    if (ec != std::errc() || ptr != text.data() + text.size() || factor.exponent == 0) {
      Fail(exponent, "unit exponent '" + std::string(exponent.text) + "' is out of range");
      return false;
    }
    end = exponent.range;
  }
  unit->range = unit->factors.empty() ? SourceRange::Join(name.range, end)
                                      : SourceRange::Join(unit->range, end);
  unit->factors.push_back(std::move(factor));
  return true;
}

bool Parser::ParseNumber(const Token& token, ast::Number* number) {
  number->text = std::string(token.text);
  number->range = token.range;
  std::string_view text = token.text;
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), number->value);
  if (ec != std::errc() || !std::isfinite(number->value)) {
    Fail(token, "number '" + number->text + "' is out of range");
    return false;
  }
  return true;
}

}  // namespace

std::optional<ast::File> Parse(const SourceFile& file, const std::vector<Token>& tokens,
                               DiagnosticSink& sink) {
  return Parser(file, tokens, sink).Run();
}

std::optional<ast::File> ParseFile(const SourceFile& file, DiagnosticSink& sink) {
  std::vector<Token> tokens = Lex(file, sink);
  return Parse(file, tokens, sink);
}

}  // namespace srl::lang
