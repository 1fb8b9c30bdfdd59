// The visitors that turn a config struct's key declarations (its Visit) into what the rest of
// srl needs: the language schema of its keys (type and default from the member) and the
// values of a checked block read back into a struct. With CheckFields (core/config_problems.h)
// they are the only code that walks a config's keys.
#pragma once

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "lang/graph_spec.h"
#include "lang/key_decl.h"
#include "lang/schema.h"
#include "runtime/core/enum_names.h"

namespace srl::runtime::kinds {

/// Visitor collecting one FieldSchema per declared key: the declaration's name, doc, unit and
/// range, the member's type, and the member's value as the default.
class SchemaCollector {
 public:
  void operator()(const lang::KeyDecl& key, const double& member) {
    Add(key, lang::ValueType::kNumber, member);
  }
  void operator()(const lang::KeyDecl& key, const int& member) {
    Add(key, lang::ValueType::kInteger, static_cast<int64_t>(member));
  }
  void operator()(const lang::KeyDecl& key, const bool& member) {
    Add(key, lang::ValueType::kBool, member);
  }
  void operator()(const lang::KeyDecl& key, const std::vector<double>& member) {
    Add(key, lang::ValueType::kNumberList, member);
  }
  void operator()(const lang::KeyDecl& key, const std::vector<int>& member) {
    Add(key, lang::ValueType::kIntegerList, std::vector<int64_t>(member.begin(), member.end()));
  }
  void operator()(const lang::KeyDecl& key, const int& rows, const int& cols) {
    Add(key, lang::ValueType::kDims, std::vector<int64_t>{rows, cols});
  }
  template <SpelledEnum Enum>
  void operator()(const lang::KeyDecl& key, const Enum& member) {
    lang::FieldSchema& field = Add(key, lang::ValueType::kEnum, std::string(EnumName(member)));
    field.enum_values = EnumNames<Enum>();
  }

  std::vector<lang::FieldSchema>& fields() { return fields_; }

 private:
  lang::FieldSchema& Add(const lang::KeyDecl& key, lang::ValueType type,
                         lang::FieldValue::Storage value);

  std::vector<lang::FieldSchema> fields_;
};

/// The language keys of `Config` with its in-class defaults.
template <typename Config>
std::vector<lang::FieldSchema> FieldsOf() {
  Config defaults;
  SchemaCollector collector;
  defaults.Visit(collector);
  return std::move(collector.fields());
}

/// Visitor reading each declared key from a checked block into the member. Remembers the keys
/// it read, so tests can compare them with the schema.
/// @throws std::logic_error when a key is missing or has another type (a catalog bug).
class SpecReader {
 public:
  explicit SpecReader(const lang::ComponentSpec& spec) : spec_(spec) {}

  void operator()(const lang::KeyDecl& key, double& member) {
    member = Read(key).Number(key.name());
  }
  void operator()(const lang::KeyDecl& key, int& member) {
    member = static_cast<int>(Read(key).Integer(key.name()));
  }
  void operator()(const lang::KeyDecl& key, bool& member) { member = Read(key).Bool(key.name()); }
  void operator()(const lang::KeyDecl& key, std::vector<double>& member) {
    member = Read(key).NumberList(key.name());
  }
  void operator()(const lang::KeyDecl& key, std::vector<int>& member);
  void operator()(const lang::KeyDecl& key, int& rows, int& cols);
  template <SpelledEnum Enum>
  void operator()(const lang::KeyDecl& key, Enum& member) {
    const std::string& text = Read(key).Symbol(key.name());
    const auto value = EnumFromName<Enum>(text);
    if (!value) ThrowBadEnum(key, text);
    member = *value;
  }

  const std::set<std::string>& keys_read() const { return keys_read_; }

 private:
  const lang::ComponentSpec& Read(const lang::KeyDecl& key) {
    keys_read_.insert(key.name());
    return spec_;
  }
  [[noreturn]] void ThrowBadEnum(const lang::KeyDecl& key, const std::string& text) const;

  const lang::ComponentSpec& spec_;
  std::set<std::string> keys_read_;
};

/// `Config` with every declared key read from `spec`; undeclared fields keep their defaults.
template <typename Config>
Config ReadConfig(const lang::ComponentSpec& spec) {
  Config config;
  SpecReader reader(spec);
  config.Visit(reader);
  return config;
}

}  // namespace srl::runtime::kinds
