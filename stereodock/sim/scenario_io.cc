// Strict scenario reader and resolved-scenario writer: the sections from their field tables
// through io/'s YAML codec, the lists and poses by hand.
#include "stereodock/sim/scenario_io.h"

#include <cmath>
#include <sstream>
#include <tuple>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "stereodock/common/errors.h"
#include "stereodock/control/controller_fields.h"
#include "stereodock/docking/docking_fields.h"
#include "stereodock/estimation/frame_guard_fields.h"
#include "stereodock/estimation/refine_fields.h"
#include "stereodock/estimation/search_space_fields.h"
#include "stereodock/io/field_yaml.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_reader.h"
#include "stereodock/optim/rmga_fields.h"
#include "stereodock/pipeline/estimator_fields.h"
#include "stereodock/sim/disturbance_fields.h"
#include "stereodock/sim/image_fields.h"
#include "stereodock/sim/thruster_fields.h"
#include "stereodock/vision/mask_fields.h"

namespace stereodock::sim {

using geometry::Vec3;
using io::FileKeys;
using io::ReadFields;
using io::ReadSection;
using io::WriteChangedSection;
using io::WriteField;
using io::WriteFields;
using io::WriteSection;
using io::YamlOverride;
using io::YamlReader;

namespace {

const std::vector<std::string> kVehiclePresets = {"tethered_box_rov", "bluerov2_scaled", "bluerov2_heavy_scaled"};

// The vehicle of a preset name (docs/vehicle.md); the name is one of kVehiclePresets.
sim::VehicleParams VehiclePreset(const std::string& name) {
  if (name == "bluerov2_scaled") return sim::VehicleParams{};
  if (name == "bluerov2_heavy_scaled") {
    const sim::VehicleParams d;
    return sim::VehicleParams::ScaledFrom(sim::VonBenzon2022BlueRov2Heavy(), d.mass_kg, d.length_m, d.width_m, d.height_m);
  }
  return sim::VehicleParams::TetheredBoxRov();
}

constexpr double kDeg = M_PI / 180.0;

const std::vector<std::string> kThrusterNames = {"horizontal_left", "horizontal_right", "vertical",
                                                 "lateral"};
const std::vector<std::string> kCameraNames = {"left", "right", "both"};
const std::vector<std::string> kAxisNames = {"x", "y", "z", "yaw"};
// The nested maps of `estimator:` beside its own keys, in the order the writer writes them.
const char* const kEstimatorMaps[] = {"search_space", "rmga", "refinement", "masks", "frame_guard"};

geometry::Isometry3 PoseOf(const Vec3& p, double yaw_rad) {
  return geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, yaw_rad), p);
}

class ScenarioParser {
 public:
  explicit ScenarioParser(const std::string& source) : r_(source) {}

  Scenario Parse(const std::string& text, const std::vector<YamlOverride>& overrides) {
    const YAML::Node root = r_.LoadMap(text);
    io::ApplyYamlOverrides(root, overrides, r_.source());
    try {
      return ParseRoot(root);
    } catch (const InputError& e) {
      throw io::AttributeToOverrides(e, overrides);
    }
  }

 private:
  Scenario ParseRoot(const YAML::Node& root) {
    r_.CheckKeys(root, "", {"name", "description", "mode", "duration_s", "stop_after_docked_s",
                            "seed", "start", "marker_pose", "estimator", "controller", "docking",
                            "image", "thruster", "vehicle", "disturbances", "faults", "mismatch"});
    Scenario s;
    s.name = r_.String(r_.Required(root, "name", "name"), "name");
    if (s.name.empty()) r_.Fail("name", "must not be empty");
    r_.Maybe(root, "description", "", &s.description,
             [&](const YAML::Node& n, const std::string& f) { return r_.String(n, f); });
    r_.Maybe(root, "mode", "", &s.mode, [&](const YAML::Node& n, const std::string& f) {
      return static_cast<sim::RunMode>(r_.Choice(n, f, {"dock", "regulate"}));
    });
    s.duration_s = r_.Positive(r_.Required(root, "duration_s", "duration_s"), "duration_s");
    r_.Maybe(root, "stop_after_docked_s", "", &s.stop_after_docked_s,
             [&](const YAML::Node& n, const std::string& f) { return r_.NonNegative(n, f); });
    r_.Maybe(root, "seed", "", &s.seed, [&](const YAML::Node& n, const std::string& f) {
      const long long v = r_.Integer(n, f);
      if (v < 0) r_.Fail(f, "must not be negative");
      return static_cast<std::uint64_t>(v);
    });
    const YAML::Node start = r_.Map(root, "start", "start", {"position_m", "yaw_deg"});
    if (!start.IsDefined()) r_.Fail("start", "missing (vehicle start: position_m [x, y, z] of H in W, yaw_deg)");
    s.start_W_T_H = Pose(start, "start.");
    const YAML::Node mp = r_.Map(root, "marker_pose", "marker_pose", {"position_m", "yaw_deg"});
    if (mp.IsDefined()) s.world.station.W_T_M = Pose(mp, "marker_pose.");
    Estimator(root, &s.estimator, &s.frame_guard);
    Controller(root, &s.controller);
    Docking(root, &s.docking);
    Image(root, &s.image);
    Thruster(root, &s.thruster);
    Vehicle(root, &s.vehicle, &s.vehicle_preset);
    Disturbances(root, &s);
    Faults(root, &s);
    Mismatch(root, &s.mismatch);
    s.disturbances.current.seed = s.seed * 7919 + 1;

    std::string field, why;
    if (!s.IsValid(&field, &why)) r_.Fail(field, why);
    return s;
  }

  geometry::Isometry3 Pose(const YAML::Node& n, const std::string& prefix) {
    const Vec3 p = r_.Vec3(r_.Required(n, "position_m", prefix + "position_m"), prefix + "position_m");
    double yaw_deg = 0.0;
    r_.Maybe(n, "yaw_deg", prefix, &yaw_deg, [&](const YAML::Node& x, const std::string& f) {
      return r_.InRange(x, f, -180.0, 180.0);
    });
    return PoseOf(p, yaw_deg * kDeg);
  }

  void Estimator(const YAML::Node& root, sim::EstimatorConfig* e, estimation::FrameGuardOptions* guard) {
    const params::Table<sim::EstimatorConfig>& table = pipeline::EstimatorFields();
    std::vector<std::string> keys = FileKeys(table);
    keys.insert(keys.end(), std::begin(kEstimatorMaps), std::end(kEstimatorMaps));
    const YAML::Node n = r_.Map(root, "estimator", "estimator", keys);
    if (!n.IsDefined()) return;
    // The library options' nested maps (docs/scenarios.md "estimator"), each its own table.
    ReadSection(r_, n, "search_space", estimation::SearchSpaceFields(), &e->options.space, "estimator.");
    ReadSection(r_, n, "rmga", optim::RmgaFields(), &e->options.ga, "estimator.");
    ReadSection(r_, n, "refinement", estimation::RefineFields(), &e->options.refine, "estimator.");
    ReadSection(r_, n, "masks", vision::MaskFields(), &e->options.mask, "estimator.");
    ReadSection(r_, n, "frame_guard", estimation::FrameGuardFields(), guard, "estimator.");
    // generations and budget_ms are alternatives (estimator_fields.h): the one given sets the
    // budget's mode here (Generations zeroes budget_s, Seconds generations), its value below.
    const bool has_generations = YamlReader::Optional(n, "generations").IsDefined();
    const bool has_budget = YamlReader::Optional(n, "budget_ms").IsDefined();
    if (has_generations && has_budget) r_.Fail("estimator.budget_ms", "give either generations or budget_ms, not both");
    if (has_generations) e->budget = estimation::FrameBudget::Generations(1);
    if (has_budget) e->budget = estimation::FrameBudget::Seconds(1.0);
    ReadFields(r_, n, "estimator.", table, e);
  }

  void Controller(const YAML::Node& root, control::ControllerOptions* c) {
    ReadSection(r_, root, "controller", control::ControllerFields(), c);
  }

  void Docking(const YAML::Node& root, docking::DockingOptions* d) {
    ReadSection(r_, root, "docking", docking::DockingFields(), d);
  }

  void Image(const YAML::Node& root, sim::ImageParams* im) { ReadSection(r_, root, "image", sim::ImageFields(), im); }

  void Thruster(const YAML::Node& root, sim::ThrusterParams* t) {
    ReadSection(r_, root, "thruster", sim::ThrusterFields(), t);
  }

  sim::Vec6 Six(const YAML::Node& n, const std::string& f) {
    if (!n.IsSequence() || n.size() != 6)
      r_.Fail(f, "must be a list of 6 numbers (surge, sway, heave, roll, pitch, yaw)" + YamlReader::LineOf(n));
    sim::Vec6 v;
    for (int k = 0; k < 6; ++k) v[k] = r_.NonNegative(n[static_cast<std::size_t>(k)], f + "[" + std::to_string(k) + "]");
    return v;
  }

  void Vehicle(const YAML::Node& root, sim::VehicleParams* v, std::string* preset) {
    const YAML::Node n = r_.Map(root, "vehicle", "vehicle", {"preset", "added_mass", "linear_damping", "quadratic_damping"});
    r_.Maybe(n, "preset", "vehicle.", v, [&](const YAML::Node& x, const std::string& f) {
      *preset = kVehiclePresets[static_cast<std::size_t>(r_.Choice(x, f, kVehiclePresets))];
      return VehiclePreset(*preset);
    });
    r_.Maybe(n, "added_mass", "vehicle.", &v->added_mass, [&](const YAML::Node& x, const std::string& f) { return Six(x, f); });
    r_.Maybe(n, "linear_damping", "vehicle.", &v->linear_damping, [&](const YAML::Node& x, const std::string& f) { return Six(x, f); });
    r_.Maybe(n, "quadratic_damping", "vehicle.", &v->quadratic_damping, [&](const YAML::Node& x, const std::string& f) { return Six(x, f); });
  }

  sim::TimeWindow Window(const YAML::Node& n, const std::string& f) {
    sim::TimeWindow w;
    w.start_s = r_.NonNegative(r_.Required(n, "start_s", f + ".start_s"), f + ".start_s");
    w.duration_s = r_.Positive(r_.Required(n, "duration_s", f + ".duration_s"), f + ".duration_s");
    return w;
  }

  void Disturbances(const YAML::Node& root, Scenario* s) {
    const YAML::Node n = r_.Map(root, "disturbances", "disturbances",
                                {"pushes", "current", "bubbles", "occluders", "distractors", "light_steps"});
    if (!n.IsDefined()) return;
    r_.ForEachMap(n, "pushes", "disturbances.pushes",
                  {"time_s", "axis", "displacement_m", "yaw_deg", "duration_s", "frame"},
                  [&](const YAML::Node& p, const std::string& f) {
      const double t = r_.NonNegative(r_.Required(p, "time_s", f + ".time_s"), f + ".time_s");
      const int axis = r_.Choice(r_.Required(p, "axis", f + ".axis"), f + ".axis", kAxisNames);
      sim::PushParams pp;
      if (axis == 3) {
        double yaw_deg = 15.0, dur = 1.0;
        r_.Maybe(p, "yaw_deg", f + ".", &yaw_deg, [&](const YAML::Node& x, const std::string& g) {
          return r_.InRange(x, g, -90.0, 90.0);
        });
        r_.Maybe(p, "duration_s", f + ".", &dur, [&](const YAML::Node& x, const std::string& g) { return r_.Positive(x, g); });
        pp = sim::PushParams::Yaw(t, yaw_deg * kDeg, dur);
      } else {
        double d = 0.175, dur = 1.75;
        int frame = 0;
        r_.Maybe(p, "displacement_m", f + ".", &d, [&](const YAML::Node& x, const std::string& g) {
          return r_.InRange(x, g, -1.0, 1.0);
        });
        r_.Maybe(p, "duration_s", f + ".", &dur, [&](const YAML::Node& x, const std::string& g) { return r_.Positive(x, g); });
        r_.Maybe(p, "frame", f + ".", &frame, [&](const YAML::Node& x, const std::string& g) {
          return r_.Choice(x, g, {"world", "vehicle"});
        });
        pp = sim::PushParams::Linear(static_cast<sim::PushAxis>(axis),
                                     frame == 0 ? sim::PushFrame::kWorld : sim::PushFrame::kVehicle, t, d, dur);
      }
      s->disturbances.pushes.push_back(pp);
    });
    const YAML::Node c = r_.Map(n, "current", "disturbances.current",
                                {"velocity_mps", "variation", "amplitude_mps", "period_s", "correlation_time_s"});
    if (c.IsDefined()) {
      auto& cp = s->disturbances.current;
      const std::string f = "disturbances.current.";
      r_.Maybe(c, "velocity_mps", f, &cp.mean_W_m_per_s, [&](const YAML::Node& x, const std::string& g) { return r_.Vec3(x, g); });
      r_.Maybe(c, "variation", f, &cp.variation, [&](const YAML::Node& x, const std::string& g) {
        return static_cast<sim::CurrentVariation>(r_.Choice(x, g, {"steady", "sinusoid", "random_walk"}));
      });
      r_.Maybe(c, "amplitude_mps", f, &cp.amplitude_W_m_per_s, [&](const YAML::Node& x, const std::string& g) { return r_.Vec3(x, g); });
      r_.Maybe(c, "period_s", f, &cp.period_s, [&](const YAML::Node& x, const std::string& g) { return r_.Positive(x, g); });
      r_.Maybe(c, "correlation_time_s", f, &cp.correlation_time_s, [&](const YAML::Node& x, const std::string& g) { return r_.Positive(x, g); });
    }
    std::vector<std::string> bubble_keys = {"start_s", "duration_s"};
    for (const std::string& k : FileKeys(BubblesFields())) bubble_keys.push_back(k);
    r_.ForEachMap(n, "bubbles", "disturbances.bubbles", bubble_keys, [&](const YAML::Node& b, const std::string& f) {
      sim::ImageDisturbanceParams::Bubbles bp;
      bp.when = Window(b, f);
      ReadFields(r_, b, f + ".", BubblesFields(), &bp);
      if (bp.radius_max_m < bp.radius_min_m) r_.Fail(f + ".radius_max_m", "must not be below radius_min_m");
      s->image_disturbances.bubbles.push_back(bp);
    });
    r_.ForEachMap(n, "occluders", "disturbances.occluders", {"start_s", "duration_s", "sphere", "fraction"},
                  [&](const YAML::Node& o, const std::string& f) {
      sim::ImageDisturbanceParams::Occluder op;
      op.when = Window(o, f);
      op.sphere = r_.String(r_.Required(o, "sphere", f + ".sphere"), f + ".sphere");
      bool known = false;
      for (const auto& sp : s->world.marker.spheres) known |= sp.name == op.sphere;
      if (!known) r_.Fail(f + ".sphere", "no marker sphere is named '" + op.sphere + "'");
      r_.Maybe(o, "fraction", f + ".", &op.fraction, [&](const YAML::Node& x, const std::string& g) {
        return r_.InRange(x, g, 0.0, 1.0);
      });
      s->image_disturbances.occluders.push_back(op);
    });
    r_.ForEachMap(n, "distractors", "disturbances.distractors",
                  {"start_s", "duration_s", "position_m", "radius_m", "colour", "hue_deg"},
                  [&](const YAML::Node& o, const std::string& f) {
      sim::ImageDisturbanceParams::Distractor dp;
      dp.when = Window(o, f);
      dp.center_W = r_.Vec3(r_.Required(o, "position_m", f + ".position_m"), f + ".position_m");
      r_.Maybe(o, "radius_m", f + ".", &dp.radius_m, [&](const YAML::Node& x, const std::string& g) {
        return r_.InRange(x, g, 0.005, 0.5);
      });
      const bool by_name = o["colour"].IsDefined(), by_hue = o["hue_deg"].IsDefined();
      if (by_name == by_hue) r_.Fail(f, "needs either colour (a marker sphere's name) or hue_deg");
      if (by_name) {
        dp.colour = r_.String(o["colour"], f + ".colour");
        bool known = false;
        for (const auto& sp : s->world.marker.spheres)
          if (sp.name == dp.colour) known = true, dp.hue_deg = sp.hue_deg;
        if (!known) r_.Fail(f + ".colour", "no marker sphere is named '" + dp.colour + "'");
      } else {
        dp.hue_deg = r_.InRange(o["hue_deg"], f + ".hue_deg", 0.0, 360.0);
      }
      s->image_disturbances.distractors.push_back(dp);
    });
    r_.ForEachMap(n, "light_steps", "disturbances.light_steps", {"time_s", "gain"},
                  [&](const YAML::Node& l, const std::string& f) {
      sim::ImageDisturbanceParams::LightStep ls;
      ls.time_s = r_.NonNegative(r_.Required(l, "time_s", f + ".time_s"), f + ".time_s");
      ls.gain = r_.InRange(r_.Required(l, "gain", f + ".gain"), f + ".gain", 0.0, 10.0);
      s->image_disturbances.light_steps.push_back(ls);
    });
  }

  void CameraWindows(const YAML::Node& n, const std::string& key, const std::string& f0,
                     std::vector<sim::CameraFaultParams::Window>* out) {
    r_.ForEachMap(n, key, f0 + key, {"start_s", "duration_s", "camera"}, [&](const YAML::Node& w, const std::string& f) {
      sim::CameraFaultParams::Window cw;
      cw.when = Window(w, f);
      r_.Maybe(w, "camera", f + ".", &cw.camera, [&](const YAML::Node& x, const std::string& g) {
        return static_cast<sim::CameraSel>(r_.Choice(x, g, kCameraNames));
      });
      out->push_back(cw);
    });
  }

  void Faults(const YAML::Node& root, Scenario* s) {
    const YAML::Node n = r_.Map(root, "faults", "faults", {"camera", "thruster_failures", "nan_pose"});
    if (!n.IsDefined()) return;
    const YAML::Node cam = r_.Map(n, "camera", "faults.camera", {"drop_probability", "drop_bursts", "freezes", "black", "disconnects"});
    if (cam.IsDefined()) {
      const std::string f = "faults.camera.";
      r_.Maybe(cam, "drop_probability", f, &s->camera.drop_probability,
               [&](const YAML::Node& x, const std::string& g) { return r_.InRange(x, g, 0.0, 1.0); });
      r_.ForEachMap(cam, "drop_bursts", f + "drop_bursts", {"start_s", "duration_s"},
                    [&](const YAML::Node& b, const std::string& g) { s->camera.drop_bursts.push_back(Window(b, g)); });
      CameraWindows(cam, "freezes", f, &s->camera.freezes);
      CameraWindows(cam, "black", f, &s->camera.black);
      CameraWindows(cam, "disconnects", f, &s->camera.disconnects);
    }
    r_.ForEachMap(n, "nan_pose", "faults.nan_pose", {"start_s", "duration_s"},
                  [&](const YAML::Node& w, const std::string& g) { s->nan_pose.push_back(Window(w, g)); });
    r_.ForEachMap(n, "thruster_failures", "faults.thruster_failures", {"time_s", "thruster"},
                  [&](const YAML::Node& e, const std::string& f) {
      sim::ThrusterFailure t;
      t.time_s = r_.NonNegative(r_.Required(e, "time_s", f + ".time_s"), f + ".time_s");
      t.thruster = static_cast<sim::ThrusterId>(
          r_.Choice(r_.Required(e, "thruster", f + ".thruster"), f + ".thruster", kThrusterNames));
      s->thruster_failures.push_back(t);
    });
  }

  // docs/scenarios.md "mismatch", docs/mismatch.md: the estimator's models differ from the truth.
  void Mismatch(const YAML::Node& root, sim::ModelMismatch* m) {
    const YAML::Node n = r_.Map(root, "mismatch", "mismatch", {"calibration", "marker"});
    if (!n.IsDefined()) return;
    const YAML::Node c = r_.Map(n, "calibration", "mismatch.calibration",
                                {"focal_error_pct", "focal_error_left_pct", "focal_error_right_pct",
                                 "principal_point_error_left_px", "principal_point_error_right_px", "baseline_error_m",
                                 "rotation_error_deg", "distortion_ignored_fraction"});
    std::string p = "mismatch.calibration.";
    auto& cal = m->calibration;
    auto pct = [&](const YAML::Node& x, const std::string& f) { return 0.01 * r_.InRange(x, f, -10.0, 10.0); };
    auto px = [&](const YAML::Node& x, const std::string& f) {
      if (!x.IsSequence() || x.size() != 2) r_.Fail(f, "must be a list of 2 numbers [du, dv] in px" + YamlReader::LineOf(x));
      return geometry::Vec2(r_.InRange(x[0], f + "[0]", -50.0, 50.0), r_.InRange(x[1], f + "[1]", -50.0, 50.0));
    };
    r_.Maybe(c, "focal_error_pct", p, &cal.focal_error_rel, pct);
    r_.Maybe(c, "focal_error_left_pct", p, &cal.focal_error_left_rel, pct);
    r_.Maybe(c, "focal_error_right_pct", p, &cal.focal_error_right_rel, pct);
    r_.Maybe(c, "principal_point_error_left_px", p, &cal.principal_point_error_left_px, px);
    r_.Maybe(c, "principal_point_error_right_px", p, &cal.principal_point_error_right_px, px);
    r_.Maybe(c, "baseline_error_m", p, &cal.baseline_error_m,
             [&](const YAML::Node& x, const std::string& f) { return r_.InRange(x, f, -0.05, 0.05); });
    r_.Maybe(c, "rotation_error_deg", p, &cal.rotation_error_rad,
             [&](const YAML::Node& x, const std::string& f) { return r_.InRange(x, f, -5.0, 5.0) * kDeg; });
    r_.Maybe(c, "distortion_ignored_fraction", p, &cal.distortion_ignored_fraction,
             [&](const YAML::Node& x, const std::string& f) { return r_.InRange(x, f, 0.0, 1.0); });
    const YAML::Node mk = r_.Map(n, "marker", "mismatch.marker",
                                 {"sphere_center_error_m", "sphere_center_offsets", "sphere_radius_error_m",
                                  "sphere_hue_error_deg", "seed"});
    p = "mismatch.marker.";
    auto& mm = m->marker;
    r_.Maybe(mk, "sphere_center_error_m", p, &mm.sphere_center_error_m,
             [&](const YAML::Node& x, const std::string& f) { return r_.InRange(x, f, 0.0, 0.01); });
    if (mk.IsDefined())
      r_.ForEachMap(mk, "sphere_center_offsets", p + "sphere_center_offsets", {"sphere", "offset_m"},
                    [&](const YAML::Node& o, const std::string& f) {
        sim::MarkerMismatch::Offset off;
        off.sphere = r_.String(r_.Required(o, "sphere", f + ".sphere"), f + ".sphere");
        off.offset_M = r_.Vec3(r_.Required(o, "offset_m", f + ".offset_m"), f + ".offset_m");
        mm.sphere_center_offsets.push_back(off);
      });
    r_.Maybe(mk, "sphere_radius_error_m", p, &mm.sphere_radius_error_m,
             [&](const YAML::Node& x, const std::string& f) { return r_.InRange(x, f, -0.01, 0.01); });
    r_.Maybe(mk, "sphere_hue_error_deg", p, &mm.sphere_hue_error_deg,
             [&](const YAML::Node& x, const std::string& f) { return r_.InRange(x, f, -90.0, 90.0); });
    if (const YAML::Node x = YamlReader::Optional(mk, "seed"); x.IsDefined()) {
      const long long v = r_.Integer(x, p + "seed");
      if (v < 0) r_.Fail(p + "seed", "must not be negative" + YamlReader::LineOf(x));
      mm.seed = static_cast<std::uint64_t>(v);
    }
  }

  YamlReader r_;
};

void EmitPose(YAML::Emitter& e, const char* key, const geometry::Isometry3& T) {
  const Vec3 p = T.translation();
  e << YAML::Key << key << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "position_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << p.z() << YAML::EndSeq;
  e << YAML::Key << "yaw_deg" << YAML::Value << geometry::RollPitchYaw(T.rotation()).z() / kDeg;
  e << YAML::EndMap;
}

void EmitVec(YAML::Emitter& e, const char* key, const Vec3& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq;
}

void EmitWindow(YAML::Emitter& e, const sim::TimeWindow& w) {
  e << YAML::Key << "start_s" << YAML::Value << w.start_s << YAML::Key << "duration_s" << YAML::Value << w.duration_s;
}

}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& source,
                       const std::vector<YamlOverride>& overrides) {
  return ScenarioParser(source).Parse(text, overrides);
}

Scenario ParseScenario(const std::string& text, const std::string& source) { return ParseScenario(text, source, {}); }

Scenario LoadScenario(const std::string& path, const std::vector<YamlOverride>& overrides) {
  return ParseScenario(io::ReadFileBytes(path), path, overrides);
}

Scenario LoadScenario(const std::string& path) { return LoadScenario(path, {}); }

namespace {

// FormatScenario's sections, each written into the open top-level map of `e`.

// The estimator's kind, then the one of its alternative budget keys in force, then the rest;
// then the library options' maps with only the keys the scenario changed.
void EmitEstimator(YAML::Emitter& e, const Scenario& s) {
  const params::Table<sim::EstimatorConfig>& estimator_fields = pipeline::EstimatorFields();
  e << YAML::Key << "estimator" << YAML::Value << YAML::BeginMap;
  WriteField(e, estimator_fields.front(), s.estimator);
  if (s.estimator.budget.generations > 0) {
    e << YAML::Key << "generations" << YAML::Value << s.estimator.budget.generations;
  } else {
    e << YAML::Key << "budget_ms" << YAML::Value << 1e3 * s.estimator.budget.budget_s;
  }
  WriteFields(e, estimator_fields, s.estimator, 1);
  // The library options' maps, only the keys a scenario changed (most change none).
  const Scenario d;
  WriteChangedSection(e, "search_space", estimation::SearchSpaceFields(), s.estimator.options.space,
                      d.estimator.options.space);
  WriteChangedSection(e, "rmga", optim::RmgaFields(), s.estimator.options.ga, d.estimator.options.ga);
  WriteChangedSection(e, "refinement", estimation::RefineFields(), s.estimator.options.refine,
                      d.estimator.options.refine);
  WriteChangedSection(e, "masks", vision::MaskFields(), s.estimator.options.mask, d.estimator.options.mask);
  WriteChangedSection(e, "frame_guard", estimation::FrameGuardFields(), s.frame_guard, d.frame_guard);
  e << YAML::EndMap;
}

// The vehicle: the preset, then only the lists the scenario changed (a preset's own values
// would lose digits at the emitter's precision and no longer reproduce the run exactly).
void EmitVehicle(YAML::Emitter& e, const Scenario& s) {
  e << YAML::Key << "vehicle" << YAML::Value << YAML::BeginMap << YAML::Key << "preset" << YAML::Value << s.vehicle_preset;
  const sim::VehicleParams preset_vehicle = VehiclePreset(s.vehicle_preset);
  for (const auto& [key, vec, base] : {std::tuple{"added_mass", &s.vehicle.added_mass, &preset_vehicle.added_mass},
                                       std::tuple{"linear_damping", &s.vehicle.linear_damping, &preset_vehicle.linear_damping},
                                       std::tuple{"quadratic_damping", &s.vehicle.quadratic_damping, &preset_vehicle.quadratic_damping}}) {
    if (*vec == *base) continue;
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 6; ++k) e << (*vec)[k];
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

// Pushes, the current, and the image disturbances (bubbles, occluders, distractors, light).
void EmitDisturbances(YAML::Emitter& e, const Scenario& s) {
  e << YAML::Key << "disturbances" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "pushes" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : s.disturbances.pushes) {
    e << YAML::BeginMap << YAML::Key << "time_s" << YAML::Value << p.start_s
      << YAML::Key << "axis" << YAML::Value << kAxisNames[static_cast<int>(p.axis)]
      << YAML::Key << "duration_s" << YAML::Value << p.duration_s;
    if (p.axis == sim::PushAxis::kYaw) {
      e << YAML::Key << "yaw_deg" << YAML::Value << p.yaw_rad / kDeg;
    } else {
      e << YAML::Key << "displacement_m" << YAML::Value << p.displacement_m
        << YAML::Key << "frame" << YAML::Value << (p.frame == sim::PushFrame::kWorld ? "world" : "vehicle");
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  const auto& cp = s.disturbances.current;
  e << YAML::Key << "current" << YAML::Value << YAML::BeginMap;
  EmitVec(e, "velocity_mps", cp.mean_W_m_per_s);
  e << YAML::Key << "variation" << YAML::Value
    << (cp.variation == sim::CurrentVariation::kSteady ? "steady"
        : cp.variation == sim::CurrentVariation::kSinusoid ? "sinusoid" : "random_walk");
  EmitVec(e, "amplitude_mps", cp.amplitude_W_m_per_s);
  e << YAML::Key << "period_s" << YAML::Value << cp.period_s
    << YAML::Key << "correlation_time_s" << YAML::Value << cp.correlation_time_s << YAML::EndMap;
  e << YAML::Key << "bubbles" << YAML::Value << YAML::BeginSeq;
  for (const auto& b : s.image_disturbances.bubbles) {
    e << YAML::BeginMap;
    EmitWindow(e, b.when);
    WriteFields(e, BubblesFields(), b);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "occluders" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : s.image_disturbances.occluders) {
    e << YAML::BeginMap;
    EmitWindow(e, o.when);
    e << YAML::Key << "sphere" << YAML::Value << o.sphere << YAML::Key << "fraction" << YAML::Value << o.fraction << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "distractors" << YAML::Value << YAML::BeginSeq;
  for (const auto& ds : s.image_disturbances.distractors) {
    e << YAML::BeginMap;
    EmitWindow(e, ds.when);
    EmitVec(e, "position_m", ds.center_W);
    e << YAML::Key << "radius_m" << YAML::Value << ds.radius_m;
    if (!ds.colour.empty()) e << YAML::Key << "colour" << YAML::Value << ds.colour;
    else e << YAML::Key << "hue_deg" << YAML::Value << ds.hue_deg;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "light_steps" << YAML::Value << YAML::BeginSeq;
  for (const auto& l : s.image_disturbances.light_steps)
    e << YAML::BeginMap << YAML::Key << "time_s" << YAML::Value << l.time_s << YAML::Key << "gain" << YAML::Value << l.gain << YAML::EndMap;
  e << YAML::EndSeq << YAML::EndMap;
}

// Camera faults, thruster failures, NaN poses.
void EmitFaults(YAML::Emitter& e, const Scenario& s) {
  e << YAML::Key << "faults" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "drop_probability" << YAML::Value << s.camera.drop_probability;
  e << YAML::Key << "drop_bursts" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : s.camera.drop_bursts) {
    e << YAML::BeginMap;
    EmitWindow(e, w);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  for (const auto& [key, list] : {std::pair{"freezes", &s.camera.freezes}, std::pair{"black", &s.camera.black},
                                  std::pair{"disconnects", &s.camera.disconnects}}) {
    e << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (const auto& w : *list) {
      e << YAML::BeginMap;
      EmitWindow(e, w.when);
      e << YAML::Key << "camera" << YAML::Value << sim::CameraSelName(w.camera) << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  e << YAML::Key << "thruster_failures" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : s.thruster_failures)
    e << YAML::BeginMap << YAML::Key << "time_s" << YAML::Value << t.time_s << YAML::Key << "thruster"
      << YAML::Value << kThrusterNames[static_cast<int>(t.thruster)] << YAML::EndMap;
  e << YAML::EndSeq;
  e << YAML::Key << "nan_pose" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : s.nan_pose) {
    e << YAML::BeginMap;
    EmitWindow(e, w);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
}

// The estimator's calibration and marker mismatch.
void EmitMismatch(YAML::Emitter& e, const Scenario& s) {
  const auto& cal = s.mismatch.calibration;
  auto px = [&](const char* key, const geometry::Vec2& v) {
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << YAML::EndSeq;
  };
  e << YAML::Key << "mismatch" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "calibration" << YAML::Value << YAML::BeginMap
    << YAML::Key << "focal_error_pct" << YAML::Value << 100.0 * cal.focal_error_rel
    << YAML::Key << "focal_error_left_pct" << YAML::Value << 100.0 * cal.focal_error_left_rel
    << YAML::Key << "focal_error_right_pct" << YAML::Value << 100.0 * cal.focal_error_right_rel;
  px("principal_point_error_left_px", cal.principal_point_error_left_px);
  px("principal_point_error_right_px", cal.principal_point_error_right_px);
  e << YAML::Key << "baseline_error_m" << YAML::Value << cal.baseline_error_m
    << YAML::Key << "rotation_error_deg" << YAML::Value << cal.rotation_error_rad / kDeg
    << YAML::Key << "distortion_ignored_fraction" << YAML::Value << cal.distortion_ignored_fraction << YAML::EndMap;
  const auto& mk = s.mismatch.marker;
  e << YAML::Key << "marker" << YAML::Value << YAML::BeginMap
    << YAML::Key << "sphere_center_error_m" << YAML::Value << mk.sphere_center_error_m
    << YAML::Key << "sphere_center_offsets" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : mk.sphere_center_offsets) {
    e << YAML::BeginMap << YAML::Key << "sphere" << YAML::Value << o.sphere;
    EmitVec(e, "offset_m", o.offset_M);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq
    << YAML::Key << "sphere_radius_error_m" << YAML::Value << mk.sphere_radius_error_m
    << YAML::Key << "sphere_hue_error_deg" << YAML::Value << mk.sphere_hue_error_deg;
  if (mk.seed) e << YAML::Key << "seed" << YAML::Value << *mk.seed;  // absent: the scenario's seed
  e << YAML::EndMap << YAML::EndMap;
}

}  // namespace

std::string FormatScenario(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "description" << YAML::Value << s.description;
  e << YAML::Key << "mode" << YAML::Value << sim::RunModeName(s.mode);
  e << YAML::Key << "duration_s" << YAML::Value << s.duration_s;
  e << YAML::Key << "stop_after_docked_s" << YAML::Value << s.stop_after_docked_s;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  EmitPose(e, "start", s.start_W_T_H);
  EmitPose(e, "marker_pose", s.world.station.W_T_M);
  EmitEstimator(e, s);
  WriteSection(e, "controller", control::ControllerFields(), s.controller);
  WriteSection(e, "docking", docking::DockingFields(), s.docking);
  WriteSection(e, "image", sim::ImageFields(), s.image);
  WriteSection(e, "thruster", sim::ThrusterFields(), s.thruster);
  EmitVehicle(e, s);
  EmitDisturbances(e, s);
  EmitFaults(e, s);
  EmitMismatch(e, s);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace stereodock::sim
