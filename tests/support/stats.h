// Small statistics for the benchmarks.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace placewise::testing {

// The p-quantile (0 ≤ p ≤ 1) of `values`, interpolated between neighbours; 0 for none.
inline double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = p * static_cast<double>(values.size() - 1);
  const std::size_t low = static_cast<std::size_t>(rank);
  const std::size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (rank - static_cast<double>(low)) * (values[high] - values[low]);
}

}  // namespace placewise::testing
