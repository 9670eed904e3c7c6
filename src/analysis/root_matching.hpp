#pragma once
// Pairing of published roots with computed ones, for validation.
#include <vector>

#include "analysis/poles_zeros.hpp"

namespace antservo::analysis {

struct RootPair {
  Complex reference;
  Complex computed;
  double relative_error;  ///< |computed - reference| / |reference| (absolute when reference = 0)
};

struct RootMatch {
  std::vector<RootPair> pairs;  ///< one per reference root, in the reference order
  Roots unmatched_computed;     ///< computed roots no reference root was paired with
  int unmatched_reference = 0;  ///< reference roots left over (more references than computed)
  double worst_relative_error() const;
};

/// Pairs each reference root with a distinct computed root, closest pairs first
/// (greedy on the global distance matrix; exact for well-separated roots).
RootMatch match_roots(const Roots& reference, const Roots& computed);

}  // namespace antservo::analysis
