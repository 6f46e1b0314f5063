// The RM-GA against the full search, and the generations per 33 ms (paper_measurements.h).
#include "stereodock/report/paper_measurements.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/geometry/pose.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/optim/full_search.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/report/order_statistics.h"
#include "stereodock/world/world.h"

namespace stereodock::report {

FullSearchComparison CompareWithFullSearch(int n) {
  FullSearchComparison c;
  const auto rig = geometry::StereoRig::Default();
  const world::World w = world::DefaultWorld();
  render::SceneRenderOptions ro;
  const render::SceneRenderer renderer(rig, w, ro);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < n; ++k) {
    // One draw at a time, in the order GCC evaluated the former one-expression draws on x86-64
    // (arguments right to left), the same on every platform (docs/simd.md "What differs on
    // aarch64").
    const double uz = u(rng), uy = u(rng), ux = u(rng), uyaw = u(rng);
    const geometry::Isometry3 H_T_M = geometry::MakeIsometry(
        geometry::RotationFromRollPitchYaw(0, 0, 0.08 * uyaw),
        geometry::Vec3(0.6 + 0.15 * ux, 0.08 * uy, -0.067 + 0.05 * uz));
    render::FrameEffects fx;
    fx.noise_seed = 100 + k;
    const auto im = renderer.Render(renderer.VehiclePoseFor(H_T_M), fx);
    estimation::EstimatorOptions o;
    o.space.dof = estimation::SearchDof::kFour;
    estimation::PoseEstimator est(rig, w.marker, o, 7 + k);
    estimation::FrameEstimate r;
    for (int f = 0; f < 30; ++f)
      r = est.ProcessFrame(im.image[0], im.image[1], estimation::FrameBudget::Generations(9));
    optim::FullSearchOptions fs;
    fs.counts = {41, 41, 21, 11};
    fs.refine_levels = 4;
    const auto full = optim::FullSearch(o.space.Box(), fs, [&](const double* p, int m, double* fit) {
      est.EvaluateCandidates(p, m, fit);
    });
    const geometry::Isometry3 F = o.space.ToPose(full.best.data());
    const geometry::Vec3 d = 1000.0 * (r.ga_H_T_M.translation() - F.translation());
    c.max_yz_mm = std::max(c.max_yz_mm, std::hypot(d.y(), d.z()));
    c.max_3d_ga_mm = std::max(c.max_3d_ga_mm, d.norm());
    c.max_3d_refined_mm = std::max(c.max_3d_refined_mm, 1000.0 * (r.H_T_M.translation() - F.translation()).norm());
    c.ga_truth_mm.push_back(1000.0 * (r.ga_H_T_M.translation() - H_T_M.translation()).norm());
    c.refined_truth_mm.push_back(1000.0 * (r.H_T_M.translation() - H_T_M.translation()).norm());
    ++c.poses;
  }
  return c;
}

double GenerationsPer33ms(bool refine) {
  const auto rig = geometry::StereoRig::Default();
  const world::World w = world::DefaultWorld();
  const render::SceneRenderer renderer(rig, w, render::SceneRenderOptions{});
  const geometry::Isometry3 H_T_M = geometry::MakeIsometry(geometry::Mat3::Identity(), geometry::Vec3(0.6, 0, -0.067));
  const auto im = renderer.Render(renderer.VehiclePoseFor(H_T_M), {});
  estimation::EstimatorOptions o;
  o.refine_enabled = refine;
  estimation::PoseEstimator est(rig, w.marker, o, 1);
  std::vector<int> g;
  for (int f = 0; f < 60; ++f)
    g.push_back(est.ProcessFrame(im.image[0], im.image[1], estimation::FrameBudget::Seconds(0.033)).generations);
  g.erase(g.begin(), g.begin() + 10);
  std::vector<double> d(g.begin(), g.end());
  return Median(d);
}

}  // namespace stereodock::report
