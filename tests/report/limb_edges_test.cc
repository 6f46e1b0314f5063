// The limb's darkening (estimation::RefineOptions::colour_edge_limb, docs/fitness.md §4, 2a
// "The limb") on the scene renderer's images under a key light (the fidelity sweep's
// key_light kind): measured at the TRUE sphere centres, as the image-by-image diagnostic of
// issue 16 does (docs/robustness/issue16/probes/diag_edges.cc), the colour edges' centre in
// each camera (the first harmonic in x of the edges' offsets from the exact silhouette) and
// its difference between the cameras, the disparity error that becomes a depth error.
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
#include "tests/test_util.h"

namespace stereodock::report {
namespace {

using geometry::Vec2;
using geometry::Vec3;

// Under the fidelity sweep's key light 0.6 the colour edges' disparity error at the true
// centres (its RMS over the spheres of 20 sweep poses, 0.4-0.9 m) is smaller with the limb's
// darkening than without: measured 0.125 against 0.134 px (the sweep's own cell, 100 poses:
// p95 1.24 -> 0.84 mm, docs/robustness.md).
TEST(LimbEdgesTest, TheLimbsDarkeningCutsTheColourEdgesDisparityErrorUnderAKeyLight) {
  SweepConfig cfg;
  cfg.seed = 1;
  cfg.poses = 20;
  cfg.marker_min_m = 0.4;
  cfg.marker_max_m = 0.9;
  const geometry::StereoRig rig = geometry::StereoRig::Default();
  const world::World world = world::DefaultWorld();
  const auto poses = SweepPoses(cfg, rig, world, false);
  render::SceneRenderer renderer(rig, world, FidelityRenderOptions(DisturbanceKind::kKeyLight, 0.6));
  estimation::RefineOptions limb, plain;
  limb.colour_edge_limb = true;
  plain.colour_edge_limb = false;
  double sq_limb = 0.0, sq_plain = 0.0;
  int spheres = 0;
  for (std::size_t pose = 0; pose < poses.size(); ++pose) {
    render::FrameEffects fx;
    fx.noise_seed = 1000003ull + pose * 1009ull + 9;
    render::StereoImages im;
    renderer.RenderInto(renderer.VehiclePoseFor(poses[pose]), fx, &im);
    vision::HueMasker masker(world.marker);
    vision::StereoCodes codes;
    masker.ComputeStereo(im.image[0], im.image[1], &codes);
    for (int i = 0; i < world.marker.size(); ++i) {
      const Vec3 c_H = poses[pose] * world.marker.spheres[i].center_M;
      const double r_m = world.marker.spheres[i].radius_m;
      double shift[2][2] = {};  // [options][camera]
      bool ok = true;
      for (int c = 0; c < 2; ++c) {
        const geometry::Side side = geometry::kSides[c];
        const auto& cam = rig.camera(side);
        const Vec3 c_C = rig.C_T_H(side) * c_H;
        const auto e = geometry::SphereSilhouette(c_C, r_m);
        ASSERT_TRUE(e.has_value());
        const double window_px = std::max(limb.window_min_px, 0.5 * cam.intrinsics().fx * r_m / c_C.z());
        for (int o = 0; o < 2; ++o) {
          const auto edges = estimation::FindSilhouetteEdges(cam, codes.code[c], i, c_C, r_m, window_px,
                                                             o == 0 ? limb : plain, &im.image[c]);
          if (edges.size() < 24) ok = false;
          if (ok) shift[o][c] = EdgeOffsetAndShiftX(cam, *e, edges)[1];
        }
      }
      if (!ok) continue;
      sq_limb += std::pow(shift[0][0] - shift[0][1], 2);
      sq_plain += std::pow(shift[1][0] - shift[1][1], 2);
      ++spheres;
    }
  }
  ASSERT_GE(spheres, 50);
  const double rms_limb = std::sqrt(sq_limb / spheres), rms_plain = std::sqrt(sq_plain / spheres);
  std::printf("key light 0.6, %d spheres: colour edges' disparity error RMS with the limb %.3f px, without %.3f px\n",
              spheres, rms_limb, rms_plain);
  EXPECT_LT(rms_limb, 0.97 * rms_plain);
}

}  // namespace
}  // namespace stereodock::report
