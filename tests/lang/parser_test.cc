#include "lang/parser.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "lang/lexer.h"

namespace srl::lang {
namespace {

// A compact, unambiguous picture of the tree: `world pendulum{length=0.5[m] start=sym(up)}`.
// Built with += only: chains of operator+ on temporaries trip a false -Wrestrict in GCC 12.
void DumpValue(const ast::Value& value, std::string* out);

struct ValueDumper {
  std::string* out;
  void operator()(const ast::Quantity& q) const {
    *out += q.number.text;
    if (q.unit) {
      *out += '[';
      *out += q.unit->ToString();
      *out += ']';
    }
  }
  void operator()(const ast::Dims& dims) const {
    *out += "dims(";
    for (size_t i = 0; i < dims.extents.size(); ++i) {
      if (i > 0) *out += 'x';
      *out += dims.extents[i].text;
    }
    *out += ')';
  }
  void operator()(const ast::String& s) const {
    *out += "str(";
    *out += s.value;
    *out += ')';
  }
  void operator()(const ast::Symbol& s) const {
    *out += "sym(";
    *out += s.text;
    *out += ')';
  }
  void operator()(const ast::List& list) const {
    *out += '[';
    for (size_t i = 0; i < list.items.size(); ++i) {
      if (i > 0) *out += ',';
      DumpValue(list.items[i], out);
    }
    *out += ']';
  }
};

void DumpValue(const ast::Value& value, std::string* out) {
  std::visit(ValueDumper{out}, value.node);
}

void DumpEntry(const ast::Entry& entry, std::string* out) {
  *out += entry.DottedPath();
  *out += '=';
  DumpValue(entry.value, out);
}

void DumpBlock(const ast::Block& block, std::string* out) {
  *out += block.keyword.text;
  if (block.name) {
    *out += ' ';
    *out += block.name->text;
  }
  if (block.type) {
    *out += ':';
    *out += block.type->text;
  }
  *out += '{';
  bool first = true;
  for (const ast::Entry& entry : block.entries) {
    if (!first) *out += ' ';
    first = false;
    DumpEntry(entry, out);
  }
  for (const ast::Block& nested : block.blocks) {
    if (!first) *out += ' ';
    first = false;
    DumpBlock(nested, out);
  }
  *out += '}';
}

std::string Dump(const ast::File& file) {
  std::string out;
  for (const ast::Include& include : file.includes) {
    out += out.empty() ? "" : " ";
    out += "include(";
    out += include.path.value;
    out += ')';
  }
  for (const ast::Entry& entry : file.entries) {
    out += out.empty() ? "" : " ";
    DumpEntry(entry, &out);
  }
  for (const ast::Block& block : file.blocks) {
    out += out.empty() ? "" : " ";
    DumpBlock(block, &out);
  }
  return out;
}

class ParserTest : public testing::Test {
 protected:
  // Parses `text`, which must have no errors.
  ast::File Parsed(const std::string& text) {
    file_ = std::make_unique<SourceFile>(SourceFile::FromString("f.srl", text));
    DiagnosticSink sink;
    std::optional<ast::File> tree = ParseFile(*file_, sink);
    EXPECT_TRUE(tree.has_value()) << RenderAll(sink);
    EXPECT_FALSE(sink.has_errors()) << RenderAll(sink);
    return tree ? std::move(*tree) : ast::File{};
  }
  std::string ParsedDump(const std::string& text) { return Dump(Parsed(text)); }
  // The rendered errors of `text`; fails if it parses, or if there are no errors.
  std::string Errors(const std::string& text) {
    file_ = std::make_unique<SourceFile>(SourceFile::FromString("f.srl", text));
    DiagnosticSink sink;
    std::optional<ast::File> tree = ParseFile(*file_, sink);
    EXPECT_FALSE(tree.has_value()) << "parsed without error: " << text;
    EXPECT_TRUE(sink.has_errors()) << "no error for: " << text;
    return RenderAll(sink);
  }
  std::string Text(const SourceRange& range) const {
    return std::string(file_->text().substr(range.begin, range.end - range.begin));
  }

  std::unique_ptr<SourceFile> file_;
};

TEST_F(ParserTest, EmptyFile) {
  EXPECT_EQ(ParsedDump(""), "");
  EXPECT_EQ(ParsedDump("\n\n  # only a comment\n"), "");
}

TEST_F(ParserTest, BlockHeaders) {
  EXPECT_EQ(ParsedDump("world pendulum { }"), "world pendulum{}");
  EXPECT_EQ(ParsedDump("sensor cam : camera {}"), "sensor cam:camera{}");
  EXPECT_EQ(ParsedDump("evaluate {}"), "evaluate{}");
  EXPECT_EQ(ParsedDump("sensor\ncam\n:\ncamera\n{\n}"), "sensor cam:camera{}");
}

TEST_F(ParserTest, ValuesOfEveryKind) {
  EXPECT_EQ(ParsedDump("b { n = 30  q = 0.5 m  s = \"a \\\"b\\\"\"  y = hanging  l = [1, 2] "
                       "d = 20 x 20  p = 20 %  e = 1e-6 }"),
            "b{n=30 q=0.5[m] s=str(a \"b\") y=sym(hanging) l=[1,2] d=dims(20x20) p=20[%] "
            "e=1e-6}");
}

TEST_F(ParserTest, ClaimBlockWithANameListAndARolloutCount) {
  // `after` is a value, then a key; `rollouts` is a unit, then `title` the next key.
  EXPECT_EQ(ParsedDump("claim vae_beats_raw { paper = \"III-B\"  better = vae5\n"
                       "  than = [raw, pca5, dae10,]  metric = after  after = 100 rollouts\n"
                       "  title = \"VAE > raw\" }\n"
                       "claim one { better = a than = b }"),
            "claim vae_beats_raw{paper=str(III-B) better=sym(vae5) "
            "than=[sym(raw),sym(pca5),sym(dae10)] metric=sym(after) after=100[rollouts] "
            "title=str(VAE > raw)} claim one{better=sym(a) than=sym(b)}");
}

TEST_F(ParserTest, CompoundUnits) {
  EXPECT_EQ(ParsedDump("w { f = 0.25 N*m*s  g = 9.81 m/s^2  v = 1 rad / s  a = 2 s^-2 }"),
            "w{f=0.25[N*m*s] g=9.81[m/s^2] v=1[rad/s] a=2[s^-2]}");
}

TEST_F(ParserTest, UnitWordFollowedByEqualsIsTheNextKey) {
  EXPECT_EQ(ParsedDump("w { length = 0.5 m   mass = 10 kg }"), "w{length=0.5[m] mass=10[kg]}");
  EXPECT_EQ(ParsedDump("e { seeds = 5 iterations = 30 }"), "e{seeds=5 iterations=30}");
  EXPECT_EQ(ParsedDump("e { keep = 3 iterations\n iterations = 30 }"),
            "e{keep=3[iterations] iterations=30}");
  EXPECT_EQ(ParsedDump("v { seeds = 5 encoder.latent = 3 }"), "v{seeds=5 encoder.latent=3}");
}

TEST_F(ParserTest, UnitWordStartingABlockIsTheNextBlock) {
  EXPECT_EQ(ParsedDump("v { a = 5 encoder vae { } b = 5 evaluate { } c = 5 sensor s : cam {} }"),
            "v{a=5 b=5 c=5 encoder vae{} evaluate{} sensor s:cam{}}");
}

TEST_F(ParserTest, WordAndNameOnTheNextLineAreABlockAfterTheUnit) {
  EXPECT_EQ(ParsedDump("a = 4 m\nt {}\nb = 4 N*m\nt {}"), "a=4[m] b=4[N*m] t{} t{}");
  EXPECT_EQ(ParsedDump("a = 4 m t {}"), "a=4 m t{}");
  EXPECT_EQ(ParsedDump("a = 20\nx {}\nb = 20\nx y {}"), "a=20 b=20 x{} x y{}");
  EXPECT_EQ(ParsedDump("include = 5 include \"a.srl\""), "include(a.srl) include=5");
}

TEST_F(ParserTest, DimsWithThreeExtentsAndWithoutSpaces) {
  EXPECT_EQ(ParsedDump("s { r = 4 x 5 x 6  t = 20x20 }"), "s{r=dims(4x5x6) t=dims(20x20)}");
}

TEST_F(ParserTest, ListsNestAndMayEndWithAComma) {
  EXPECT_EQ(ParsedDump("e { h = [[1, 2], [], [3 iterations, \"s\", sym],] }"),
            "e{h=[[1,2],[],[3[iterations],str(s),sym(sym)]]}");
  EXPECT_EQ(ParsedDump("e { h = [\n  120,\n  50\n] }"), "e{h=[120,50]}");
}

TEST_F(ParserTest, IncludesAndTopLevelEntries) {
  EXPECT_EQ(ParsedDump("include \"base.srl\"\nencoder.latent = 3\nworld p {}"),
            "include(base.srl) encoder.latent=3 world p{}");
}

TEST_F(ParserTest, IncludeIsAnOrdinaryKeyInsideBlocks) {
  EXPECT_EQ(ParsedDump("b { include = 1 }\ninclude = 2"), "include=2 b{include=1}");
}

TEST_F(ParserTest, NestedBlocksAreSyntacticallyAllowed) {
  EXPECT_EQ(ParsedDump("variant v { encoder.latent = 3  encoder vae { latent = 4 world w { } } }"),
            "variant v{encoder.latent=3 encoder vae{latent=4 world w{}}}");
}

TEST_F(ParserTest, NumbersKeepTheirTextAndValue) {
  ast::File file = Parsed("b { a = -1.5e3 }");
  const auto& q = std::get<ast::Quantity>(file.blocks[0].entries[0].value.node);
  EXPECT_EQ(q.number.text, "-1.5e3");
  EXPECT_DOUBLE_EQ(q.number.value, -1500.0);
}

TEST_F(ParserTest, RangesCoverTheirNodes) {
  ast::File file = Parsed("# c\nworld p {\n  g = 9.81 m/s^2  # t\n  h = [1, 2]\n}\n");
  const ast::Block& block = file.blocks[0];
  EXPECT_EQ(Text(block.range), "world p {\n  g = 9.81 m/s^2  # t\n  h = [1, 2]\n}");
  EXPECT_EQ(Text(block.keyword.range), "world");
  EXPECT_EQ(Text(block.name->range), "p");
  EXPECT_EQ(Text(block.entries[0].range), "g = 9.81 m/s^2");
  const auto& q = std::get<ast::Quantity>(block.entries[0].value.node);
  EXPECT_EQ(Text(q.range), "9.81 m/s^2");
  EXPECT_EQ(Text(q.unit->range), "m/s^2");
  EXPECT_EQ(Text(block.entries[1].value.range()), "[1, 2]");
  EXPECT_EQ(block.entries[0].path[0].range.file, file_.get());
  EXPECT_EQ(file.source, file_.get());
}

TEST_F(ParserTest, CommentsAttachToTheirNodes) {
  ast::File file = Parsed(
      "# file head\n"
      "include \"a.srl\"  # base\n"
      "# about the world\n"
      "world p {  # on the brace line\n"
      "  # about g\n"
      "  g = 9.81  # gravity\n"
      "  h = [1,  # inside\n"
      "       2]\n"
      "  # before the end\n"
      "}  # after the block\n"
      "# the end\n");
  ASSERT_EQ(file.includes.size(), 1u);
  EXPECT_EQ(file.includes[0].comments.leading[0].text, " file head");
  EXPECT_EQ(file.includes[0].comments.trailing->text, " base");
  const ast::Block& block = file.blocks[0];
  ASSERT_EQ(block.comments.leading.size(), 1u);
  EXPECT_EQ(block.comments.leading[0].text, " about the world");
  EXPECT_EQ(block.comments.trailing->text, " after the block");
  const ast::Entry& g = block.entries[0];
  ASSERT_EQ(g.comments.leading.size(), 2u);
  EXPECT_EQ(g.comments.leading[0].text, " on the brace line");
  EXPECT_EQ(g.comments.leading[1].text, " about g");
  EXPECT_EQ(g.comments.trailing->text, " gravity");
  const ast::Entry& h = block.entries[1];
  ASSERT_EQ(h.comments.leading.size(), 1u);  // moved above the entry
  EXPECT_EQ(h.comments.leading[0].text, " inside");
  EXPECT_FALSE(h.comments.trailing.has_value());
  ASSERT_EQ(block.closing_comments.size(), 1u);
  EXPECT_EQ(block.closing_comments[0].text, " before the end");
  ASSERT_EQ(file.closing_comments.size(), 1u);
  EXPECT_EQ(file.closing_comments[0].text, " the end");
  EXPECT_EQ(Text(file.closing_comments[0].range), "# the end");
}

TEST_F(ParserTest, NestingUpToTheLimitIsAccepted) {
  std::string deep = "a = ";
  deep += std::string(kMaxNesting, '[');
  deep += std::string(kMaxNesting, ']');
  Parsed(deep);
  std::string blocks;
  for (int i = 0; i < kMaxNesting; ++i) blocks += "b {";
  blocks += std::string(kMaxNesting, '}');
  Parsed(blocks);
}

TEST_F(ParserTest, TenThousandLinesParse) {
  std::string text;
  for (int i = 0; i < 2000; ++i) {
    text += "world w";
    text += std::to_string(i);
    text += " {\n  length = 0.5 m  mass = 10 kg\n";
    text += "  hidden = [120, 50]\n  # comment\n}\n";
  }
  ast::File file = Parsed(text);
  EXPECT_EQ(file.blocks.size(), 2000u);
  EXPECT_EQ(file.blocks[1999].entries.size(), 3u);
}

// Each case: input, then its rendered diagnostics (as ninja's ParserTest.Errors).
TEST_F(ParserTest, Errors) {
  EXPECT_EQ(Errors("world {\n  mass 10 kg\n}\n"),
            "f.srl:2:8: error: expected '=' after key 'mass'\n"
            "    mass 10 kg\n"
            "         ^~\n");
  EXPECT_EQ(Errors("world {\n  mass\n  length = 1\n}\n"),
            "f.srl:2:7: error: expected '=' after key 'mass'\n"
            "    mass\n"
            "        ^\n");
  EXPECT_EQ(Errors("world {\n  mass =\n  length = 1\n}\n"),
            "f.srl:2:9: error: expected a value for key 'mass'\n"
            "    mass =\n"
            "          ^\n");
  EXPECT_EQ(Errors("world { mass = }"),
            "f.srl:1:16: error: expected a value for key 'mass'\n"
            "  world { mass = }\n"
            "                 ^\n");
  EXPECT_EQ(Errors("world { = 3 }"),
            "f.srl:1:9: error: expected a key before '='\n"
            "  world { = 3 }\n"
            "          ^\n");
  EXPECT_EQ(Errors("world { a. = 3 }"),
            "f.srl:1:12: error: expected a key after '.'\n"
            "  world { a. = 3 }\n"
            "             ^\n");
  EXPECT_EQ(Errors("}\n"),
            "f.srl:1:1: error: unexpected '}' (no block is open here)\n"
            "  }\n"
            "  ^\n");
  EXPECT_EQ(Errors("include base.srl\n"),
            "f.srl:1:9: error: expected a file name in double quotes after 'include'\n"
            "  include base.srl\n"
            "          ^~~~\n");
  EXPECT_EQ(Errors("world pendulum 3 {}\n"),
            "f.srl:1:16: error: expected '{' after 'pendulum'\n"
            "  world pendulum 3 {}\n"
            "                 ^\n");
  EXPECT_EQ(Errors("sensor cam : {}\n"),
            "f.srl:1:14: error: expected a type name after ':'\n"
            "  sensor cam : {}\n"
            "               ^\n");
  EXPECT_EQ(Errors("sensor : camera {}\n"),
            "f.srl:1:8: error: expected a block name before ':'\n"
            "  sensor : camera {}\n"
            "         ^\n");
  EXPECT_EQ(Errors("5 = 3\n"),
            "f.srl:1:1: error: expected a block, an entry or 'include', found number '5'\n"
            "  5 = 3\n"
            "  ^\n");
  EXPECT_EQ(Errors("w { \"k\" = 3 }\n"),
            "f.srl:1:5: error: expected a key or '}', found a string\n"
            "  w { \"k\" = 3 }\n"
            "      ^~~\n");
}

TEST_F(ParserTest, ValueErrors) {
  EXPECT_EQ(Errors("w { a = 5 * }"),
            "f.srl:1:11: error: expected a unit before '*'\n"
            "  w { a = 5 * }\n"
            "            ^\n");
  EXPECT_EQ(Errors("w { a = 5 N* }"),
            "f.srl:1:14: error: expected a unit after '*'\n"
            "  w { a = 5 N* }\n"
            "               ^\n");
  EXPECT_EQ(Errors("w { a = 5 s^ }"),
            "f.srl:1:14: error: expected an integer exponent after '^'\n"
            "  w { a = 5 s^ }\n"
            "               ^\n");
  EXPECT_EQ(Errors("w { a = 5 s^1.5 }"),
            "f.srl:1:13: error: expected an integer exponent after '^'\n"
            "  w { a = 5 s^1.5 }\n"
            "              ^~~\n");
  EXPECT_EQ(Errors("w { a = 5 s^0 }"),
            "f.srl:1:13: error: unit exponent '0' is out of range\n"
            "  w { a = 5 s^0 }\n"
            "              ^\n");
  EXPECT_EQ(Errors("w { a = 1e999 }"),
            "f.srl:1:9: error: number '1e999' is out of range\n"
            "  w { a = 1e999 }\n"
            "          ^~~~~\n");
  EXPECT_EQ(Errors("s { r = 20 x }"),
            "f.srl:1:14: error: expected a number after 'x' in dimensions\n"
            "  s { r = 20 x }\n"
            "               ^\n");
  EXPECT_EQ(Errors("s { r = 20 x y }"),
            "f.srl:1:14: error: expected a number after 'x' in dimensions\n"
            "  s { r = 20 x y }\n"
            "               ^\n");
  EXPECT_EQ(Errors("e { h = [1 2] }"),
            "f.srl:1:12: error: expected ',' between list items\n"
            "  e { h = [1 2] }\n"
            "             ^\n");
  EXPECT_EQ(Errors("e { h = [1, , 2] }"),
            "f.srl:1:13: error: expected a value in list\n"
            "  e { h = [1, , 2] }\n"
            "              ^\n");
  EXPECT_EQ(Errors("e {\n  h = [1, 2\n  k = 3\n}\n"),
            "f.srl:2:12: error: expected ']' to close list\n"
            "    h = [1, 2\n"
            "             ^\n"
            "f.srl:2:7: note: list opened here\n"
            "    h = [1, 2\n"
            "        ^\n");
}

TEST_F(ParserTest, UnclosedBlockPointsAtItsBrace) {
  EXPECT_EQ(Errors("world pendulum {\n  mass = 10 kg\n\n"),
            "f.srl:2:15: error: expected '}' to close block 'world pendulum'\n"
            "    mass = 10 kg\n"
            "                ^\n"
            "f.srl:1:16: note: block 'world pendulum' opened here\n"
            "  world pendulum {\n"
            "                 ^\n");
}

TEST_F(ParserTest, LexerErrorsAreNotReportedTwice) {
  EXPECT_EQ(Errors("w { a = $ }\nv { b = \"x }\n"),
            "f.srl:1:9: error: unexpected '$'\n"
            "  w { a = $ }\n"
            "          ^\n"
            "f.srl:2:9: error: unterminated string\n"
            "  v { b = \"x }\n"
            "          ^\n"
            "f.srl:2:13: error: expected '}' to close block 'v'\n"
            "  v { b = \"x }\n"
            "              ^\n"
            "f.srl:2:3: note: block 'v' opened here\n"
            "  v { b = \"x }\n"
            "    ^\n");
}

TEST_F(ParserTest, AllErrorsOfAFileAreReported) {
  std::string errors = Errors(
      "experiment e {\n  seeds 5\n}\n"
      "world w {\n  mass = \n}\n"
      "sensor s {\n  r = 20 x\n  ok = 1\n  blur = 20 % %\n}\n");
  EXPECT_NE(errors.find("f.srl:2:9: error: expected '=' after key 'seeds'"), std::string::npos)
      << errors;
  EXPECT_NE(errors.find("f.srl:5:9: error: expected a value for key 'mass'"), std::string::npos)
      << errors;
  EXPECT_NE(errors.find("f.srl:8:11: error: expected a number after 'x' in dimensions"),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find("f.srl:10:15: error: expected a key or '}', found '%'"), std::string::npos)
      << errors;
}

TEST_F(ParserTest, TooDeepNestingIsOneClearError) {
  std::string deep = "a = ";
  deep += std::string(100000, '[');
  deep += std::string(100000, ']');
  std::string errors = Errors(deep);
  EXPECT_EQ(errors.substr(0, errors.find('\n')),
            "f.srl:1:37: error: blocks and lists are nested too deeply (at most 32 levels)");
  EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n'), 3);
  std::string blocks;
  for (int i = 0; i <= kMaxNesting; ++i) blocks += "b {\n";
  EXPECT_EQ(Errors(blocks),
            "f.srl:33:3: error: blocks and lists are nested too deeply (at most 32 levels)\n"
            "  b {\n"
            "    ^\n");
}

TEST_F(ParserTest, ManyErrorsStopAtALimit) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "}\n";
  DiagnosticSink sink;
  SourceFile file = SourceFile::FromString("f.srl", text);
  EXPECT_FALSE(ParseFile(file, sink).has_value());
  ASSERT_EQ(sink.error_count(), 51);
  EXPECT_EQ(sink.diagnostics()[49].message, "unexpected '}' (no block is open here)");
  EXPECT_EQ(sink.diagnostics()[50].message,
            "too many syntax errors; the rest of the file is not parsed");
}

TEST_F(ParserTest, ParseTakesTokensFromLex) {
  SourceFile file = SourceFile::FromString("f.srl", "w { a = 1 }");
  DiagnosticSink sink;
  std::vector<Token> tokens = Lex(file, sink);
  std::optional<ast::File> tree = Parse(file, tokens, sink);
  ASSERT_TRUE(tree.has_value());
  EXPECT_EQ(Dump(*tree), "w{a=1}");
  // Without the end-of-file token the parser still stops.
  tokens.pop_back();
  EXPECT_TRUE(Parse(file, tokens, sink).has_value());
}

}  // namespace
}  // namespace srl::lang
