// Closed-loop simulation: render -> camera faults -> pipeline::DockingStep (guard ->
// estimate -> state machine) -> thrusters -> dynamics, one 33 ms control period per Step().
#include "stereodock/sim/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "stereodock/common/check.h"
#include "stereodock/render/marker_renderer.h"
#include "stereodock/render/occluder_placement.h"

namespace stereodock::sim {

using geometry::Isometry3;
using geometry::Vec3;

namespace {
// Telemetry's `fault` column: active faults, ';'-separated.
void AddFault(std::string* faults, const std::string& f) { *faults += (faults->empty() ? "" : ";") + f; }
}  // namespace

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kRunning: return "running";
    case Outcome::kDocked: return "docked";
    case Outcome::kFalseDock: return "false_dock";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kCompleted: return "completed";
    case Outcome::kInterrupted: return "interrupted";
    case Outcome::kAborted: return "aborted";
    case Outcome::kDiverged: return "diverged";
  }
  return "unknown";
}

struct ClosedLoop::Physics {
  Physics(const Scenario& s)
      : vehicle(s.vehicle, s.world.vehicle.cg_H),
        thrusters(LayoutFor(s)),
        disturbances(s.disturbances),
        contact(s.world, s.contact) {
    vehicle.SetPose(s.start_W_T_H);
  }
  static ThrusterLayout LayoutFor(const Scenario& s) {
    ThrusterLayout layout = ThrusterLayout::Default();
    for (auto& t : layout.mounts) {
      t.params.dead_band_v = s.thruster.dead_band_v;
      t.params.time_constant_s = s.thruster.time_constant_s;
    }
    return layout;
  }
  VehicleModel vehicle;
  ThrusterSet thrusters;
  Disturbances disturbances;
  ContactModel contact;
  struct Pending {
    double at_s;
    control::AxisVoltages axis;
    control::ThrusterVoltages thrusters;
  };
  std::deque<Pending> queue;  // commands decided, applied after the latency
  std::vector<bool> failed_applied;
};

namespace {


}  // namespace

ClosedLoop::ClosedLoop(const Scenario& scenario, const geometry::StereoRig& rig)
    : scenario_(scenario), rig_(rig), rng_(scenario.seed * 0x9E3779B97F4A7C15ull + 17) {
  std::string field, why;
  if (!scenario_.IsValid(&field, &why)) throw std::invalid_argument("scenario " + field + ": " + why);
  render::SceneRenderOptions ro;
  ro.water.turbidity = scenario_.image.turbidity;
  ro.light.gain = 1.0;
  ro.light.leds_on = scenario_.image.leds;
  ro.sensor.noise_sigma = scenario_.image.noise_sigma;
  ro.sensor.seed = scenario_.seed;
  // The renderer draws the true rig and marker; the estimator (either kind) gets its own
  // copies, which differ from them by the scenario's model mismatch (zero: the same).
  renderer_ = std::make_unique<render::SceneRenderer>(rig_, scenario_.world, ro);
  if (!scenario_.mismatch.calibration.FitsRig(rig_, &field, &why))
    throw std::invalid_argument("scenario mismatch.calibration." + field + ": " + why);
  est_rig_ = EstimatorRig(rig_, scenario_.mismatch.calibration);
  est_marker_ = EstimatorMarker(scenario_.world.marker, scenario_.mismatch.marker, scenario_.seed);
  step_ = std::make_unique<pipeline::DockingStep>(est_rig_, est_marker_, PipelineOptionsOf(scenario_));
  physics_ = std::make_unique<Physics>(scenario_);
  physics_->failed_applied.assign(scenario_.thruster_failures.size(), false);
  Log(0.0, "start", "scenario " + scenario_.name + " (" + RunModeName(scenario_.mode) + "), seed " +
                        std::to_string(scenario_.seed));
}

ClosedLoop::~ClosedLoop() = default;

void ClosedLoop::Log(double t, const std::string& kind, const std::string& text) {
  events_.push_back({t, kind, text});
}

render::FrameEffects ClosedLoop::EffectsAt(double t, const Isometry3& W_T_H) {
  render::FrameEffects fx;
  fx.light_gain = scenario_.image.light_gain;
  for (const auto& step : scenario_.image_disturbances.light_steps)
    if (t >= step.time_s) fx.light_gain = step.gain;
  fx.noise_seed = scenario_.seed * 1000003ull + static_cast<std::uint64_t>(period_);
  // Bubbles: released below and in front of the cameras, rising through the view.
  const double T = scenario_.control_period_s;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& spec : scenario_.image_disturbances.bubbles) {
    if (!spec.when.Contains(t)) continue;
    std::poisson_distribution<int> count(spec.rate_per_s * T);
    for (int k = count(rng_); k > 0; --k) {
      render::Bubble b;
      // One draw at a time, z first (as GCC evaluated the former one-expression draw on
      // x86-64; a call's argument order is unspecified, and aarch64 evaluates it the other way).
      const double uz = u(rng_), uy = u(rng_), ux = u(rng_);
      b.center_H = Vec3(0.06 + 0.25 * ux, -0.18 + 0.36 * uy, 0.14 + 0.04 * uz);
      b.radius_m = spec.radius_min_m + (spec.radius_max_m - spec.radius_min_m) * u(rng_);
      bubbles_.push_back({b, spec.rise_speed_mps});
    }
  }
  // Each bubble rises at the speed of the window that released it (z_H is down).
  for (auto& rb : bubbles_) rb.bubble.center_H.z() -= rb.rise_mps * T;
  bubbles_.erase(std::remove_if(bubbles_.begin(), bubbles_.end(),
                                [](const RisingBubble& rb) { return rb.bubble.center_H.z() < -0.2; }),
                 bubbles_.end());
  fx.bubbles.reserve(bubbles_.size());
  for (const auto& rb : bubbles_) fx.bubbles.push_back(rb.bubble);
  // Occluders: a grey sphere between the cameras and the named marker sphere, placed each
  // frame for the cameras' current positions so that it hides `fraction` of the sphere's
  // silhouette (mean over both cameras; at 1 wholly, from both), the same placement as the
  // robustness sweep (render/occluder_placement.h). A fixed occluder would uncover the sphere
  // by parallax as the vehicle moves.
  const auto& station = scenario_.world.station;
  std::vector<Vec3> eyes_W;
  for (const auto side : geometry::kSides) eyes_W.push_back(W_T_H * rig_.C_T_H(side).inverse().translation());
  for (const auto& o : scenario_.image_disturbances.occluders) {
    if (!o.when.Contains(t) || o.fraction <= 0.0) continue;
    for (const auto& sp : scenario_.world.marker.spheres) {
      if (sp.name != o.sphere) continue;
      const Vec3 c_W = station.W_T_M * sp.center_M;
      // Sideways outward (away from the marker's centre), so the other spheres stay clear.
      const Vec3 side = station.W_T_M.linear() * sp.center_M;
      fx.occluders.push_back(render::OccluderForFraction(c_W, sp.radius_m, eyes_W, std::min(1.0, o.fraction), side));
    }
  }
  // Distractors: coloured balls fixed in the pool, with the marker spheres' look.
  const auto& look = renderer_->options().look;
  for (const auto& d : scenario_.image_disturbances.distractors)
    if (d.when.Contains(t))
      fx.occluders.push_back(
          {d.center_W, d.radius_m, render::HsvToBgr(d.hue_deg, look.sphere_saturation, look.sphere_value) * (1.0 / 255.0)});
  return fx;
}

void ClosedLoop::ApplyCameraFaults(double t, render::StereoImages* im, std::string* fault) {
  auto add = [&](const std::string& f) { AddFault(fault, f); };
  const auto& cam = scenario_.camera;
  bool drop = false;
  for (const auto& w : cam.drop_bursts) drop |= w.Contains(t);
  if (cam.drop_probability > 0.0) {
    std::bernoulli_distribution d(cam.drop_probability);
    drop |= d(rng_);
  }
  if (drop) {
    im->image[0] = cv::Mat();
    im->image[1] = cv::Mat();
    add("frame_dropped");
    return;
  }
  bool frozen[2] = {false, false};
  for (const auto& w : cam.freezes) {
    if (!w.when.Contains(t)) continue;
    for (int c = 0; c < 2; ++c) frozen[c] |= w.camera == CameraSel::kBoth || static_cast<int>(w.camera) == c;
    add(std::string("frozen_") + CameraSelName(w.camera));
  }
  for (int c = 0; c < 2; ++c) {
    // The camera freezes on the frame at the start of the window and repeats it.
    if (!frozen[c]) {
      frozen_[c].release();
    } else if (frozen_[c].empty()) {
      frozen_[c] = im->image[c].clone();
    } else {
      frozen_[c].copyTo(im->image[c]);
    }
  }
  for (const auto& w : cam.disconnects) {
    if (!w.when.Contains(t)) continue;
    for (int c = 0; c < 2; ++c)
      if (w.camera == CameraSel::kBoth || static_cast<int>(w.camera) == c) im->image[c] = cv::Mat();
    add(std::string("disconnected_") + CameraSelName(w.camera));
  }
  for (const auto& w : cam.black) {
    if (!w.when.Contains(t)) continue;
    for (int c = 0; c < 2; ++c) {
      const bool hit = w.camera == CameraSel::kBoth || static_cast<int>(w.camera) == c;
      if (hit) im->image[c] = cv::Mat::zeros(rig_.height(), rig_.width(), CV_8UC3);
    }
    add(std::string("black_") + CameraSelName(w.camera));
  }
}

void ClosedLoop::LogWindows(double t) {
  // Start and end of every scheduled disturbance and fault, once each.
  struct Named {
    std::string what;
    TimeWindow when;
  };
  std::vector<Named> all;
  for (const auto& p : scenario_.disturbances.pushes) {
    static const char* axes[] = {"x", "y", "z", "yaw"};
    all.push_back({std::string("push ") + axes[static_cast<int>(p.axis)], {p.start_s, p.duration_s}});
  }
  for (const auto& b : scenario_.image_disturbances.bubbles) all.push_back({"bubbles", b.when});
  for (const auto& o : scenario_.image_disturbances.occluders) all.push_back({"occluder over " + o.sphere, o.when});
  for (const auto& d : scenario_.image_disturbances.distractors) {
    std::ostringstream os;
    os << "distractor (" << (d.colour.empty() ? "hue " + std::to_string(static_cast<int>(std::lround(d.hue_deg))) + " deg" : d.colour)
       << ", r " << d.radius_m << " m) at (" << d.center_W.x() << ", " << d.center_W.y() << ", " << d.center_W.z() << ") m";
    all.push_back({os.str(), d.when});
  }
  for (const auto& w : scenario_.camera.drop_bursts) all.push_back({"camera frames dropped", w});
  for (const auto& w : scenario_.camera.freezes) all.push_back({std::string("camera frozen (") + CameraSelName(w.camera) + ")", w.when});
  for (const auto& w : scenario_.camera.black) all.push_back({std::string("camera black (") + CameraSelName(w.camera) + ")", w.when});
  for (const auto& w : scenario_.camera.disconnects)
    all.push_back({std::string("camera disconnected (") + CameraSelName(w.camera) + ")", w.when});
  for (const auto& w : scenario_.nan_pose) all.push_back({"estimator output NaN", w});
  if (window_active_.size() != all.size()) window_active_.assign(all.size(), false);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const bool active = all[i].when.Contains(t);
    if (active != window_active_[i]) Log(t, active ? "disturbance" : "disturbance_end", all[i].what + (active ? " begins" : " ends"));
    window_active_[i] = active;
  }
  for (const auto& l : scenario_.image_disturbances.light_steps)
    if (t >= l.time_s && t - scenario_.control_period_s < l.time_s) {
      std::ostringstream os;
      os << "light level steps to " << l.gain;
      Log(t, "disturbance", os.str());
    }
}

const TelemetryRow& ClosedLoop::Step() {
  const double T = scenario_.control_period_s;
  const double t = period_ * T;
  t_s_ = t;
  TelemetryRow& row = row_;
  row = TelemetryRow{};
  row.t_s = t;
  LogWindows(t);

  // --- sense -----------------------------------------------------------------------------
  const Isometry3 W_T_H = physics_->vehicle.W_T_H();
  const Isometry3& W_T_M = scenario_.world.station.W_T_M;
  row.W_T_H = W_T_H;
  row.true_H_T_M = world::RelativeMarkerPose(W_T_H, W_T_M);
  const bool budget_mode = scenario_.estimator.budget.generations <= 0;
  if (budget_mode && t < busy_until_s_ - 1e-9) {
    // The estimator is still on an earlier frame: this one is never processed.
    row.frame = estimation::FrameCheck::kStale;
    row.fault = "estimator_busy";
  } else {
    const render::FrameEffects fx = EffectsAt(t, W_T_H);
    renderer_->RenderInto(W_T_H, fx, &images_);
    std::string fault;
    ApplyCameraFaults(t, &images_, &fault);
    row.fault = fault;
    // The simulator's estimator fault: inside a nan_pose window the fresh estimate's pose
    // and fitness are corrupted before they become the measurement.
    bool nan_pose = false;
    const pipeline::DockingStep::EstimateHook corrupt = [&](estimation::FrameEstimate* e) {
      for (const auto& w : scenario_.nan_pose) {
        if (!w.Contains(t)) continue;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        e->H_T_M.translation() = Vec3(nan, nan, nan);
        e->fitness = nan;
        nan_pose = true;
        break;
      }
    };
    pipeline::StepFrame frame;
    frame.index = period_;
    frame.t_s = t;
    frame.left = images_.image[0];
    frame.right = images_.image[1];
    // --- perceive and decide (the camera runtime's step) ---------------------------------
    static_cast<pipeline::FrameRow&>(row) =
        step_->Step(frame, T, scenario_.nan_pose.empty() ? pipeline::DockingStep::EstimateHook() : corrupt);
    if (nan_pose) AddFault(&row.fault, "nan_pose");
    // The command acts after the pose's age (fresh frames) or the configured latency.
    const double latency = row.frame == estimation::FrameCheck::kFresh ? row.age_s : scenario_.estimator.latency_s;
    busy_until_s_ = t + latency;
    physics_->queue.push_back({t + latency, row.axis_v, row.thruster_v});
  }
  if (row.fault == "estimator_busy") {
    // No new decision this period: report what the vehicle is doing.
    row.axis_v = applied_axis_;
  }
  const docking::DockingStateMachine& sm = step_->state_machine();
  row.state = sm.state();
  for (; transitions_logged_ < sm.transitions().size(); ++transitions_logged_) {
    const auto& tr = sm.transitions()[transitions_logged_];
    Log(tr.time_s, "transition", std::string(docking::DockingStateName(tr.from)) + " -> " +
                                     docking::DockingStateName(tr.to) + ": " + tr.cause);
  }
  for (; notes_logged_ < sm.notes().size(); ++notes_logged_) {
    const auto& note = sm.notes()[notes_logged_];
    Log(note.time_s, "hold", note.text);
  }
  row.true_error = control::ComputeError(row.setpoint, row.true_H_T_M);

  // --- act: thrusters and dynamics over the period ------------------------------------------
  Physics& ph = *physics_;
  const int n = scenario_.physics_substeps;
  const double dt = T / n;
  bool collision = false, wall = false, push = false, docked_contact = false;
  for (int k = 0; k < n; ++k) {
    const double ts = t + k * dt;
    while (!ph.queue.empty() && ph.queue.front().at_s <= ts + 1e-9) {
      applied_axis_ = ph.queue.front().axis;
      applied_ = ph.queue.front().thrusters;
      ph.queue.pop_front();
    }
    for (std::size_t i = 0; i < scenario_.thruster_failures.size(); ++i) {
      const auto& f = scenario_.thruster_failures[i];
      if (!ph.failed_applied[i] && ts >= f.time_s) {
        ph.thrusters.set_failed(f.thruster, true);
        ph.failed_applied[i] = true;
        Log(ts, "fault", std::string("thruster ") + ThrusterName(f.thruster) + " stops responding");
      }
    }
    ph.thrusters.Update(applied_, dt);
    const Vec6 thrust = ph.thrusters.Wrench_V();
    push |= ph.disturbances.PushActive(ts);
    const Vec3 current = ph.disturbances.Current_W(ts);
    ph.vehicle.Step(
        [&](double tau_t, const VehicleState& x) {
          return Vec6(thrust + ph.disturbances.PushWrench_V(tau_t, x) + ph.contact.Wrench_V(x));
        },
        current, dt);
    const ContactResult c = ph.contact.Evaluate(ph.vehicle.state());
    collision |= c.rod_collision;
    wall |= c.wall_contact;
    docked_contact = c.docked;  // at the end of the period
  }
  for (std::size_t i = 0; i < scenario_.thruster_failures.size(); ++i)
    if (ph.failed_applied[i])
      AddFault(&row.fault, std::string("thruster_failed_") + ThrusterName(scenario_.thruster_failures[i].thruster));
  const auto thrusts = ph.thrusters.thrusts_n();
  for (int i = 0; i < 4; ++i) row.thrust_n[i] = thrusts[i];
  const Vec6 w = ph.thrusters.Wrench_V();
  row.axis_force = {w[0], w[1], w[2], w[5]};
  row.thruster_v = applied_;
  row.rod = world::EvaluateRod(scenario_.world, row.true_H_T_M.inverse());
  // Docked as judged by the contact model (a rod resting on the hole wall is still in it).
  row.rod.docked = docked_contact;
  row.collision = collision;
  row.wall_contact = wall;
  row.push_active = push;
  if (collision && !collision_prev_) {
    std::ostringstream os;
    os << "rod hit the station outside the hole (radial " << 1000 * row.rod.radial_m << " mm)";
    Log(t, "contact", os.str());
  }
  collision_prev_ = collision;

  // --- end conditions -------------------------------------------------------------------------
  if (sm.state() == docking::DockingState::kAborted && aborted_at_s_ < 0.0) aborted_at_s_ = t;
  if (!physics_->vehicle.state().IsFinite()) {
    outcome_ = Outcome::kDiverged;
    Log(t, "fault", "vehicle state is not finite: simulation stopped");
  }
  if (sm.state() == docking::DockingState::kDocked && docked_at_s_ < 0.0) {
    docked_at_s_ = t;
    Log(t, "docked", row.rod.docked ? "rod in the hole at insertion depth" : "state machine docked, rod not yet at depth");
  }
  ++period_;
  t_s_ = period_ * T;
  if (outcome_ != Outcome::kRunning) {
    // diverged: already decided
  } else if (aborted_at_s_ >= 0.0 && t_s_ - aborted_at_s_ >= scenario_.stop_after_docked_s) {
    outcome_ = Outcome::kAborted;
  } else if (docked_at_s_ >= 0.0 && t_s_ - docked_at_s_ >= scenario_.stop_after_docked_s) {
    outcome_ = row.rod.docked ? Outcome::kDocked : Outcome::kFalseDock;
  } else if (t_s_ >= scenario_.duration_s - 1e-9) {
    outcome_ = scenario_.mode == RunMode::kDock ? Outcome::kTimeout : Outcome::kCompleted;
  }
  if (outcome_ != Outcome::kRunning) Log(t_s_, "outcome", OutcomeName(outcome_));
  return row;
}

bool ClosedLoop::Finished() const { return outcome_ != Outcome::kRunning; }

void ClosedLoop::Interrupt() {
  if (outcome_ == Outcome::kRunning) {
    outcome_ = Outcome::kInterrupted;
    Log(t_s_, "outcome", OutcomeName(outcome_));
  }
}

}  // namespace stereodock::sim
