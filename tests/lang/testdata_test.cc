// Runs the whole front end on every tests/lang/testdata/fail_*.srl (except the syntax cases,
// tested with the parser) and compares the rendered diagnostics with the .stderr file beside
// it; every ok_*.srl must check without errors. SRL_UPDATE_GOLDEN=1 rewrites the .stderr files.
// A `# set: block.key=value` line in a case is passed as a command-line override.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/lang/lang_test_util.h"

namespace srl::lang {
namespace {

using testing::ListFiles;
using testing::ReadFile;
using testing::RunFrontend;

const char kTestdata[] = "tests/lang/testdata";

std::vector<std::string> OverridesOf(const std::string& path) {
  std::vector<std::string> overrides;
  std::istringstream lines(ReadFile(path));
  std::string line;
  const std::string marker = "# set: ";
  while (std::getline(lines, line)) {
    if (line.rfind(marker, 0) == 0) overrides.push_back(line.substr(marker.size()));
  }
  return overrides;
}

std::vector<std::string> FailCases() {
  std::vector<std::string> cases;
  for (const std::string& path : ListFiles(kTestdata, "fail_", ".srl")) {
    if (path.find("/fail_syntax_") == std::string::npos) cases.push_back(path);
  }
  return cases;
}

TEST(TestdataTest, ThereAreManyFailureCases) { EXPECT_GE(FailCases().size(), 30u); }

TEST(TestdataTest, FailureCasesMatchTheirExpectedDiagnostics) {
  for (const std::string& path : FailCases()) {
    SCOPED_TRACE(path);
    testing::FrontendResult result = RunFrontend(path, OverridesOf(path));
    const std::string golden = path.substr(0, path.size() - 4) + ".stderr";
    if (testing::UpdateGolden()) testing::WriteFile(golden, result.diagnostics);
    // A case must produce diagnostics; only the warning cases may still give a result.
    EXPECT_GT(result.diagnostic_count, 0);
    if (path.find("/fail_warn_") == std::string::npos) {
      EXPECT_TRUE(result.has_errors);
      EXPECT_FALSE(result.experiment.has_value());
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << "missing " << golden;
    EXPECT_EQ(result.diagnostics, ReadFile(golden));
  }
}

TEST(TestdataTest, OkCasesCheckWithoutErrors) {
  const std::vector<std::string> cases = ListFiles(kTestdata, "ok_", ".srl");
  EXPECT_FALSE(cases.empty());
  for (const std::string& path : cases) {
    SCOPED_TRACE(path);
    testing::FrontendResult result = RunFrontend(path, OverridesOf(path));
    EXPECT_FALSE(result.has_errors) << result.diagnostics;
    EXPECT_TRUE(result.experiment.has_value());
  }
}

}  // namespace
}  // namespace srl::lang
