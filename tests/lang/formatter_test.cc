#include "lang/formatter.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lang/parser.h"

namespace srl::lang {
namespace {

// Formats `text`, which must parse.
std::string Formatted(const std::string& text) {
  SourceFile file = SourceFile::FromString("f.srl", text);
  DiagnosticSink sink;
  std::optional<std::string> out = FormatSource(file, sink);
  EXPECT_TRUE(out.has_value()) << RenderAll(sink);
  return out.value_or("");
}

TEST(FormatterTest, CanonicalLayout) {
  EXPECT_EQ(Formatted("world pendulum {\n"
                      "  length = 0.5 m            mass = 10 kg  friction=0.25 N * m * s\n"
                      "  gravity = 9.81 m/s^2 start = hanging\n"
                      "}\n"
                      "sensor camera { sees = pendulum   resolution = 20x20   blur = 20% }\n"
                      "encoder vae { hidden = [ 512 ,256, ]  title = \"a \\\"b\\\"\" }\n"
                      "evaluate { }\n"),
            "world pendulum {\n"
            "  length = 0.5 m\n"
            "  mass = 10 kg\n"
            "  friction = 0.25 N*m*s\n"
            "  gravity = 9.81 m/s^2\n"
            "  start = hanging\n"
            "}\n"
            "\n"
            "sensor camera {\n"
            "  sees = pendulum\n"
            "  resolution = 20 x 20\n"
            "  blur = 20 %\n"
            "}\n"
            "\n"
            "encoder vae {\n"
            "  hidden = [512, 256]\n"
            "  title = \"a \\\"b\\\"\"\n"
            "}\n"
            "\n"
            "evaluate {}\n");
}

TEST(FormatterTest, ClaimBlockIsCanonicalAndIdempotent) {
  const std::string canonical =
      "claim vae_beats_raw {\n"
      "  paper = \"III-B: most VAE features beat raw images\"\n"
      "  better = vae5\n"
      "  than = [raw, pca5, dae10]  # the baselines\n"
      "  metric = after\n"
      "  after = 100 rollouts\n"
      "}\n"
      "\n"
      "claim one {\n"
      "  better = a\n"
      "  than = b\n"
      "}\n";
  EXPECT_EQ(Formatted("claim vae_beats_raw{paper=\"III-B: most VAE features beat raw images\" "
                      "better=vae5 than=[ raw,pca5 , dae10, ] # the baselines\n"
                      "metric=after after=100rollouts}  claim one { better = a than = b }"),
            canonical);
  EXPECT_EQ(Formatted(canonical), canonical);
}

TEST(FormatterTest, IncludesThenEntriesThenBlocks) {
  EXPECT_EQ(Formatted("world w {}\nencoder.latent = 3\ninclude \"base.srl\"\nseeds = 2\n"),
            "include \"base.srl\"\n"
            "\n"
            "encoder.latent = 3\n"
            "seeds = 2\n"
            "\n"
            "world w {}\n");
}

TEST(FormatterTest, TypeIsWrittenOnlyWhenItDiffersFromTheName) {
  EXPECT_EQ(Formatted("sensor cam : camera {}\nsensor camera : camera {}\nworld w{}"),
            "sensor cam : camera {}\n\nsensor camera {}\n\nworld w {}\n");
}

TEST(FormatterTest, NestedBlocksAreIndentedAfterTheEntries) {
  EXPECT_EQ(Formatted("variant v { encoder vae { latent = 3 }  encoder.hidden = [[1], []] "
                      "learner npreps { epsilon = 0.5 } }"),
            "variant v {\n"
            "  encoder.hidden = [[1], []]\n"
            "\n"
            "  encoder vae {\n"
            "    latent = 3\n"
            "  }\n"
            "\n"
            "  learner npreps {\n"
            "    epsilon = 0.5\n"
            "  }\n"
            "}\n");
}

TEST(FormatterTest, NumbersKeepTheirLiteralText) {
  EXPECT_EQ(Formatted("b { a = 1e-6  b = -0.50  c = +3  d = 2.5E+3 s^-2 }"),
            "b {\n  a = 1e-6\n  b = -0.50\n  c = +3\n  d = 2.5E+3 s^-2\n}\n");
}

TEST(FormatterTest, StringsAreReEscaped) {
  EXPECT_EQ(Formatted("b { t = \"tab\\there\\nnew \\\\ \\\"q\\\" Dämpfung\" }"),
            "b {\n  t = \"tab\\there\\nnew \\\\ \\\"q\\\" Dämpfung\"\n}\n");
}

TEST(FormatterTest, CommentsAreKept) {
  EXPECT_EQ(Formatted("# pendulum experiments\n"
                      "include \"a.srl\" # base\n"
                      "\n"
                      "# the plant\n"
                      "world p {   # brace line\n"
                      "  # gravity below\n"
                      "  g = 9.81 m/s^2 # standard\n"
                      "  h = [1, # one\n"
                      "    2]\n"
                      "  # end of world\n"
                      "} # after\n"
                      "evaluate {\n"
                      "  # nothing yet\n"
                      "}\n"
                      "# closing\n"),
            "# pendulum experiments\n"
            "include \"a.srl\"  # base\n"
            "\n"
            "# the plant\n"
            "world p {\n"
            "  # brace line\n"
            "  # gravity below\n"
            "  g = 9.81 m/s^2  # standard\n"
            "  # one\n"
            "  h = [1, 2]\n"
            "  # end of world\n"
            "}  # after\n"
            "\n"
            "evaluate {\n"
            "  # nothing yet\n"
            "}\n"
            "\n"
            "# closing\n");
}

TEST(FormatterTest, OneBlankLineBetweenEntriesIsKept) {
  EXPECT_EQ(Formatted("world p {\n  a = 1\n\n\n\n  # about b\n  b = 2\n  c = 3\n\n  d = 4  # d\n"
                      "\n  e = 5\n}\n"),
            "world p {\n  a = 1\n\n  # about b\n  b = 2\n  c = 3\n\n  d = 4  # d\n\n  e = 5\n}\n");
}

// The example of docs/grammar.md.
TEST(FormatterTest, DocumentedExample) {
  EXPECT_EQ(Formatted("world pendulum{ length=0.5 m mass = 10 kg # heavy\n\n"
                      "   friction = 0.25 N * m * s }\n"
                      "sensor camera : camera {resolution = 20x20 blur=20%}\n"
                      "include \"base.srl\"\n"),
            "include \"base.srl\"\n"
            "\n"
            "world pendulum {\n"
            "  length = 0.5 m\n"
            "  mass = 10 kg  # heavy\n"
            "\n"
            "  friction = 0.25 N*m*s\n"
            "}\n"
            "\n"
            "sensor camera {\n"
            "  resolution = 20 x 20\n"
            "  blur = 20 %\n"
            "}\n");
}

TEST(FormatterTest, CommentOnlyFile) {
  EXPECT_EQ(Formatted("  # one\n\n# two\n"), "# one\n# two\n");
  EXPECT_EQ(Formatted(""), "");
}

TEST(FormatterTest, FormatSourceReportsSyntaxErrors) {
  SourceFile file = SourceFile::FromString("f.srl", "world {\n");
  DiagnosticSink sink;
  EXPECT_FALSE(FormatSource(file, sink).has_value());
  EXPECT_TRUE(sink.has_errors());
}

// Inputs that parse, in many shapes; each must format to a fixed point that parses to the
// same tree shape, with every comment kept.
const std::vector<std::string>& Samples() {
  static const std::vector<std::string> samples = {
      "",
      "# only\n",
      "world pendulum {}",
      "experiment e { seeds = 5 iterations = 30 }",
      "world pendulum {\n  length = 0.5 m   mass = 10 kg   friction = 0.25 N*m*s\n"
      "  max_torque = 30 N*m  dt = 50 ms  control_noise = 4.5 N*m\n"
      "  reset_probability = 0.02  start = hanging  wrap = symmetric\n}\n",
      "sensor camera { sees = pendulum resolution = 20 x 20 blur = 20 % difference = true }",
      "encoder vae { input = camera hidden = [512] latent = 5 window = 3 iterations }",
      "learner npreps { features = vae epsilon = 0.5 keep = 3 iterations }",
      "evaluate { rollouts = 100 seed = 2016 }",
      "variant v { encoder.latent = [3, 5] seeds = 2 encoder dae { latent = 3 } }",
      "include \"a.srl\" include \"b \\\"q\\\".srl\" encoder.latent = 3",
      "b { x = 5 kg\n kg = 3 }",
      "b { x = 5\n encoder vae {} y = 1 }",
      "b { x = 5 x 6\n x = 7 }",
      "b { l = [[[1, 2], [3]], [], [a, \"b\", 1 m/s^2, 2 x 3, 50 %]] }",
      "# a\n# b\nb { # c\n # d\n a = 1 # e\n # f\n} # g\n# h\n",
      "b {\n  a = [1, # x\n  2, # y\n  3]  # z\n}\n",
      "w # in the header\n p : # more\n q { }\n",
      "b { a = 1 } c { d = 2 }\n\n\n\ne {}",
      "b {\n\n  a = 1\n\n  b = 2\n\n}\n",
      "b { t = \"\\t\\n\\\\\" u = \"\" }",
      "top.level.path = -1e-3 rad/s",
      "a = 1\n\nb = 2\n# c\nd = 3",
      // Reordering puts entries before blocks; units must not swallow the next block.
      "t { }\nworld.a = 4 N*m",
      "t { }\nworld.a = 4 m",
      "x { }\nworld.a = 20",
      "x y { }\nworld.a = 20 x 3",
      "b { c {} a = 4 m  d e {} f = 3 s }",
      "b { x {} a = 20 x 3 }",
      "b { a = 4\n x0  c = 20x3 d = 5 x20 }",
  };
  return samples;
}

int CountComments(const std::string& text) {
  int count = 0;
  for (char c : text) count += c == '#';
  return count;
}

TEST(FormatterTest, FormatIsIdempotentOnManyInputs) {
  for (const std::string& sample : Samples()) {
    std::string once = Formatted(sample);
    std::string twice = Formatted(once);
    EXPECT_EQ(once, twice) << "input:\n" << sample;
    EXPECT_EQ(CountComments(once), CountComments(sample)) << "input:\n" << sample;
  }
}

TEST(FormatterTest, FormattedTextParsesToTheSameTree) {
  for (const std::string& sample : Samples()) {
    SourceFile original = SourceFile::FromString("a.srl", sample);
    DiagnosticSink sink;
    std::optional<ast::File> before = ParseFile(original, sink);
    ASSERT_TRUE(before.has_value()) << RenderAll(sink);
    SourceFile formatted = SourceFile::FromString("b.srl", Format(*before));
    std::optional<ast::File> after = ParseFile(formatted, sink);
    ASSERT_TRUE(after.has_value()) << RenderAll(sink);
    ASSERT_EQ(before->blocks.size(), after->blocks.size()) << sample;
    ASSERT_EQ(before->entries.size(), after->entries.size()) << sample;
    ASSERT_EQ(before->includes.size(), after->includes.size()) << sample;
    for (size_t i = 0; i < before->blocks.size(); ++i) {
      const ast::Block& a = before->blocks[i];
      const ast::Block& b = after->blocks[i];
      EXPECT_EQ(a.keyword.text, b.keyword.text);
      ASSERT_EQ(a.entries.size(), b.entries.size()) << sample;
      for (size_t k = 0; k < a.entries.size(); ++k) {
        EXPECT_EQ(a.entries[k].DottedPath(), b.entries[k].DottedPath());
        EXPECT_EQ(a.entries[k].value.node.index(), b.entries[k].value.node.index());
      }
      EXPECT_EQ(a.blocks.size(), b.blocks.size());
    }
  }
}

// Every experiment file of the repository that parses formats to a fixed point, keeping its
// comments.
TEST(FormatterTest, FormatIsIdempotentOnTheRepositoryFiles) {
  int formatted = 0;
  for (const char* folder : {"experiments", "tests/lang/testdata"}) {
    std::filesystem::path root = std::filesystem::path(SRL_SOURCE_DIR) / folder;
    if (!std::filesystem::exists(root)) continue;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
      if (entry.path().extension() != ".srl") continue;
      std::ifstream in(entry.path(), std::ios::binary);
      std::stringstream text;
      text << in.rdbuf();
      SourceFile file = SourceFile::FromString(entry.path().string(), text.str());
      DiagnosticSink sink;
      std::optional<std::string> once = FormatSource(file, sink);
      if (!once) continue;  // a syntax failure case
      EXPECT_EQ(Formatted(*once), *once) << entry.path();
      EXPECT_EQ(CountComments(*once), CountComments(text.str())) << entry.path();
      ++formatted;
    }
  }
  EXPECT_GT(formatted, 0);
}

}  // namespace
}  // namespace srl::lang
