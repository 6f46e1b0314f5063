// Order statistics of the report's samples (docs/results.md): the median, the nearest-rank
// percentile and the maximum of a list of values, NaN for an empty list (a figure that
// does not exist is printed as "–", never as 0).
#pragma once

#include <vector>

namespace stereodock::report {

/// The median (the mean of the two middle values for an even count); NaN if `v` is empty.
double Median(std::vector<double> v);
/// The nearest-rank percentile: the smallest value with at least a fraction `q` (0 < q ≤ 1)
/// of the values at or below it, i.e. the ⌈q·n⌉-th smallest. q = 0.5 is the lower median.
/// NaN if `v` is empty.
double NearestRank(std::vector<double> v, double q);
/// The largest value; NaN if `v` is empty.
double Max(const std::vector<double>& v);
/// The arithmetic mean; NaN if `v` is empty.
double Mean(const std::vector<double>& v);

}  // namespace stereodock::report
