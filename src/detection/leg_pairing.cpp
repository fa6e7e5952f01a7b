#include "detection/leg_pairing.h"

#include <algorithm>

namespace laflector::detection {

std::vector<std::pair<std::size_t, std::size_t>> pairClosest(const std::vector<Eigen::Vector2d>& centres, double max_m,
                                                             std::vector<bool>& used) {
  struct Pair {
    double d;
    std::size_t a, b;
  };
  std::vector<Pair> pairs;
  for (std::size_t a = 0; a < centres.size(); ++a) {
    for (std::size_t b = a + 1; b < centres.size(); ++b) {
      const double d = (centres[a] - centres[b]).norm();
      if (d <= max_m) pairs.push_back({d, a, b});
    }
  }
  // Stable: equal distances keep index order, as the heuristic always did.
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.d < y.d; });
  used.assign(centres.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const Pair& p : pairs) {
    if (used[p.a] || used[p.b]) continue;
    used[p.a] = used[p.b] = true;
    out.emplace_back(p.a, p.b);
  }
  return out;
}

}  // namespace laflector::detection
