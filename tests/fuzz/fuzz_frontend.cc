// libFuzzer target over the language front end. Every phase must survive any input without
// crashing, and on inputs that parse the formatter must reach a fixed point at once:
// Format(Parse(Format(x))) == Format(x); the checker must give a result or a diagnostic.
// Each phase is one function call below.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "lang/checker.h"
#include "lang/diagnostics.h"
#include "lang/formatter.h"
#include "lang/lexer.h"
#include "lang/parser.h"
#include "lang/source.h"
#include "runtime/kinds/catalog.h"

namespace srl::lang {
namespace {

[[noreturn]] void Die(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_frontend: %s\n%s\n", what, detail.c_str());
  std::abort();
}

std::vector<Token> LexPhase(const SourceFile& file, DiagnosticSink& sink) {
  std::vector<Token> tokens = Lex(file, sink);
  if (tokens.empty() || tokens.back().kind != TokenKind::kEndOfFile) {
    Die("token list does not end with end of file", "");
  }
  for (const Token& token : tokens) {
    if (token.range.end < token.range.begin || token.range.end > file.text().size()) {
      Die("token range outside the file", std::string(token.text));
    }
  }
  return tokens;
}

std::optional<ast::File> ParsePhase(const SourceFile& file, const std::vector<Token>& tokens,
                                    DiagnosticSink& sink) {
  std::optional<ast::File> tree = Parse(file, tokens, sink);
  if (!tree && !sink.has_errors()) Die("parse failed without a diagnostic", "");
  if (tree && sink.has_errors()) Die("parse succeeded despite errors", RenderAll(sink));
  return tree;
}

void RenderPhase(const DiagnosticSink& sink) {
  std::string rendered = RenderAll(sink);
  if (sink.has_errors() && rendered.empty()) Die("errors rendered as nothing", "");
}

void FormatPhase(const ast::File& tree) {
  std::string once = Format(tree);
  SourceFile formatted = SourceFile::FromString("formatted.srl", once);
  DiagnosticSink sink;
  std::optional<ast::File> reparsed = ParseFile(formatted, sink);
  if (!reparsed) Die("formatted text does not parse", once + "\n" + RenderAll(sink));
  std::string twice = Format(*reparsed);
  if (twice != once) Die("format is not idempotent", once + "\n----\n" + twice);
}

// The checker must survive any tree: it either gives a checked experiment or says why.
void CheckPhase(const ast::File& tree) {
  DiagnosticSink sink;
  CheckInput input;
  input.files.push_back(&tree);
  std::optional<CheckedExperiment> checked = Check(input, sink);
  if (!checked && !sink.has_errors()) Die("check failed without a diagnostic", "");
  if (checked && sink.has_errors()) Die("check succeeded despite errors", RenderAll(sink));
  RenderPhase(sink);
}

}  // namespace
}  // namespace srl::lang

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  srl::runtime::InstallComponentKinds();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace srl::lang;
  SourceFile file =
      SourceFile::FromString("fuzz.srl", std::string(reinterpret_cast<const char*>(data), size));
  DiagnosticSink sink;
  std::vector<Token> tokens = LexPhase(file, sink);
  std::optional<ast::File> tree = ParsePhase(file, tokens, sink);
  RenderPhase(sink);
  if (tree) {
    FormatPhase(*tree);
    CheckPhase(*tree);
  }
  return 0;
}
