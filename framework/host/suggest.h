// "Did you mean" for unknown names: the closest candidates by edit distance.
#ifndef SRL_HOST_SUGGEST_H_
#define SRL_HOST_SUGGEST_H_

#include <string>
#include <string_view>
#include <vector>

namespace srl::host {

// Levenshtein distance between two strings.
int EditDistance(std::string_view a, std::string_view b);

// " (did you mean 'x'?)" for the closest candidates within a small distance (all of them
// on a tie, alphabetically), else
// " (known: a, b, c)"; empty when there are no candidates.
std::string SuggestName(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace srl::host

#endif  // SRL_HOST_SUGGEST_H_
