// Median, nearest-rank percentile, maximum and mean of the report's samples.
#include "stereodock/report/order_statistics.h"

#include <algorithm>
#include <cmath>

namespace stereodock::report {

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double NearestRank(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  // The small slack keeps q·n that is whole in exact arithmetic (0.95 · 20) from rounding up.
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size()) - 1e-9);
  const std::size_t k = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(k, v.size() - 1)];
}

double Max(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

double Mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace stereodock::report
