#include "headway/core/association.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace headway::core {

std::vector<std::pair<std::size_t, std::size_t>> AssociateStamps(const std::vector<double>& a,
                                                                 const std::vector<double>& b,
                                                                 double offset,
                                                                 double max_difference) {
  // Candidates (difference, t_a, t_b) sorted as associate.py sorts its tuples; the search window
  // is wider than max_difference so that the exact test below alone decides, as in Python.
  std::vector<std::size_t> order_b(b.size());
  for (std::size_t j = 0; j < b.size(); ++j) order_b[j] = j;
  std::sort(order_b.begin(), order_b.end(),
            [&](std::size_t x, std::size_t y) { return b[x] + offset < b[y] + offset; });
  std::vector<std::tuple<double, double, double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto lo = std::lower_bound(order_b.begin(), order_b.end(), a[i] - 2.0 * max_difference,
                               [&](std::size_t j, double t) { return b[j] + offset < t; });
    for (auto it = lo; it != order_b.end() && b[*it] + offset <= a[i] + 2.0 * max_difference;
         ++it) {
      const double diff = std::abs(a[i] - (b[*it] + offset));
      if (diff < max_difference) candidates.emplace_back(diff, a[i], b[*it], i, *it);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> used_a(a.size(), false), used_b(b.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& [diff, ta, tb, i, j] : candidates) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = true;
    matches.emplace_back(i, j);
  }
  std::sort(matches.begin(), matches.end(), [&](const auto& x, const auto& y) {
    return std::tie(a[x.first], b[x.second]) < std::tie(a[y.first], b[y.second]);
  });
  return matches;
}

}  // namespace headway::core
