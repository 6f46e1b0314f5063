// Robustness sweep (issue 4): both estimators (RM-GA + refinement, blob baseline) on frames
// of the pool renderer with known truth, per disturbance and severity, and per model
// mismatch (the estimators' calibration or marker model off the truth, docs/mismatch.md).
// Pure pieces: the config (sweeps/*.yaml), the seeded poses, the image disturbances applied
// after rendering, one cell's evaluation, and its CSV / markdown rows. `stereodock sweep`
// (apps/cmd_sweep.cc) runs them and plots with scripts/plot_sweep.py; docs/robustness.md
// has the results.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/estimation/estimator_select.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/io/yaml_overrides.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/sim/model_mismatch.h"
#include "stereodock/world/world.h"

namespace stereodock::report {

/// What is disturbed; the meaning and unit of a severity per kind (docs/robustness.md):
enum class DisturbanceKind {
  kClean,         ///< nothing (severity 0)
  kBubbles,       ///< air bubbles per frame in front of the marker (count, r 2-5 mm)
  kOcclusion,     ///< hidden fraction 0..1 of `sphere` (a name or "all"), grey occluder
  kTurbidity,     ///< water turbidity τ 0..1
  kLight,         ///< global light gain (1 = default)
  kLed,           ///< LED power relative to the default (0 = LEDs off)
  kNoise,         ///< Gaussian sensor noise σ, DN
  kSaltPepper,    ///< fraction 0..1 of pixels set to black or white
  kDistractors,   ///< count of spheres in the marker's colours (cycling red, green, blue) off the marker
  kMotionBlur,    ///< horizontal linear blur kernel length, px
  kNoMarkerAway,  ///< vehicle turned away (60-120° yaw): no marker; severity = distractor count
  kNoMarkerFar,   ///< marker 1.15-1.6 m ahead, outside the search range; severity = distractor count
  // Renderer fidelity (issue 16 part 3, report/sweep_fidelity.h): what an independent renderer
  // showed and the default scene does not.
  kKeyLight,          ///< share 0..0.98 of the marker face's light from a key light (0 = flat, ambient only)
  kShadows,           ///< backing plate, key light of this share, soft shadows of the marker
  kHardShadows,       ///< the same with hard shadows
  kArmGrey,           ///< grey albedo 0..1 of the arms, hub and post (default 0.55)
  kWhitePlate,        ///< backing plate of this grey albedo 0..1 behind the marker (default 0.5)
  kPalePool,          ///< pool tiles blended towards white, 0..1
  kSpherePx,          ///< sphere image radius, px (marker at the distance that gives it)
  kGamma,             ///< both cameras gamma-encoded, severity = gamma (1 = linear, as rendered)
  kGammaRight,        ///< the right camera only gamma-encoded
  kWhiteBalanceRight, ///< the right camera warmer by w: gains (B, G, R) = (1 - w, 1, 1 + w)
  // Model mismatch (issue 16, docs/mismatch.md): clean frames of the true rig and marker, the
  // estimators built with perturbed copies (sim/model_mismatch.h). One block, in this order.
  kMismatchFocal,           ///< focal-length error of `camera` (fx and fy), % (+1 = 1 % longer)
  kMismatchPrincipalPoint,  ///< principal-point offset Δcx of `camera`, px
  kMismatchBaseline,        ///< baseline error along T, mm
  kMismatchRotation,        ///< right camera turned about its vertical axis through its centre, deg (+ = toe-out)
  kMismatchDistortion,      ///< fraction 0..1 of the lens distortion the estimator ignores (needs a distorted `calibration`)
  kMismatchSphereCenter,    ///< every sphere centre displaced by this, mm, direction drawn per pose and sphere
  kMismatchSphereRadius,    ///< sphere radius error, mm
  kMismatchSphereHue,       ///< sphere hue error, deg
};
const char* DisturbanceKindName(DisturbanceKind kind);
/// True for the kinds whose frames have no marker inside the search range.
bool IsNoMarker(DisturbanceKind kind);
/// True for the model-mismatch kinds (kMismatchFocal ... kMismatchSphereHue).
bool IsMismatch(DisturbanceKind kind);

struct DisturbanceSpec {
  DisturbanceKind kind = DisturbanceKind::kClean;
  std::string name;    ///< unique label (default: the kind's name, "occlusion_<sphere>", "<kind>_<camera>")
  std::string sphere;  ///< kOcclusion only: a marker sphere's name or "all"
  /// kMismatchFocal and kMismatchPrincipalPoint only: "left", "right" or "both" cameras.
  std::string camera = "both";
  std::vector<double> severities{0.0};
};

/// The estimator's mismatch of a mismatch kind at `severity` (in the kind's unit); zero for
/// the other kinds. The sphere-centre directions are drawn from `marker_seed`.
sim::ModelMismatch MismatchFor(const DisturbanceSpec& spec, double severity, std::uint64_t marker_seed = 1);

struct SweepConfig {
  std::uint64_t seed = 1;     ///< poses, estimator seeds, noise, bubbles, distractors
  int poses = 40;             ///< N per cell
  int frames = 10;            ///< K frames of the still scene per pose for the RM-GA (cold start)
  int generations = 30;       ///< RM-GA generations per frame (fixed: reproducible)
  double marker_min_m = 0.4;  ///< marker distance ahead (x of H_T_M), m
  double marker_max_m = 0.9;
  double yaw_abs_deg = 10.0;         ///< relative yaw uniform in ±this, deg
  double roll_pitch_abs_deg = 2.0;   ///< relative roll and pitch, deg
  double false_lock_mm = 20.0;       ///< a detection farther than this from the truth is a false lock
  /// Overrides EstimatorOptions::unconfirmed_detection_threshold of the RM-GA (< 0: keep the
  /// estimator's default). For experiments: with 0.5 a GA pose the refinement could not
  /// confirm (e.g. one sphere fully hidden) counts as detected at the paper's F >= 0.5.
  double rmga_unconfirmed_threshold = -1.0;
  /// Overrides RefineOptions::partial_pose of the RM-GA (a pose from all spheres but one,
  /// docs/occlusion.md). For experiments: false drops the partial pose only (the refinement
  /// still runs from GA F >= refine_min_fitness, 0.4).
  bool rmga_partial_pose = true;
  std::vector<estimation::EstimatorKind> estimators{estimation::EstimatorKind::kRmga,
                                                    estimation::EstimatorKind::kBlob};
  std::vector<DisturbanceSpec> disturbances;
  /// Stereo calibration file of the rig (renderer and, with its mismatch, estimators); empty:
  /// the default rig. LoadSweepConfig resolves a relative path against the sweep file's folder.
  std::string calibration;
  /// The pages of docs/ whose figures this sweep makes (`docs:` in the file); informative,
  /// for `stereodock report --all`, which runs the sweeps that name one.
  std::vector<std::string> docs;

  /// `field` (dotted path) and `why` on failure.
  bool IsValid(std::string* field, std::string* why) const;
};

/// Parses a sweep file's text (`source` names it in errors). Unknown keys, wrong types,
/// out-of-range severities and unknown sphere names are InputErrors naming file and field.
/// `overrides` (`--set KEY=VALUE`, io/yaml_overrides.h) are set in the file's map before it
/// is read, and errors about them name `--set KEY`.
SweepConfig ParseSweepConfig(const std::string& yaml_text, const std::string& source,
                             const marker::MarkerModel& marker = marker::MarkerModel::Default(),
                             const std::vector<io::YamlOverride>& overrides = {});
SweepConfig LoadSweepConfig(const std::string& path,
                            const marker::MarkerModel& marker = marker::MarkerModel::Default());
/// LoadSweepConfig of a file's text already read (`path` names it and anchors a relative
/// `calibration`): a sweep shard's manifest carries the text (report/sweep_shard.h).
SweepConfig ParseSweepFile(const std::string& yaml_text, const std::string& path,
                           const marker::MarkerModel& marker = marker::MarkerModel::Default(),
                           const std::vector<io::YamlOverride>& overrides = {});
/// The text of a sweep file with `--set KEY=VALUE` overrides applied (io/yaml_overrides.h;
/// dotted keys as in the file, e.g. `poses=20`, `disturbances=[{kind: clean}]`): the file's
/// map with each key set, emitted as YAML under a comment naming the file and the overrides.
/// Without overrides, `yaml_text` unchanged. What a shard's manifest records (so that shards
/// of different overrides do not merge); the run itself reads the file with ParseSweepFile and
/// the overrides, whose errors keep the file's line numbers. Throws InputError for a
/// malformed file (path) or an override through a non-map value.
std::string SweepTextWithOverrides(const std::string& yaml_text, const std::string& path,
                                   const std::vector<io::YamlOverride>& overrides);
/// Checks the mismatch cells against the rig they will run on: every calibration mismatch
/// must leave a rig (sim::CalibrationMismatch::FitsRig), and kMismatchDistortion needs a rig
/// with lens distortion. Throws InputError(source, "disturbances[i]...", reason).
void CheckSweepFitsRig(const SweepConfig& config, const geometry::StereoRig& rig, const std::string& source);

/// The N marker poses H_T_M of a sweep: x uniform in [marker_min_m, marker_max_m], y and z
/// uniform with every sphere at least 4 px inside both images and no part of a sphere hidden
/// from either camera by the docking block or the vehicle's rod, yaw/roll/pitch uniform in
/// their ranges. `far` draws x in 1.15..1.6 m instead (beyond the search range).
std::vector<geometry::Isometry3> SweepPoses(const SweepConfig& config, const geometry::StereoRig& rig,
                                            const world::World& world, bool far = false);

/// Sets `fraction` of the pixels (chosen by a generator seeded with `seed`) to black or
/// white (half each, all channels). CV_8UC3.
void ApplySaltPepper(cv::Mat* bgr, double fraction, std::uint64_t seed);
/// Horizontal linear motion blur: cv::filter2D with a 1 × length_px box kernel (centred,
/// border replicated). length_px <= 1 leaves the image unchanged.
void ApplyMotionBlur(cv::Mat* bgr, int length_px);

/// Fraction (0..1) of the marker spheres' silhouettes covered by `bubbles` (in H), mean over
/// both cameras (rays through a grid on each sphere's cross-section disc).
double BubbleCoverage(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                      const geometry::Isometry3& H_T_M, const std::vector<render::Bubble>& bubbles);

/// One pose of a cell (the `sweep_poses.csv` rows): what the estimator's last frame gave.
struct PoseOutcome {
  int pose = 0;                ///< index into the cell's poses
  geometry::Vec3 true_position_H = geometry::Vec3::Zero();  ///< of H_T_M, m
  bool detected = false;
  /// |p_est - p_true| (mm), its signed part along the viewing direction p_true/|p_true|
  /// (mm, > 0: estimate too far) and the rotation error (deg); NaN when not detected or
  /// when the cell has no truth (no_marker_away).
  double error_mm = NAN, along_mm = NAN, rotation_deg = NAN;
};

/// One cell: a disturbance at one severity, one estimator.
struct CellResult {
  std::string disturbance;  ///< DisturbanceSpec::name
  DisturbanceKind kind = DisturbanceKind::kClean;
  double severity = 0.0;
  estimation::EstimatorKind estimator = estimation::EstimatorKind::kRmga;
  bool marker_present = true;  ///< false in the no-marker cells
  int poses = 0;
  int detected = 0;            ///< poses with the (last) frame detected
  int false_locks = 0;         ///< detected but > false_lock_mm from the truth (marker cells)
  double detection_rate = 0.0; ///< detected / poses (marker cells)
  double false_detection_rate = 0.0;  ///< detected / poses in no-marker cells, false_locks / poses else
  double pos_median_mm = 0.0, pos_p95_mm = 0.0;    ///< over detected poses (NaN if none)
  double rot_median_deg = 0.0, rot_p95_deg = 0.0;
  double time_ms = 0.0;        ///< mean estimator time per frame
  std::string measure_name;    ///< what `measure` is ("" if nothing)
  double measure = 0.0;        ///< mean over poses: hidden fraction, bubble coverage, transmittance...
  /// Signed median over detected poses of 100 (x_est - x_true) / x_true: the depth error in %
  /// (x of H_T_M, against the true H).
  double depth_rel_median_pct = 0.0;
  /// Mismatch kinds (NaN otherwise): the geometric prediction's median position error (mm)
  /// and signed median depth error (%) over the same poses (report/mismatch_prediction.h).
  double pred_pos_median_mm = NAN, pred_depth_rel_median_pct = NAN;
  std::vector<PoseOutcome> pose_outcomes;  ///< one per pose, in pose order
};

/// Evaluates cells: holds the rig, the world and the default renderer. Const, thread-safe.
class SweepEvaluator {
 public:
  SweepEvaluator(const SweepConfig& config, const geometry::StereoRig& rig, const world::World& world);
  ~SweepEvaluator();

  /// Every pose of the config under `spec` at `severity`, once per estimator of the config
  /// (same frames for all). Per pose the RM-GA starts cold (a fresh PoseEstimator seeded
  /// with seed and pose index) and gets `frames` frames of the still scene (fresh noise,
  /// bubbles and salt-and-pepper per frame) at `generations` each; its last frame counts.
  /// The blob estimator gets the last frame only. Mismatch kinds: the frames are rendered
  /// with the true rig and marker, both estimators are built with MismatchFor(spec, severity)
  /// applied to them (the sphere-centre directions drawn per pose), and errors are against
  /// the true pose in the true H.
  std::vector<CellResult> Evaluate(const DisturbanceSpec& spec, double severity) const;

  const std::vector<geometry::Isometry3>& poses() const { return poses_; }

 private:
  SweepConfig config_;
  geometry::StereoRig rig_;
  world::World world_;
  std::unique_ptr<render::SceneRenderer> renderer_;
  std::vector<geometry::Isometry3> poses_, far_poses_;
};

std::string SweepCsvHeader();
std::string SweepCsvRow(const CellResult& r);
/// `sweep_poses.csv`: one row per pose of every cell (the tails of a cell's statistics).
std::string SweepPosesCsvHeader();
std::string SweepPosesCsvRows(const CellResult& r);  ///< newline-terminated rows
/// Markdown: one table per disturbance (severity, measure, both estimators side by side).
std::string SweepMarkdown(const SweepConfig& config, const std::vector<CellResult>& results);

}  // namespace stereodock::report
