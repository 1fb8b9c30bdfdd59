#include "runtime/kinds/field_visitors.h"

namespace srl::runtime::kinds {

lang::FieldSchema& SchemaCollector::Add(const lang::KeyDecl& key, lang::ValueType type,
                                        lang::FieldValue::Storage value) {
  lang::FieldSchema field = key.partial_schema();
  field.type = type;
  lang::FieldValue v;
  v.type = type;
  v.value = std::move(value);
  v.defaulted = true;
  field.default_value = std::move(v);
  fields_.push_back(std::move(field));
  return fields_.back();
}

void SpecReader::operator()(const lang::KeyDecl& key, std::vector<int>& member) {
  member.clear();
  for (int64_t value : Read(key).IntegerList(key.name())) member.push_back(static_cast<int>(value));
}

void SpecReader::operator()(const lang::KeyDecl& key, int& rows, int& cols) {
  const std::vector<int64_t>& dims = Read(key).Dims(key.name());
  if (dims.size() != 2) {
    throw std::logic_error(key.name() + " of " + spec_.name + " must have two extents");
  }
  rows = static_cast<int>(dims[0]);
  cols = static_cast<int>(dims[1]);
}

void SpecReader::ThrowBadEnum(const lang::KeyDecl& key, const std::string& text) const {
  throw std::logic_error("value '" + text + "' of " + key.name() + " in " + spec_.keyword + " '" +
                         spec_.name + "' has no run-time meaning");
}

}  // namespace srl::runtime::kinds
