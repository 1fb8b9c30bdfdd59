#include <sstream>

#include "runtime/graph/component_graph.h"

namespace srl::runtime {
namespace {

// Record labels treat these characters as structure; block names are identifiers, but
// types and run names are escaped all the same.
std::string EscapeRecord(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::string_view("{}|<>\"\\").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string PortList(const std::vector<Port>& ports, const char* prefix) {
  std::string out;
  for (size_t i = 0; i < ports.size(); ++i) {
    if (i) out += "|";
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on long operator+ chains.
    out.append("<").append(prefix).append(ports[i].name).append("> ").append(ports[i].name);
    out.append(" (").append(std::to_string(ports[i].size)).append(")");
  }
  return out;
}

}  // namespace

std::string GraphToDot(const ComponentGraph& graph) {
  std::ostringstream out;
  out << "digraph \"" << EscapeRecord(graph.run_name) << "\" {\n"
      << "  rankdir=LR;\n"
      << "  node [shape=record, fontname=\"Helvetica\", fontsize=10];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const GraphNode& node = graph.nodes[i];
    std::string title = node.keyword;
    if (node.name != node.keyword) title += " " + node.name;
    if (!node.type.empty() && node.type != node.name) title += " : " + node.type;
    out << "  n" << i << " [label=\"{";
    if (!node.inputs.empty()) out << "{" << PortList(node.inputs, "in_") << "}|";
    out << EscapeRecord(title);
    if (!node.outputs.empty()) out << "|{" << PortList(node.outputs, "out_") << "}";
    out << "}\"];\n";
  }
  for (const GraphEdge& edge : graph.edges) {
    out << "  n" << edge.from << ":out_" << edge.from_port << " -> n" << edge.to << ":in_"
        << edge.to_port << " [label=\"" << edge.size << "\"];\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace srl::runtime
