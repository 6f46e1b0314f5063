// Diagnostic of issue 16 (not built by default): per sphere and camera, the mask's and the colour
// edges' signed offsets from the exact silhouette at the TRUE centre, for the sweep's poses;
// the first harmonic in x of each camera's offsets, left minus right, is the disparity error
// (px, > 0: too near). Build: add `add_executable(diag_edges <this file>)` and
// `target_link_libraries(diag_edges PRIVATE stereodock)` to the top CMakeLists.txt. Usage:
// diag_edges key_light|led|clean SEVERITY POSE (POSE -1: statistics over the 100 poses;
// CROP=i writes /tmp/crop_{0,1}.png of sphere i, DUMP=1 the per-direction offsets).
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <algorithm>
#include <vector>
#include <Eigen/Dense>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include "stereodock/estimation/refine.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/report/sweep.h"
#include "stereodock/report/sweep_fidelity.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/vision/hue_masks.h"
#include "stereodock/world/world.h"
using namespace stereodock;
using geometry::Vec2; using geometry::Vec3; using geometry::Isometry3;
int main(int argc, char** argv) {
  const char* kindname = argc > 1 ? argv[1] : "key_light";
  double sev = argc > 2 ? atof(argv[2]) : 0.6;
  int pose_arg = argc > 3 ? atoi(argv[3]) : 82;
  const bool quiet = pose_arg < 0;
  std::vector<double> all_disp[2], all_mean[2];
  report::SweepConfig cfg;
  cfg.seed = 1; cfg.poses = 100; cfg.frames = 10; cfg.marker_min_m = 0.4; cfg.marker_max_m = 0.9;
  const auto rig = geometry::StereoRig::Default();
  const world::World world = world::DefaultWorld();
  const auto poses = report::SweepPoses(cfg, rig, world, false);
  render::SceneRenderOptions ro;
  std::string kn = kindname;
  if (kn == "key_light") ro = report::FidelityRenderOptions(report::DisturbanceKind::kKeyLight, sev);
  if (kn == "led") { ro.light.leds_on = true; ro.light.led_power *= sev; }
  render::SceneRenderer renderer(rig, world, ro);
  for (int pose = quiet ? 0 : pose_arg; pose < (quiet ? 100 : pose_arg + 1); ++pose) {
  const Isometry3& H_T_M = poses[pose];
  const Isometry3 W_T_H = renderer.VehiclePoseFor(H_T_M);
  render::FrameEffects fx;
  fx.noise_seed = cfg.seed * 1000003ull + pose * 1009ull + 9;
  render::StereoImages im;
  renderer.RenderInto(W_T_H, fx, &im);
  const auto& marker = world.marker;
  vision::HueMasker masker(marker);
  vision::StereoCodes codes;
  masker.ComputeStereo(im.image[0], im.image[1], &codes);
  estimation::RefineOptions o;
  if (getenv("PASSES")) o.colour_edge_local_passes = atoi(getenv("PASSES"));
  if (!quiet) printf("pose %d x=%.3f\n", pose, H_T_M.translation().x());
  double sum_disp[2] = {0,0};
  for (int i = 0; i < (int)marker.spheres.size(); ++i) {
    const Vec3 c_H = H_T_M * marker.spheres[i].center_M;
    const double r = marker.spheres[i].radius_m;
    double dx[2][2], dy[2][2];
    for (int c = 0; c < 2; ++c) {
      const auto s = geometry::kSides[c];
      const auto& cam = rig.camera(s);
      const Vec3 c_C = rig.C_T_H(s) * c_H;
      const double r_px = cam.intrinsics().fx * r / c_C.z();
      const double win = std::max(o.window_min_px, 0.5 * r_px);
      const auto e = *geometry::SphereSilhouette(c_C, r);
      for (int mode = 0; mode < 2; ++mode) {
        estimation::SilhouetteEdgeStats st;
        auto edges = estimation::FindSilhouetteEdges(cam, codes.code[c], i, c_C, r, win, o, mode ? &im.image[c] : nullptr, &st);
        // offset of each edge from the true ellipse: radial in normalized coords approx
        const Vec2 cpx = cam.NormalizedToPixel(e.center);
        if (mode == 1 && getenv("CROP") && atoi(getenv("CROP")) == i) {
          const int R = (int)(2.2 * r_px);
          cv::Rect roi((int)cpx.x() - R, (int)cpx.y() - R, 2 * R, 2 * R);
          roi &= cv::Rect(0, 0, im.image[c].cols, im.image[c].rows);
          cv::Mat big; cv::resize(im.image[c](roi), big, cv::Size(), 16, 16, cv::INTER_NEAREST);
          for (const Vec2& q : edges) cv::circle(big, cv::Point((int)((q.x() - roi.x + 0.5) * 16), (int)((q.y() - roi.y + 0.5) * 16)), 3, cv::Scalar(255,255,255), -1);
          cv::imwrite(std::string("/tmp/crop_") + char('0' + c) + ".png", big);
        }
        // fit x, y shift + scale: offset_k = a + bx cos + by sin
        Eigen::MatrixXd A(edges.size(), 3); Eigen::VectorXd b(edges.size());
        std::vector<double> offs;
        for (size_t k = 0; k < edges.size(); ++k) {
          const Vec2 q = edges[k];
          // true edge along the ray from centre: find t s.t. point on ellipse
          const Vec2 d = (q - cpx);
          const double ang = std::atan2(d.y(), d.x());
          // project to normalized, compute ellipse radius in that direction
          const Vec2 qn = cam.PixelToNormalized(q);
          const Vec2 rel = qn - e.center;
          const Vec2 u = e.major_dir, v(-u.y(), u.x());
          const double pu = rel.dot(u), pv = rel.dot(v);
          const double rho = std::sqrt(pu*pu/(e.semi_major*e.semi_major) + pv*pv/(e.semi_minor*e.semi_minor));
          const double off_px = (1.0 - 1.0/rho) * d.norm();
          A(k,0) = 1; A(k,1) = std::cos(ang); A(k,2) = std::sin(ang); b[k] = off_px; offs.push_back(off_px);
        }
        Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
        dx[c][mode] = x[1]; dy[c][mode] = x[2];
        all_mean[mode].push_back(x[0]);
        if (!quiet) printf("  sph %d cam %d %s n=%zu r=%.1fpx mean %+.3f  x1 %+.3f  y1 %+.3f smear %.2f clip %d\n", i, c, mode?"colour":"mask  ", edges.size(), r_px, x[0], x[1], x[2], st.mask_smear_px, st.clipped_profiles);
        if (getenv("DUMP") && mode) {
          for (size_t k = 0; k < edges.size(); ++k) printf("    %+.2f %+.3f\n", std::atan2(A(k,2),A(k,1))*57.3, offs[k]);
        }
      }
    }
    for (int mode = 0; mode < 2; ++mode) {
      // centre shift ~ x1 (first harmonic of a displaced circle = displacement); disparity error = dxL - dxR
      all_disp[mode].push_back(dx[0][mode]-dx[1][mode]);
      if (!quiet) printf("  sph %d %s disparity err %+.3f px  (dy L-R %+.3f)\n", i, mode?"colour":"mask  ", dx[0][mode]-dx[1][mode], dy[0][mode]-dy[1][mode]);
      sum_disp[mode] += dx[0][mode]-dx[1][mode];
    }
  }
  if (!quiet) printf("mean disparity err mask %+.3f colour %+.3f\n", sum_disp[0]/3, sum_disp[1]/3);
  }
  {
    std::vector<double> a; double s2 = 0, s1 = 0;
    for (size_t k = 0; k < all_disp[0].size(); ++k) { const double v = 0.5 * (all_disp[0][k] + all_disp[1][k]); s2 += v*v; s1 += v; a.push_back(std::abs(v)); }
    std::sort(a.begin(), a.end());
    double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0; const size_t n = all_disp[0].size();
    for (size_t k = 0; k < n; ++k) { double x = all_disp[0][k], y = all_disp[1][k]; sx += x; sy += y; sxy += x*y; sxx += x*x; syy += y*y; }
    const double corr = (sxy - sx*sy/n) / std::sqrt((sxx - sx*sx/n) * (syy - sy*sy/n));
    printf("avg    disparity err: rms %.3f mean %+.3f p95|.| %.3f   corr(mask,colour) %.2f\n", std::sqrt(s2/n), s1/n, a[n*95/100], corr);
  }
  for (int mode = 0; mode < 2; ++mode) {
    double s2 = 0, s1 = 0, m = 0; std::vector<double> a;
    for (double v : all_disp[mode]) { s2 += v * v; s1 += v; a.push_back(std::abs(v)); }
    for (double v : all_mean[mode]) m += v;
    std::sort(a.begin(), a.end());
    printf("%s disparity err over %zu: rms %.3f mean %+.3f p95|.| %.3f  radial mean %+.3f\n", mode ? "colour" : "mask  ", a.size(), std::sqrt(s2 / a.size()), s1 / a.size(), a[a.size() * 95 / 100], m / all_mean[mode].size());
  }
}
