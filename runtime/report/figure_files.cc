#include "runtime/report/figure_files.h"

#include "runtime/core/atomic_file.h"
#include "runtime/report/png_canvas.h"
#include "runtime/report/svg_canvas.h"

namespace srl::runtime {

void WriteSvgAndPng(double width, double height, double png_scale,
                    const std::function<void(Canvas&)>& draw, const std::string& stem) {
  SvgCanvas svg(width, height);
  draw(svg);
  PngCanvas png(width, height, png_scale);
  draw(png);
  WriteFileAtomically(stem + ".svg", svg.Finish());
  WriteFileAtomically(stem + ".png", png.EncodePng());
}

}  // namespace srl::runtime
