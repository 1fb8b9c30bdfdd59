// Edit distance and "did you mean" suggestions for misspelled keys, kinds, units and names.
// Uses the optimal-string-alignment distance, so a swap of two letters costs one edit.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace srl::lang {

/// Insertions, deletions, substitutions and adjacent transpositions turning `a` into `b`.
int EditDistance(std::string_view a, std::string_view b);

/// The candidate closest to `word`, if it is close enough to be a plausible typo: at most
/// max(1, min(3, (size + 1) / 3)) edits for a word of `size` characters. Ties go to the
/// earlier candidate; an exact match is never suggested.
std::optional<std::string> ClosestMatch(std::string_view word,
                                        const std::vector<std::string>& candidates);

}  // namespace srl::lang
