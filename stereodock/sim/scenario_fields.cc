// The field tables of the scenario's own keys (docs/scenarios.md has what they mean; the
// ranges are those the hand-written reader checked).
#include "stereodock/sim/scenario_fields.h"

#include <cmath>
#include <limits>

#include "stereodock/control/controller_fields.h"
#include "stereodock/docking/docking_fields.h"
#include "stereodock/sim/disturbance_fields.h"
#include "stereodock/sim/image_fields.h"
#include "stereodock/sim/thruster_fields.h"

namespace stereodock::sim {

using params::Range;
using params::Table;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The axis-dependent defaults of a push (docs/scenarios.md "disturbances"): a duration left
// out is NaN until the push is completed, then 1 s (yaw) or 1.75 s (x, y, z).
PushParams PushBeforeItsKeys() {
  PushParams p;
  p.duration_s = kNaN;
  p.yaw_rad = 15.0 * params::kDegreesDivided.to_member;
  return p;
}
bool CompletePush(const Scenario&, PushParams& p, std::string*, std::string*) {
  if (p.axis == PushAxis::kYaw) {
    p = PushParams::Yaw(p.start_s, p.yaw_rad, std::isnan(p.duration_s) ? 1.0 : p.duration_s);
  } else {
    p = PushParams::Linear(p.axis, p.frame, p.start_s, p.displacement_m, std::isnan(p.duration_s) ? 1.75 : p.duration_s);
  }
  return true;
}

const Table<PushParams>& PushFields() {
  using P = PushParams;
  auto yaw = [](const P& p) { return p.axis == PushAxis::kYaw; };
  auto linear = [](const P& p) { return p.axis != PushAxis::kYaw; };
  static const Table<P> table = {
      params::Number<P>("time_s", &P::start_s, "s", Range::AtLeast(0), "simulation time the push begins").Required(),
      params::Choice<P>("axis", &P::axis, {"x", "y", "z", "yaw"}, "translational along x, y, z of `frame`, or a yaw")
          .Required(),
      params::Number<P>("duration_s", &P::duration_s, "s", Range::Above(0), "minimum-jerk profile over this time")
          .DefaultText("1.75 (x, y, z), 1 (yaw)"),
      params::Number<P>("yaw_deg", &P::yaw_rad, "deg", Range::Closed(-90, 90), "signed yaw (axis `yaw` only)")
          .Scaled(params::kDegreesDivided)
          .WrittenIf(yaw),
      params::Number<P>("displacement_m", &P::displacement_m, "m", Range::Closed(-1, 1),
                        "signed displacement along the axis (x, y, z only)")
          .WrittenIf(linear),
      params::Choice<P>("frame", &P::frame, {"world", "vehicle"},
                        "axes of W, or of V frozen at the push's start (x, y, z only)")
          .WrittenIf(linear),
  };
  return table;
}

const Table<TimeWindow>& WindowFields() {
  static const Table<TimeWindow> table = {
      params::Number<TimeWindow>("start_s", &TimeWindow::start_s, "s", Range::AtLeast(0), "window start").Required(),
      params::Number<TimeWindow>("duration_s", &TimeWindow::duration_s, "s", Range::Above(0), "window length")
          .Required(),
  };
  return table;
}

// A record's rows: its time window `when` (start_s, duration_s), then `rows`.
template <typename R>
Table<R> Windowed(Table<R> rows) {
  Table<R> t = params::Lifted<R>(&R::when, WindowFields());
  t.insert(t.end(), rows.begin(), rows.end());
  return t;
}

bool IsSphere(const Scenario& s, const std::string& name) {
  for (const auto& sp : s.world.marker.spheres)
    if (sp.name == name) return true;
  return false;
}

const Table<ImageDisturbanceParams::Bubbles>& BubbleRecordFields() {
  static const Table<ImageDisturbanceParams::Bubbles> table = Windowed(BubblesFields());
  return table;
}
bool CheckBubbles(const Scenario&, ImageDisturbanceParams::Bubbles& b, std::string* key, std::string* why) {
  if (b.radius_max_m >= b.radius_min_m) return true;
  *key = "radius_max_m";
  *why = "must not be below radius_min_m";
  return false;
}

const Table<ImageDisturbanceParams::Occluder>& OccluderFields() {
  using O = ImageDisturbanceParams::Occluder;
  static const Table<O> table = Windowed<O>({
      params::Text<O>("sphere", &O::sphere, "the marker sphere hidden").Required(),
      params::Number<O>("fraction", &O::fraction, "–", Range::Closed(0, 1),
                        "of the sphere's silhouette hidden (mean of both cameras)"),
  });
  return table;
}
bool CheckOccluder(const Scenario& s, ImageDisturbanceParams::Occluder& o, std::string* key, std::string* why) {
  if (IsSphere(s, o.sphere)) return true;
  *key = "sphere";
  *why = "no marker sphere is named '" + o.sphere + "'";
  return false;
}

// A distractor's hue is NaN until completed: from `hue_deg`, or from the sphere `colour` names.
const Table<ImageDisturbanceParams::Distractor>& DistractorFields() {
  using D = ImageDisturbanceParams::Distractor;
  static const Table<D> table = Windowed<D>({
      params::Vector<D>("position_m", &D::center_W, "m", Range::Any(), "[x, y, z]", "the ball's centre in W")
          .Required(),
      params::Number<D>("radius_m", &D::radius_m, "m", Range::Closed(0.005, 0.5), "the ball's radius"),
      params::Text<D>("colour", &D::colour, "the marker sphere whose hue it has (or `hue_deg`)")
          .WrittenIf([](const D& d) { return !d.colour.empty(); }),
      params::Number<D>("hue_deg", &D::hue_deg, "deg", Range::Closed(0, 360), "its hue (or `colour`)")
          .WrittenIf([](const D& d) { return d.colour.empty(); })
          .DefaultText("`colour`'s"),
  });
  return table;
}
ImageDisturbanceParams::Distractor DistractorBeforeItsKeys() {
  ImageDisturbanceParams::Distractor d;
  d.hue_deg = kNaN;
  return d;
}
bool CompleteDistractor(const Scenario& s, ImageDisturbanceParams::Distractor& d, std::string* key, std::string* why) {
  const bool by_name = !d.colour.empty(), by_hue = !std::isnan(d.hue_deg);
  if (by_name == by_hue) {
    *why = "needs either colour (a marker sphere's name) or hue_deg";
    return false;
  }
  if (by_hue) return true;
  for (const auto& sp : s.world.marker.spheres)
    if (sp.name == d.colour) {
      d.hue_deg = sp.hue_deg;
      return true;
    }
  *key = "colour";
  *why = "no marker sphere is named '" + d.colour + "'";
  return false;
}

const Table<ImageDisturbanceParams::LightStep>& LightStepFields() {
  using L = ImageDisturbanceParams::LightStep;
  static const Table<L> table = {
      params::Number<L>("time_s", &L::time_s, "s", Range::AtLeast(0), "from this time on").Required(),
      params::Number<L>("gain", &L::gain, "–", Range::Closed(0, 10), "the global light level").Required(),
  };
  return table;
}

const Table<CurrentParams>& CurrentFields() {
  using C = CurrentParams;
  static const Table<C> table = {
      params::Vector<C>("velocity_mps", &C::mean_W_m_per_s, "m/s", Range::Any(), "[x, y, z]", "mean current in W"),
      params::Choice<C>("variation", &C::variation, {"steady", "sinusoid", "random_walk"},
                        "constant, sinusoid about the mean, or first-order Gauss-Markov"),
      params::Vector<C>("amplitude_mps", &C::amplitude_W_m_per_s, "m/s", Range::Any(), "[x, y, z]",
                        "per axis of W: the sinusoid's amplitude, or the random walk's std-dev"),
      params::Number<C>("period_s", &C::period_s, "s", Range::Above(0), "sinusoid period"),
      params::Number<C>("correlation_time_s", &C::correlation_time_s, "s", Range::Above(0),
                        "random walk's correlation time"),
  };
  return table;
}

const Table<CameraFaultParams::Window>& CameraWindowFields() {
  using W = CameraFaultParams::Window;
  static const Table<W> table = Windowed<W>({
      params::Choice<W>("camera", &W::camera, {"left", "right", "both"}, "the camera(s) affected"),
  });
  return table;
}

const Table<CameraFaultParams>& CameraFaultFields() {
  using C = CameraFaultParams;
  static const Table<C> table = {
      params::Number<C>("drop_probability", &C::drop_probability, "–", Range::Closed(0, 1),
                        "each frame dropped (no image from either camera) independently"),
      params::Records<C, TimeWindow>("drop_bursts", &C::drop_bursts, WindowFields(), "every frame dropped inside"),
      params::Records<C, C::Window>("freezes", &C::freezes, CameraWindowFields(), "the camera repeats its last image"),
      params::Records<C, C::Window>("black", &C::black, CameraWindowFields(), "the camera delivers a dark frame"),
      params::Records<C, C::Window>("disconnects", &C::disconnects, CameraWindowFields(), "the camera delivers none"),
  };
  return table;
}

const Table<ThrusterFailure>& ThrusterFailureFields() {
  using T = ThrusterFailure;
  static const Table<T> table = {
      params::Number<T>("time_s", &T::time_s, "s", Range::AtLeast(0), "from this time on").Required(),
      params::Choice<T>("thruster", &T::thruster, {"horizontal_left", "horizontal_right", "vertical", "lateral"},
                        "the thruster that gives no thrust")
          .Required(),
  };
  return table;
}

const Table<CalibrationMismatch>& CalibrationMismatchFields() {
  using C = CalibrationMismatch;
  static const Table<C> table = {
      params::Number<C>("focal_error_pct", &C::focal_error_rel, "%", Range::Closed(-10, 10),
                        "both cameras' focal lengths")
          .Scaled(params::kPercent),
      params::Number<C>("focal_error_left_pct", &C::focal_error_left_rel, "%", Range::Closed(-10, 10),
                        "the left camera's, added")
          .Scaled(params::kPercent),
      params::Number<C>("focal_error_right_pct", &C::focal_error_right_rel, "%", Range::Closed(-10, 10),
                        "the right camera's, added")
          .Scaled(params::kPercent),
      params::Vector<C>("principal_point_error_left_px", &C::principal_point_error_left_px, "px", Range::Closed(-50, 50),
                        "[du, dv]", "the left principal point's error"),
      params::Vector<C>("principal_point_error_right_px", &C::principal_point_error_right_px, "px",
                        Range::Closed(-50, 50), "[du, dv]", "the right principal point's error"),
      params::Number<C>("baseline_error_m", &C::baseline_error_m, "m", Range::Closed(-0.05, 0.05),
                        "added to the baseline's length (the right camera's centre moves along it)"),
      params::Number<C>("rotation_error_deg", &C::rotation_error_rad, "deg", Range::Closed(-5, 5),
                        "the right camera turned about its own y axis (vertical); + toe-out")
          .Scaled(params::kDegreesDivided),
      params::Number<C>("distortion_ignored_fraction", &C::distortion_ignored_fraction, "–", Range::Closed(0, 1),
                        "of the lens distortion the estimator's model leaves out"),
  };
  return table;
}

const Table<MarkerMismatch::Offset>& OffsetFields() {
  using O = MarkerMismatch::Offset;
  static const Table<O> table = {
      params::Text<O>("sphere", &O::sphere, "the marker sphere").Required(),
      params::Vector<O>("offset_m", &O::offset_M, "m", Range::Any(), "[x, y, z]", "its centre's error, in M").Required(),
  };
  return table;
}

const Table<MarkerMismatch>& MarkerMismatchFields() {
  using M = MarkerMismatch;
  params::Field<M> seed = params::Computed<M>(
      "seed", "–", Range::AtLeast(0), [](const M& m) { return static_cast<double>(m.seed.value_or(0)); },
      [](M& m, double v) { m.seed = static_cast<std::uint64_t>(v); }, "the drawn directions' seed");
  seed.kind = params::Kind::kInteger;
  static const Table<M> table = {
      params::Number<M>("sphere_center_error_m", &M::sphere_center_error_m, "m", Range::Closed(0, 0.01),
                        "every sphere centre displaced by this, in a direction drawn per sphere"),
      params::Records<M, M::Offset>("sphere_center_offsets", &M::sphere_center_offsets, OffsetFields(),
                                    "given displacements of named spheres' centres, added"),
      params::Number<M>("sphere_radius_error_m", &M::sphere_radius_error_m, "m", Range::Closed(-0.01, 0.01),
                        "added to every sphere's radius"),
      params::Number<M>("sphere_hue_error_deg", &M::sphere_hue_error_deg, "deg", Range::Closed(-90, 90),
                        "added to every sphere's hue centre"),
      std::move(seed).WrittenIf([](const M& m) { return m.seed.has_value(); }).DefaultText("the scenario's"),
  };
  return table;
}

// A pose: position_m and yaw_deg (about z; roll and pitch zero).
const Table<geometry::Isometry3>& PoseFields() {
  using T = geometry::Isometry3;
  params::Field<T> position;  // the translation is no member to reach: got and set here
  position.key = "position_m";
  position.kind = params::Kind::kVector;
  position.unit = "m";
  position.shape = "[x, y, z]";
  position.doc = "position in W";
  position.get_vector = [](const T& pose) {
    const geometry::Vec3 p = pose.translation();
    return std::vector<double>{p.x(), p.y(), p.z()};
  };
  position.set_vector = [](T& pose, const std::vector<double>& v) { pose.translation() = geometry::Vec3(v[0], v[1], v[2]); };
  position.size = 3;
  static const Table<T> table = {
      std::move(position).Required(),
      params::Computed<T>(
          "yaw_deg", "deg", Range::Closed(-180, 180),
          [](const T& pose) { return geometry::RollPitchYaw(pose.rotation()).z(); },
          [](T& pose, double yaw_rad) { pose.linear() = geometry::RotationFromRollPitchYaw(0, 0, yaw_rad); }, "yaw")
          .Scaled(params::kDegreesDivided),
  };
  return table;
}

const Table<Scenario>& VehicleFields() {
  using S = Scenario;
  static const Table<S> table = {
      params::Choice<S>(
          "preset", VehiclePresetNames(),
          [](const S& s) {
            const auto& names = VehiclePresetNames();
            return static_cast<int>(std::find(names.begin(), names.end(), s.vehicle_preset) - names.begin());
          },
          [](S& s, int i) {
            s.vehicle_preset = VehiclePresetNames().at(static_cast<std::size_t>(i));
            s.vehicle = VehiclePreset(s.vehicle_preset);
          },
          "the vehicle the lists below override (docs/vehicle.md)"),
      params::Vector<S>("added_mass", [](auto& s) -> auto& { return s.vehicle.added_mass; }, "kg, kg·m²",
                        Range::AtLeast(0), "(surge, sway, heave, roll, pitch, yaw)", "added mass")
          .WrittenIf([](const S& s) { return s.vehicle.added_mass != VehiclePreset(s.vehicle_preset).added_mass; })
          .DefaultText("the preset's"),
      params::Vector<S>("linear_damping", [](auto& s) -> auto& { return s.vehicle.linear_damping; }, "N·s/m, N·m·s/rad",
                        Range::AtLeast(0), "(surge, sway, heave, roll, pitch, yaw)", "linear damping, positive")
          .WrittenIf([](const S& s) { return s.vehicle.linear_damping != VehiclePreset(s.vehicle_preset).linear_damping; })
          .DefaultText("the preset's"),
      params::Vector<S>("quadratic_damping", [](auto& s) -> auto& { return s.vehicle.quadratic_damping; },
                        "N·s²/m², N·m·s²/rad²", Range::AtLeast(0), "(surge, sway, heave, roll, pitch, yaw)",
                        "quadratic damping, positive")
          .WrittenIf([](const S& s) {
            return s.vehicle.quadratic_damping != VehiclePreset(s.vehicle_preset).quadratic_damping;
          })
          .DefaultText("the preset's"),
  };
  return table;
}

auto Identity = [](geometry::Isometry3& T) { T = geometry::Isometry3::Identity(); };

}  // namespace

const std::vector<std::string>& VehiclePresetNames() {
  static const std::vector<std::string> names = {"tethered_box_rov", "bluerov2_scaled", "bluerov2_heavy_scaled"};
  return names;
}

VehicleParams VehiclePreset(const std::string& name) {
  if (name == "bluerov2_scaled") return VehicleParams{};
  if (name == "bluerov2_heavy_scaled") {
    const VehicleParams d;
    return VehicleParams::ScaledFrom(VonBenzon2022BlueRov2Heavy(), d.mass_kg, d.length_m, d.width_m, d.height_m);
  }
  return VehicleParams::TetheredBoxRov();
}

const Table<Scenario>& ScenarioKeyFields() {
  using S = Scenario;
  static const Table<S> table = {
      params::Text<S>("name", &S::name, "the scenario's name (a shipped one's is its file's)").Required(),
      params::Text<S>("description", &S::description, "one line on what it shows"),
      params::Choice<S>("mode", &S::mode, {"dock", "regulate"}, "dock, or regulate at the servoing pose"),
      params::Number<S>("duration_s", &S::duration_s, "s", Range::Above(0), "simulated time limit").Required(),
      params::Number<S>("stop_after_docked_s", &S::stop_after_docked_s, "s", Range::AtLeast(0),
                        "keep running this long after docking"),
      params::Integer<S>("seed", &S::seed, "–", Range::AtLeast(0), "the run's seed (noise, faults, current)"),
      params::Map<S>("start", &S::start_W_T_H, PoseFields(), "the vehicle's start: H in W")
          .Required("(vehicle start: position_m [x, y, z] of H in W, yaw_deg)")
          .ResetBy([](S& s) { Identity(s.start_W_T_H); }),
      params::Map<S>("marker_pose", [](auto& s) -> auto& { return s.world.station.W_T_M; }, PoseFields(),
                     "the marker's pose M in W")
          .ResetBy([](S& s) { Identity(s.world.station.W_T_M); })
          .DefaultText("the default world's"),
      params::Group<S>("vehicle", VehicleFields(), "the vehicle's hydrodynamics"),
  };
  return table;
}

const Table<Scenario>& DisturbanceFields() {
  using S = Scenario;
  using I = ImageDisturbanceParams;
  static const Table<S> table = {
      params::Records<S, PushParams>("pushes", [](auto& s) -> auto& { return s.disturbances.pushes; }, PushFields(),
                                     "pushes by hand (paper §6.4)", CompletePush, PushBeforeItsKeys),
      params::Map<S>("current", [](auto& s) -> auto& { return s.disturbances.current; }, CurrentFields(),
                     "the water current"),
      params::Records<S, I::Bubbles>("bubbles", [](auto& s) -> auto& { return s.image_disturbances.bubbles; },
                                     BubbleRecordFields(), "bubbles in front of the cameras", CheckBubbles),
      params::Records<S, I::Occluder>("occluders", [](auto& s) -> auto& { return s.image_disturbances.occluders; },
                                      OccluderFields(), "a marker sphere hidden", CheckOccluder),
      params::Records<S, I::Distractor>("distractors",
                                        [](auto& s) -> auto& { return s.image_disturbances.distractors; },
                                        DistractorFields(), "coloured balls in the pool", CompleteDistractor,
                                        DistractorBeforeItsKeys),
      params::Records<S, I::LightStep>("light_steps", [](auto& s) -> auto& { return s.image_disturbances.light_steps; },
                                       LightStepFields(), "steps of the global light level"),
  };
  return table;
}

const Table<Scenario>& FaultFields() {
  using S = Scenario;
  static const Table<S> table = {
      params::Map<S>("camera", &S::camera, CameraFaultFields(), "camera faults"),
      params::Records<S, ThrusterFailure>("thruster_failures", &S::thruster_failures, ThrusterFailureFields(),
                                          "thrusters failing"),
      params::Records<S, TimeWindow>("nan_pose", &S::nan_pose, WindowFields(),
                                     "the estimate replaced by NaN inside these windows"),
  };
  return table;
}

const Table<ModelMismatch>& MismatchFields() {
  using M = ModelMismatch;
  static const Table<M> table = {
      params::Map<M>("calibration", &M::calibration, CalibrationMismatchFields(),
                     "the estimator's calibration against the true one (docs/mismatch.md)"),
      params::Map<M>("marker", &M::marker, MarkerMismatchFields(), "the estimator's marker model against the true one"),
  };
  return table;
}

const Table<Scenario>& ScenarioFields() {
  using S = Scenario;
  static const Table<S> table = [] {
    const Table<S>& keys = ScenarioKeyFields();
    Table<S> t(keys.begin(), keys.end() - 1);  // all but the vehicle, written after the thruster
    t.push_back(params::Map<S>("controller", &S::controller, control::ControllerFields(), "the controller"));
    t.push_back(params::Map<S>("docking", &S::docking, docking::DockingFields(), "the docking state machine"));
    t.push_back(params::Map<S>("image", &S::image, ImageFields(), "image formation"));
    t.push_back(params::Map<S>("thruster", &S::thruster, ThrusterFields(), "the thrusters"));
    t.push_back(keys.back());
    t.push_back(params::Group<S>("disturbances", DisturbanceFields(), "pushes, current, image disturbances"));
    t.push_back(params::Group<S>("faults", FaultFields(), "camera faults, thruster failures, NaN poses"));
    t.push_back(params::Map<S>("mismatch", &S::mismatch, MismatchFields(), "model mismatch"));
    return t;
  }();
  return table;
}

std::size_t ScenarioEstimatorPosition() { return ScenarioKeyFields().size() - 1; }

}  // namespace stereodock::sim
