// "Did you mean": the closest of a set of known words (commands, option names) to a mistyped
// one by edit distance, for error messages (command and option names, job keys).
#pragma once
#include <string>
#include <vector>

namespace blanch {

/// Levenshtein distance (insertions, deletions, substitutions of single characters).
size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate nearest to `word` if it is close enough to be a plausible typo (at most 2
/// edits, and at most half of the word's letters), else "".
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

/// " (did you mean 'X'?)" for closest_match, or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace blanch
