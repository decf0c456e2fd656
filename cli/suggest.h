// "Did you mean …?" for the mogra command: the nearest of some known words to a typo.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mogra::cli {

// Optimal string alignment distance (edits, with a swap of two neighbours as one edit).
size_t EditDistance(const std::string& a, const std::string& b);

// The candidate nearest to `word`, when it is close enough to be what was meant: at most one edit
// for words of up to four letters, two for longer ones. Ties go to the first candidate. Never
// `word` itself.
std::optional<std::string> Nearest(const std::string& word,
                                   const std::vector<std::string>& candidates);

}  // namespace mogra::cli
