// Low-passed finite-difference rate.
#include "stereodock/control/rate_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stereodock::control {

RateFilter::RateFilter(double tau_s, double max_gap_s) : tau_s_(tau_s), max_gap_s_(max_gap_s) {
  if (!(tau_s > 0.0 && std::isfinite(tau_s)) || !(max_gap_s > 0.0 && std::isfinite(max_gap_s)))
    throw std::invalid_argument("RateFilter: tau_s and max_gap_s must be finite and > 0");
}

double RateFilter::Update(double t_s, double x) {
  if (!std::isfinite(x) || !std::isfinite(t_s)) return rate_;
  const double gap = t_s - last_t_s_;
  if (has_sample_ && !(gap > 1e-9)) return rate_;
  if (has_sample_ && gap <= max_gap_s_) {
    const double a = std::min(1.0, gap / tau_s_);
    rate_ += a * ((x - last_x_) / gap - rate_);
    has_rate_ = true;
  } else {
    rate_ = 0.0;
    has_rate_ = false;
  }
  last_t_s_ = t_s;
  last_x_ = x;
  has_sample_ = true;
  return rate_;
}

void RateFilter::Reset() {
  last_t_s_ = last_x_ = rate_ = 0.0;
  has_sample_ = has_rate_ = false;
}

}  // namespace stereodock::control
