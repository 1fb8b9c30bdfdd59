#include "runtime/run/spec_reader.h"

#include <stdexcept>

namespace srl::runtime {
namespace {

template <typename Enum, typename Parser>
bool ParseWith(Parser parse, std::string_view text, Enum& out) {
  const auto parsed = parse(text);
  if (parsed) out = *parsed;
  return parsed.has_value();
}

}  // namespace

bool ParseEnumValue(std::string_view text, PendulumStart& out) {
  return ParseWith(ParsePendulumStart, text, out);
}
bool ParseEnumValue(std::string_view text, AngleWrap& out) {
  return ParseWith(ParseAngleWrap, text, out);
}
bool ParseEnumValue(std::string_view text, IntegrationMethod& out) {
  return ParseWith(ParseIntegrationMethod, text, out);
}
bool ParseEnumValue(std::string_view text, CameraRenderer& out) {
  return ParseWith(ParseCameraRenderer, text, out);
}
bool ParseEnumValue(std::string_view text, learn::RepresenterSet& out) {
  return ParseWith(learn::ParseRepresenterSet, text, out);
}
bool ParseEnumValue(std::string_view text, learn::HessianMode& out) {
  return ParseWith(learn::ParseHessianMode, text, out);
}
bool ParseEnumValue(std::string_view text, learn::PolicyFitMethod& out) {
  return ParseWith(learn::ParsePolicyFitMethod, text, out);
}

bool ParseEnumValue(std::string_view text, learn::PolicyTarget& out) {
  return ParseWith(learn::ParsePolicyTarget, text, out);
}
bool ParseEnumValue(std::string_view text, learn::PolicyWeightScale& out) {
  return ParseWith(learn::ParsePolicyWeightScale, text, out);
}
bool ParseEnumValue(std::string_view text, learn::PolicyMeanRange& out) {
  return ParseWith(learn::ParsePolicyMeanRange, text, out);
}
bool ParseEnumValue(std::string_view text, learn::PolicyKind& out) {
  return ParseWith(learn::ParsePolicyKind, text, out);
}
bool ParseEnumValue(std::string_view text, learn::WarmStart& out) {
  return ParseWith(learn::ParseWarmStart, text, out);
}

void SpecReader::operator()(std::string_view key, int& rows, int& cols) {
  const std::vector<int64_t>& dims = Read(key).Dims(key);
  if (dims.size() != 2) {
    throw std::logic_error(std::string(key) + " of " + spec_.name + " must have two extents");
  }
  rows = static_cast<int>(dims[0]);
  cols = static_cast<int>(dims[1]);
}

void SpecReader::ThrowBadEnum(std::string_view key, const std::string& text) const {
  throw std::logic_error("value '" + text + "' of " + std::string(key) + " in " + spec_.keyword +
                         " '" + spec_.name + "' has no run-time meaning");
}

}  // namespace srl::runtime
