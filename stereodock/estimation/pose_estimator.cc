// Pose estimator: masks -> RM-GA -> refinement, one stereo frame at a time.
#include "stereodock/estimation/pose_estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <omp.h>

#include "stereodock/estimation/estimator_options_fields.h"

namespace stereodock::estimation {

using Clock = std::chrono::steady_clock;

bool MotionPredictionOptions::IsValid(std::string* why) const {
  // Every range is the field table's (estimator_options_fields.cc); named as EstimatorOptions' member.
  std::string key, reason;
  if (params::CheckFields(MotionPredictionFields(), *this, &key, &reason)) return true;
  if (why) *why = "prediction." + key + " " + reason;
  return false;
}

bool EstimatorOptions::IsValid(std::string* why) const {
  if (!space.IsValid(why)) return false;
  if (!prediction.IsValid(why)) return false;
  if (!ga.IsValid(why)) return false;
  if (!fitness.IsValid(why)) return false;
  if (!refine.IsValid(why)) return false;
  if (!ideal_view.IsValid(why)) return false;
  if (!mask.IsValid(why)) {
    if (why) *why = "mask: " + *why;
    return false;
  }
  // Its own members' ranges are the field table's (estimator_options_fields.cc).
  return params::CheckFields(EstimatorOptionsFields(), *this, why);
}

bool FrameBudget::IsValid(std::string* why) const {
  if (generations > 0) return true;
  if (generations == 0 && budget_s > 0.0 && std::isfinite(budget_s)) return true;
  if (why) *why = "a frame needs a positive generation count or a positive time budget";
  return false;
}

const char* FrameStatusName(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk: return "ok";
    case FrameStatus::kInvalidFrame: return "invalid_frame";
  }
  return "unknown";
}

namespace {
EstimatorOptions Validated(const EstimatorOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("estimator options: " + why);
  return o;
}
}  // namespace

PoseEstimator::PoseEstimator(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                             const EstimatorOptions& options, std::uint64_t seed, optim::TimeSource clock)
    : rig_(rig),
      marker_(marker),
      options_(Validated(options)),
      ideal_(rig, options.ideal_view),
      fitness_(ideal_.rig(), marker, options.fitness),
      ga_(options.space.Box(), options.ga, seed),
      masker_(marker, options.mask),
      clock_(std::move(clock)) {}

Clock::time_point PoseEstimator::Now() const { return clock_ ? clock_() : Clock::now(); }

void PoseEstimator::Reset() {
  ga_.Randomize();
  history_size_ = 0;
}

geometry::Isometry3 ExtrapolatePose(const geometry::Isometry3& a, double t_a,
                                    const geometry::Isometry3& b, double t_b, double t) {
  // a to b in H, carried on for (t - t_b) / (t_b - t_a) of the same interval.
  return geometry::PowerOfMotion(b * a.inverse(), (t - t_b) / (t_b - t_a)) * b;
}

bool PoseEstimator::InjectPrediction(double time_s) {
  const MotionPredictionOptions& o = options_.prediction;
  if (!o.enabled || history_size_ < 2) return false;
  const Detection& a = history_[0];
  const Detection& b = history_[1];
  const double gap_ab = b.time_s - a.time_s, gap_now = time_s - b.time_s;
  if (!(gap_ab > 0.0 && gap_ab <= o.max_gap_s + 1e-9 && gap_now > 0.0 && gap_now <= o.max_gap_s + 1e-9))
    return false;
  const geometry::Isometry3 p = ExtrapolatePose(a.H_T_M, a.time_s, b.H_T_M, b.time_s, time_s);
  const std::vector<double> x = options_.space.FromPose(p);
  for (const double v : x)
    if (!std::isfinite(v)) return false;
  // Its fitness is unknown until the GA rescores the population; the worst's is kept.
  ga_.Inject(x, ga_.population().back().fitness);
  return true;
}

void PoseEstimator::EvaluateCandidates(const double* params, int count, double* fitness) const {
  const int dim = options_.space.dim();
  // Interleaved static schedule: a generation's batch is the offspring (near the marker,
  // the costly candidates) followed by the random re-seeds (often partly off the images,
  // cheap), so contiguous halves would load one thread with most of the work. Each
  // candidate's fitness is a pure function, so the result does not depend on the threads.
#pragma omp parallel for num_threads(options_.threads) schedule(static, 1) if (options_.threads > 1)
  for (int k = 0; k < count; ++k) {
    fitness[k] = fitness_.Evaluate(codes(), options_.space.ToPose(params + k * dim));
  }
}

FrameEstimate PoseEstimator::ProcessFrame(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                          const FrameBudget& budget, double time_s) {
  const auto t0 = Now();
  FrameEstimate out;
  // The frame's time: given, or one nominal period after the previous frame's.
  if (!std::isfinite(time_s))
    time_s = std::isfinite(last_time_s_) ? last_time_s_ + options_.prediction.frame_period_s : 0.0;
  last_time_s_ = time_s;
  std::string why;
  if (!budget.IsValid(&why)) {
    out.message = why;
    return out;
  }
  const cv::Mat* images[2] = {&left_bgr, &right_bgr};
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& im = *images[c];
    const char* side = geometry::SideName(geometry::kSides[c]);
    if (im.empty()) {
      out.message = std::string(side) + " image is empty";
      return out;
    }
    if (im.type() != CV_8UC3) {
      out.message = std::string(side) + " image is not 8-bit 3-channel";
      return out;
    }
    if (im.cols != rig_.width() || im.rows != rig_.height()) {
      out.message = std::string(side) + " image is " + std::to_string(im.cols) + "x" +
                    std::to_string(im.rows) + ", calibration expects " +
                    std::to_string(rig_.width()) + "x" + std::to_string(rig_.height());
      return out;
    }
  }
  masker_.ComputeStereo(left_bgr, right_bgr, &codes_);  // adapts the gates to the frame
  if (ideal_.active()) {
    const auto t_remap = Now();
    ideal_.Remap(codes_, &ideal_codes_);
    out.remap_s = std::chrono::duration<double>(Now() - t_remap).count();
    out.ideal_view = true;
  }
  const auto t_mask = Now();
  out.mask_s = std::chrono::duration<double>(t_mask - t0).count();

  optim::StopRule stop;
  stop.clock = clock_;
  if (budget.generations > 0) {
    stop.max_generations = budget.generations;
  } else {
    stop.max_generations = 0;
    const double reserve = options_.refine_enabled ? refine_reserve_s_ : 0.0;
    stop.deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(budget.budget_s - reserve));
  }
  const optim::BatchObjective objective = [this](const double* p, int n, double* f) {
    EvaluateCandidates(p, n, f);
  };
  out.predicted = InjectPrediction(time_s);
  const optim::RmgaSummary ga = ga_.Step(objective, stop);
  const auto t_ga = Now();
  out.ga_s = std::chrono::duration<double>(t_ga - t_mask).count();
  out.generations = ga.generations;
  out.evaluations = ga.evaluations;
  out.ga_H_T_M = options_.space.ToPose(ga.best.data());
  out.ga_fitness = ga.best_fitness;
  out.H_T_M = out.ga_H_T_M;
  out.fitness = out.ga_fitness;

  // Refine only a (nearly) detected marker: polishing noise would be meaningless.
  if (options_.refine_enabled &&
      ga.best_fitness >= std::min(options_.refine_min_fitness, options_.detection_threshold)) {
    const bool yaw_only = options_.space.dof == SearchDof::kFour;
    // Scores on the same codes as the GA; the edges on the cameras' own, through the lens,
    // and on their images (colour edges).
    const std::array<cv::Mat, 2> bgr{left_bgr, right_bgr};
    const RefineResult r =
        RefinePose(fitness_, codes(), rig_, codes_, out.ga_H_T_M, options_.refine, yaw_only, &bgr);
    if (r.ok && options_.space.Contains(r.H_T_M)) {
      const double f = fitness_.Evaluate(codes(), r.H_T_M);
      // Accept unless the refined pose explains the images clearly worse than the GA's;
      // a partial pose also needs the left-out sphere's place not to contradict it.
      double f_missing = 0.0, f_other = -1.0;
      if (r.partial()) {
        const geometry::Vec3 c = r.H_T_M * marker_.spheres[r.missing].center_M;
        f_missing = fitness_.SphereFitness(codes(), r.missing, c);
        for (int j = 0; j < marker_.size(); ++j)
          if (j != r.missing) f_other = std::max(f_other, fitness_.SphereFitness(codes(), j, c));
      }
      if (r.partial() && f_missing < options_.partial_missing_min_fitness) {
        out.message = "partial pose rejected: " + marker_.spheres[r.missing].name +
                      " seen around its predicted place";
      } else if (r.partial() && f_other > options_.partial_missing_max_other) {
        out.message = "partial pose rejected: another colour where " +
                      marker_.spheres[r.missing].name + " should be";
      } else if (f >= ga.best_fitness - 0.1 && f >= options_.detection_threshold) {
        out.H_T_M = r.H_T_M;
        out.fitness = f;
        out.refined = true;
        out.spheres_used = r.spheres_used;
        if (r.partial())
          out.message = "partial pose: " + marker_.spheres[r.missing].name +
                        (r.turn_from_missing ? " turned by its visible edges" : " not used");
        // Carry the refined pose into the next frame's population.
        const auto x = options_.space.FromPose(r.H_T_M);
        ga_.Inject(x, f);
      } else {
        out.message = "refinement rejected: fitness fell";
      }
    } else {
      out.message = r.ok ? "refinement rejected: outside the search space" : r.why_failed;
    }
    const auto t_ref = Now();
    out.refine_s = std::chrono::duration<double>(t_ref - t_ga).count();
    refine_reserve_s_ = refine_reserve_s_ == 0.0 ? out.refine_s
                                                 : 0.8 * refine_reserve_s_ + 0.2 * out.refine_s;
  }
  {
    const auto& sp = options_.space;
    const geometry::Vec3 p = out.H_T_M.translation();
    const double lo[3] = {sp.x_min_m, sp.y_min_m, sp.z_min_m}, hi[3] = {sp.x_max_m, sp.y_max_m, sp.z_max_m};
    for (int d = 0; d < 3; ++d) {
      const double margin = options_.boundary_margin_fraction * (hi[d] - lo[d]);
      out.on_boundary |= p[d] < lo[d] + margin || p[d] > hi[d] - margin;
    }
  }
  {
    // The terms of F at the pose finally chosen, once per frame (one evaluation).
    const FitnessDetail det = fitness_.EvaluateDetail(codes(), out.H_T_M);
    out.weakest_sphere_cover = 1.0;
    for (int i = 0; i < marker_.size(); ++i) {
      out.sphere_cover[i] = std::min(det.inner_fraction[0][i], det.inner_fraction[1][i]);
      out.weakest_sphere_cover = std::min(out.weakest_sphere_cover, out.sphere_cover[i]);
    }
  }
  const bool unconfirmed = options_.refine_enabled && !out.refined;
  const double threshold = unconfirmed ? std::max(options_.detection_threshold, options_.unconfirmed_detection_threshold)
                                       : options_.detection_threshold;
  out.detected = out.fitness >= threshold && !out.on_boundary;
  if (out.detected) {  // the newest detection in [1], the one before in [0]
    history_[0] = history_[1];
    history_[1] = Detection{out.H_T_M, time_s};
    history_size_ = std::min(history_size_ + 1, 2);
  }
  if (out.on_boundary && out.message.empty()) out.message = "best pose on the search box's edge";
  out.status = FrameStatus::kOk;
  out.total_s = std::chrono::duration<double>(Now() - t0).count();
  return out;
}

}  // namespace stereodock::estimation
