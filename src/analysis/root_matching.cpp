#include "analysis/root_matching.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace antservo::analysis {

double RootMatch::worst_relative_error() const {
  double w = 0.0;
  for (const auto& p : pairs) w = std::max(w, p.relative_error);
  return w;
}

RootMatch match_roots(const Roots& reference, const Roots& computed, double floor) {
  struct Cand { double dist; std::size_t r, c; };
  std::vector<Cand> cands;
  for (std::size_t r = 0; r < reference.size(); ++r)
    for (std::size_t c = 0; c < computed.size(); ++c)
      cands.push_back({std::abs(reference[r] - computed[c]) / std::max({std::abs(reference[r]), floor, 1e-300}), r, c});
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.dist < b.dist; });
  std::vector<int> ref_to(reference.size(), -1);
  std::vector<bool> used(computed.size(), false);
  for (const auto& k : cands) {
    if (ref_to[k.r] >= 0 || used[k.c]) continue;
    ref_to[k.r] = static_cast<int>(k.c);
    used[k.c] = true;
  }
  RootMatch m;
  for (std::size_t r = 0; r < reference.size(); ++r) {
    if (ref_to[r] < 0) {
      ++m.unmatched_reference;
      continue;
    }
    const Complex c = computed[static_cast<std::size_t>(ref_to[r])];
    const double den = std::max(std::abs(reference[r]), floor);
    m.pairs.push_back({reference[r], c, den > 0.0 ? std::abs(c - reference[r]) / den : std::abs(c)});
  }
  for (std::size_t c = 0; c < computed.size(); ++c)
    if (!used[c]) m.unmatched_computed.push_back(computed[c]);
  return m;
}

}  // namespace antservo::analysis
