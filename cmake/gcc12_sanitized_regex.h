// Included before every file of a sanitizer build with GCC 12: under -fsanitize=address its
// <regex> automaton moves std::function members that GCC then reports as "may be used
// uninitialized" in libstdc++'s own std_function.h (GCC bug 105562, fixed in GCC 13).
// Diagnostics are ignored in the text of these headers only, so the same warnings in our
// own code still show.
#pragma once
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <functional>
#include <regex>
#pragma GCC diagnostic pop
