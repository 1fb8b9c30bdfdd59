#include "runtime/report/svg_canvas.h"

#include <gtest/gtest.h>

#include "tests/runtime/report/xml_check.h"

namespace srl::runtime {
namespace {

TEST(SvgCanvasTest, NumbersHaveFixedShortForms) {
  EXPECT_EQ(SvgNumber(12.5), "12.5");
  EXPECT_EQ(SvgNumber(3.0), "3");
  EXPECT_EQ(SvgNumber(-0.001), "0");
  EXPECT_EQ(SvgNumber(1.0 / 3.0), "0.33");
  EXPECT_EQ(SvgNumber(-7.255), "-7.25");  // binary -7.25499..., printf rounding
}

TEST(SvgCanvasTest, EscapesTheFiveXmlCharacters) {
  EXPECT_EQ(XmlEscape("a & b <c> \"d\" 'e'"), "a &amp; b &lt;c&gt; &quot;d&quot; &apos;e&apos;");
}

TEST(SvgCanvasTest, KeepsUtf8AndReplacesWhatXmlCannotHold) {
  EXPECT_EQ(XmlEscape("\u00b1 \u03b8"), "\u00b1 \u03b8");
  EXPECT_EQ(XmlEscape("a\x01"
                      "b\nc\td"),
            "a b c\td");
  EXPECT_EQ(XmlEscape("x\xff\xc3y\xe2\x82"), "x??y??");
}

TEST(SvgCanvasTest, DocumentIsWellFormedAndGolden) {
  SvgCanvas canvas(100, 50);
  canvas.Line({0, 0}, {10.126, 5}, {0, 114, 178}, 1.5);
  canvas.Text({5, 20}, "x < 1 & y", {10, {0, 0, 0}, TextAnchor::kEnd, true, true});
  const std::string svg = canvas.Finish();
  EXPECT_EQ(svg,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"100\" "
            "height=\"50\" viewBox=\"0 0 100 50\" font-family=\"Helvetica, Arial, sans-serif\">\n"
            "<rect x=\"0\" y=\"0\" width=\"100\" height=\"50\" fill=\"#ffffff\"/>\n"
            "<line x1=\"0\" y1=\"0\" x2=\"10.13\" y2=\"5\" stroke=\"#0072b2\" "
            "stroke-width=\"1.5\"/>\n"
            "<text x=\"5\" y=\"20\" font-size=\"10\" fill=\"#000000\" text-anchor=\"end\" "
            "font-weight=\"bold\" transform=\"rotate(-90 5 20)\">x &lt; 1 &amp; y</text>\n"
            "</svg>\n");
  EXPECT_EQ(testing::XmlProblem(svg), "");
}

TEST(SvgCanvasTest, CheckerCatchesMalformedDocuments) {
  EXPECT_NE(testing::XmlProblem("<svg><g></svg>"), "");
  EXPECT_NE(testing::XmlProblem("<svg><text>a & b</text></svg>"), "");
  EXPECT_NE(testing::XmlProblem("<svg>"), "");
  EXPECT_EQ(testing::XmlProblem("<svg><g/><text>a &amp; b</text></svg>"), "");
}

}  // namespace
}  // namespace srl::runtime
