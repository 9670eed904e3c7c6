#pragma once
// Pairing of published roots with computed ones, for validation.
#include <vector>

#include "analysis/poles_zeros.hpp"

namespace antservo::analysis {

struct RootPair {
  Complex reference;
  Complex computed;
  double relative_error;  ///< |computed - reference| / max(|reference|, floor)
};

struct RootMatch {
  std::vector<RootPair> pairs;  ///< one per reference root, in the reference order
  Roots unmatched_computed;     ///< computed roots no reference root was paired with
  int unmatched_reference = 0;  ///< reference roots left over (more references than computed)
  double worst_relative_error() const;
};

/// Pairs each reference root with a distinct computed root, closest pairs first
/// (greedy on the global distance matrix; exact for well-separated roots).
/// `floor` (rad/s) keeps the measure finite for roots at or near s = 0.
RootMatch match_roots(const Roots& reference, const Roots& computed, double floor = 0.0);

}  // namespace antservo::analysis
