// Values against their schema: types, units (converted to SI), integer-ness, ranges, enum
// values, and sweeps (a list for a scalar key, a list of lists for a list key).
#include <algorithm>
#include <cmath>

#include "lang/checker_internal.h"
#include "lang/spelling.h"
#include "lang/str_cat.h"
#include "lang/units.h"

namespace srl::lang::check {
namespace {

std::string Quoted(const std::string& key) { return StrCat("'", key, "'"); }

std::string WhatIsWritten(const ast::Value& value) {
  if (std::holds_alternative<ast::Quantity>(value.node)) return "a number";
  if (std::holds_alternative<ast::Dims>(value.node)) return "dimensions";
  if (std::holds_alternative<ast::String>(value.node)) return "a string";
  if (std::holds_alternative<ast::List>(value.node)) return "a list";
  return StrCat("the name '", std::get<ast::Symbol>(value.node).text, "'");
}

// Compact text of a value for run names: no spaces, no slashes.
std::string Label(const ast::Value& value) {
  if (const auto* s = std::get_if<ast::String>(&value.node)) return s->value;
  std::string label;
  for (char c : SourceText(value.range())) {
    if (c == ' ' || c == '\t' || c == '\n') continue;
    if (c == '/') {
      label += "-per-";
      continue;
    }
    label += c;
  }
  return label;
}

class Converter {
 public:
  Converter(const FieldSchema& field, Context& context) : field_(field), context_(context) {}

  std::optional<FieldValue> One(const ast::Value& value) {
    std::optional<FieldValue::Storage> storage = Storage(value);
    if (!storage) return std::nullopt;
    FieldValue result;
    result.type = field_.type;
    result.value = std::move(*storage);
    result.range = value.range();
    return result;
  }

 private:
  std::optional<FieldValue::Storage> Storage(const ast::Value& value) {
    switch (field_.type) {
      case ValueType::kNumber:
      case ValueType::kInteger:
        if (const auto* q = std::get_if<ast::Quantity>(&value.node)) return Scalar(*q);
        break;
      case ValueType::kBool:
        return Bool(value);
      case ValueType::kEnum:
        return Enum(value);
      case ValueType::kString:
        if (const auto* s = std::get_if<ast::String>(&value.node)) return s->value;
        break;
      case ValueType::kReference:
        if (const auto* s = std::get_if<ast::Symbol>(&value.node)) return Reference{s->text};
        break;
      case ValueType::kNumberList:
      case ValueType::kIntegerList:
        if (const auto* l = std::get_if<ast::List>(&value.node)) return List(*l);
        break;
      case ValueType::kDims:
        if (const auto* d = std::get_if<ast::Dims>(&value.node)) return Dims(*d);
        break;
      case ValueType::kReferenceList:
        if (const auto* s = std::get_if<ast::Symbol>(&value.node)) {
          return std::vector<std::string>{s->text};  // one name is a list of one
        }
        if (const auto* l = std::get_if<ast::List>(&value.node)) return Names(*l);
        break;
    }
    WrongType(value);
    return std::nullopt;
  }

  void WrongType(const ast::Value& value) {
    std::string message = StrCat(Quoted(field_.name), " expects ", field_.ExpectedText(), ", not ",
                                 WhatIsWritten(value));
    if (std::holds_alternative<ast::List>(value.node)) {
      message = StrCat("a sweep cannot be nested: ", Quoted(field_.name), " expects ",
                       field_.ExpectedText());
    }
    context_.Error(value.range(), message);
  }

  std::optional<FieldValue::Storage> Scalar(const ast::Quantity& quantity) {
    std::optional<double> si = ToSi(quantity);
    if (!si || !InRange(*si, quantity.range)) return std::nullopt;
    if (field_.type == ValueType::kNumber) return *si;
    return Integer(*si, quantity.range);
  }

  std::optional<FieldValue::Storage> Integer(double value, SourceRange range) {
    if (std::floor(value) != value || std::abs(value) > 9.0e15) {
      context_.Error(range,
                     StrCat(Quoted(field_.name), " expects an integer, got ", SourceText(range)));
      return std::nullopt;
    }
    return static_cast<int64_t>(value);
  }

  // The number in SI units, after checking its unit against the field's dimension.
  std::optional<double> ToSi(const ast::Quantity& quantity) {
    const Dimension& wanted = field_.dimension;
    if (!quantity.unit) {
      if (wanted.dimensionless() || wanted.is_count()) return quantity.number.value;
      Diagnostic* d = context_.Error(
          quantity.range, StrCat(Quoted(field_.name), " needs a unit: it is ", wanted.Describe()));
      if (d) {
        const std::string example = field_.DefaultText().empty()
                                        ? StrCat("1 ", wanted.PreferredUnit())
                                        : field_.DefaultText();
        d->notes.push_back({SourceRange{}, StrCat("add a unit, e.g. '", example, "'")});
      }
      return std::nullopt;
    }
    DiagnosticSink scratch;
    std::optional<UnitValue> unit = EvaluateUnit(*quantity.unit, scratch);
    context_.Forward(scratch);
    if (!unit) return std::nullopt;
    const SourceRange unit_range = quantity.unit->range;
    if (field_.fraction) {
      if (!unit->dimension.dimensionless()) {
        context_.Error(unit_range, StrCat(Quoted(field_.name),
                                          " is a fraction: write a plain number or a percentage"));
        return std::nullopt;
      }
    } else if (wanted.dimensionless()) {
      context_.Error(unit_range,
                     StrCat(Quoted(field_.name), " is a plain number and takes no unit"));
      return std::nullopt;
    } else if (unit->dimension != wanted) {
      context_.Error(unit_range, StrCat(Quoted(field_.name), " expects ", wanted.Describe(),
                                        ", not ", unit->dimension.Describe()));
      return std::nullopt;
    }
    return quantity.number.value * unit->scale;
  }

  bool InRange(double value, SourceRange range) {
    const bool below =
        field_.min && (value < *field_.min || (!field_.min_inclusive && value == *field_.min));
    const bool above =
        field_.max && (value > *field_.max || (!field_.max_inclusive && value == *field_.max));
    if (!below && !above && std::isfinite(value)) return true;
    Diagnostic* d = context_.Error(range, StrCat(Quoted(field_.name), " must be ",
                                                 field_.RangeText(), ", got ", SourceText(range)));
    const std::string text = SourceText(range);
    if (d && field_.fraction && value > 1 && text.find('%') == std::string::npos) {
      d->notes.push_back({SourceRange{}, StrCat("for a percentage write '", text, " %'")});
    }
    return false;
  }

  std::optional<FieldValue::Storage> Bool(const ast::Value& value) {
    const auto* symbol = std::get_if<ast::Symbol>(&value.node);
    if (symbol && (symbol->text == "true" || symbol->text == "false")) {
      return symbol->text == "true";
    }
    if (!symbol) {
      WrongType(value);
    } else {
      context_.Error(value.range(), StrCat(Quoted(field_.name), " expects true or false, got '",
                                           symbol->text, "'"));
    }
    return std::nullopt;
  }

  std::optional<FieldValue::Storage> Enum(const ast::Value& value) {
    const auto* symbol = std::get_if<ast::Symbol>(&value.node);
    if (!symbol) {
      WrongType(value);
      return std::nullopt;
    }
    for (const std::string& allowed : field_.enum_values) {
      if (allowed == symbol->text) return symbol->text;
    }
    Diagnostic* d = context_.Error(
        value.range(), StrCat("unknown value '", symbol->text, "' for ", Quoted(field_.name),
                              ": expected ", field_.ExpectedText()));
    SuggestNote(d, value.range(), symbol->text, field_.enum_values);
    return std::nullopt;
  }

  std::optional<FieldValue::Storage> List(const ast::List& list) {
    std::vector<double> numbers;
    std::vector<int64_t> integers;
    bool ok = true;
    for (const ast::Value& item : list.items) {
      const auto* q = std::get_if<ast::Quantity>(&item.node);
      if (!q) {
        context_.Error(item.range(), StrCat("items of ", Quoted(field_.name),
                                            " must be numbers, not ", WhatIsWritten(item)));
        ok = false;
        continue;
      }
      std::optional<double> si = ToSi(*q);
      if (!si || !InRange(*si, q->range)) {
        ok = false;
        continue;
      }
      if (field_.type == ValueType::kNumberList) {
        numbers.push_back(*si);
      } else if (auto integer = Integer(*si, q->range)) {
        integers.push_back(std::get<int64_t>(*integer));
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    if (field_.type == ValueType::kNumberList) return numbers;
    return integers;
  }

  std::optional<FieldValue::Storage> Names(const ast::List& list) {
    std::vector<std::string> names;
    bool ok = true;
    for (const ast::Value& item : list.items) {
      if (const auto* symbol = std::get_if<ast::Symbol>(&item.node)) {
        names.push_back(symbol->text);
        continue;
      }
      context_.Error(item.range(), StrCat("items of ", Quoted(field_.name), " must be names, not ",
                                          WhatIsWritten(item)));
      ok = false;
    }
    if (!ok) return std::nullopt;
    return names;
  }

  std::optional<FieldValue::Storage> Dims(const ast::Dims& dims) {
    std::vector<int64_t> extents;
    bool ok = true;
    for (const ast::Number& number : dims.extents) {
      auto integer = Integer(number.value, number.range);
      if (!integer || !InRange(number.value, number.range)) {
        ok = false;
        continue;
      }
      extents.push_back(std::get<int64_t>(*integer));
    }
    if (!ok) return std::nullopt;
    return extents;
  }

  const FieldSchema& field_;
  Context& context_;
};

bool IsListType(ValueType type) {
  return type == ValueType::kNumberList || type == ValueType::kIntegerList ||
         type == ValueType::kReferenceList;
}

// A list is a sweep for a scalar key, and for a list key when every item is a list.
bool IsSweep(const ast::Value& value, const FieldSchema& field) {
  const auto* list = std::get_if<ast::List>(&value.node);
  if (!list) return false;
  if (!IsListType(field.type)) return true;
  if (list->items.empty()) return false;
  for (const ast::Value& item : list->items) {
    if (!std::holds_alternative<ast::List>(item.node)) return false;
  }
  return true;
}

}  // namespace

Setting ConvertSetting(const ast::Value& value, const FieldSchema& field, Context& context) {
  Setting setting;
  setting.range = value.range();
  Converter converter(field, context);
  if (!IsSweep(value, field)) {
    std::optional<FieldValue> one = converter.One(value);
    setting.bad = !one;
    if (one) {
      setting.options.push_back(std::move(*one));
      setting.labels.push_back(Label(value));
    }
    if (const auto* list = std::get_if<ast::List>(&value.node)) {
      for (const ast::Value& item : list->items) setting.item_ranges.push_back(item.range());
    }
    return setting;
  }
  setting.sweep = true;
  const auto& items = std::get<ast::List>(value.node).items;
  if (!field.sweepable) {
    context.Error(value.range(), StrCat("'", field.name, "' cannot be swept"));
    setting.bad = true;
    return setting;
  }
  if (items.empty()) {
    context.Error(value.range(), StrCat("empty sweep for '", field.name, "'"));
    setting.bad = true;
    return setting;
  }
  for (const ast::Value& item : items) {
    std::optional<FieldValue> one = converter.One(item);
    if (!one) {
      setting.bad = true;
      continue;
    }
    // Two equal points would give two runs of one name and one configuration.
    auto equal = std::find(setting.options.begin(), setting.options.end(), *one);
    if (equal != setting.options.end()) {
      Diagnostic* d = context.Error(item.range(), StrCat("'", field.name, "' sweeps over ",
                                                         SourceText(item.range()), " twice"));
      if (d) d->notes.push_back({equal->range, "the same value here"});
      setting.bad = true;
      continue;
    }
    setting.options.push_back(std::move(*one));
    setting.labels.push_back(Label(item));
  }
  return setting;
}

}  // namespace srl::lang::check
