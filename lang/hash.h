// The 64-bit hashes srl keys everything with: configuration hashes, checksums of files and
// the seeds of random streams. One definition, shared by the language and the runtime.
#pragma once

#include <cstdint>
#include <string_view>

namespace srl::lang {

/// FNV-1a, 64 bit, of the bytes of `text`.
uint64_t Fnv1a64(std::string_view text);
/// One SplitMix64 output for state `x`: a good mixer of nearby integers.
uint64_t SplitMix64(uint64_t x);

}  // namespace srl::lang
