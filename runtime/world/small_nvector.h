// Lean kernels for SUNDIALS serial vectors of a few elements (the pendulum's 2): the library's
// versions cost more in dispatch and special-casing than in arithmetic at that size.
#pragma once

#include <sundials/sundials_nvector.h>

namespace srl::runtime {

/// Replaces the hot operations of a serial N_Vector (and of every vector later cloned from it,
/// since clones copy the operation table) by plain loops that round exactly like the
/// library's: an integration gives bit-identical results with or without them.
/// @throws std::invalid_argument if `vector` is not a serial N_Vector.
void UseLeanSerialKernels(N_Vector vector);

}  // namespace srl::runtime
