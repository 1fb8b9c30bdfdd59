// A small well-formedness check for the SVG the figures write: balanced, properly nested
// tags, quoted attributes and only the five XML entities.
#pragma once

#include <string>
#include <vector>

namespace srl::runtime::testing {

/// Empty when `xml` is well-formed (in the subset the figures use), else what is wrong.
inline std::string XmlProblem(const std::string& xml) {
  std::vector<std::string> open;
  size_t i = 0;
  auto entity_ok = [&](size_t at) {
    for (const char* entity : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"}) {
      if (xml.compare(at, std::string(entity).size(), entity) == 0) return true;
    }
    return false;
  };
  while (i < xml.size()) {
    if (xml[i] == '&' && !entity_ok(i)) return "bare & at " + std::to_string(i);
    if (xml[i] == '>') return "bare > at " + std::to_string(i);
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    size_t end = i + 1;
    bool in_quotes = false;
    while (end < xml.size() && (in_quotes || xml[end] != '>')) {
      if (xml[end] == '"') in_quotes = !in_quotes;
      if (xml[end] == '<') return "< inside a tag at " + std::to_string(end);
      if (in_quotes && xml[end] == '&' && !entity_ok(end)) return "bare & in an attribute";
      ++end;
    }
    if (end >= xml.size()) return "unterminated tag at " + std::to_string(i);
    const std::string tag = xml.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.front() == '?') continue;  // the XML declaration
    const bool closing = tag.front() == '/';
    const bool self_closing = tag.back() == '/';
    const size_t name_end = tag.find_first_of(" /", closing ? 1 : 0);
    const std::string name =
        tag.substr(closing ? 1 : 0, name_end == std::string::npos ? std::string::npos
                                                                  : name_end - (closing ? 1 : 0));
    if (closing) {
      if (open.empty() || open.back() != name) return "unbalanced </" + name + ">";
      open.pop_back();
    } else if (!self_closing) {
      open.push_back(name);
    }
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

}  // namespace srl::runtime::testing
