// Refinement: rigid fit of sphere centres, sub-pixel silhouette edges, and the recovery of
// the pose from perturbed starts (including a start on a side peak) on rendered images.
#include "stereodock/estimation/refine.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/render/marker_renderer.h"
#include "tests/test_util.h"

namespace stereodock::estimation {
namespace {

using geometry::Isometry3;
using geometry::Vec2;
using geometry::Vec3;

// The codes with sphere `hidden`'s bit cleared everywhere: that sphere wholly occluded
// (by something of no marker colour).
vision::StereoCodes Without(const vision::StereoCodes& in, int hidden) {
  vision::StereoCodes codes;
  for (int c = 0; c < 2; ++c) {
    codes.code[c] = in.code[c].clone();  // cv::Mat copies share their pixels
    cv::Mat& code = codes.code[c];
    const std::uint8_t keep = static_cast<std::uint8_t>(~(1u << hidden));
    for (int y = 0; y < code.rows; ++y) {
      std::uint8_t* row = code.ptr<std::uint8_t>(y);
      for (int x = 0; x < code.cols; ++x) row[x] &= keep;
    }
  }
  return codes;
}

class RefineTest : public ::testing::Test {
 protected:
  vision::StereoCodes Codes(const Isometry3& T) {
    const auto im = renderer_.Render(marker_, T);
    vision::HueMasker masker(marker_);
    vision::StereoCodes codes;
    for (int c = 0; c < 2; ++c) masker.Compute(im.image[c], &codes.code[c]);
    return codes;
  }
  geometry::StereoRig rig_ = geometry::StereoRig::Default();
  marker::MarkerModel marker_ = marker::MarkerModel::Default();
  render::MarkerRenderer renderer_{rig_, render::RenderOptions{}};
  FitnessFunction fitness_{rig_, marker_, FitnessOptions{}};
};

TEST_F(RefineTest, RigidFitRecoversExactTransforms) {
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    const Isometry3 T = geometry::MakeIsometry(
        geometry::RotationFromRollPitchYaw(0.3 * u(rng), 0.3 * u(rng), u(rng)),
        Vec3(0.6 + 0.2 * u(rng), 0.2 * u(rng), 0.1 * u(rng)));
    std::vector<Vec3> c;
    for (const auto& s : marker_.spheres) c.push_back(T * s.center_M);
    EXPECT_LT((FitMarkerPose(marker_, c, false).matrix() - T.matrix()).norm(), 1e-9);
    // yaw-only fit of a yaw-only transform is exact too
    const Isometry3 Y = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, u(rng)),
                                               T.translation());
    std::vector<Vec3> cy;
    for (const auto& s : marker_.spheres) cy.push_back(Y * s.center_M);
    const Isometry3 F = FitMarkerPose(marker_, cy, true);
    EXPECT_LT((F.matrix() - Y.matrix()).norm(), 1e-9);
  }
}

TEST_F(RefineTest, EdgesLieOnTheTrueSilhouette) {
  std::mt19937_64 rng(31);
  RefineOptions o;
  for (int k = 0; k < 10; ++k) {
    const Isometry3 T = testing::RandomVisiblePose(rig_, marker_, {}, rng);
    const auto codes = Codes(T);
    for (int c = 0; c < 2; ++c) {
      const auto s = geometry::kSides[c];
      for (int i = 0; i < 3; ++i) {
        const Vec3 c_C = rig_.C_T_H(s) * (T * marker_.spheres[i].center_M);
        // start from a prediction 1 px off in depth-equivalent size
        const auto edges = FindSilhouetteEdges(rig_.camera(s), codes.code[c], i, c_C * 1.01,
                                               marker_.spheres[i].radius_m, 4.0, o);
        ASSERT_GT(edges.size(), 60u);
        double sum = 0;
        for (const Vec2& q : edges) {
          const double res = geometry::SilhouetteAngularResidual(rig_.camera(s).PixelRay(q), c_C,
                                                                 marker_.spheres[i].radius_m);
          sum += std::abs(res) * 400.0;
        }
        EXPECT_LT(sum / edges.size(), 0.35) << "mean |edge offset| px";
      }
    }
  }
}

// The edge search as first written: every profile sample of a direction, then the
// crossing nearest to the prediction. FindSilhouetteEdges samples lazily from the centre
// outwards and must return exactly the same points.
std::optional<double> ReferenceSampleBit(const cv::Mat& code, std::uint8_t bit, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  if (x0 < 0 || y0 < 0 || x0 + 1 >= code.cols || y0 + 1 >= code.rows) return std::nullopt;
  const double ax = x - fx, ay = y - fy;
  const std::uint8_t* r0 = code.ptr<std::uint8_t>(y0);
  const std::uint8_t* r1 = code.ptr<std::uint8_t>(y0 + 1);
  const double v00 = (r0[x0] & bit) ? 1.0 : 0.0, v01 = (r0[x0 + 1] & bit) ? 1.0 : 0.0;
  const double v10 = (r1[x0] & bit) ? 1.0 : 0.0, v11 = (r1[x0 + 1] & bit) ? 1.0 : 0.0;
  return (1 - ay) * ((1 - ax) * v00 + ax * v01) + ay * ((1 - ax) * v10 + ax * v11);
}

std::vector<Vec2> ReferenceSilhouetteEdges(const geometry::PinholeCamera& camera, const cv::Mat& code,
                                           int index, const Vec3& center_C, double radius_m,
                                           double half_window_px, const RefineOptions& options) {
  std::vector<Vec2> edges;
  const auto e = geometry::SphereSilhouette(center_C, radius_m);
  if (!e) return edges;
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << index);
  const Vec2 u = e->major_dir, v(-u.y(), u.x());
  const int steps = static_cast<int>(std::ceil(half_window_px / options.profile_step_px));
  std::vector<double> prof(2 * steps + 1);
  for (int k = 0; k < options.profile_directions; ++k) {
    const double t = 2.0 * M_PI * (k + 0.5) / options.profile_directions;
    const Vec2 p0 = e->center + e->semi_major * std::cos(t) * u + e->semi_minor * std::sin(t) * v;
    const Vec2 n = (std::cos(t) / e->semi_major * u + std::sin(t) / e->semi_minor * v).normalized();
    const Vec2 q0 = camera.NormalizedToPixel(p0);
    const Vec2 q1 = camera.NormalizedToPixel(p0 + 1e-4 * n);
    const Vec2 dir = (q1 - q0).normalized();
    bool complete = true;
    for (int j = -steps; j <= steps; ++j) {
      const Vec2 q = q0 + (j * options.profile_step_px) * dir;
      const auto val = ReferenceSampleBit(code, bit, q.x(), q.y());
      if (!val) {
        complete = false;
        break;
      }
      prof[j + steps] = *val;
    }
    if (!complete) continue;
    double best_s = 0.0, best_abs = 1e30;
    for (int j = 0; j + 1 < static_cast<int>(prof.size()); ++j) {
      if (prof[j] >= 0.5 && prof[j + 1] < 0.5) {
        const double a = (prof[j] - 0.5) / (prof[j] - prof[j + 1]);
        const double s = (j - steps + a) * options.profile_step_px;
        if (std::abs(s) < best_abs) {
          best_abs = std::abs(s);
          best_s = s;
        }
      }
    }
    if (best_abs < 1e29) edges.push_back(q0 + best_s * dir);
  }
  return edges;
}

// Property: over random spheres (some near or across the image border), silhouettes
// drawn a little off the prediction with speckle inside and outside (several crossings
// per profile), random windows and steps, the lazy search returns the reference's points
// bit for bit.
TEST_F(RefineTest, LazyEdgeSearchMatchesTheExhaustiveOneExactly) {
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> u(0, 1);
  const double steps_px[] = {0.5, 0.37, 1.0, 2.0};
  long points = 0;
  for (int k = 0; k < 300; ++k) {
    const auto& cam = rig_.camera(geometry::kSides[k % 2]);
    const double r = 0.01 + 0.03 * u(rng);
    // Centre anywhere in (and a little beyond) the view, 0.25 .. 1.2 m ahead.
    const double z = 0.25 + 0.95 * u(rng);
    const Vec2 px(-40 + 720 * u(rng), -40 + 560 * u(rng));
    const Vec3 c_C = cam.PixelRay(px) * (z / cam.PixelRay(px).z());
    cv::Mat code(rig_.height(), rig_.width(), CV_8UC1, cv::Scalar(0));
    const int index = k % 3;
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << index);
    const auto e = geometry::SphereSilhouette(c_C, r);
    if (!e) continue;
    const Vec2 q = cam.NormalizedToPixel(e->center);
    const double r_px = cam.intrinsics().fx * r / z * (0.85 + 0.3 * u(rng));
    cv::circle(code, cv::Point(static_cast<int>(q.x()), static_cast<int>(q.y())), static_cast<int>(r_px),
               cv::Scalar(bit | 0x08), cv::FILLED);
    const double speckle = 0.3 * u(rng);
    for (int y = 0; y < code.rows; ++y)
      for (int x = 0; x < code.cols; ++x) {
        if (std::abs(std::hypot(x - q.x(), y - q.y()) - r_px) > 0.6 * r_px + 4) continue;
        if (u(rng) < speckle) code.at<std::uint8_t>(y, x) ^= bit;
      }
    RefineOptions o;
    o.profile_step_px = steps_px[k % 4];
    o.profile_directions = 8 + static_cast<int>(80 * u(rng));
    const double window = 0.2 + 30.0 * u(rng);
    const auto got = FindSilhouetteEdges(cam, code, index, c_C, r, window, o);
    const auto want = ReferenceSilhouetteEdges(cam, code, index, c_C, r, window, o);
    ASSERT_EQ(got.size(), want.size()) << "case " << k;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].x(), want[i].x()) << "case " << k << " point " << i;
      EXPECT_EQ(got[i].y(), want[i].y()) << "case " << k << " point " << i;
    }
    points += static_cast<long>(got.size());
  }
  EXPECT_GT(points, 3000) << "the cases must exercise the search";
}

// A disc of radius `r_img` px at `q`, blurred by a Gaussian of `blur` px as a lens does (none
// for 0): each pixel's coverage from 8x8 sub-samples, which take sphere(px, py, rho) inside the
// disc (px, py: offsets from q in px; rho: the fraction of the radius) and background(px, py)
// outside it, as does every pixel beyond the disc's neighbourhood (the colour-edge tests below).
using ColourAt = std::function<cv::Vec3f(double px, double py, double rho)>;
using BackgroundAt = std::function<cv::Vec3f(double px, double py)>;
cv::Mat DiscImage(const geometry::PinholeCamera& cam, const Vec2& q, double r_img, double blur,
                  const ColourAt& sphere, const BackgroundAt& background) {
  constexpr int kS = 8;
  const int half = static_cast<int>(r_img) + 6;
  const int bx = static_cast<int>(std::floor(q.x())) - half, by = static_cast<int>(std::floor(q.y())) - half;
  cv::Mat hi(2 * half * kS, 2 * half * kS, CV_32FC3);
  for (int y = 0; y < hi.rows; ++y)
    for (int x = 0; x < hi.cols; ++x) {
      // Pixel (i, j) covers [i - 0.5, i + 0.5): sub-sample centres in pixel coordinates.
      const double px = bx + (x + 0.5) / kS - 0.5 - q.x(), py = by + (y + 0.5) / kS - 0.5 - q.y();
      const double rho = std::hypot(px, py) / r_img;
      hi.at<cv::Vec3f>(y, x) = rho > 1.0 ? background(px, py) : sphere(px, py, rho);
    }
  cv::Mat img(cam.height(), cam.width(), CV_32FC3), lo;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<cv::Vec3f>(y, x) = background(x - q.x(), y - q.y());
  cv::resize(hi, lo, cv::Size(2 * half, 2 * half), 0, 0, cv::INTER_AREA);
  lo.copyTo(img(cv::Rect(bx, by, 2 * half, 2 * half)));
  if (blur > 0.0) cv::GaussianBlur(img, img, cv::Size(0, 0), blur);
  cv::Mat bgr;
  img.convertTo(bgr, CV_8UC3);
  return bgr;
}

// A red disc (DiscImage), its rim darkening by up to `dark` towards the direction `side`, on a
// grey `bg` DN background.
cv::Mat ShadedDiscImage(const geometry::PinholeCamera& cam, const Vec2& q, double r_img, double blur,
                        double dark, double side, double bg) {
  const cv::Vec3f grey(static_cast<float>(bg), static_cast<float>(bg), static_cast<float>(bg));
  return DiscImage(
      cam, q, r_img, blur,
      [&](double px, double py, double rho) {
        const double towards = std::max(0.0, std::cos(std::atan2(py, px) - side));
        const double shade = 1.0 - dark * towards * rho * rho * rho * rho;
        return cv::Vec3f(static_cast<float>(30 * shade), static_cast<float>(30 * shade), static_cast<float>(220 * shade));
      },
      [&](double, double) { return grey; });
}

// Colour edges (docs/fitness.md §4, 2a): a sphere image whose rim darkens towards one side
// (a light beside the camera), blurred as a lens does, on a grey background. The mask's edge
// sits at a few per cent coverage, so it lies outside the outline by about the blur and by
// less where the rim is dark: the centre of its edge points moves away from the dark side.
// The colour profile's half-way point stays near the outline on every side. Seeded discs:
// radius 6-30 px, blur sigma 0.5-1 px, rim darkening 0-50 % towards a random side,
// background 60-200 DN.
TEST_F(RefineTest, ColourEdgesFollowTheOutlineWhereTheMaskFollowsTheShading) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const geometry::PinholeCamera cam(geometry::CameraIntrinsics{});
  const double r_m = 0.02;
  std::vector<double> radial_mask, radial_colour, centre_mask, centre_colour;
  for (int k = 0; k < 40; ++k) {
    const double r_px = 6.0 + 24.0 * u(rng), z = cam.intrinsics().fx * r_m / r_px;
    // A sphere on the optical axis images as a circle of radius fx r / sqrt(z^2 - r^2).
    const double r_img = cam.intrinsics().fx * r_m / std::sqrt(z * z - r_m * r_m);
    const Vec3 c_C(0.0, 0.0, z);
    const Vec2 q = cam.NormalizedToPixel(Vec2::Zero()) + Vec2(u(rng) - 0.5, u(rng) - 0.5);
    const double blur = 0.5 + 0.5 * u(rng), dark = 0.5 * u(rng), side = 2.0 * M_PI * u(rng);
    const double bg = 60.0 + 140.0 * u(rng);
    const cv::Mat bgr = ShadedDiscImage(cam, q, r_img, blur, dark, side, bg);
    vision::HueMasker masker(marker_);
    vision::StereoCodes codes;
    masker.ComputeStereo(bgr, bgr, &codes);
    const Vec3 at_C = c_C + Vec3((q.x() - cam.intrinsics().cx) / cam.intrinsics().fx * z,
                                 (q.y() - cam.intrinsics().cy) / cam.intrinsics().fy * z, 0.0);
    RefineOptions o;
    const auto mask_edges = FindSilhouetteEdges(cam, codes.code[0], 0, at_C, r_m, 3.0, o);
    const auto colour_edges = FindSilhouetteEdges(cam, codes.code[0], 0, at_C, r_m, 3.0, o, &bgr);
    ASSERT_EQ(mask_edges.size(), colour_edges.size()) << k;
    ASSERT_GE(mask_edges.size(), 60u) << k;
    Vec2 m_sum = Vec2::Zero(), c_sum = Vec2::Zero();
    for (std::size_t i = 0; i < mask_edges.size(); ++i) {
      radial_mask.push_back(std::abs((mask_edges[i] - q).norm() - r_img));
      radial_colour.push_back(std::abs((colour_edges[i] - q).norm() - r_img));
      m_sum += mask_edges[i] - q;
      c_sum += colour_edges[i] - q;
    }
    centre_mask.push_back((m_sum / static_cast<double>(mask_edges.size())).norm());
    centre_colour.push_back((c_sum / static_cast<double>(colour_edges.size())).norm());
  }
  const double rm = testing::Quantile(radial_mask, 0.5), rc = testing::Quantile(radial_colour, 0.5);
  const double cm = testing::Quantile(centre_mask, 0.5), cc = testing::Quantile(centre_colour, 0.5);
  std::printf("distance from the outline, median: mask %.3f px, colour %.3f px (p95 %.3f); "
              "edge-centre offset, median: mask %.3f px, colour %.3f px (max %.3f)\n",
              rm, rc, testing::Quantile(radial_colour, 0.95), cm, cc, testing::Quantile(centre_colour, 1.0));
  EXPECT_LT(rc, 0.5 * rm);
  EXPECT_LT(cc, 0.5 * cm);
  EXPECT_LT(cc, 0.05);
}

// A red sphere of image radius `r_img` px at `q` lit from the camera (Lambertian: each
// sub-sample's brightness is ambient + (1 - ambient)·cos of its normal to the view, so the rim
// darkens steeply to `ambient` at the limb), on a uniform `bg_bgr` background, Gaussian
// blur `blur` px (the local-plateau test below).
cv::Mat LimbDarkenedDiscImage(const geometry::PinholeCamera& cam, const Vec2& q, double r_img, double blur,
                              double ambient, const cv::Vec3f& bg_bgr, double band_x_px = 1e9,
                              const cv::Vec3f& band_bgr = cv::Vec3f(0, 0, 0)) {
  return DiscImage(
      cam, q, r_img, blur,
      [&](double, double, double rho) {
        const double shade = ambient + (1.0 - ambient) * std::sqrt(1.0 - rho * rho);
        return cv::Vec3f(static_cast<float>(25 * shade), static_cast<float>(40 * shade), static_cast<float>(230 * shade));
      },
      [&](double px, double) { return px > band_x_px ? band_bgr : bg_bgr; });
}

// The local plateaus (RefineOptions::colour_edge_local_passes, docs/fitness.md §4, 2a). A
// sphere's rim darkens towards its limb, so the colour of the profile's inner quarter is
// brighter than the sphere's colour at the outline and the half-way point between the outer
// quarters lies inside it; and the outer quarter (up to 3 px out) takes in whatever lies
// beside the sphere, such as the edge of the dark docking hole, which shifts the crossing on
// that side only (in one camera and not the other, by parallax: a disparity error). Seeded
// spheres (radius 7-25 px, blur σ 0.3-0.7 px, ambient 0.1-0.5) on a dark and on a pale
// background, and on the pale one with a dark band from 1.5-2.5 px beside the outline
// outwards: taking the plateaus just beside the transition keeps the edges nearer the outline
// and the band moves them at most 0.7 times as much (measured 0.56).
TEST_F(RefineTest, LocalPlateausKeepTheColourEdgeOnTheOutlineBesideTheLimbAndOtherObjects) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const geometry::PinholeCamera cam(geometry::CameraIntrinsics{});
  const double r_m = 0.02;
  RefineOptions local, quarters;
  quarters.colour_edge_local_passes = 0;
  local.colour_edge_limb = quarters.colour_edge_limb = false;  // the local plateaus alone
  std::vector<double> gap_local, gap_quarters, off_local, off_quarters;
  for (int k = 0; k < 30; ++k) {
    const double r_px = 7.0 + 18.0 * u(rng), z = cam.intrinsics().fx * r_m / r_px;
    const double r_img = cam.intrinsics().fx * r_m / std::sqrt(z * z - r_m * r_m);
    const Vec2 q = cam.NormalizedToPixel(Vec2::Zero()) + Vec2(u(rng) - 0.5, u(rng) - 0.5);
    const double blur = 0.3 + 0.4 * u(rng), ambient = 0.1 + 0.4 * u(rng);
    const Vec3 at_C((q.x() - cam.intrinsics().cx) / cam.intrinsics().fx * z,
                    (q.y() - cam.intrinsics().cy) / cam.intrinsics().fy * z, z);
    // The edge points' mean signed distance from the outline (> 0: outside) and their mean
    // x minus the centre's (a shift of the sphere's image), px.
    auto edge_offsets = [&](const cv::Mat& bgr, const RefineOptions& o) {
      vision::HueMasker masker(marker_);
      vision::StereoCodes codes;
      masker.ComputeStereo(bgr, bgr, &codes);
      const auto edges = FindSilhouetteEdges(cam, codes.code[0], 0, at_C, r_m, 3.0, o, &bgr);
      EXPECT_GE(edges.size(), 60u) << k;
      double radial = 0.0, x = 0.0;
      for (const Vec2& e : edges) {
        radial += (e - q).norm() - r_img;
        x += e.x() - q.x();
      }
      const double n = static_cast<double>(std::max<std::size_t>(1, edges.size()));
      return std::pair<double, double>(radial / n, x / n);
    };
    const cv::Vec3f dark(12, 14, 10), pale(170, 180, 160);
    const cv::Mat on_dark = LimbDarkenedDiscImage(cam, q, r_img, blur, ambient, dark);
    const cv::Mat on_pale = LimbDarkenedDiscImage(cam, q, r_img, blur, ambient, pale);
    const cv::Mat banded = LimbDarkenedDiscImage(cam, q, r_img, blur, ambient, pale, r_img + 1.5 + u(rng), dark);
    for (const auto* o : {&local, &quarters}) {
      const auto d = edge_offsets(on_dark, *o), p = edge_offsets(on_pale, *o), b = edge_offsets(banded, *o);
      (o == &local ? off_local : off_quarters).push_back(std::abs(d.first));
      (o == &local ? off_local : off_quarters).push_back(std::abs(p.first));
      (o == &local ? gap_local : gap_quarters).push_back(std::abs(b.second - p.second));
    }
  }
  const double gl = testing::Quantile(gap_local, 0.5), gq = testing::Quantile(gap_quarters, 0.5);
  const double ol = testing::Quantile(off_local, 0.5), oq = testing::Quantile(off_quarters, 0.5);
  std::printf("median |mean edge offset from the outline|: local %.3f px, outer quarters %.3f px; "
              "median |shift of the edges' x| by a dark band beside the sphere: local %.3f px, "
              "outer quarters %.3f px\n", ol, oq, gl, gq);
  EXPECT_LT(ol, oq);
  EXPECT_LT(gl, 0.7 * gq);
}

// A red Lambertian sphere of image radius `r_img` px at `q` under a key light from the
// direction `light` (camera frame, towards the light; ambient share `ambient`), on a uniform
// `bg_bgr` background, lens blur `blur` px: its rim is dark on the side away from the light
// and bright towards it.
cv::Mat KeyLitDiscImage(const geometry::PinholeCamera& cam, const Vec2& q, double r_img, double blur, double ambient,
                        const Vec3& light, const cv::Vec3f& bg_bgr) {
  return DiscImage(
      cam, q, r_img, blur,
      [&](double px, double py, double rho) {
        // Normal of the visible hemisphere, camera frame (z towards the camera is -z_C).
        const Vec3 n(px / r_img, py / r_img, -std::sqrt(std::max(0.0, 1.0 - rho * rho)));
        const double shade = ambient + (1.0 - ambient) * std::max(0.0, n.dot(light));
        return cv::Vec3f(static_cast<float>(25 * shade), static_cast<float>(40 * shade), static_cast<float>(230 * shade));
      },
      [&](double, double) { return bg_bgr; });
}

// The limb (RefineOptions::colour_edge_limb, docs/fitness.md §4, 2a "The limb") is used only
// where its model holds: beside a sharp edge. Seeded Lambertian spheres (radius 7-25 px,
// ambient 0.1-0.4, a key light 30-60° off the view in a random direction) on a dark and a
// pale background under a blur of σ 1.5-2.5 px (a transition wider than the gap, whose
// outside is no plateau) keep nearly all their edges as without it; the same spheres under a
// lens blur of σ 0.3-0.7 px keep their edges' centre as well as without it (within 0.005
// px; this analytic shading moves it by only ~0.01 px either way: the gain on the scene
// renderer's images is tests/report/limb_edges_test.cc's).
TEST_F(RefineTest, TheLimbsDarkeningLeavesBlurredEdgesAndKeepsSharpOnesCentred) {
  std::mt19937_64 rng(20261226);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const geometry::PinholeCamera cam(geometry::CameraIntrinsics{});
  const double r_m = 0.02;
  RefineOptions limb, plain;
  limb.colour_edge_limb = true;
  plain.colour_edge_limb = false;
  std::vector<double> off_limb, off_plain;
  long blurred_points = 0, blurred_moved = 0;
  for (int k = 0; k < 30; ++k) {
    const double r_px = 7.0 + 18.0 * u(rng), z = cam.intrinsics().fx * r_m / r_px;
    const double r_img = cam.intrinsics().fx * r_m / std::sqrt(z * z - r_m * r_m);
    const Vec2 q = cam.NormalizedToPixel(Vec2::Zero()) + Vec2(u(rng) - 0.5, u(rng) - 0.5);
    const double sharp = 0.3 + 0.4 * u(rng), wide = 1.5 + u(rng), ambient = 0.2 + 0.3 * u(rng);
    const double off_view = (30.0 + 30.0 * u(rng)) * M_PI / 180.0, towards = 2.0 * M_PI * u(rng);
    const Vec3 light(std::sin(off_view) * std::cos(towards), std::sin(off_view) * std::sin(towards), -std::cos(off_view));
    const Vec3 at_C((q.x() - cam.intrinsics().cx) / cam.intrinsics().fx * z,
                    (q.y() - cam.intrinsics().cy) / cam.intrinsics().fy * z, z);
    auto edges_of = [&](const cv::Mat& bgr, const RefineOptions& o) {
      vision::HueMasker masker(marker_);
      vision::StereoCodes codes;
      masker.ComputeStereo(bgr, bgr, &codes);
      return FindSilhouetteEdges(cam, codes.code[0], 0, at_C, r_m, 3.0, o, &bgr);
    };
    // |mean of the edge points - the sphere's centre in the image|, px.
    auto centre_offset = [&](const std::vector<Vec2>& edges) {
      Vec2 sum = Vec2::Zero();
      for (const Vec2& e : edges) sum += e - q;
      return (sum / static_cast<double>(std::max<std::size_t>(1, edges.size()))).norm();
    };
    for (const cv::Vec3f& bg : {cv::Vec3f(12, 14, 10), cv::Vec3f(170, 180, 160)}) {
      // (a dark rim on a dark background can fall below the value gate: such a case counts
      // only with min_edges_per_camera points)
      const cv::Mat bgr = KeyLitDiscImage(cam, q, r_img, sharp, ambient, light, bg);
      const auto sharp_limb = edges_of(bgr, limb), sharp_plain = edges_of(bgr, plain);
      ASSERT_EQ(sharp_limb.size(), sharp_plain.size()) << k;
      if (sharp_limb.size() >= 12u) {
        off_limb.push_back(centre_offset(sharp_limb));
        off_plain.push_back(centre_offset(sharp_plain));
      }
      const cv::Mat blurred = KeyLitDiscImage(cam, q, r_img, wide, ambient, light, bg);
      const auto a = edges_of(blurred, limb), b = edges_of(blurred, plain);
      ASSERT_EQ(a.size(), b.size()) << k;
      for (std::size_t i = 0; i < a.size(); ++i) blurred_moved += (a[i] - b[i]).norm() > 1e-9;
      blurred_points += static_cast<long>(a.size());
    }
  }
  ASSERT_GE(off_limb.size(), 50u);
  ASSERT_GE(blurred_points, 1000);
  const double ol = testing::Quantile(off_limb, 0.5), op = testing::Quantile(off_plain, 0.5);
  std::printf("median offset of the edges' centre under a key light: with the limb %.3f px, without %.3f px; "
              "blurred (σ 1.5-2.5 px): %ld of %ld edge points moved by the limb\n",
              ol, op, blurred_moved, blurred_points);
  EXPECT_LE(ol, op + 0.005);
  EXPECT_LT(blurred_moved, blurred_points / 20);
}

// The colour edges' model check (docs/fitness.md §4, 2a): the profile's half-way point is the
// outline only for a transition the profile holds between plateaus that are linear blends.
// Seeded lens-blurred discs as above (radius 8-30 px) hold it; the same discs smeared by a
// motion blur of 9 px in a random direction (the mask's outline then has a second harmonic of
// ~0.2 x 9 px), or brightened until their red channel clips, do not, and the refinement gives
// such a sphere the mask's edges in both cameras.
TEST_F(RefineTest, ColourEdgesAreRefusedWhereTheOutlineIsSmearedOrClipped) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const geometry::PinholeCamera cam(geometry::CameraIntrinsics{});
  const double r_m = 0.02;
  const RefineOptions o;
  vision::HueMasker masker(marker_);
  auto stats_of = [&](const cv::Mat& bgr, const Vec3& at_C) {
    vision::StereoCodes codes;
    masker.ComputeStereo(bgr, bgr, &codes);
    SilhouetteEdgeStats stats;
    const auto edges = FindSilhouetteEdges(cam, codes.code[0], 0, at_C, r_m, 3.0, o, &bgr, &stats);
    EXPECT_EQ(stats.edge_points, static_cast<int>(edges.size()));
    EXPECT_GE(edges.size(), 24u);
    EXPECT_GT(stats.colour_half_px, 0.0);
    return stats;
  };
  double sharp_smear_max = 0.0, smeared_smear_min = 1e9;
  int sharp_refused = 0, smeared_held = 0, clipped_held = 0;
  for (int k = 0; k < 30; ++k) {
    const double r_px = 8.0 + 22.0 * u(rng), z = cam.intrinsics().fx * r_m / r_px;
    const double r_img = cam.intrinsics().fx * r_m / std::sqrt(z * z - r_m * r_m);
    const Vec2 q = cam.NormalizedToPixel(Vec2::Zero()) + Vec2(u(rng) - 0.5, u(rng) - 0.5);
    const double blur = 0.5 + 0.5 * u(rng), dark = 0.5 * u(rng), side = 2.0 * M_PI * u(rng);
    const double bg = 60.0 + 40.0 * u(rng), motion_rad = M_PI * u(rng);
    const Vec3 at_C((q.x() - cam.intrinsics().cx) / cam.intrinsics().fx * z,
                    (q.y() - cam.intrinsics().cy) / cam.intrinsics().fy * z, z);
    const cv::Mat bgr = ShadedDiscImage(cam, q, r_img, blur, dark, side, bg);
    const SilhouetteEdgeStats sharp = stats_of(bgr, at_C);
    sharp_smear_max = std::max(sharp_smear_max, sharp.mask_smear_px);
    sharp_refused += !sharp.ColourModelHolds(o);
    // A 9-px line kernel at motion_rad (normalized, so that colours stay as they are).
    cv::Mat kernel = cv::Mat::zeros(9, 9, CV_32F);
    const cv::Point reach(static_cast<int>(std::lround(4 * std::cos(motion_rad))),
                          static_cast<int>(std::lround(4 * std::sin(motion_rad))));
    cv::line(kernel, cv::Point(4, 4) - reach, cv::Point(4, 4) + reach, cv::Scalar(1.0));
    kernel /= cv::sum(kernel)[0];
    cv::Mat smeared, bright;
    cv::filter2D(bgr, smeared, -1, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    const SilhouetteEdgeStats smeared_stats = stats_of(smeared, at_C);
    smeared_smear_min = std::min(smeared_smear_min, smeared_stats.mask_smear_px);
    smeared_held += smeared_stats.ColourModelHolds(o);
    bgr.convertTo(bright, CV_8UC3, 1.6);  // red 220 DN -> clipped at 255
    clipped_held += stats_of(bright, at_C).ColourModelHolds(o);
  }
  std::printf("mask outline smear: sharp discs max %.2f px, motion-blurred min %.2f px\n", sharp_smear_max,
              smeared_smear_min);

  EXPECT_EQ(sharp_refused, 0);
  EXPECT_EQ(smeared_held, 0);
  EXPECT_EQ(clipped_held, 0);
}

TEST_F(RefineTest, RecoversThePoseFromPerturbedStarts) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> errors;
  for (int k = 0; k < 20; ++k) {
    const Isometry3 T = testing::RandomVisiblePose(rig_, marker_, {}, rng);
    Isometry3 start = T;
    start.translation() += Vec3(0.015 * u(rng), 0.005 * u(rng), 0.005 * u(rng));
    start.linear() = geometry::RotationFromRollPitchYaw(0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng)) *
                     T.linear();
    const RefineResult r = RefinePose(fitness_, Codes(T), start, RefineOptions{}, false);
    ASSERT_TRUE(r.ok) << r.why_failed;
    errors.push_back(testing::PositionError(r.H_T_M, T));
    EXPECT_LT(testing::RotationError(r.H_T_M, T), 2.0 * M_PI / 180);
  }
  EXPECT_LT(testing::Quantile(errors, 0.5), 0.001);
  EXPECT_LT(testing::Quantile(errors, 1.0), 0.003);
}

TEST_F(RefineTest, AcquiresSpheresFromASidePeak) {
  // Start 30 mm and 12° off: too far for the edge search alone, the per-sphere local
  // search brings each sphere back.
  const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.05),
                                             Vec3(0.65, -0.05, 0.03));
  Isometry3 start = T;
  start.translation() += Vec3(0.0, 0.03, -0.01);
  start.linear() = geometry::RotationFromRollPitchYaw(0.2, 0, 0) * T.linear();
  const RefineResult r = RefinePose(fitness_, Codes(T), start, RefineOptions{}, false);
  ASSERT_TRUE(r.ok) << r.why_failed;
  EXPECT_TRUE(r.acquired[0] || r.acquired[1] || r.acquired[2]);
  EXPECT_LT(testing::PositionError(r.H_T_M, T), 0.002);
}

TEST_F(RefineTest, FailsCleanlyWithoutTheMarker) {
  vision::StereoCodes empty;
  for (int c = 0; c < 2; ++c) empty.code[c] = cv::Mat::zeros(480, 640, CV_8UC1);
  const Isometry3 T = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.6, 0, 0));
  const RefineResult r = RefinePose(fitness_, empty, T, RefineOptions{}, false);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.why_failed.empty());
  vision::StereoCodes wrong;
  for (int c = 0; c < 2; ++c) wrong.code[c] = cv::Mat::zeros(10, 10, CV_8UC1);
  EXPECT_FALSE(RefinePose(fitness_, wrong, T, RefineOptions{}, false).ok);
}

TEST_F(RefineTest, YawOnlyKeepsRollAndPitchZero) {
  const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, -0.12),
                                             Vec3(0.5, 0.1, -0.08));
  Isometry3 start = T;
  start.translation() += Vec3(0.004, -0.003, 0.002);
  const RefineResult r = RefinePose(fitness_, Codes(T), start, RefineOptions{}, true);
  ASSERT_TRUE(r.ok) << r.why_failed;
  const Vec3 rpy = geometry::RollPitchYaw(r.H_T_M.rotation());
  EXPECT_NEAR(rpy.x(), 0.0, 1e-12);
  EXPECT_NEAR(rpy.y(), 0.0, 1e-12);
  EXPECT_NEAR(rpy.z(), -0.12, 0.01);
  EXPECT_LT(testing::PositionError(r.H_T_M, T), 0.001);
}

TEST_F(RefineTest, SubsetFitOfTwoCentresIsExactForLevelPosesAndForTheInitialRotation) {
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    const Vec3 t(0.6 + 0.2 * u(rng), 0.2 * u(rng), 0.1 * u(rng));
    const Isometry3 level = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.3 * u(rng)), t);
    const Isometry3 tilted = geometry::MakeIsometry(
        geometry::RotationFromRollPitchYaw(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)), t);
    for (int missing = 0; missing < 3; ++missing) {
      const std::uint32_t used = 7u & ~(1u << missing);
      std::vector<Vec3> c, ct;
      for (const auto& s : marker_.spheres) {
        c.push_back(level * s.center_M);
        ct.push_back(tilted * s.center_M);
      }
      c[missing] = ct[missing] = Vec3(9, 9, 9);  // never read
      const Isometry3 a = FitMarkerPoseSubset(marker_, c, used, false, PartialRoll::kLevel,
                                              geometry::Mat3::Identity());
      EXPECT_LT((a.matrix() - level.matrix()).norm(), 1e-9) << "level, missing " << missing;
      const Isometry3 y = FitMarkerPoseSubset(marker_, c, used, true, PartialRoll::kLevel,
                                              geometry::Mat3::Identity());
      EXPECT_LT((y.matrix() - level.matrix()).norm(), 1e-9) << "yaw only, missing " << missing;
      // The initial rotation 5° off about an arbitrary axis: the two centres still fix
      // the pose up to the turn about their axis, taken closest to the initial.
      const geometry::Mat3 near = Eigen::AngleAxisd(0.087, Vec3(u(rng), u(rng), u(rng)).normalized())
                                      .toRotationMatrix() * tilted.linear();
      const Isometry3 b = FitMarkerPoseSubset(marker_, ct, used, false, PartialRoll::kInitial, near);
      for (int i = 0; i < 3; ++i) {
        if (i == missing) continue;
        EXPECT_LT((b * marker_.spheres[i].center_M - ct[i]).norm(), 1e-9);
      }
      EXPECT_LT(testing::RotationError(b, tilted), 0.087 + 1e-9);
      const Isometry3 exact = FitMarkerPoseSubset(marker_, ct, used, false, PartialRoll::kInitial,
                                                  tilted.linear());
      EXPECT_LT((exact.matrix() - tilted.matrix()).norm(), 1e-9);
    }
    // All three: the same as the full fit.
    std::vector<Vec3> c;
    for (const auto& s : marker_.spheres) c.push_back(tilted * s.center_M);
    EXPECT_LT((FitMarkerPoseSubset(marker_, c, 7u, false, PartialRoll::kLevel, geometry::Mat3::Identity())
                   .matrix() - tilted.matrix()).norm(), 1e-9);
  }
}

TEST_F(RefineTest, OneSphereWhollyHiddenGivesAPartialPoseFromTheOtherTwo) {
  // Property over random poses: each sphere in turn wholly hidden; the pose rests on the
  // other two, with the turn about their axis from the level prior. With roll = pitch = 0
  // that prior is right and the error is the refinement's; with tilts up to 2° the level
  // prior costs at most the marker-centre offset (37.5 mm from the pair's axis) × the tilt.
  std::mt19937_64 rng(34);
  testing::PoseRanges level;
  level.roll_abs_deg = level.pitch_abs_deg = 0.0;
  testing::PoseRanges tilted;
  tilted.roll_abs_deg = tilted.pitch_abs_deg = 2.0;
  level.margin_px = tilted.margin_px = 8.0;  // whole profiles around every sphere
  std::vector<double> level_mm, tilted_mm;
  int tried = 0, ok = 0;
  for (int k = 0; k < testing::Scaled(20, 5); ++k) {
    const bool is_level = k % 2 == 0;
    const Isometry3 T = testing::RandomVisiblePose(rig_, marker_, is_level ? level : tilted, rng);
    const auto codes = Codes(T);
    std::uniform_real_distribution<double> u(-1, 1);
    Isometry3 start = T;
    start.translation() += Vec3(0.005 * u(rng), 0.003 * u(rng), 0.003 * u(rng));
    for (int hidden = 0; hidden < 3; ++hidden) {
      const RefineResult r = RefinePose(fitness_, Without(codes, hidden), start, RefineOptions{}, false);
      ++tried;
      if (!r.ok) {
        std::printf("pose %d hidden %d: %s\n", k, hidden, r.why_failed.c_str());
        continue;
      }
      ++ok;
      EXPECT_TRUE(r.partial());
      EXPECT_EQ(r.missing, hidden);
      EXPECT_EQ(r.spheres_used, 7u & ~(1u << hidden));
      EXPECT_EQ(SpheresUsedCount(r.spheres_used), 2);
      EXPECT_FALSE(r.sphere_ok[hidden]);
      (is_level ? level_mm : tilted_mm).push_back(1e3 * testing::PositionError(r.H_T_M, T));
    }
  }
  // A sphere next to the hidden one can still fail its own fit now and then (a start
  // 5 mm off, a rim profile leaving the image): then there is no pose at all.
  EXPECT_GE(ok, (9 * tried) / 10);
  ASSERT_FALSE(level_mm.empty());
  ASSERT_FALSE(tilted_mm.empty());
  EXPECT_LT(testing::Quantile(level_mm, 1.0), 2.0);
  EXPECT_LT(testing::Quantile(tilted_mm, 1.0), 0.0375 * std::sqrt(2.0) * 2.0 * M_PI / 180 * 1e3 + 2.0);
  // Switched off: the old behaviour (no pose).
  RefineOptions off;
  off.partial_pose = false;
  const Isometry3 T = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.6, 0.0, 0.0));
  const RefineResult r = RefinePose(fitness_, Without(Codes(T), 1), T, off, false);
  EXPECT_FALSE(r.ok);
}

TEST_F(RefineTest, ASphereThatDoesNotFitTheOthersIsLeftOut) {
  // Render a marker whose blue sphere sits 20 mm off its model place (as an edge fit
  // misled by an occluder would put it): the three centres do not form the marker, the
  // pose comes from red and green.
  marker::MarkerModel bent = marker_;
  bent.spheres[2].center_M += Vec3(0.0, 0.0, 0.02);
  const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.05),
                                             Vec3(0.6, 0.02, -0.01));
  const auto im = renderer_.Render(bent, T);
  vision::HueMasker masker(marker_);
  vision::StereoCodes codes;
  for (int c = 0; c < 2; ++c) masker.Compute(im.image[c], &codes.code[c]);
  const RefineResult r = RefinePose(fitness_, codes, T, RefineOptions{}, false);
  ASSERT_TRUE(r.ok) << r.why_failed;
  EXPECT_TRUE(r.sphere_ok[2]);
  EXPECT_EQ(r.missing, 2);
  EXPECT_LT(testing::PositionError(r.H_T_M, T), 0.002);
  RefineOptions off;
  off.partial_pose = false;
  EXPECT_FALSE(RefinePose(fitness_, codes, T, off, false).ok);
}

TEST_F(RefineTest, OptionsRejectBadPartialSettings) {
  RefineOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.partial_min_coverage = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  o = RefineOptions{};
  o.partial_pair_tol_m = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = RefineOptions{};
  o.partial_max_rms_px = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_STREQ(PartialRollName(PartialRoll::kLevel), "level");
  EXPECT_STREQ(PartialRollName(PartialRoll::kInitial), "initial");
}

}  // namespace
}  // namespace stereodock::estimation
