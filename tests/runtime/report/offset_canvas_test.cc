#include "runtime/report/offset_canvas.h"

#include <gtest/gtest.h>

#include "runtime/report/svg_canvas.h"

namespace srl::runtime {
namespace {

// The same drawing made directly at the offset and through the adapter gives the same SVG.
TEST(OffsetCanvasTest, MovesEveryShapeByTheOffset) {
  SvgCanvas direct(200, 200), shifted(200, 200);
  OffsetCanvas placed(shifted, 10, 100);
  const Rgb ink{34, 34, 34};
  direct.Line({11, 102}, {13, 104}, ink, 1);
  placed.Line({1, 2}, {3, 4}, ink, 1);
  direct.Polyline({{10, 100}, {15, 105}, {20, 100}}, ink, 1.6);
  placed.Polyline({{0, 0}, {5, 5}, {10, 0}}, ink, 1.6);
  direct.FillRect(12, 103, 5, 6, ink);
  placed.FillRect(2, 3, 5, 6, ink);
  direct.StrokeRect(12, 103, 5, 6, ink, 0.9);
  placed.StrokeRect(2, 3, 5, 6, ink, 0.9);
  direct.FillPolygon({{10, 100}, {20, 100}, {15, 110}}, ink, 0.5);
  placed.FillPolygon({{0, 0}, {10, 0}, {5, 10}}, ink, 0.5);
  direct.FillCircle({15, 105}, 2.6, ink);
  placed.FillCircle({5, 5}, 2.6, ink);
  const TextStyle vertical{11, ink, TextAnchor::kMiddle, false, true};
  direct.Text({18, 150}, "eta", vertical);
  placed.Text({8, 50}, "eta", vertical);
  EXPECT_EQ(shifted.Finish(), direct.Finish());
}

}  // namespace
}  // namespace srl::runtime
