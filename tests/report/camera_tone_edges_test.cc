// The colour edges decode each camera's tone curve (estimation::RefineOptions::camera_tone,
// docs/fitness.md §4, 2a "The camera's tone curve"), on the scene renderer's images with the
// right camera gamma-encoded (the fidelity sweep's gamma_right kind): measured at the TRUE
// sphere centres, the colour edges' centre shift in x in each camera (the first harmonic of
// the edges' offsets from the exact silhouette) and its difference between the cameras, the
// disparity error that becomes a depth error.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "stereodock/estimation/refine.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/report/sweep.h"
#include "stereodock/report/sweep_fidelity.h"
#include "stereodock/vision/hue_masks.h"
#include "stereodock/world/world.h"
#include "tests/report/edge_harmonics.h"

namespace stereodock::report {
namespace {

using geometry::Vec2;
using geometry::Vec3;

struct EdgeErrors {
  double mean_disparity_px = 0.0, rms_disparity_px = 0.0;
  double right_minus_left_offset_px = 0.0;  // mean of the right camera's mean offset less the left's
  int spheres = 0;
};

// Over 20 sweep poses (0.4-0.9 m) rendered with `render_options`, the colour edges found with
// `refine` at the true centres.
EdgeErrors MeasureEdges(const render::SceneRenderOptions& render_options, const estimation::RefineOptions& refine) {
  SweepConfig cfg;
  cfg.seed = 1;
  cfg.poses = 20;
  cfg.marker_min_m = 0.4;
  cfg.marker_max_m = 0.9;
  const geometry::StereoRig rig = geometry::StereoRig::Default();
  const world::World world = world::DefaultWorld();
  const auto poses = SweepPoses(cfg, rig, world, false);
  render::SceneRenderer renderer(rig, world, render_options);
  vision::HueMasker masker(world.marker);
  EdgeErrors out;
  double sum = 0.0, sq = 0.0, offsets = 0.0;
  for (std::size_t pose = 0; pose < poses.size(); ++pose) {
    render::FrameEffects fx;
    fx.noise_seed = 1000003ull + pose * 1009ull + 9;
    render::StereoImages im;
    renderer.RenderInto(renderer.VehiclePoseFor(poses[pose]), fx, &im);
    vision::StereoCodes codes;
    masker.ComputeStereo(im.image[0], im.image[1], &codes);
    for (int i = 0; i < world.marker.size(); ++i) {
      const Vec3 c_H = poses[pose] * world.marker.spheres[i].center_M;
      const double r_m = world.marker.spheres[i].radius_m;
      Eigen::Vector2d fit[2];
      bool ok = true;
      for (int c = 0; c < 2 && ok; ++c) {
        const geometry::Side side = geometry::kSides[c];
        const auto& cam = rig.camera(side);
        const Vec3 c_C = rig.C_T_H(side) * c_H;
        const auto e = geometry::SphereSilhouette(c_C, r_m);
        if (!e) return out;
        const double window_px = std::max(refine.window_min_px, 0.5 * cam.intrinsics().fx * r_m / c_C.z());
        const auto edges = estimation::FindSilhouetteEdges(cam, codes.code[c], i, c_C, r_m, window_px, refine,
                                                           &im.image[c], nullptr, refine.camera_tone[c]);
        ok = edges.size() >= 24;
        if (ok) fit[c] = EdgeOffsetAndShiftX(cam, *e, edges);
      }
      if (!ok) continue;
      const double disparity = fit[0][1] - fit[1][1];
      sum += disparity;
      sq += disparity * disparity;
      offsets += fit[1][0] - fit[0][0];
      ++out.spheres;
    }
  }
  if (out.spheres > 0) {
    out.mean_disparity_px = sum / out.spheres;
    out.rms_disparity_px = std::sqrt(sq / out.spheres);
    out.right_minus_left_offset_px = offsets / out.spheres;
  }
  return out;
}

// With the right camera gamma 2.2 encoded, the half-way point of its profiles lies towards the
// darker side (in encoded values the linear mean is nearer the brighter colour), so its edges
// sit off the left camera's by a systematic offset; decoding the right camera's tone curve
// takes the offset most of the way back to what the same scene rendered linear in both
// cameras gives, and the disparity error's RMS back to the linear render's. Measured (60
// spheres): right - left offset +0.015 px linear, +0.054 encoded, +0.038 decoded; disparity
// RMS 0.113 / 0.122 / 0.111 px. The rest of the offset is the masks' (their gates read the
// encoded values) where a profile keeps the mask's point. The sweep's gamma cells, decoded,
// score as the linear clean cell does (docs/fitness.md, "The camera's tone curve").
TEST(CameraToneEdgesTest, DecodingTheToneCurveTakesTheEdgesBackToTheLinearRendersOnes) {
  estimation::RefineOptions plain, decoded;
  decoded.camera_tone[1] = ToneResponse{ToneCurve::kGamma, 2.2};
  const EdgeErrors linear = MeasureEdges(render::SceneRenderOptions{}, plain);
  const render::SceneRenderOptions gamma_right = FidelityRenderOptions(DisturbanceKind::kGammaRight, 2.2);
  const EdgeErrors encoded = MeasureEdges(gamma_right, plain);
  const EdgeErrors fixed = MeasureEdges(gamma_right, decoded);
  for (const auto& [name, e] : {std::pair{"linear render", linear}, {"right gamma 2.2, not decoded", encoded},
                                {"right gamma 2.2, decoded", fixed}})
    std::printf("%-30s %d spheres: right - left mean edge offset %+.3f px, disparity error mean %+.3f RMS %.3f px\n",
                name, e.spheres, e.right_minus_left_offset_px, e.mean_disparity_px, e.rms_disparity_px);
  ASSERT_GE(linear.spheres, 50);
  ASSERT_GE(encoded.spheres, 50);
  ASSERT_GE(fixed.spheres, 50);
  const double encoded_bias = std::abs(encoded.right_minus_left_offset_px - linear.right_minus_left_offset_px);
  const double fixed_bias = std::abs(fixed.right_minus_left_offset_px - linear.right_minus_left_offset_px);
  EXPECT_GT(encoded_bias, 0.02);  // the encoding's effect is there to be removed
  EXPECT_LT(fixed_bias, 0.7 * encoded_bias);
  EXPECT_LT(fixed.rms_disparity_px, encoded.rms_disparity_px);
}

}  // namespace
}  // namespace stereodock::report
