// Rate of a sampled signal for the control laws: the finite difference of consecutive
// samples, low-passed (first order, time constant tau). Used for the sway loop's damping
// (d e_y / dt) and the docking search's bearing rate.
#pragma once

namespace stereodock::control {

class RateFilter {
 public:
  /// tau_s > 0: low-pass time constant (the discrete gain per sample is min(1, dt / tau));
  /// max_gap_s: a sample further than this from the previous one (a lost marker, dropped
  /// frames) restarts the estimate at rate 0 instead of differencing across the gap.
  explicit RateFilter(double tau_s = 0.1, double max_gap_s = 0.2);

  /// Adds the sample x at time t_s (s) and returns the rate (unit of x per s). A non-finite
  /// x, or a time that does not advance, is ignored (the rate is unchanged).
  double Update(double t_s, double x);
  /// Forgets every sample.
  void Reset();

  double rate() const { return rate_; }
  /// True once two samples within max_gap_s have been differenced since the last restart.
  bool has_rate() const { return has_rate_; }
  /// The last sample (0 before any).
  double last_value() const { return last_x_; }

 private:
  double tau_s_, max_gap_s_;
  double last_t_s_ = 0.0, last_x_ = 0.0, rate_ = 0.0;
  bool has_sample_ = false, has_rate_ = false;
};

}  // namespace stereodock::control
