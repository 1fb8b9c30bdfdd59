#include "lang/formatter.h"

#include "lang/parser.h"

namespace srl::lang {
namespace {

std::string Indent(int level) { return std::string(2 * static_cast<size_t>(level), ' '); }

std::string EscapeString(const std::string& value) {
  std::string out = "\"";
  for (char c : value) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        out += c;
    }
  }
  out += '"';
  return out;
}

void AppendValue(const ast::Value& value, std::string* out);

struct ValuePrinter {
  std::string* out;
  void operator()(const ast::Quantity& quantity) const {
    *out += quantity.number.text;
    if (quantity.unit) {
      *out += ' ';
      *out += quantity.unit->ToString();
    }
  }
  void operator()(const ast::Dims& dims) const {
    for (size_t i = 0; i < dims.extents.size(); ++i) {
      if (i > 0) *out += " x ";
      *out += dims.extents[i].text;
    }
  }
  void operator()(const ast::String& string) const { *out += EscapeString(string.value); }
  void operator()(const ast::Symbol& symbol) const { *out += symbol.text; }
  void operator()(const ast::List& list) const {
    *out += '[';
    for (size_t i = 0; i < list.items.size(); ++i) {
      if (i > 0) *out += ", ";
      AppendValue(list.items[i], out);
    }
    *out += ']';
  }
};

void AppendValue(const ast::Value& value, std::string* out) {
  std::visit(ValuePrinter{out}, value.node);
}

void AppendComment(const ast::Comment& comment, int level, std::string* out) {
  *out += Indent(level) + "#" + comment.text + "\n";
}

void AppendLeading(const ast::Comments& comments, int level, std::string* out) {
  for (const ast::Comment& comment : comments.leading) AppendComment(comment, level, out);
}

// Ends the node's line, with its trailing comment if it has one.
void EndLine(const ast::Comments& comments, std::string* out) {
  if (comments.trailing) *out += "  #" + comments.trailing->text;
  *out += '\n';
}

// Where a node starts in its file, counting its leading comments, and where it ends,
// counting its trailing comment.
uint32_t StartOf(const ast::Entry& entry) {
  return entry.comments.leading.empty() ? entry.range.begin
                                        : entry.comments.leading.front().range.begin;
}
uint32_t EndOf(const ast::Entry& entry) {
  return entry.comments.trailing ? entry.comments.trailing->range.end : entry.range.end;
}

// True when the user left a blank line between two consecutive entries of one file.
bool BlankLineBetween(const ast::Entry& previous, const ast::Entry& next) {
  const SourceFile* file = previous.range.file;
  if (file == nullptr || file != next.range.file) return false;
  uint32_t from = EndOf(previous);
  uint32_t to = StartOf(next);
  if (from >= to || to > file->text().size()) return false;
  // A blank line: two newlines with only spaces between them.
  bool after_newline = false;
  for (char c : file->text().substr(from, to - from)) {
    if (c == '\n') {
      if (after_newline) return true;
      after_newline = true;
    } else if (c != ' ' && c != '\t' && c != '\r') {
      after_newline = false;
    }
  }
  return false;
}

void AppendEntry(const ast::Entry& entry, int level, std::string* out) {
  AppendLeading(entry.comments, level, out);
  *out += Indent(level) + entry.DottedPath() + " = ";
  AppendValue(entry.value, out);
  EndLine(entry.comments, out);
}

void AppendEntries(const std::vector<ast::Entry>& entries, int level, std::string* out) {
  for (size_t i = 0; i < entries.size(); ++i) {
    if (i > 0 && BlankLineBetween(entries[i - 1], entries[i])) *out += '\n';
    AppendEntry(entries[i], level, out);
  }
}

void AppendBlock(const ast::Block& block, int level, std::string* out) {
  AppendLeading(block.comments, level, out);
  *out += Indent(level) + block.keyword.text;
  if (block.name) {
    *out += ' ' + block.name->text;
    if (block.type && block.type->text != block.name->text) *out += " : " + block.type->text;
  }
  if (block.entries.empty() && block.blocks.empty() && block.closing_comments.empty()) {
    *out += " {}";
    EndLine(block.comments, out);
    return;
  }
  *out += " {\n";
  AppendEntries(block.entries, level + 1, out);
  for (size_t i = 0; i < block.blocks.size(); ++i) {
    if (i > 0 || !block.entries.empty()) *out += '\n';
    AppendBlock(block.blocks[i], level + 1, out);
  }
  for (const ast::Comment& comment : block.closing_comments) {
    AppendComment(comment, level + 1, out);
  }
  *out += Indent(level) + "}";
  EndLine(block.comments, out);
}

}  // namespace

std::string Format(const ast::File& file) {
  std::string out;
  for (const ast::Include& include : file.includes) {
    AppendLeading(include.comments, 0, &out);
    out += "include " + EscapeString(include.path.value);
    EndLine(include.comments, &out);
  }
  if (!file.entries.empty()) {
    if (!out.empty()) out += '\n';
    AppendEntries(file.entries, 0, &out);
  }
  for (const ast::Block& block : file.blocks) {
    if (!out.empty()) out += '\n';
    AppendBlock(block, 0, &out);
  }
  if (!file.closing_comments.empty()) {
    if (!out.empty()) out += '\n';
    for (const ast::Comment& comment : file.closing_comments) AppendComment(comment, 0, &out);
  }
  return out;
}

std::optional<std::string> FormatSource(const SourceFile& file, DiagnosticSink& sink) {
  std::optional<ast::File> tree = ParseFile(file, sink);
  if (!tree) return std::nullopt;
  return Format(*tree);
}

}  // namespace srl::lang
