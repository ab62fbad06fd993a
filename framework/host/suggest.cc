#include "suggest.h"

#include <algorithm>
#include <numeric>

namespace srl::host {

int EditDistance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string SuggestName(std::string_view name, const std::vector<std::string>& candidates) {
  if (candidates.empty()) return "";
  const std::string* best = nullptr;
  int best_distance = 0;
  for (const std::string& c : candidates) {
    const int d = EditDistance(name, c);
    if (best == nullptr || d < best_distance) best = &c, best_distance = d;
  }
  const int tolerance = std::max<int>(2, static_cast<int>(name.size()) / 3);
  if (best_distance <= tolerance) return " (did you mean '" + *best + "'?)";
  std::string known;
  for (const std::string& c : candidates) known += (known.empty() ? "" : ", ") + c;
  return " (known: " + known + ")";
}

}  // namespace srl::host
