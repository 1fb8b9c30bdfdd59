// A figure written twice from one drawing function: <stem>.svg and <stem>.png, atomically.
#pragma once

#include <functional>
#include <string>

#include "runtime/report/canvas.h"

namespace srl::runtime {

/// Calls `draw` on an SVG canvas and on a PNG canvas (`png_scale` pixels per logical unit),
/// both `width` x `height` logical units, and writes <stem>.svg and <stem>.png.
/// @throws std::runtime_error on I/O failure.
void WriteSvgAndPng(double width, double height, double png_scale,
                    const std::function<void(Canvas&)>& draw, const std::string& stem);

}  // namespace srl::runtime
