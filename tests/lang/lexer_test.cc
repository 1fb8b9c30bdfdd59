#include "lang/lexer.h"

#include <gtest/gtest.h>

#include <string>

namespace srl::lang {
namespace {

const char* KindName(TokenKind kind) {
  switch (kind) {
    case TokenKind::kIdentifier:
      return "id";
    case TokenKind::kNumber:
      return "num";
    case TokenKind::kString:
      return "str";
    case TokenKind::kComment:
      return "comment";
    case TokenKind::kLeftBrace:
      return "{";
    case TokenKind::kRightBrace:
      return "}";
    case TokenKind::kLeftBracket:
      return "[";
    case TokenKind::kRightBracket:
      return "]";
    case TokenKind::kEquals:
      return "=";
    case TokenKind::kComma:
      return ",";
    case TokenKind::kDot:
      return ".";
    case TokenKind::kColon:
      return ":";
    case TokenKind::kStar:
      return "*";
    case TokenKind::kSlash:
      return "/";
    case TokenKind::kCaret:
      return "^";
    case TokenKind::kPercent:
      return "%";
    case TokenKind::kNewline:
      return "nl";
    case TokenKind::kError:
      return "error";
    case TokenKind::kEndOfFile:
      return "eof";
  }
  return "?";
}

// "kind(text) kind(text) ..." for a whole input; fails the test on any diagnostic.
std::string Tokens(const std::string& text) {
  SourceFile file = SourceFile::FromString("f.srl", text);
  DiagnosticSink sink;
  std::vector<Token> tokens = Lex(file, sink);
  EXPECT_FALSE(sink.has_errors()) << RenderAll(sink);
  std::string out;
  for (const Token& token : tokens) {
    if (!out.empty()) out += ' ';
    out += KindName(token.kind);
    if (token.kind == TokenKind::kIdentifier || token.kind == TokenKind::kNumber ||
        token.kind == TokenKind::kString || token.kind == TokenKind::kComment) {
      out += '(';
      out += token.text;
      out += ')';
    }
  }
  return out;
}

// The rendered diagnostics of lexing `text`; fails the test if there are none.
std::string LexErrors(const std::string& text) {
  SourceFile file = SourceFile::FromString("f.srl", text);
  DiagnosticSink sink;
  Lex(file, sink);
  EXPECT_TRUE(sink.has_errors()) << "no error for: " << text;
  return RenderAll(sink);
}

TEST(LexerTest, EntryWithUnit) {
  EXPECT_EQ(Tokens("length = 0.5 m"), "id(length) = num(0.5) id(m) eof");
}

TEST(LexerTest, NumbersWithSignsDecimalsAndExponents) {
  EXPECT_EQ(Tokens("-1 1e-6 2.5E+3 +4 0.25 10"),
            "num(-1) num(1e-6) num(2.5E+3) num(+4) num(0.25) num(10) eof");
}

TEST(LexerTest, NumberWithUnitSuffixSplits) { EXPECT_EQ(Tokens("50ms"), "num(50) id(ms) eof"); }

TEST(LexerTest, DimensionsWithoutSpacesSplitAtX) {
  EXPECT_EQ(Tokens("20x20"), "num(20) id(x) num(20) eof");
  // Only when attached: with a space, `x20` is a word (and the formatter keeps the space).
  EXPECT_EQ(Tokens("20 x20"), "num(20) id(x20) eof");
  EXPECT_EQ(Tokens("x20"), "id(x20) eof");
}

TEST(LexerTest, AllPunctuation) {
  EXPECT_EQ(Tokens("{ } [ ] = , . : * / ^ %"), "{ } [ ] = , . : * / ^ % eof");
}

TEST(LexerTest, CompoundUnits) {
  EXPECT_EQ(Tokens("N*m*s m/s^2"), "id(N) * id(m) * id(s) id(m) / id(s) ^ num(2) eof");
}

TEST(LexerTest, CommentsAndNewlinesAreTokens) {
  EXPECT_EQ(Tokens("# head\nseeds = 5  # runs   \n"),
            "comment(# head) nl id(seeds) = num(5) comment(# runs) nl eof");
}

TEST(LexerTest, CarriageReturnsAreSpace) {
  EXPECT_EQ(Tokens("a = 1\r\nb = 2\r\n"), "id(a) = num(1) nl id(b) = num(2) nl eof");
}

TEST(LexerTest, StringsWithEscapes) {
  std::string text = R"(title = "say \"hi\"\n\\ \t" x)";
  EXPECT_EQ(Tokens(text), R"(id(title) = str("say \"hi\"\n\\ \t") id(x) eof)");
  EXPECT_EQ(UnescapeString(R"("say \"hi\"\n\\ \t")"), "say \"hi\"\n\\ \t");
}

TEST(LexerTest, NonAsciiInStringsAndCommentsIsFine) {
  EXPECT_EQ(Tokens("title = \"Dämpfung\" # größer\n"),
            "id(title) = str(\"Dämpfung\") comment(# größer) nl eof");
}

TEST(LexerTest, EndOfFileSitsAfterTheLastText) {
  SourceFile file = SourceFile::FromString("f.srl", "a = 1  \n\n\n");
  DiagnosticSink sink;
  std::vector<Token> tokens = Lex(file, sink);
  ASSERT_FALSE(tokens.empty());
  EXPECT_EQ(tokens.back().kind, TokenKind::kEndOfFile);
  EXPECT_EQ(tokens.back().range.begin, 5u);
  EXPECT_EQ(tokens.back().range.end, 5u);
}

TEST(LexerTest, TokenTextPointsIntoTheFile) {
  SourceFile file = SourceFile::FromString("f.srl", "mass = 10 kg");
  DiagnosticSink sink;
  std::vector<Token> tokens = Lex(file, sink);
  ASSERT_EQ(tokens.size(), 5u);
  EXPECT_EQ(tokens[3].text.data(), file.text().data() + 10);
  EXPECT_EQ(tokens[3].range.begin, 10u);
  EXPECT_EQ(tokens[3].range.end, 12u);
  EXPECT_EQ(tokens[3].range.file, &file);
}

TEST(LexerTest, UnterminatedStringIsReportedAtItsStart) {
  EXPECT_EQ(LexErrors("title = \"abc\nseeds = 5\n"),
            "f.srl:1:9: error: unterminated string\n"
            "  title = \"abc\n"
            "          ^\n");
}

TEST(LexerTest, UnknownEscapeIsReported) {
  EXPECT_EQ(LexErrors(R"(title = "a\qb")"),
            "f.srl:1:11: error: unknown escape '\\q' in string (use \\\" \\\\ \\n or \\t)\n"
            "  title = \"a\\qb\"\n"
            "            ^~\n");
}

TEST(LexerTest, BadCharacterGivesErrorTokenAndLexingGoesOn) {
  SourceFile file = SourceFile::FromString("f.srl", "a = (1) b");
  DiagnosticSink sink;
  std::vector<Token> tokens = Lex(file, sink);
  EXPECT_EQ(RenderAll(sink),
            "f.srl:1:5: error: unexpected '('\n"
            "  a = (1) b\n"
            "      ^\n"
            "f.srl:1:7: error: unexpected ')'\n"
            "  a = (1) b\n"
            "        ^\n");
  ASSERT_EQ(tokens.size(), 7u);
  EXPECT_EQ(tokens[2].kind, TokenKind::kError);
  EXPECT_EQ(tokens[5].text, "b");
}

TEST(LexerTest, RunOfNonAsciiBytesIsOneError) {
  EXPECT_EQ(LexErrors("größe = 1\n"),
            "f.srl:1:3: error: non-ASCII characters are only allowed in strings and comments\n"
            "  größe = 1\n"
            "    ^~\n");
}

TEST(LexerTest, ControlCharactersAreReported) {
  EXPECT_EQ(LexErrors(std::string("a = 1\x01\x02\n")),
            "f.srl:1:6: error: unexpected control character 0x01\n"
            "  a = 1\x01\x02\n"
            "       ^~\n");
}

TEST(LexerTest, MalformedNumberIsOneError) {
  EXPECT_EQ(LexErrors("v = 1.2.3\n"),
            "f.srl:1:5: error: invalid number '1.2.3'\n"
            "  v = 1.2.3\n"
            "      ^~~~~\n");
}

TEST(LexerTest, MinusWithoutDigitIsABadCharacter) {
  EXPECT_EQ(LexErrors("v = - 1\n"),
            "f.srl:1:5: error: unexpected '-'\n"
            "  v = - 1\n"
            "      ^\n");
}

TEST(LexerTest, BinaryInputDoesNotStopTheLexer) {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  bytes += bytes;
  SourceFile file = SourceFile::FromString("f.srl", bytes);
  DiagnosticSink sink;
  std::vector<Token> tokens = Lex(file, sink);
  EXPECT_TRUE(sink.has_errors());
  EXPECT_EQ(tokens.back().kind, TokenKind::kEndOfFile);
  uint32_t previous_end = 0;
  for (size_t i = 0; i + 1 < tokens.size(); ++i) {
    EXPECT_GE(tokens[i].range.begin, previous_end);
    EXPECT_GT(tokens[i].range.end, tokens[i].range.begin);
    previous_end = tokens[i].range.end;
  }
}

TEST(LexerTest, ReportsAtMostFiftyBadCharacters) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "$ ";
  SourceFile file = SourceFile::FromString("f.srl", text);
  DiagnosticSink sink;
  std::vector<Token> tokens = Lex(file, sink);
  EXPECT_EQ(tokens.size(), 1001u);  // every bad character is still a token
  ASSERT_EQ(sink.error_count(), 51);
  EXPECT_EQ(sink.diagnostics()[50].message,
            "too many invalid characters; later ones are not reported");
}

TEST(LexerTest, DescribeNamesTokensForMessages) {
  SourceFile file = SourceFile::FromString("f.srl", "mass 10 { \"s\"");
  DiagnosticSink sink;
  std::vector<Token> tokens = Lex(file, sink);
  EXPECT_EQ(Describe(tokens[0]), "'mass'");
  EXPECT_EQ(Describe(tokens[1]), "number '10'");
  EXPECT_EQ(Describe(tokens[2]), "'{'");
  EXPECT_EQ(Describe(tokens[3]), "a string");
  EXPECT_EQ(Describe(tokens[4]), "end of file");
}

}  // namespace
}  // namespace srl::lang
