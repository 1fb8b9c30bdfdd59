// StrCat: concatenation by appending (avoids g++ 12's false -Wrestrict on "literal" + string).
#pragma once

#include <string>
#include <string_view>

namespace srl::lang {

template <typename... Parts>
std::string StrCat(const Parts&... parts) {
  std::string text;
  (text.append(std::string_view(parts)), ...);
  return text;
}

}  // namespace srl::lang
