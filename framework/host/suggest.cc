#include "suggest.h"

#include <algorithm>
#include <cstdint>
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
  const int tolerance = std::max<int>(2, static_cast<int>(name.size()) / 3);
  int best_distance = INT32_MAX;
  for (const std::string& c : candidates) {
    // the distance is at least the difference in length: a name of megabytes is compared with none
    const size_t longer = std::max(name.size(), c.size()), shorter = std::min(name.size(), c.size());
    if (longer - shorter <= static_cast<size_t>(tolerance))
      best_distance = std::min(best_distance, EditDistance(name, c));
  }
  if (best_distance <= tolerance) {
    // every candidate at the closest distance, alphabetically: 'a', 'b' or 'c'
    std::vector<std::string> closest;
    for (const std::string& c : candidates) {
      if (EditDistance(name, c) == best_distance) closest.push_back(c);
    }
    std::sort(closest.begin(), closest.end());
    std::string list;
    for (size_t i = 0; i < closest.size(); ++i) {
      list += (i == 0 ? "" : i + 1 == closest.size() ? " or " : ", ") + ("'" + closest[i] + "'");
    }
    return " (did you mean " + list + "?)";
  }
  std::string known;
  for (const std::string& c : candidates) known += (known.empty() ? "" : ", ") + c;
  return " (known: " + known + ")";
}

}  // namespace srl::host
