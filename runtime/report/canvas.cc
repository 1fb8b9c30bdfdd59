#include "runtime/report/canvas.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "runtime/report/png_canvas.h"

namespace srl::runtime {
namespace {

// Advance widths of Helvetica for ASCII 32..126, in 1/1000 em: the font SVG viewers most
// often substitute for "sans-serif" has nearly the same metrics (Arial, Liberation Sans).
// clang-format off
constexpr std::array<int, 95> kHelveticaWidths = {
    278, 278, 355, 556, 556, 889, 667, 191, 333, 333, 389, 584, 278, 333, 278, 278,   // ' '../
    556, 556, 556, 556, 556, 556, 556, 556, 556, 556, 278, 278, 584, 584, 584, 556,   // 0..?
    1015, 667, 667, 722, 722, 667, 611, 778, 722, 278, 500, 667, 556, 833, 722, 778,  // @..O
    667, 778, 722, 667, 611, 722, 667, 944, 667, 667, 611, 278, 278, 278, 469, 556,   // P.._
    333, 556, 556, 500, 556, 556, 278, 556, 556, 222, 222, 500, 222, 833, 556, 556,   // `..o
    556, 556, 333, 500, 278, 556, 500, 722, 500, 500, 500, 334, 260, 334, 584};       // p..~
// clang-format on

double SansSerifWidth(const std::string& text, double size) {
  int thousandths = 0;
  for (unsigned char c : text) {
    if (c >= 32 && c < 127) {
      thousandths += kHelveticaWidths[c - 32];
    } else if ((c & 0xC0) != 0x80 && c >= 0x80) {  // first byte of a UTF-8 sequence
      thousandths += 556;
    }
  }
  return thousandths * size / 1000.0;
}

}  // namespace

double TextWidth(const std::string& text, double size) {
  return std::max(SansSerifWidth(text, size), RasterTextWidth(text, size));
}

const std::vector<Rgb>& SeriesPalette() {
  // Okabe & Ito (2008): blue, vermillion, bluish green, reddish purple, orange, sky blue,
  // black, yellow.
  static const std::vector<Rgb> palette = {{0, 114, 178},   {213, 94, 0},  {0, 158, 115},
                                           {204, 121, 167}, {230, 159, 0}, {86, 180, 233},
                                           {0, 0, 0},       {240, 228, 66}};
  return palette;
}

namespace {

// Linear interpolation between evenly spaced colour stops, t in [0, 1].
template <size_t N>
Rgb Interpolate(const std::array<Rgb, N>& stops, double t) {
  const double position = t * (N - 1);
  const size_t low = std::min(static_cast<size_t>(position), N - 2);
  const double f = position - low;
  auto mix = [f](uint8_t a, uint8_t b) {
    return static_cast<uint8_t>(std::lround(a + f * (static_cast<double>(b) - a)));
  };
  const Rgb& a = stops[low];
  const Rgb& b = stops[low + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

}  // namespace

Rgb Viridis(double t) {
  // Viridis sampled at nine evenly spaced points, linearly interpolated between them.
  static constexpr std::array<Rgb, 9> kStops = {
      Rgb{68, 1, 84},    Rgb{71, 45, 123}, Rgb{59, 82, 139},  Rgb{44, 114, 142}, Rgb{33, 145, 140},
      Rgb{40, 174, 128}, Rgb{94, 201, 98}, Rgb{173, 220, 48}, Rgb{253, 231, 37}};
  if (!(t > 0)) t = 0;  // NaN too
  if (t > 1) t = 1;
  return Interpolate(kStops, t);
}

Rgb CyclicColour(double t) {
  // Hand-made after matplotlib's "twilight" idea: a loop from dark through blue to light and
  // back through red, RGB stops every eighth of a turn, linearly interpolated. The light
  // stop is a grey, not white, so that points stay visible on the white panel.
  static constexpr std::array<Rgb, 9> kStops = {
      Rgb{47, 30, 62},    Rgb{58, 72, 140},   Rgb{70, 120, 190},
      Rgb{130, 165, 205}, Rgb{195, 190, 200}, Rgb{215, 150, 125},
      Rgb{195, 95, 70},   Rgb{125, 45, 62},   Rgb{47, 30, 62}};
  if (!std::isfinite(t)) t = 0;
  t -= std::floor(t);
  return Interpolate(kStops, t);
}

}  // namespace srl::runtime
