// The perception-to-decision step: guard, estimate, measurement, state machine, command.
#include "stereodock/pipeline/docking_step.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "stereodock/pipeline/estimator_fields.h"

namespace stereodock::pipeline {

namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const PipelineOptions& Checked(const PipelineOptions& o) {
  std::string field, why;
  if (!o.IsValid(&field, &why)) throw std::invalid_argument(field + ": " + why);
  return o;
}

}  // namespace

bool PipelineOptions::IsValid(std::string* field, std::string* why) const {
  auto fail = [&](const std::string& f, const std::string& m) {
    if (field) *field = f;
    if (why) *why = m;
    return false;
  };
  std::string w;
  if (!controller.IsValid(&w)) return fail("controller", w);
  if (!docking.IsValid(&w)) return fail("docking", w);
  // The parts a scenario sets in the nested maps of its `estimator:` first, named as there.
  const estimation::EstimatorOptions& eo = estimator.options;
  if (!eo.space.IsValid(&w)) return fail("estimator.search_space", w);
  if (!eo.ga.IsValid(&w)) return fail("estimator.rmga", w);
  if (!eo.refine.IsValid(&w)) return fail("estimator.refinement", w);
  if (!eo.mask.IsValid(&w)) return fail("estimator.masks", w);
  if (!guard.IsValid(&w)) return fail("estimator.frame_guard", w);
  if (!eo.IsValid(&w)) return fail("estimator", w);
  if (estimator.budget.generations > 0 && estimator.latency_s > docking.max_pose_age_s) {
    std::ostringstream os;
    os << "latency " << 1e3 * estimator.latency_s << " ms exceeds the oldest pose the controller may use ("
       << 1e3 * docking.max_pose_age_s << " ms, docking.max_pose_age_s): no pose would ever be used";
    return fail("estimator.latency_ms", os.str());
  }
  if (!estimator.budget.IsValid(&w)) return fail("estimator", w);
  if (std::string f; !params::CheckFields(EstimatorFields(), estimator, &f, &w)) return fail("estimator." + f, w);
  return true;
}

DockingStep::DockingStep(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                         const PipelineOptions& options, AgeClock clock)
    : options_(Checked(options)),
      clock_(clock),
      estimator_(estimation::AnyEstimator::Make(options.estimator.kind, rig, marker, options.estimator.options,
                                                options.estimator.blob, options.seed)),
      sm_(options.docking, control::PController(options.controller)),
      guard_(options.guard) {}

const FrameRow& DockingStep::Step(const StepFrame& f, double period_s, const EstimateHook& hook) {
  FrameRow& row = row_;
  row = FrameRow{};
  row.index = f.index;
  row.t_s = f.t_s;
  row.problem = f.problem;
  docking::Measurement m;
  m.time_s = f.t_s;
  row.frame = guard_.Check(f.left, f.right, f.t_s);
  if (row.frame == estimation::FrameCheck::kFresh) {
    const EstimatorConfig& ec = options_.estimator;
    estimate_ = estimator_.ProcessFrame(f.left, f.right, ec.budget, f.t_s);
    if (hook) hook(&estimate_);
    const estimation::FrameEstimate& e = estimate_;
    row.estimated = e.status == estimation::FrameStatus::kOk;
    if (!row.estimated) row.problem = row.problem.empty() ? e.message : row.problem + "; " + e.message;
    row.detected = e.detected;
    row.refined = e.refined;
    row.predicted = e.predicted;
    row.spheres_used = e.refined ? e.spheres_used : 0u;
    row.fitness = e.fitness;
    row.weakest_sphere_cover = e.weakest_sphere_cover;
    row.generations = e.generations;
    row.estimator_ms = 1e3 * e.total_s;
    row.est_H_T_M = e.H_T_M;
    if (clock_ == AgeClock::kSteady) {
      row.age_s = SteadySeconds() - f.t_s;
    } else {
      row.age_s = ec.budget.generations > 0 ? ec.latency_s : e.total_s;
    }
    m.valid = row.estimated;
    m.detected = e.detected;
    m.fitness = e.fitness;
    m.weakest_sphere_cover = e.weakest_sphere_cover;
    m.H_T_M = e.H_T_M;
    m.age_s = row.age_s;
  }
  const docking::DockingCommand cmd = sm_.Update(m, period_s);
  row.state = cmd.state;
  row.pose_used = cmd.pose_used;
  row.setpoint = cmd.setpoint;
  row.error = cmd.error;
  row.axis_v = cmd.voltages;
  row.thruster_v = cmd.thrusters;
  return row;
}

}  // namespace stereodock::pipeline
