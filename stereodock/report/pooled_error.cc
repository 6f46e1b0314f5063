// Estimation error pooled over the frames of many runs, and the miss rate.
#include "stereodock/report/pooled_error.h"

#include <cmath>

#include "stereodock/geometry/pose.h"
#include "stereodock/report/order_statistics.h"

namespace stereodock::report {

namespace {

bool InPoseUsingState(docking::DockingState s) {
  return s == docking::DockingState::kServoing || s == docking::DockingState::kDocking ||
         s == docking::DockingState::kDocked;
}

ErrorStats StatsOf(const std::vector<double>& v) {
  return {Median(v), NearestRank(v, 0.95), Max(v)};
}

}  // namespace

EstimationSamples CollectEstimationSamples(const std::vector<sim::TelemetryRow>& rows) {
  EstimationSamples s;
  for (const auto& r : rows) {
    if (!InPoseUsingState(r.state) || r.frame != estimation::FrameCheck::kFresh) continue;
    ++s.frames;
    const geometry::Vec3 d = r.est_H_T_M.translation() - r.true_H_T_M.translation();
    // A pose that is not finite (an injected NaN fault) is no pose.
    if (!r.detected || !d.allFinite() || !r.est_H_T_M.rotation().allFinite()) {
      ++s.missed;
      continue;
    }
    s.position_m.push_back(d.norm());
    for (int a = 0; a < 3; ++a) s.abs_axis_error[a].push_back(std::abs(d[a]));
    const double yaw_est = geometry::RollPitchYaw(r.est_H_T_M.rotation()).z();
    const double yaw_true = geometry::RollPitchYaw(r.true_H_T_M.rotation()).z();
    s.abs_axis_error[3].push_back(std::abs(std::remainder(yaw_est - yaw_true, 2 * M_PI)));
  }
  return s;
}

PooledEstimationError PoolEstimationError(const std::vector<EstimationSamples>& runs) {
  PooledEstimationError p;
  std::vector<double> position;
  std::array<std::vector<double>, 4> axis;
  for (const auto& r : runs) {
    ++p.runs;
    p.frames += r.frames;
    p.missed += r.missed;
    position.insert(position.end(), r.position_m.begin(), r.position_m.end());
    for (int a = 0; a < 4; ++a) axis[a].insert(axis[a].end(), r.abs_axis_error[a].begin(), r.abs_axis_error[a].end());
  }
  p.with_pose = p.frames - p.missed;
  p.miss_rate = p.frames > 0 ? static_cast<double>(p.missed) / p.frames : NAN;
  p.position_m = StatsOf(position);
  for (int a = 0; a < 4; ++a) p.axis[a] = StatsOf(axis[a]);
  return p;
}

}  // namespace stereodock::report
