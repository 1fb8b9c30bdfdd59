// The catalog's entries, by keyword: each file adds the kinds of one keyword.
#pragma once

#include <vector>

#include "runtime/kinds/catalog.h"
#include "runtime/kinds/field_visitors.h"

namespace srl::runtime::kinds {

void AddWorldKinds(std::vector<KindEntry>& entries);
void AddSensorKinds(std::vector<KindEntry>& entries);
void AddEncoderKinds(std::vector<KindEntry>& entries);
void AddLearnerKinds(std::vector<KindEntry>& entries);

/// `references` then the keys of `Config`.
template <typename Config>
std::vector<lang::FieldSchema> KeysOf(std::vector<lang::FieldSchema> references) {
  std::vector<lang::FieldSchema> fields = std::move(references);
  for (lang::FieldSchema& field : FieldsOf<Config>()) fields.push_back(std::move(field));
  return fields;
}

/// @throws std::invalid_argument naming the block when `problems` is not empty.
void ThrowIfInvalid(const lang::ComponentSpec& block, const std::vector<std::string>& problems);

}  // namespace srl::runtime::kinds
