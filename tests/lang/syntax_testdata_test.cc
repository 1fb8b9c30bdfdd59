// Runs Lex + Parse on every tests/lang/testdata/fail_syntax_*.srl and compares the rendered
// diagnostics with the .stderr file beside it. SRL_UPDATE_GOLDEN=1 rewrites the .stderr files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "lang/lexer.h"
#include "lang/parser.h"

namespace srl::lang {
namespace {

constexpr const char* kTestdata = "tests/lang/testdata";

std::string SourcePath(const std::string& relative) {
  return std::string(SRL_SOURCE_DIR) + "/" + relative;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

bool UpdateGolden() {
  const char* value = std::getenv("SRL_UPDATE_GOLDEN");
  return value != nullptr && std::string(value) == "1";
}

// Paths relative to the repository root, sorted, so diagnostics name files as users see them.
std::vector<std::string> SyntaxCases() {
  std::vector<std::string> cases;
  for (const auto& entry : std::filesystem::directory_iterator(SourcePath(kTestdata))) {
    std::string name = entry.path().filename().string();
    if (name.rfind("fail_syntax_", 0) == 0 && entry.path().extension() == ".srl") {
      cases.push_back(std::string(kTestdata) + "/" + name);
    }
  }
  std::sort(cases.begin(), cases.end());
  return cases;
}

TEST(SyntaxTestdataTest, ThereAreAtLeastFifteenCases) { EXPECT_GE(SyntaxCases().size(), 15u); }

TEST(SyntaxTestdataTest, CasesMatchTheirExpectedDiagnostics) {
  for (const std::string& path : SyntaxCases()) {
    SCOPED_TRACE(path);
    SourceFile file = SourceFile::FromString(path, ReadBytes(SourcePath(path)));
    DiagnosticSink sink;
    std::vector<Token> tokens = Lex(file, sink);
    std::optional<ast::File> tree = Parse(file, tokens, sink);
    std::string rendered = RenderAll(sink);
    EXPECT_FALSE(tree.has_value()) << "parsed without error";
    EXPECT_TRUE(sink.has_errors()) << "no error reported";
    std::string golden = SourcePath(path.substr(0, path.size() - 4) + ".stderr");
    if (UpdateGolden()) std::ofstream(golden, std::ios::binary) << rendered;
    ASSERT_TRUE(std::filesystem::exists(golden)) << "missing " << golden;
    EXPECT_EQ(rendered, ReadBytes(golden));
  }
}

}  // namespace
}  // namespace srl::lang
