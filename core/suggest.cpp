// Edit distance and "did you mean" suggestions; see suggest.h.
#include "core/suggest.h"

#include <algorithm>

namespace blanch {

size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    size_t best_d = 0;
    for (const std::string& c : candidates) {
        size_t d = edit_distance(word, c);
        if (best.empty() || d < best_d) best = c, best_d = d;
    }
    // Leading dashes are not letters of the word: "--sp" is 2 letters long, not 4.
    size_t letters = word.size() - std::min(word.find_first_not_of('-'), word.size());
    if (best.empty() || best_d > 2 || 2 * best_d > letters) return "";
    return best;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
    std::string m = closest_match(word, candidates);
    return m.empty() ? "" : " (did you mean '" + m + "'?)";
}

}  // namespace blanch
