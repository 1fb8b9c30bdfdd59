#include "lang/schema.h"

#include <charconv>
#include <cmath>

#include "lang/str_cat.h"

namespace srl::lang {
namespace {

std::string Shortest(double value) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

// A bound in the unit users write: plain numbers bare, fractions as is, others with the
// preferred unit of their dimension (SI scale 1 for all of those).
std::string BoundText(const FieldSchema& field, double value) {
  std::string text = Shortest(value);
  if (!field.dimension.dimensionless() && !field.dimension.is_count()) {
    text += StrCat(" ", field.dimension.PreferredUnit());
  }
  return text;
}

std::string Article(const std::string& noun) {
  std::string text = (noun[0] == 'a' || noun[0] == 'e' || noun[0] == 'i') ? "an " : "a ";
  text += noun;
  return text;
}

}  // namespace

std::string FieldSchema::ExpectedText() const {
  switch (type) {
    case ValueType::kNumber:
      if (fraction) return "a fraction (a number or a percentage)";
      return dimension.dimensionless() ? "a number" : dimension.Describe();
    case ValueType::kInteger:
      return dimension.is_count() ? dimension.Describe() : "an integer";
    case ValueType::kBool:
      return "true or false";
    case ValueType::kEnum: {
      std::string text = "one of ";
      for (size_t i = 0; i < enum_values.size(); ++i) {
        if (i > 0) text += i + 1 == enum_values.size() ? " or " : ", ";
        text += enum_values[i];
      }
      return text;
    }
    case ValueType::kString:
      return "a string";
    case ValueType::kReferenceList:
      return StrCat("the name of ", Article(reference_targets.front()));
    case ValueType::kReference: {
      std::string text = "the name of ";
      for (size_t i = 0; i < reference_targets.size(); ++i) {
        if (i > 0) text += " or ";
        std::string target = reference_targets[i];
        auto colon = target.find(':');
        if (colon != std::string::npos) {
          target = StrCat(target.substr(colon + 1), " ", target.substr(0, colon));
        }
        text += Article(target);
      }
      return text;
    }
    case ValueType::kNumberList:
      return "a list of numbers";
    case ValueType::kIntegerList:
      return "a list of integers";
    case ValueType::kDims:
      return "dimensions like '20 x 20'";
  }
  return "a value";
}

std::string FieldSchema::RangeText() const {
  std::string text;
  if (min && max && *min == *max) {
    text = "= ";
    text += BoundText(*this, *min);
  } else if (min && max) {
    text = min_inclusive ? "in [" : "in (";
    text += BoundText(*this, *min);
    text += ", ";
    text += BoundText(*this, *max);
    text += max_inclusive ? "]" : ")";
  } else if (min) {
    text = min_inclusive ? ">= " : "> ";
    text += BoundText(*this, *min);
  } else if (max) {
    text = max_inclusive ? "<= " : "< ";
    text += BoundText(*this, *max);
  }
  return text;
}

std::string FieldSchema::DefaultText() const {
  if (!default_value) return "";
  if (!default_text.empty()) return default_text;
  const FieldValue& v = *default_value;
  if (v.type == ValueType::kDims) {
    std::string text;
    for (int64_t extent : std::get<std::vector<int64_t>>(v.value)) {
      if (!text.empty()) text += " x ";
      text += std::to_string(extent);
    }
    return text;
  }
  std::string text = v.CanonicalText();
  if (v.type == ValueType::kInteger && dimension.is_count()) {
    text += StrCat(" ", dimension.PreferredUnit());
  } else if (v.type == ValueType::kNumber && !dimension.dimensionless()) {
    text += StrCat(" ", dimension.PreferredUnit());
  }
  return text;
}

const FieldSchema* BlockSchema::Find(std::string_view key) const {
  for (const FieldSchema& field : fields) {
    if (field.name == key) return &field;
  }
  return nullptr;
}

std::vector<std::string> BlockSchema::FieldNames() const {
  std::vector<std::string> names;
  for (const FieldSchema& field : fields) names.push_back(field.name);
  return names;
}

std::string BlockSchema::Title() const {
  return type.empty() ? keyword : StrCat(keyword, " ", type);
}

const BlockSchema* FindSchema(std::string_view keyword, std::string_view type,
                              const std::vector<BlockSchema>& schemas) {
  for (const BlockSchema& schema : schemas) {
    if (schema.keyword == keyword && schema.type == type) return &schema;
  }
  return nullptr;
}

std::vector<std::string> BlockKeywords(const std::vector<BlockSchema>& schemas) {
  std::vector<std::string> keywords;
  for (const BlockSchema& schema : schemas) {
    if (keywords.empty() || keywords.back() != schema.keyword) {
      bool seen = false;
      for (const std::string& k : keywords) seen = seen || k == schema.keyword;
      if (!seen) keywords.push_back(schema.keyword);
    }
  }
  return keywords;
}

bool KeywordHasType(std::string_view keyword, const std::vector<BlockSchema>& schemas) {
  for (const BlockSchema& schema : schemas) {
    if (schema.keyword == keyword && !schema.type.empty()) return true;
  }
  return false;
}

std::vector<std::string> TypesOf(std::string_view keyword,
                                 const std::vector<BlockSchema>& schemas) {
  std::vector<std::string> types;
  for (const BlockSchema& schema : schemas) {
    if (schema.keyword == keyword && !schema.type.empty()) types.push_back(schema.type);
  }
  return types;
}

}  // namespace srl::lang
