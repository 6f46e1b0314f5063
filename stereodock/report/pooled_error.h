// The estimation error of one experiment pooled over the frames of all its runs
// (docs/results.md): |p_est − p_true| over every frame that reported a pose, its median,
// p95 and maximum, per axis too, and the miss rate, the fraction of the frames the
// estimator looked at that reported none. Pooling frames, not per-run figures, gives a
// long run and a short one the weight of their frames, and keeps a bad frame of any run
// in the p95 and the maximum.
#pragma once

#include <array>
#include <vector>

#include "stereodock/sim/telemetry.h"

namespace stereodock::report {

/// The frames of one run that count, and the errors of those with a pose.
///
/// The window is every control period whose state (after its update) is servoing, docking
/// or docked — the states that act on the poses, entered only after the first detection —
/// and whose frame reached the estimator (frame guard verdict `fresh`; a dropped, frozen,
/// black or stale frame, or one skipped by a busy estimator, is the camera's or the
/// scheduler's miss, not the estimator's). A frame in the window with `detected` and a
/// finite estimate reported a pose; any other is a miss.
struct EstimationSamples {
  int frames = 0;                       ///< periods in the window
  int missed = 0;                       ///< of those, without a pose
  std::vector<double> position_m;       ///< per frame with a pose: |p_est − p_true| (3-D, in H), m
  std::array<std::vector<double>, 4> abs_axis_error;  ///< |x|, |y|, |z| in H (m), |yaw| (rad)
};

/// The samples of one run's telemetry (rows in time order).
EstimationSamples CollectEstimationSamples(const std::vector<sim::TelemetryRow>& rows);

struct ErrorStats {
  double median = 0.0, p95 = 0.0, max = 0.0;  ///< NaN when there is no sample
};

/// The pooled figures of one experiment (any number of runs).
struct PooledEstimationError {
  int runs = 0;
  int frames = 0;            ///< periods in the windows of all runs
  int with_pose = 0;         ///< of those, with a pose (the samples of the statistics below)
  int missed = 0;            ///< frames − with_pose
  double miss_rate = 0.0;    ///< missed / frames; NaN when there is no frame
  ErrorStats position_m;     ///< 3-D position error, m (median, nearest-rank p95, max)
  std::array<ErrorStats, 4> axis;  ///< |x|, |y|, |z| errors (m) and |yaw| (rad)
};

/// Pools the samples of every run: the percentiles are over all frames with a pose together.
PooledEstimationError PoolEstimationError(const std::vector<EstimationSamples>& runs);

}  // namespace stereodock::report
