#include "lang/graph_spec.h"

#include <charconv>
#include <stdexcept>

namespace srl::lang {
namespace {

std::string FormatNumber(double value) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string QuoteString(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (c == '\n') {
      quoted += "\\n";
      continue;
    }
    quoted += c;
  }
  return quoted + "\"";
}

template <typename T>
std::string JoinList(const std::vector<T>& items) {
  std::string text = "[";
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) text += ", ";
    if constexpr (std::is_same_v<T, double>) {
      text += FormatNumber(items[i]);
    } else if constexpr (std::is_same_v<T, std::string>) {
      text += items[i];
    } else {
      text += std::to_string(items[i]);
    }
  }
  return text + "]";
}

[[noreturn]] void ThrowWrongType(const ComponentSpec& spec, std::string_view key,
                                 const FieldValue& value, const char* wanted) {
  throw std::logic_error("field '" + std::string(key) + "' of " + spec.keyword + " '" + spec.name +
                         "' is a " + ValueTypeName(value.type) + ", not a " + wanted);
}

}  // namespace

const char* ValueTypeName(ValueType type) {
  switch (type) {
    case ValueType::kNumber:
      return "number";
    case ValueType::kInteger:
      return "integer";
    case ValueType::kBool:
      return "bool";
    case ValueType::kEnum:
      return "enum";
    case ValueType::kString:
      return "string";
    case ValueType::kReference:
      return "reference";
    case ValueType::kNumberList:
      return "number list";
    case ValueType::kIntegerList:
      return "integer list";
    case ValueType::kDims:
      return "dims";
    case ValueType::kReferenceList:
      return "reference list";
  }
  return "value";
}

std::string FieldValue::CanonicalText() const {
  switch (type) {
    case ValueType::kNumber:
      return FormatNumber(std::get<double>(value));
    case ValueType::kInteger:
      return std::to_string(std::get<int64_t>(value));
    case ValueType::kBool:
      return std::get<bool>(value) ? "true" : "false";
    case ValueType::kEnum:
      return std::get<std::string>(value);
    case ValueType::kString:
      return QuoteString(std::get<std::string>(value));
    case ValueType::kReference: {
      const std::string& name = std::get<lang::Reference>(value).name;
      return name.empty() ? "none" : name;
    }
    case ValueType::kNumberList:
      return JoinList(std::get<std::vector<double>>(value));
    case ValueType::kIntegerList:
      return JoinList(std::get<std::vector<int64_t>>(value));
    case ValueType::kDims: {
      std::string text;
      for (int64_t extent : std::get<std::vector<int64_t>>(value)) {
        if (!text.empty()) text += "x";
        text += std::to_string(extent);
      }
      return text;
    }
    case ValueType::kReferenceList:
      return JoinList(std::get<std::vector<std::string>>(value));
  }
  return "";
}

const FieldValue& ComponentSpec::Field(std::string_view key) const {
  auto it = fields.find(std::string(key));
  if (it == fields.end()) {
    throw std::logic_error(keyword + " '" + name + "' has no field '" + std::string(key) + "'");
  }
  return it->second;
}

double ComponentSpec::Number(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kNumber) ThrowWrongType(*this, key, v, "number");
  return std::get<double>(v.value);
}

int64_t ComponentSpec::Integer(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kInteger) ThrowWrongType(*this, key, v, "integer");
  return std::get<int64_t>(v.value);
}

bool ComponentSpec::Bool(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kBool) ThrowWrongType(*this, key, v, "bool");
  return std::get<bool>(v.value);
}

const std::string& ComponentSpec::Symbol(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kEnum && v.type != ValueType::kString) {
    ThrowWrongType(*this, key, v, "enum or string");
  }
  return std::get<std::string>(v.value);
}

const std::string& ComponentSpec::Reference(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kReference) ThrowWrongType(*this, key, v, "reference");
  return std::get<lang::Reference>(v.value).name;
}

const std::vector<double>& ComponentSpec::NumberList(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kNumberList) ThrowWrongType(*this, key, v, "number list");
  return std::get<std::vector<double>>(v.value);
}

const std::vector<int64_t>& ComponentSpec::IntegerList(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kIntegerList) ThrowWrongType(*this, key, v, "integer list");
  return std::get<std::vector<int64_t>>(v.value);
}

const std::vector<int64_t>& ComponentSpec::Dims(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kDims) ThrowWrongType(*this, key, v, "dims");
  return std::get<std::vector<int64_t>>(v.value);
}

const std::vector<std::string>& ComponentSpec::ReferenceList(std::string_view key) const {
  const FieldValue& v = Field(key);
  if (v.type != ValueType::kReferenceList) ThrowWrongType(*this, key, v, "reference list");
  return std::get<std::vector<std::string>>(v.value);
}

const ComponentSpec* RunSpec::Find(std::string_view component_name) const {
  for (const ComponentSpec& c : components) {
    if (c.name == component_name) return &c;
  }
  return nullptr;
}

const ComponentSpec& RunSpec::Only(std::string_view keyword) const {
  const ComponentSpec* found = nullptr;
  for (const ComponentSpec& c : components) {
    if (c.keyword != keyword) continue;
    if (found) throw std::logic_error("run '" + name + "' has several " + c.keyword + "s");
    found = &c;
  }
  if (!found) throw std::logic_error("run '" + name + "' has no " + std::string(keyword));
  return *found;
}

std::string HashHex(uint64_t hash) {
  static const char* kDigits = "0123456789abcdef";
  std::string text(16, '0');
  for (int i = 15; i >= 0; --i) {
    text[i] = kDigits[hash & 0xf];
    hash >>= 4;
  }
  return text;
}

uint64_t DeriveRunSeed(uint64_t experiment_seed, int k) {
  return SplitMix64(SplitMix64(experiment_seed) + static_cast<uint64_t>(k));
}

}  // namespace srl::lang
