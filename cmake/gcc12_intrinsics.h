// Included before every file that uses Eigen when the compiler is GCC 12: its x86 intrinsics
// headers warn on their own code once inlined (`__m512d __Y = __Y;` read as "is used" or "may
// be used uninitialized", GCC bug 105593, fixed in GCC 13; Eigen's dead fixed-size paths'
// unaligned 512-bit loads as "array bounds"). Diagnostics are ignored in the text of these
// headers only, so the same warnings in our own code still show.
#pragma once
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <immintrin.h>
#pragma GCC diagnostic pop
