#include "runtime/kinds/catalog.h"

#include <stdexcept>

#include "runtime/kinds/kind_tables.h"

namespace srl::runtime {
namespace {

std::vector<KindEntry> BuildCatalog() {
  std::vector<KindEntry> entries;
  kinds::AddWorldKinds(entries);
  kinds::AddSensorKinds(entries);
  kinds::AddEncoderKinds(entries);
  kinds::AddLearnerKinds(entries);
  return entries;
}

std::vector<KindEntry>& MutableCatalog() {
  static std::vector<KindEntry> catalog = BuildCatalog();
  return catalog;
}

}  // namespace

lang::BlockSchema KindEntry::Schema() const {
  lang::BlockSchema schema{keyword, type, fields, doc};
  schema.ordered = ordered;
  return schema;
}

const std::vector<KindEntry>& Catalog() { return MutableCatalog(); }

const KindEntry* FindKind(const std::string& keyword, const std::string& type) {
  for (const KindEntry& entry : Catalog())
    if (entry.keyword == keyword && entry.type == type) return &entry;
  return nullptr;
}

const KindEntry& KindOf(const lang::ComponentSpec& block) {
  const KindEntry* entry = FindKind(block.keyword, block.type);
  if (entry == nullptr) {
    throw std::logic_error("no component kind '" + block.keyword + " " + block.type +
                           "' in the catalog (block '" + block.name + "')");
  }
  return *entry;
}

void InstallComponentKinds() {
  std::vector<lang::BlockSchema> schemas;
  for (const KindEntry& entry : Catalog()) schemas.push_back(entry.Schema());
  lang::InstallComponentSchemas(std::move(schemas));
}

void AddKind(KindEntry entry) {
  std::vector<KindEntry>& catalog = MutableCatalog();
  // After the last entry of its keyword, so documentation order keeps keywords together.
  auto at = catalog.end();
  for (auto it = catalog.begin(); it != catalog.end(); ++it)
    if (it->keyword == entry.keyword) at = it + 1;
  catalog.insert(at, std::move(entry));
  InstallComponentKinds();
}

void RemoveKind(const std::string& keyword, const std::string& type) {
  std::vector<KindEntry>& catalog = MutableCatalog();
  std::erase_if(catalog,
                [&](const KindEntry& e) { return e.keyword == keyword && e.type == type; });
  InstallComponentKinds();
}

lang::FieldSchema ReferenceKey(std::string name, std::string doc,
                               std::vector<std::string> targets) {
  lang::FieldSchema field;
  field.name = std::move(name);
  field.doc = std::move(doc);
  field.type = lang::ValueType::kReference;
  field.reference_targets = std::move(targets);
  return field;
}

}  // namespace srl::runtime
