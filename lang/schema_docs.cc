// Renders the key reference of docs/language.md from the schemas, so the docs cannot drift.
#include "lang/schema.h"

namespace srl::lang {
namespace {

std::string UnitColumn(const FieldSchema& field) {
  if (field.fraction) return "fraction or %";
  if (field.type == ValueType::kReference || field.type == ValueType::kReferenceList ||
      field.type == ValueType::kEnum || field.type == ValueType::kBool ||
      field.type == ValueType::kString || field.type == ValueType::kDims) {
    return "";
  }
  if (field.dimension.dimensionless()) return "";
  if (field.dimension.is_count()) return field.dimension.PreferredUnit() + " (optional)";
  return field.dimension.PreferredUnit();
}

std::string TypeColumn(const FieldSchema& field) {
  switch (field.type) {
    case ValueType::kEnum: {
      std::string text;
      for (const std::string& value : field.enum_values) {
        text += (text.empty() ? "" : " \\| ") + ("`" + value + "`");
      }
      return text;
    }
    case ValueType::kReference: {
      // "the name of a sensor" -> "reference to a sensor"
      return "reference to " + field.ExpectedText().substr(std::string("the name of ").size());
    }
    case ValueType::kReferenceList:
      return "reference to " + field.ExpectedText().substr(std::string("the name of ").size()) +
             " or a list of them";
    default:
      return ValueTypeName(field.type);
  }
}

}  // namespace

std::string SchemaReferenceMarkdown(const std::vector<BlockSchema>& schemas) {
  std::string out;
  for (const BlockSchema& schema : schemas) {
    out += "### `" + schema.Title() + "`\n\n" + schema.doc + "\n\n";
    if (schema.fields.empty()) continue;
    out += "| key | type | unit | default | range | meaning |\n";
    out += "| --- | --- | --- | --- | --- | --- |\n";
    for (const FieldSchema& field : schema.fields) {
      std::string default_text = field.required() ? "required" : "`" + field.DefaultText() + "`";
      if (field.type == ValueType::kString && field.DefaultText() == "\"\"")
        default_text = "`\"\"`";
      const std::string range = field.RangeText();
      out += "| `" + field.name + "` | " + TypeColumn(field) + " | " + UnitColumn(field) + " | " +
             default_text + " | " + (range.empty() ? "" : range) + " | " + field.doc + " |\n";
    }
    for (const auto& [a, b] : schema.ordered) {
      out += "\nConstraint: `" + a + "` < `" + b + "`.\n";
    }
    out += "\n";
  }
  return out;
}

}  // namespace srl::lang
