// Diagnostic (issue 16, not built by default): on an independent validation set, per case,
// sphere and camera, the silhouette edges' signed offsets from the exact silhouette at the TRUE
// centre, for the mask's edges and the colour edges decoded linear / sRGB (and sRGB + limb);
// the first harmonic in x of each camera's offsets, left minus right, is the disparity error
// (px, > 0: the estimate too near). Usage: diag_validation_edges SET_DIR [CASE]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
#include <Eigen/Dense>
#include <opencv2/imgcodecs.hpp>
#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/estimation/refine.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/marker_io.h"
#include "stereodock/io/validation_truth.h"
#include "stereodock/vision/hue_masks.h"
using namespace stereodock;
using geometry::Vec2; using geometry::Vec3;

struct Harmonics { double mean = 0, x1 = 0, y1 = 0; int n = 0; };

static Harmonics Fit(const geometry::PinholeCamera& cam, const Vec3& c_C, double r,
                     const std::vector<Vec2>& edges) {
  Harmonics h; h.n = edges.size();
  if (edges.size() < 6) return h;
  const auto e = *geometry::SphereSilhouette(c_C, r);
  const Vec2 cpx = cam.Project(c_C).value_or(Vec2(0, 0));
  Eigen::MatrixXd A(edges.size(), 3); Eigen::VectorXd b(edges.size());
  for (size_t k = 0; k < edges.size(); ++k) {
    const Vec2 d = edges[k] - cpx;
    const double ang = std::atan2(d.y(), d.x());
    const Vec2 rel = cam.PixelToNormalized(edges[k]) - e.center;
    const Vec2 u = e.major_dir, v(-u.y(), u.x());
    const double pu = rel.dot(u), pv = rel.dot(v);
    const double rho = std::sqrt(pu * pu / (e.semi_major * e.semi_major) + pv * pv / (e.semi_minor * e.semi_minor));
    A(k, 0) = 1; A(k, 1) = std::cos(ang); A(k, 2) = std::sin(ang);
    b[k] = (1.0 - 1.0 / rho) * d.norm();
  }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
  h.mean = x[0]; h.x1 = x[1]; h.y1 = x[2];
  return h;
}

int main(int argc, char** argv) {
  if (argc < 2) { std::fprintf(stderr, "usage: %s SET_DIR [CASE]\n", argv[0]); return 2; }
  const std::string dir = argv[1];
  const std::string only = argc > 2 ? argv[2] : "";
  const auto rig = io::LoadStereoCalibration(dir + "/calib.yaml");
  const auto marker = io::LoadMarker(dir + "/marker.yaml");
  const auto cases = io::LoadValidationTruth(dir + "/truth.json");
  const char* names[] = {"mask", "lin", "srgb", "srgb+limb"};
  const int kModes = 4;
  std::vector<double> disp[kModes];
  for (const auto& vc : cases) {
    if (!only.empty() && vc.id != only) continue;
    cv::Mat im[2] = {cv::imread(dir + "/" + vc.id + "/left.png"), cv::imread(dir + "/" + vc.id + "/right.png")};
    vision::HueMasker masker(marker, estimation::EstimatorOptions{}.mask);
    vision::StereoCodes codes;
    masker.ComputeStereo(im[0], im[1], &codes);
    std::printf("%s (%s)\n", vc.id.c_str(), vc.condition.c_str());
    for (int i = 0; i < (int)marker.spheres.size(); ++i) {
      const Vec3 c_H = vc.H_T_M * marker.spheres[i].center_M;
      const double r = marker.spheres[i].radius_m;
      Harmonics hm[2][kModes];
      for (int c = 0; c < 2; ++c) {
        const auto s = geometry::kSides[c];
        const auto& cam = rig.camera(s);
        const Vec3 c_C = rig.C_T_H(s) * c_H;
        const double r_px = cam.intrinsics().fx * r / c_C.z();
        for (int m = 0; m < kModes; ++m) {
          estimation::RefineOptions o;
          if (m >= 2) o.camera_tone[0].curve = o.camera_tone[1].curve = ToneCurve::kSrgb;
          if (m == 3) o.colour_edge_limb = true;
          const double win = std::max(o.window_min_px, 0.5 * r_px);
          const ToneResponse tone = o.camera_tone[c];
          const auto edges = estimation::FindSilhouetteEdges(cam, codes.code[c], i, c_C, r, win, o,
                                                             m ? &im[c] : nullptr, nullptr, tone);
          hm[c][m] = Fit(cam, c_C, r, edges);
        }
      }
      std::printf("  %-6s", marker.spheres[i].name.c_str());
      for (int m = 0; m < kModes; ++m) {
        const double d = hm[0][m].x1 - hm[1][m].x1;
        disp[m].push_back(d);
        std::printf(" %s disp %+.3f (L mean %+.2f x %+.2f y %+.2f | R mean %+.2f x %+.2f y %+.2f)\n        ",
                    names[m], d, hm[0][m].mean, hm[0][m].x1, hm[0][m].y1, hm[1][m].mean, hm[1][m].x1, hm[1][m].y1);
      }
      std::printf("\n");
    }
  }
  for (int m = 0; m < kModes; ++m) {
    double s1 = 0, s2 = 0; std::vector<double> a;
    for (double v : disp[m]) { s1 += v; s2 += v * v; a.push_back(std::abs(v)); }
    std::sort(a.begin(), a.end());
    const size_t n = a.size();
    std::printf("%-10s disparity err over %zu spheres: mean %+.3f rms %.3f p90|.| %.3f max|.| %.3f\n", names[m], n,
                s1 / n, std::sqrt(s2 / n), a[n * 9 / 10], a.back());
  }
}
