#include "lang/diagnostics.h"

#include <gtest/gtest.h>

namespace srl::lang {
namespace {

// The range of the first occurrence of `what` in `file`.
SourceRange Find(const SourceFile& file, std::string_view what) {
  size_t at = file.text().find(what);
  EXPECT_NE(at, std::string_view::npos) << what;
  return {&file, static_cast<uint32_t>(at), static_cast<uint32_t>(at + what.size())};
}

TEST(DiagnosticsTest, RendersLocationLineAndCaret) {
  SourceFile file = SourceFile::FromString("f.srl", "world pendulum {\n  mass = 10 kgg\n}\n");
  DiagnosticSink sink;
  sink.Error(Find(file, "kgg"), "unknown unit 'kgg'");
  EXPECT_EQ(RenderAll(sink),
            "f.srl:2:13: error: unknown unit 'kgg'\n"
            "    mass = 10 kgg\n"
            "              ^~~\n");
}

TEST(DiagnosticsTest, NotesWithRangeQuoteTheirLine) {
  SourceFile file =
      SourceFile::FromString("experiments/p.srl", "sensor cam : camra { fps = 30 }\n");
  DiagnosticSink sink;
  sink.Error(Find(file, "camra"), "unknown sensor kind 'camra'")
      .notes.push_back({Find(file, "cam "), "declared here"});
  EXPECT_EQ(RenderAll(sink),
            "experiments/p.srl:1:14: error: unknown sensor kind 'camra'\n"
            "  sensor cam : camra { fps = 30 }\n"
            "               ^~~~~\n"
            "experiments/p.srl:1:8: note: declared here\n"
            "  sensor cam : camra { fps = 30 }\n"
            "         ^~~~\n");
}

TEST(DiagnosticsTest, NoteAtTheDiagnosticsOwnRangeIsNotQuotedTwice) {
  SourceFile file =
      SourceFile::FromString("experiments/pendulum.srl", "sensor cam : camra { fps = 30 }\n");
  DiagnosticSink sink;
  sink.Error(Find(file, "camra"), "unknown sensor kind 'camra'")
      .notes.push_back({Find(file, "camra"), "did you mean 'camera'?"});
  EXPECT_EQ(RenderAll(sink),
            "experiments/pendulum.srl:1:14: error: unknown sensor kind 'camra'\n"
            "  sensor cam : camra { fps = 30 }\n"
            "               ^~~~~\n"
            "experiments/pendulum.srl:1:14: note: did you mean 'camera'?\n");
}

TEST(DiagnosticsTest, NoteWithoutRangeIsOneLine) {
  SourceFile file = SourceFile::FromString("f.srl", "a = b\n");
  DiagnosticSink sink;
  sink.Error(Find(file, "b"), "unknown name 'b'").notes.push_back({{}, "did you mean 'a'?"});
  EXPECT_EQ(RenderAll(sink),
            "f.srl:1:5: error: unknown name 'b'\n"
            "  a = b\n"
            "      ^\n"
            "note: did you mean 'a'?\n");
}

TEST(DiagnosticsTest, DiagnosticWithoutRangeNamesTheTool) {
  DiagnosticSink sink;
  sink.Error({}, "cannot open 'x.srl': no such file or directory");
  EXPECT_EQ(RenderAll(sink), "srl: error: cannot open 'x.srl': no such file or directory\n");
}

TEST(DiagnosticsTest, WarningsSayWarningAndDoNotCountAsErrors) {
  SourceFile file = SourceFile::FromString("f.srl", "seeds = 5\n");
  DiagnosticSink sink;
  sink.Warning(Find(file, "seeds"), "unused key 'seeds'");
  EXPECT_FALSE(sink.has_errors());
  EXPECT_EQ(sink.error_count(), 0);
  EXPECT_EQ(RenderAll(sink),
            "f.srl:1:1: warning: unused key 'seeds'\n"
            "  seeds = 5\n"
            "  ^~~~~\n");
}

TEST(DiagnosticsTest, TabsAreKeptSoTheCaretLinesUp) {
  SourceFile file = SourceFile::FromString("f.srl", "\tmass =\t10 kgg\n");
  DiagnosticSink sink;
  sink.Error(Find(file, "kgg"), "unknown unit 'kgg'");
  EXPECT_EQ(RenderAll(sink),
            "f.srl:1:12: error: unknown unit 'kgg'\n"
            "  \tmass =\t10 kgg\n"
            "  \t      \t   ^~~\n");
}

TEST(DiagnosticsTest, ColumnsAndCaretsCountCharactersNotBytes) {
  SourceFile file = SourceFile::FromString("f.srl", "title = \"Pendel mit Dämpfung\" x\n");
  DiagnosticSink sink;
  sink.Error(Find(file, "\"Pendel mit Dämpfung\""), "a string");
  sink.Error(Find(file, "x"), "after");
  EXPECT_EQ(RenderAll(sink),
            "f.srl:1:9: error: a string\n"
            "  title = \"Pendel mit Dämpfung\" x\n"
            "          ^~~~~~~~~~~~~~~~~~~~~\n"
            "f.srl:1:31: error: after\n"
            "  title = \"Pendel mit Dämpfung\" x\n"
            "                                ^\n");
}

TEST(DiagnosticsTest, RangeOverSeveralLinesMarksItsFirstLine) {
  SourceFile file = SourceFile::FromString("f.srl", "hidden = [1,\n  2]\n");
  DiagnosticSink sink;
  sink.Error(Find(file, "[1,\n  2]"), "a list");
  EXPECT_EQ(RenderAll(sink),
            "f.srl:1:10: error: a list\n"
            "  hidden = [1,\n"
            "           ^~~\n");
}

TEST(DiagnosticsTest, EmptyRangeGetsOneCaret) {
  SourceFile file = SourceFile::FromString("f.srl", "mass =");
  DiagnosticSink sink;
  sink.Error({&file, 6, 6}, "expected a value");
  EXPECT_EQ(RenderAll(sink),
            "f.srl:1:7: error: expected a value\n"
            "  mass =\n"
            "        ^\n");
}

TEST(DiagnosticsTest, LongLinesAreQuotedAsAWindowAroundTheRange) {
  std::string text(1000, 'a');
  text.replace(500, 3, "BAD");
  SourceFile file = SourceFile::FromString("f.srl", text);
  DiagnosticSink sink;
  sink.Error(Find(file, "BAD"), "bad");
  std::string expected = "f.srl:1:501: error: bad\n  ...";
  expected += std::string(80, 'a') + "BAD" + std::string(157, 'a');
  expected += "...\n  ";
  expected += std::string(83, ' ');
  expected += "^~~\n";
  EXPECT_EQ(RenderAll(sink), expected);
}

TEST(DiagnosticsTest, SortedByFileThenOffsetThenSeverity) {
  SourceFile a = SourceFile::FromString("a.srl", "x y z\n");
  SourceFile b = SourceFile::FromString("b.srl", "x y z\n");
  DiagnosticSink sink;
  sink.Error(Find(b, "x"), "b x");
  sink.Warning(Find(a, "y"), "a y warning");
  sink.Error(Find(a, "z"), "a z");
  sink.Error(Find(a, "y"), "a y error");
  sink.Error({}, "no place");
  std::vector<Diagnostic> sorted = sink.Sorted();
  ASSERT_EQ(sorted.size(), 5u);
  EXPECT_EQ(sorted[0].message, "no place");
  EXPECT_EQ(sorted[1].message, "a y error");
  EXPECT_EQ(sorted[2].message, "a y warning");
  EXPECT_EQ(sorted[3].message, "a z");
  EXPECT_EQ(sorted[4].message, "b x");
  EXPECT_EQ(sink.error_count(), 4);
  EXPECT_TRUE(sink.has_errors());
  // Insertion order is kept in diagnostics().
  EXPECT_EQ(sink.diagnostics()[0].message, "b x");
}

TEST(DiagnosticsTest, RenderOfOneDiagnosticMatchesRenderAll) {
  SourceFile file = SourceFile::FromString("f.srl", "a = 1\n");
  DiagnosticSink sink;
  sink.Error(Find(file, "1"), "bad");
  EXPECT_EQ(Render(sink.diagnostics()[0]), RenderAll(sink));
}

}  // namespace
}  // namespace srl::lang
