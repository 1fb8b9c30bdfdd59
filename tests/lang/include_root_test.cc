// Includes are confined to the experiment root and the --include-dir folders: every way out
// (absolute, `..`, a symbolic link, a chain, an override) is refused with a located
// diagnostic, and no byte of the file outside ever reaches the output.
#include "lang/include_root.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "lang/frontend.h"
#include "tests/lang/lang_test_util.h"

namespace srl::lang {
namespace {

namespace fs = std::filesystem;

// Written into the file outside the root. Not valid srl, so a read of it would be quoted
// in a syntax error.
constexpr char kSecret[] = "SECRET_7f3a9c_MUST_NOT_LEAK";

constexpr char kExperiment[] =
    "experiment t { seeds = 1 }\n"
    "world pendulum { }\n"
    "sensor camera { sees = pendulum }\n"
    "learner npreps { features = camera }\n";

class IncludeRootTest : public ::testing::Test {
 protected:
  // scratch/outside/secret.srl        the file no include may reach
  // scratch/project/.srl-root         the root of project/exp/*
  // scratch/project/base.srl          reachable from project/exp through `..`
  void SetUp() override {
    scratch_ = fs::temp_directory_path() /
               ("srl-include-root-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_ / "outside/deep");
    fs::create_directories(scratch_ / "project/exp");
    scratch_ = fs::canonical(scratch_);
    Write("outside/secret.srl", std::string(kSecret) + " leaked\n");
    Write("outside/deep/x.srl", std::string(kSecret) + " leaked\n");
    Write("project/.srl-root", "");
    Write("project/base.srl", "evaluate { rollouts = 7 }\n");
  }
  void TearDown() override { fs::remove_all(scratch_); }

  void Write(const std::string& relative, const std::string& text) {
    fs::create_directories((scratch_ / relative).parent_path());
    testing::WriteFile((scratch_ / relative).string(), text);
  }
  std::string Path(const std::string& relative) const { return (scratch_ / relative).string(); }

  // The front end on scratch/`main`, diagnostics rendered.
  testing::FrontendResult Check(const std::string& main,
                                const std::vector<std::string>& include_dirs = {},
                                const std::vector<std::string>& overrides = {}) {
    DiagnosticSink sink;
    testing::FrontendResult result;
    result.sources = std::make_unique<SourceSet>();
    result.experiment =
        LoadExperiment(Path(main), overrides, IncludeOptions{include_dirs}, *result.sources, sink);
    result.diagnostics = RenderAll(sink);
    result.has_errors = sink.has_errors();
    EXPECT_EQ(result.diagnostics.find(kSecret), std::string::npos) << result.diagnostics;
    return result;
  }

  // The refusal of `include "written"` on line 1 of `main`, as rendered.
  std::string Refusal(const std::string& main, const std::string& written,
                      const std::string& message, const std::string& root) const {
    const std::string caret = "^" + std::string(written.size() + 1, '~');
    return Path(main) + ":1:9: error: " + message + "\n  include \"" + written + "\"\n" +
           "          " + caret + "\n" + Path(main) +
           ":1:9: note: an include names a file by a relative path that stays inside the "
           "experiment root '" +
           root +
           "' (the nearest folder above the main file that holds a .srl-root file, else the "
           "main file's folder) or inside a folder given with --include-dir\n";
  }

  fs::path scratch_;
};

TEST_F(IncludeRootTest, AbsolutePathIsRefused) {
  const std::string written = Path("outside/secret.srl");
  Write("project/exp/main.srl", "include \"" + written + "\"\n" + kExperiment);
  const testing::FrontendResult result = Check("project/exp/main.srl");
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_EQ(result.diagnostics,
            Refusal("project/exp/main.srl", written,
                    "include path '" + written +
                        "' is absolute; includes are relative to the including file",
                    Path("project")));
}

TEST_F(IncludeRootTest, DotDotOutOfTheRootIsRefused) {
  Write("project/exp/main.srl",
        "include \"../../outside/secret.srl\"\n" + std::string(kExperiment));
  const testing::FrontendResult result = Check("project/exp/main.srl");
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_EQ(result.diagnostics,
            Refusal("project/exp/main.srl", "../../outside/secret.srl",
                    "include path '../../outside/secret.srl' leads outside the experiment root '" +
                        Path("project") + "'",
                    Path("project")));
}

TEST_F(IncludeRootTest, DotDotInsideTheRootIsAllowed) {
  Write("project/exp/main.srl", "include \"../base.srl\"\n" + std::string(kExperiment));
  const testing::FrontendResult result = Check("project/exp/main.srl");
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
  EXPECT_EQ(result.experiment->runs.at(0).Only("evaluate").Integer("rollouts"), 7);
}

TEST_F(IncludeRootTest, WithoutAMarkerTheMainFilesFolderIsTheRoot) {
  Write("plain/exp/main.srl", "include \"../base.srl\"\n" + std::string(kExperiment));
  Write("plain/base.srl", "evaluate { rollouts = 7 }\n");
  const testing::FrontendResult result = Check("plain/exp/main.srl");
  EXPECT_EQ(result.diagnostics,
            Refusal("plain/exp/main.srl", "../base.srl",
                    "include path '../base.srl' leads outside the experiment root '" +
                        Path("plain/exp") + "'",
                    Path("plain/exp")));
  Write("plain/.srl-root", "");  // the marker widens the root to plain/
  EXPECT_TRUE(Check("plain/exp/main.srl").experiment.has_value());
}

TEST_F(IncludeRootTest, SymlinkToAFileOutsideIsRefused) {
  fs::create_symlink(Path("outside/secret.srl"), Path("project/exp/link.srl"));
  Write("project/exp/main.srl", "include \"link.srl\"\n" + std::string(kExperiment));
  const testing::FrontendResult result = Check("project/exp/main.srl");
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_EQ(result.diagnostics,
            Refusal("project/exp/main.srl", "link.srl",
                    "include path 'link.srl' leads outside the experiment root '" +
                        Path("project") + "' through a symbolic link",
                    Path("project")));
}

TEST_F(IncludeRootTest, DotDotAfterASymlinkedFolderIsResolvedAsTheSystemWould) {
  // Lexically "deep/../secret.srl" is project/exp/secret.srl, but the system opens
  // outside/secret.srl: `..` applies to the link's target.
  fs::create_directory_symlink(Path("outside/deep"), Path("project/exp/deep"));
  Write("project/exp/secret.srl", "evaluate { rollouts = 3 }\n");
  Write("project/exp/main.srl", "include \"deep/../secret.srl\"\n" + std::string(kExperiment));
  const testing::FrontendResult result = Check("project/exp/main.srl");
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_NE(result.diagnostics.find("leads outside the experiment root '" + Path("project") +
                                    "' through a symbolic link"),
            std::string::npos)
      << result.diagnostics;
}

TEST_F(IncludeRootTest, SymlinkThatStaysInsideIsAllowed) {
  fs::create_symlink(Path("project/base.srl"), Path("project/exp/base_link.srl"));
  Write("project/exp/main.srl", "include \"base_link.srl\"\n" + std::string(kExperiment));
  const testing::FrontendResult result = Check("project/exp/main.srl");
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
  EXPECT_EQ(result.experiment->runs.at(0).Only("evaluate").Integer("rollouts"), 7);
}

TEST_F(IncludeRootTest, EveryStepOfAChainIsChecked) {
  Write("project/exp/main.srl", "include \"lib/a.srl\"\n" + std::string(kExperiment));
  Write("project/exp/lib/a.srl", "include \"b.srl\"\n");
  Write("project/exp/lib/b.srl", "include \"../../../outside/secret.srl\"\n");
  const testing::FrontendResult result = Check("project/exp/main.srl");
  EXPECT_FALSE(result.experiment.has_value());
  // The refusal is at b.srl's include line, the file shown by the name it was reached under.
  const std::string b = Path("project/exp/lib/b.srl");
  EXPECT_EQ(result.diagnostics.rfind(b +
                                         ":1:9: error: include path "
                                         "'../../../outside/secret.srl' leads outside the "
                                         "experiment root '" +
                                         Path("project") + "'\n",
                                     0),
            0u)
      << result.diagnostics;
}

TEST_F(IncludeRootTest, OverrideCannotInclude) {
  Write("project/exp/main.srl", kExperiment);
  const testing::FrontendResult result =
      Check("project/exp/main.srl", {}, {"include \"" + Path("outside/secret.srl") + "\""});
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_NE(result.diagnostics.find("<command line>:1:1: error: an override is written "
                                    "'block.key=value'"),
            std::string::npos)
      << result.diagnostics;
}

TEST_F(IncludeRootTest, IncludeDirAdmitsAnOutsideFolder) {
  Write("shared/world.srl", "include \"more/evaluate.srl\"\n");
  Write("shared/more/evaluate.srl", "evaluate { rollouts = 9 }\n");
  // Found by searching the include folder...
  Write("project/exp/main.srl", "include \"world.srl\"\n" + std::string(kExperiment));
  EXPECT_FALSE(Check("project/exp/main.srl").experiment.has_value());
  testing::FrontendResult result = Check("project/exp/main.srl", {Path("shared")});
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
  EXPECT_EQ(result.experiment->runs.at(0).Only("evaluate").Integer("rollouts"), 9);
  // ...or reached by a relative path that lands in it.
  Write("project/exp/main.srl", "include \"../../shared/world.srl\"\n" + std::string(kExperiment));
  result = Check("project/exp/main.srl", {Path("shared")});
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
}

TEST_F(IncludeRootTest, IncludeDirDoesNotAdmitItsParent) {
  Write("shared/world.srl", "include \"../outside/secret.srl\"\n");
  Write("project/exp/main.srl", "include \"world.srl\"\n" + std::string(kExperiment));
  const testing::FrontendResult result = Check("project/exp/main.srl", {Path("shared")});
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_NE(result.diagnostics.find(Path("shared/world.srl") +
                                    ":1:9: error: include path '../outside/secret.srl' leads "
                                    "outside the experiment root"),
            std::string::npos)
      << result.diagnostics;
}

TEST_F(IncludeRootTest, IncludeDirMustBeAFolder) {
  Write("project/exp/main.srl", kExperiment);
  const testing::FrontendResult result = Check("project/exp/main.srl", {Path("no_such_folder")});
  EXPECT_EQ(result.diagnostics,
            "srl: error: --include-dir '" + Path("no_such_folder") + "': no such folder\n");
}

TEST_F(IncludeRootTest, NulCharacterIsRefused) {
  Write("project/exp/main.srl", kExperiment);
  const IncludeResolver resolver(Path("project/exp/main.srl"), {});
  const IncludeTarget target = resolver.Resolve("main.srl", Path("project/exp/main.srl"),
                                                std::string("base.srl\0../../x", 16));
  EXPECT_EQ(target.refusal, IncludeRefusal::kBadCharacter);
}

TEST_F(IncludeRootTest, RootIsTheNearestFolderWithAMarker) {
  Write("project/exp/inner/.srl-root", "");
  EXPECT_EQ(ExperimentRoot(Path("project/exp/inner/a.srl")), scratch_ / "project/exp/inner");
  EXPECT_EQ(ExperimentRoot(Path("project/exp/a.srl")), scratch_ / "project");
  EXPECT_EQ(ExperimentRoot(Path("outside/a.srl")), scratch_ / "outside");
}

TEST(IsInsideTest, ComparesWholeComponents) {
  EXPECT_TRUE(IsInside("/a/b", "/a/b"));
  EXPECT_TRUE(IsInside("/a/b/c.srl", "/a/b"));
  EXPECT_TRUE(IsInside("/a/b/c.srl", "/a/b/"));
  EXPECT_FALSE(IsInside("/a/bc/c.srl", "/a/b"));
  EXPECT_FALSE(IsInside("/a", "/a/b"));
  EXPECT_TRUE(IsInside("/a/b", "/"));
}

}  // namespace
}  // namespace srl::lang
