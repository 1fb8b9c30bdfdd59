#include "lang/ast.h"

namespace srl::lang::ast {

std::string Unit::ToString() const {
  std::string out;
  for (size_t i = 0; i < factors.size(); ++i) {
    const Factor& factor = factors[i];
    if (i > 0) out += factor.op;
    out += factor.name.text;
    if (factor.exponent != 1) {
      out += '^';
      out += std::to_string(factor.exponent);
    }
  }
  return out;
}

SourceRange Value::range() const {
  return std::visit([](const auto& alternative) { return alternative.range; }, node);
}

std::string Entry::DottedPath() const {
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    if (i > 0) out += '.';
    out += path[i].text;
  }
  return out;
}

}  // namespace srl::lang::ast
