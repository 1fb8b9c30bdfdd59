#include "runtime/report/svg_canvas.h"

#include <cstdio>

namespace srl::runtime {
namespace {

std::string Hex(Rgb colour) {
  char buffer[8];
  std::snprintf(buffer, sizeof(buffer), "#%02x%02x%02x", colour.r, colour.g, colour.b);
  return buffer;
}

std::string PointList(const std::vector<Point>& points) {
  std::string out;
  for (const Point& p : points) {
    if (!out.empty()) out += ' ';
    out += SvgNumber(p.x) + "," + SvgNumber(p.y);
  }
  return out;
}

const char* AnchorName(TextAnchor anchor) {
  switch (anchor) {
    case TextAnchor::kStart:
      return "start";
    case TextAnchor::kMiddle:
      return "middle";
    case TextAnchor::kEnd:
      return "end";
  }
  return "start";
}

// Length of the well-formed UTF-8 sequence starting at text[at] (a byte >= 0x80), or 0.
size_t Utf8SequenceLength(const std::string& text, size_t at) {
  const unsigned char lead = text[at];
  const size_t length = (lead >= 0xC2 && lead <= 0xDF)   ? 2
                        : (lead >= 0xE0 && lead <= 0xEF) ? 3
                        : (lead >= 0xF0 && lead <= 0xF4) ? 4
                                                         : 0;
  if (length == 0 || at + length > text.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((static_cast<unsigned char>(text[at + k]) & 0xC0) != 0x80) return 0;
  }
  return length;
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = text[i];
    if (c >= 0x80) {
      // Keep well-formed UTF-8 sequences; a stray byte would make the document invalid.
      const size_t length = Utf8SequenceLength(text, i);
      out += length ? text.substr(i, length) : "?";
      i += length ? length - 1 : 0;
      continue;
    }
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += (c < 0x20 && c != '\t') ? ' ' : static_cast<char>(c);  // XML 1.0 chars
    }
  }
  return out;
}

std::string SvgNumber(double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  std::string text = buffer;
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  if (text == "-0") text = "0";
  return text;
}

SvgCanvas::SvgCanvas(double width, double height) : width_(width), height_(height) {}

void SvgCanvas::Line(Point from, Point to, Rgb colour, double width) {
  body_ += "<line x1=\"" + SvgNumber(from.x) + "\" y1=\"" + SvgNumber(from.y) + "\" x2=\"" +
           SvgNumber(to.x) + "\" y2=\"" + SvgNumber(to.y) + "\" stroke=\"" + Hex(colour) +
           "\" stroke-width=\"" + SvgNumber(width) + "\"/>\n";
}

void SvgCanvas::Polyline(const std::vector<Point>& points, Rgb colour, double width) {
  if (points.size() < 2) return;
  body_ += "<polyline points=\"" + PointList(points) + "\" fill=\"none\" stroke=\"" + Hex(colour) +
           "\" stroke-width=\"" + SvgNumber(width) + "\" stroke-linejoin=\"round\"/>\n";
}

void SvgCanvas::FillRect(double x, double y, double width, double height, Rgb colour) {
  body_ += "<rect x=\"" + SvgNumber(x) + "\" y=\"" + SvgNumber(y) + "\" width=\"" +
           SvgNumber(width) + "\" height=\"" + SvgNumber(height) + "\" fill=\"" + Hex(colour) +
           "\"/>\n";
}

void SvgCanvas::StrokeRect(double x, double y, double width, double height, Rgb colour,
                           double line_width) {
  body_ += "<rect x=\"" + SvgNumber(x) + "\" y=\"" + SvgNumber(y) + "\" width=\"" +
           SvgNumber(width) + "\" height=\"" + SvgNumber(height) + "\" fill=\"none\" stroke=\"" +
           Hex(colour) + "\" stroke-width=\"" + SvgNumber(line_width) + "\"/>\n";
}

void SvgCanvas::FillPolygon(const std::vector<Point>& points, Rgb colour, double opacity) {
  if (points.size() < 3) return;
  body_ += "<polygon points=\"" + PointList(points) + "\" fill=\"" + Hex(colour) +
           "\" fill-opacity=\"" + SvgNumber(opacity) + "\" stroke=\"none\"/>\n";
}

void SvgCanvas::FillCircle(Point centre, double radius, Rgb colour) {
  body_ += "<circle cx=\"" + SvgNumber(centre.x) + "\" cy=\"" + SvgNumber(centre.y) + "\" r=\"" +
           SvgNumber(radius) + "\" fill=\"" + Hex(colour) + "\"/>\n";
}

void SvgCanvas::Text(Point at, const std::string& text, const TextStyle& style) {
  std::string element = "<text x=\"" + SvgNumber(at.x) + "\" y=\"" + SvgNumber(at.y) +
                        "\" font-size=\"" + SvgNumber(style.size) + "\" fill=\"" +
                        Hex(style.colour) + "\" text-anchor=\"" + AnchorName(style.anchor) + "\"";
  if (style.bold) element += " font-weight=\"bold\"";
  if (style.vertical) {
    element += " transform=\"rotate(-90 " + SvgNumber(at.x) + " " + SvgNumber(at.y) + ")\"";
  }
  body_ += element + ">" + XmlEscape(text) + "</text>\n";
}

std::string SvgCanvas::Finish() const {
  const std::string w = SvgNumber(width_), h = SvgNumber(height_);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
         w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h +
         "\" font-family=\"Helvetica, Arial, sans-serif\">\n"
         "<rect x=\"0\" y=\"0\" width=\"" +
         w + "\" height=\"" + h + "\" fill=\"#ffffff\"/>\n" + body_ + "</svg>\n";
}

}  // namespace srl::runtime
