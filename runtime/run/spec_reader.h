// Fills a component's config struct from its checked block through the struct's Visit list,
// so that the language's schema and the C++ defaults meet in one place per component.
#pragma once

#include <set>
#include <string>
#include <string_view>
#include <type_traits>

#include "lang/graph_spec.h"
#include "runtime/learn/npreps.h"
#include "runtime/sense/camera_config.h"
#include "runtime/world/pendulum_config.h"

namespace srl::runtime {

// Enum values by their language spelling; one overload per enum a config uses.
bool ParseEnumValue(std::string_view text, PendulumStart& out);
bool ParseEnumValue(std::string_view text, AngleWrap& out);
bool ParseEnumValue(std::string_view text, IntegrationMethod& out);
bool ParseEnumValue(std::string_view text, CameraRenderer& out);
bool ParseEnumValue(std::string_view text, learn::RepresenterSet& out);
bool ParseEnumValue(std::string_view text, learn::HessianMode& out);
bool ParseEnumValue(std::string_view text, learn::PolicyFitMethod& out);
bool ParseEnumValue(std::string_view text, learn::PolicyTarget& out);
bool ParseEnumValue(std::string_view text, learn::PolicyWeightScale& out);
bool ParseEnumValue(std::string_view text, learn::PolicyMeanRange& out);
bool ParseEnumValue(std::string_view text, learn::PolicyKind& out);
bool ParseEnumValue(std::string_view text, learn::WarmStart& out);

/// Visitor for `Config::Visit`: reads each visited key from the spec. Remembers the keys it
/// read, so tests can compare them with the schema.
/// @throws std::logic_error when a key is missing or has another type (a schema bug).
class SpecReader {
 public:
  explicit SpecReader(const lang::ComponentSpec& spec) : spec_(spec) {}

  void operator()(std::string_view key, double& field) { field = Read(key).Number(key); }
  void operator()(std::string_view key, int& field) {
    field = static_cast<int>(Read(key).Integer(key));
  }
  void operator()(std::string_view key, bool& field) { field = Read(key).Bool(key); }
  void operator()(std::string_view key, int& rows, int& cols);
  template <typename Enum>
    requires std::is_enum_v<Enum>
  void operator()(std::string_view key, Enum& field) {
    const std::string& text = Read(key).Symbol(key);
    if (!ParseEnumValue(text, field)) ThrowBadEnum(key, text);
  }

  const std::set<std::string>& keys_read() const { return keys_read_; }

 private:
  const lang::ComponentSpec& Read(std::string_view key) {
    keys_read_.insert(std::string(key));
    return spec_;
  }
  [[noreturn]] void ThrowBadEnum(std::string_view key, const std::string& text) const;

  const lang::ComponentSpec& spec_;
  std::set<std::string> keys_read_;
};

/// Reads `Config` from `spec` through Config::Visit.
template <typename Config>
Config ReadConfig(const lang::ComponentSpec& spec) {
  Config config;
  SpecReader reader(spec);
  config.Visit(reader);
  return config;
}

}  // namespace srl::runtime
