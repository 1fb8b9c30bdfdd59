// Claim blocks through the checker: their values, and the errors that need the variants
// (the golden cases are tests/lang/testdata/fail_claim_*.srl).
#include <gtest/gtest.h>

#include <deque>

#include "lang/checker.h"
#include "lang/parser.h"

namespace srl::lang {
namespace {

const char kVariants[] = R"(experiment t { seeds = 3 }
world pendulum { }
sensor camera { sees = pendulum }
encoder pixels : raw { input = camera }
encoder pca { input = camera   components = 2 }
learner npreps { features = camera }
variant state {}
variant raw { npreps.features = pixels }
variant pca { npreps.features = pca }
)";

class CheckerClaimsTest : public ::testing::Test {
 protected:
  std::optional<CheckedExperiment> CheckText(const std::string& text,
                                             const std::vector<std::string>& overrides = {}) {
    CheckInput input;
    input.files.push_back(Parse("main.srl", text));
    for (const std::string& o : overrides) input.overrides.push_back(Parse("<command line>", o));
    return Check(input, sink_);
  }
  const ast::File* Parse(const std::string& name, const std::string& text) {
    const SourceFile& file = sources_.Add(SourceFile::FromString(name, text));
    std::optional<ast::File> tree = ParseFile(file, sink_);
    EXPECT_TRUE(tree.has_value()) << RenderAll(sink_);
    trees_.push_back(tree ? std::move(*tree) : ast::File{});
    return &trees_.back();
  }
  std::vector<std::string> Messages() const {
    std::vector<std::string> messages;
    for (const Diagnostic& d : sink_.Sorted()) messages.push_back(d.message);
    return messages;
  }

  SourceSet sources_;
  DiagnosticSink sink_;
  std::deque<ast::File> trees_;
};

TEST_F(CheckerClaimsTest, ClaimsArriveWithTheirVariantsAndMetric) {
  auto checked = CheckText(std::string(kVariants) + R"(
claim state_wins {
  paper = "III-B: the state beats raw images and PCA"
  better = state
  than = [raw, pca]
  metric = after
  after = 40 rollouts
  title = "state first"
}
claim by_area { paper = "x"   better = pca   than = raw   metric = area }
)");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  ASSERT_EQ(checked->claims.size(), 2u);
  const ComponentSpec& first = checked->claims[0];
  EXPECT_EQ(first.keyword, "claim");
  EXPECT_EQ(first.name, "state_wins");
  EXPECT_EQ(first.Symbol("paper"), "III-B: the state beats raw images and PCA");
  EXPECT_EQ(first.Reference("better"), "state");
  EXPECT_EQ(first.ReferenceList("than"), (std::vector<std::string>{"raw", "pca"}));
  EXPECT_EQ(first.Symbol("metric"), "after");
  EXPECT_EQ(first.Integer("after"), 40);
  EXPECT_EQ(first.Symbol("title"), "state first");
  // One name without brackets is a list of one.
  const ComponentSpec& second = checked->claims[1];
  EXPECT_EQ(second.ReferenceList("than"), (std::vector<std::string>{"raw"}));
  EXPECT_EQ(second.Symbol("metric"), "area");
  EXPECT_TRUE(second.Field("after").defaulted);
  EXPECT_EQ(second.Field("than").CanonicalText(), "[raw]");
}

TEST_F(CheckerClaimsTest, MetricDefaultsToFinal) {
  auto checked =
      CheckText(std::string(kVariants) + "claim c { paper = \"x\"  better = raw  than = pca }\n");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  EXPECT_EQ(checked->claims.at(0).Symbol("metric"), "final");
}

TEST_F(CheckerClaimsTest, EveryErrorOfEveryClaimIsReported) {
  EXPECT_FALSE(CheckText(std::string(kVariants) + R"(
claim a { better = sate   than = [raw, pac] }
claim b { paper = "x"   better = raw   than = [] }
claim b { paper = "y"   better = raw   than = pca }
claim c { paper = "x"   better = raw   than = [[pca], [state]] }
claim d { paper = "x"   better = raw   than = [pca, 3] }
variant v { claim e { paper = "x"   better = raw   than = pca } }
)"));
  EXPECT_EQ(Messages(), (std::vector<std::string>{
                            "claim 'a' needs 'paper' (a string)",
                            "no variant named 'sate'",
                            "no variant named 'pac'",
                            "'than' names no variant",
                            "duplicate block name 'b'",
                            "a claim cannot sweep 'than'",
                            "items of 'than' must be names, not a number",
                            "a claim block cannot appear inside a variant",
                        }));
}

TEST_F(CheckerClaimsTest, ASweepOfTheCommandLineOverAClaimedVariantIsAnError) {
  const std::string text =
      std::string(kVariants) + "claim c { paper = \"x\"  better = raw  than = pca }\n";
  EXPECT_FALSE(CheckText(text, {"pca.components=[2,3]"}));
  EXPECT_EQ(Messages(), (std::vector<std::string>{"variant 'pca' sweeps 'components'; a claim "
                                                  "compares variants of one configuration each"}));
}

TEST_F(CheckerClaimsTest, ASweepOfAVariantNoClaimNamesIsFine) {
  auto checked = CheckText(std::string(kVariants) + R"(
variant pca_sweep { npreps.features = pca   pca.components = [2, 3] }
claim c { paper = "x"  better = raw  than = pca }
)");
  EXPECT_TRUE(checked) << RenderAll(sink_);
}

}  // namespace
}  // namespace srl::lang
