// Classical baseline: colour blobs -> centres -> bias correction -> triangulation -> Umeyama.
#include "stereodock/estimation/blob_estimator.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "stereodock/estimation/blob_fields.h"
#include "stereodock/geometry/sphere_silhouette.h"

namespace stereodock::estimation {

using Clock = std::chrono::steady_clock;
using geometry::Side;
using geometry::Vec2;
using geometry::Vec3;

const char* BlobCentreName(BlobCentre c) {
  switch (c) {
    case BlobCentre::kMoments: return "moments";
    case BlobCentre::kEnclosingCircle: return "enclosing_circle";
    case BlobCentre::kAuto: return "auto";
  }
  return "unknown";
}

namespace {

BlobEstimatorOptions Validated(const BlobEstimatorOptions& o, const marker::MarkerModel& m) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("blob estimator options: " + why);
  if (!m.IsValid(&why)) throw std::invalid_argument("blob estimator marker: " + why);
  if (m.size() < 3) throw std::invalid_argument("blob estimator marker: a rigid fit needs >= 3 spheres");
  return o;
}

/// Why a frame cannot be processed (empty string: it can). Same wording as PoseEstimator.
std::string FrameProblem(const cv::Mat* images[2], int width, int height) {
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& im = *images[c];
    const std::string side = geometry::SideName(geometry::kSides[c]);
    if (im.empty()) return side + " image is empty";
    if (im.type() != CV_8UC3) return side + " image is not 8-bit 3-channel";
    if (im.cols != width || im.rows != height)
      return side + " image is " + std::to_string(im.cols) + "x" + std::to_string(im.rows) +
             ", calibration expects " + std::to_string(width) + "x" + std::to_string(height);
  }
  return {};
}

/// Centre (px) of component `label` of `labels` inside `box` by the chosen method.
Vec2 ComponentCentre(const cv::Mat& labels, int label, const cv::Rect& box, BlobCentre method,
                     const geometry::PinholeCamera& cam, double auto_fill_ratio) {
  const cv::Rect roi = (box + cv::Point(-1, -1) + cv::Size(2, 2)) & cv::Rect(0, 0, labels.cols, labels.rows);
  cv::Mat mask = labels(roi) == label;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::size_t best = 0;
  for (std::size_t k = 1; k < contours.size(); ++k)
    if (contours[k].size() > contours[best].size()) best = k;
  const Vec2 offset(roi.x, roi.y);
  if (contours.empty()) return offset;
  cv::Point2f cc;
  float cr = 0.0f;
  cv::minEnclosingCircle(contours[best], cc, cr);
  const Vec2 circle = offset + Vec2(cc.x, cc.y);
  if (method == BlobCentre::kEnclosingCircle) return circle;
  // Holes filled: the highlight's unmatched pixels belong to the sphere's silhouette.
  cv::Mat filled = cv::Mat::zeros(mask.size(), CV_8UC1);
  cv::drawContours(filled, contours, static_cast<int>(best), cv::Scalar(255), cv::FILLED);
  const cv::Moments m = cv::moments(filled, true);
  if (m.m00 <= 0.0) return circle;
  const Vec2 centroid = offset + Vec2(m.m10 / m.m00, m.m01 / m.m00);
  if (method == BlobCentre::kMoments) return centroid;
  // kAuto: a whole silhouette fills its enclosing circle by b/a = cos(angle of its ray off
  // the optical axis) (docs/fitness.md: b/a = sqrt(Z² - r²) / sqrt(|c|² - r²)); the
  // contour runs through pixel centres, so the circle's pixel extent is r + 0.5.
  const Vec2 xn = cam.PixelToNormalized(circle);
  const double expected = 1.0 / std::sqrt(1.0 + xn.squaredNorm());
  const double r_px = cr + 0.5;
  const double fill = m.m00 / (M_PI * r_px * r_px);
  return fill >= auto_fill_ratio * expected ? centroid : circle;
}

/// Where the blob centre of a sphere at `center_C` is expected in the image (px), by the
/// same method as the measurement: the centre of its exact silhouette ellipse, through the
/// lens model. Empty if the silhouette does not exist.
std::optional<Vec2> PredictedBlobCentre(const geometry::PinholeCamera& cam, const Vec3& center_C,
                                        double radius_m) {
  const auto e = geometry::SphereSilhouette(center_C, radius_m);
  if (!e) return std::nullopt;
  if (!cam.has_distortion()) return cam.NormalizedToPixel(e->center);  // affine: centre maps to centre
  // Distorted: the image of the ellipse is no ellipse; take the area centroid of its polygon
  // (for moments) — for the enclosing circle the difference is far below a pixel.
  const std::vector<Vec2> poly = geometry::SilhouettePolyline(cam, *e, 1.0, 64);
  double a = 0.0, cx = 0.0, cy = 0.0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2& p = poly[k];
    const Vec2& q = poly[(k + 1) % poly.size()];
    const double w = p.x() * q.y() - q.x() * p.y();
    a += w;
    cx += (p.x() + q.x()) * w;
    cy += (p.y() + q.y()) * w;
  }
  if (std::abs(a) < 1e-12) return cam.NormalizedToPixel(e->center);
  return Vec2(cx / (3.0 * a), cy / (3.0 * a));
}

}  // namespace

BlobEstimator::BlobEstimator(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                             const BlobEstimatorOptions& options)
    : rig_(rig),
      marker_(marker),
      options_(Validated(options, marker)),
      fitness_(rig, marker, options.fitness),
      masker_(marker, options.mask) {}

namespace {

// One hypothesis for one sphere: a left blob, the largest right blob in its epipolar band,
// and the centre they triangulate to.
struct BlobCandidate {
  BlobSphere sphere;  // found, areas, raw centres; centre_H and reprojection once triangulated
  std::string problem;  // why it did not triangulate (empty when it did)
};

// The rig's geometry that pairs blobs across the cameras and triangulates their centres.
class BlobTriangulator {
 public:
  BlobTriangulator(const geometry::StereoRig& rig, const BlobEstimatorOptions& options)
      : rig_(rig), options_(options) {
    // Epipolar line in the right normalized plane of a left normalized point x_L:
    // l = [t]x R (x_L, 1)  (X_R = R X_L + t).
    const Vec3& t = rig.t_R_L();
    geometry::Mat3 tx;
    tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
    E_ = tx * rig.R_R_L();
    const auto& right = rig.camera(Side::kRight).intrinsics();
    f_right_px_ = 0.5 * (right.fx + right.fy);
    for (int c = 0; c < 2; ++c) {
      const Eigen::Matrix<double, 3, 4> m = rig.C_T_H(geometry::kSides[c]).matrix().topRows<3>();
      P_[c] = cv::Mat(3, 4, CV_64F);
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 4; ++k) P_[c].at<double>(r, k) = m(r, k);
    }
  }

  // The right image's epipolar line of a left pixel, in the right normalized plane (unit
  // normal where it has one).
  Vec3 EpipolarLine(const Vec2& left_px) const {
    const Vec2 xl = rig_.camera(Side::kLeft).PixelToNormalized(left_px);
    Vec3 line = E_ * Vec3(xl.x(), xl.y(), 1.0);
    const double norm = std::hypot(line.x(), line.y());
    if (norm > 0.0) line /= norm;
    return line;
  }

  // Distance of a right pixel from that line, px of the right camera.
  double EpipolarDistancePx(const Vec3& line, const Vec2& right_px) const {
    const Vec2 xr = rig_.camera(Side::kRight).PixelToNormalized(right_px);
    return std::abs(line.dot(Vec3(xr.x(), xr.y(), 1.0))) * f_right_px_;
  }

  // Triangulation with the perspective-bias correction: the blob centre is the centre of
  // the silhouette ellipse, not the projection of the sphere centre (docs/fitness.md §2); the offset
  // depends on the (unknown) centre, so iterate: triangulate, predict the offset at that
  // centre, subtract it from the measurement, triangulate again. Then plausibility: in
  // front of both cameras, reprojecting onto both blobs.
  void TriangulateSphere(const marker::SphereSpec& spec, BlobCandidate* cand) const {
    BlobSphere& s = cand->sphere;
    const double r = spec.radius_m;
    Vec2 px[2] = {s.centre_px[0], s.centre_px[1]};
    Vec3 X_H;
    bool ok = TriangulatePixels(px, &X_H);
    for (int it = 0; ok && it < options_.bias_iterations; ++it) {
      for (int c = 0; c < 2 && ok; ++c) {
        const Side side = geometry::kSides[c];
        const Vec3 c_C = rig_.C_T_H(side) * X_H;
        const auto pred = PredictedBlobCentre(rig_.camera(side), c_C, r);
        const auto proj = rig_.camera(side).Project(c_C);
        ok = pred && proj;
        if (ok) px[c] = s.centre_px[c] - (*pred - *proj);
      }
      ok = ok && TriangulatePixels(px, &X_H);
    }
    if (!ok) {
      cand->problem = "sphere " + spec.name + " did not triangulate";
      return;
    }
    double reproj = 0.0;
    for (int c = 0; c < 2 && ok; ++c) {
      const Side side = geometry::kSides[c];
      const Vec3 c_C = rig_.C_T_H(side) * X_H;
      if (!(c_C.z() > std::max(options_.min_depth_m, r))) {
        ok = false;
        break;
      }
      const auto pred = PredictedBlobCentre(rig_.camera(side), c_C, r);
      ok = pred.has_value();
      if (ok) reproj = std::max(reproj, (*pred - s.centre_px[c]).norm());
    }
    s.centre_H = X_H;
    s.reprojection_px = reproj;
    if (!ok) {
      cand->problem = "sphere " + spec.name + " behind a camera";
    } else if (reproj > options_.max_reprojection_px) {
      cand->problem = "sphere " + spec.name + " reprojects " + std::to_string(reproj) + " px off";
    } else {
      s.triangulated = true;
    }
  }

 private:
  bool TriangulatePixels(const Vec2 px[2], Vec3* X_H) const {
    cv::Mat pts[2], X;
    for (int c = 0; c < 2; ++c) {
      const Vec2 xn = rig_.camera(geometry::kSides[c]).PixelToNormalized(px[c]);
      pts[c] = (cv::Mat_<double>(2, 1) << xn.x(), xn.y());
    }
    cv::triangulatePoints(P_[0], P_[1], pts[0], pts[1], X);
    const double w = X.at<double>(3, 0);
    if (!(std::abs(w) > 1e-12)) return false;
    *X_H = Vec3(X.at<double>(0, 0), X.at<double>(1, 0), X.at<double>(2, 0)) / w;
    return X_H->allFinite();
  }

  const geometry::StereoRig& rig_;
  const BlobEstimatorOptions& options_;
  geometry::Mat3 E_;
  double f_right_px_ = 0.0;
  cv::Mat P_[2];  // C_T_H of each camera, 3x4 (normalized coordinates)
};

// The combination of one candidate per sphere whose triangulated centres best keep the
// marker's inter-centre distances (smallest worst error; equal: the larger blobs). `choice`
// gets the candidate index per sphere; returns the worst distance error, m.
double ChooseConsistent(const marker::MarkerModel& marker, const std::vector<std::vector<BlobCandidate>>& cands,
                        std::vector<int>* choice) {
  const int n = marker.size();
  std::vector<int> idx(static_cast<std::size_t>(n), 0);
  double best = std::numeric_limits<double>::infinity();
  long best_area = -1;
  while (true) {
    double worst = 0.0;
    long area = 0;
    for (int i = 0; i < n; ++i) {
      const BlobSphere& a = cands[i][idx[i]].sphere;
      area += a.area_px[0] + a.area_px[1];
      for (int j = i + 1; j < n; ++j) {
        const double d = (a.centre_H - cands[j][idx[j]].sphere.centre_H).norm() -
                         (marker.spheres[i].center_M - marker.spheres[j].center_M).norm();
        worst = std::max(worst, std::abs(d));
      }
    }
    if (worst < best - 1e-12 || (std::abs(worst - best) <= 1e-12 && area > best_area)) {
      best = worst;
      best_area = area;
      *choice = idx;
    }
    int i = 0;  // next combination (odometer over the spheres' candidate lists)
    while (i < n && ++idx[i] == static_cast<int>(cands[i].size())) idx[i++] = 0;
    if (i == n) break;
  }
  return best;
}

// Rigid fit of the model centres onto the chosen triangulated ones (least squares, no
// scale); fills the fit's RMS and worst inter-centre distance error into `detail`.
geometry::Isometry3 FitRigid(const marker::MarkerModel& marker, BlobDetail* detail) {
  const int n = marker.size();
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    src.col(i) = marker.spheres[i].center_M;
    dst.col(i) = detail->spheres[i].centre_H;
  }
  const geometry::Isometry3 H_T_M(Eigen::umeyama(src, dst, false));
  double sq = 0.0;
  for (int i = 0; i < n; ++i) sq += (H_T_M * src.col(i) - dst.col(i)).squaredNorm();
  detail->fit_rms_m = std::sqrt(sq / n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double d = (dst.col(i) - dst.col(j)).norm() - (src.col(i) - src.col(j)).norm();
      detail->max_distance_error_m = std::max(detail->max_distance_error_m, std::abs(d));
    }
  return H_T_M;
}

}  // namespace

// A connected component of one sphere's colour bit: its area, the centre the options ask
// for, and the plain centroid (for the epipolar test).
struct BlobEstimator::ColourBlob {
  int area;
  Vec2 centre_px, centroid_px;
};

std::vector<BlobEstimator::ColourBlob> BlobEstimator::ColourBlobs(int sphere, int camera) {
  cv::bitwise_and(codes_.code[camera], cv::Scalar(1 << sphere), plane_);
  const int count = cv::connectedComponentsWithStats(plane_, labels_, stats_, centroids_, 8, CV_32S);
  std::vector<int> order;
  for (int k = 1; k < count; ++k)
    if (stats_.at<int>(k, cv::CC_STAT_AREA) >= options_.min_area_px) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return stats_.at<int>(a, cv::CC_STAT_AREA) > stats_.at<int>(b, cv::CC_STAT_AREA);
  });
  // The left image's few largest; in the right image every one may be someone's match.
  if (camera == 0 && static_cast<int>(order.size()) > options_.candidates_per_colour)
    order.resize(static_cast<std::size_t>(options_.candidates_per_colour));
  std::vector<ColourBlob> blobs;
  for (const int k : order) {
    const cv::Rect box(stats_.at<int>(k, cv::CC_STAT_LEFT), stats_.at<int>(k, cv::CC_STAT_TOP),
                       stats_.at<int>(k, cv::CC_STAT_WIDTH), stats_.at<int>(k, cv::CC_STAT_HEIGHT));
    blobs.push_back({stats_.at<int>(k, cv::CC_STAT_AREA),
                     ComponentCentre(labels_, k, box, options_.centre, rig_.camera(geometry::kSides[camera]),
                                     options_.auto_fill_ratio),
                     Vec2(centroids_.at<double>(k, 0), centroids_.at<double>(k, 1))});
  }
  return blobs;
}

FrameEstimate BlobEstimator::ProcessFrame(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                          BlobDetail* detail_out) {
  const auto t0 = Clock::now();
  FrameEstimate out;
  BlobDetail local;
  BlobDetail& detail = detail_out ? *detail_out : local;
  detail = BlobDetail{};
  const cv::Mat* images[2] = {&left_bgr, &right_bgr};
  out.message = FrameProblem(images, rig_.width(), rig_.height());
  if (!out.message.empty()) return out;
  masker_.ComputeStereo(left_bgr, right_bgr, &codes_);  // adapts the gates when mask.adaptive
  out.mask_s = std::chrono::duration<double>(Clock::now() - t0).count();
  out.status = FrameStatus::kOk;

  // 1. Candidates per sphere: the largest `candidates_per_colour` components of its bit in
  // the left image; for each, the largest component in the right image inside its epipolar
  // band; triangulated.
  const int n = marker_.size();
  const BlobTriangulator triangulator(rig_, options_);
  std::vector<std::vector<BlobCandidate>> cands(static_cast<std::size_t>(n));
  std::string problem;
  for (int i = 0; i < n; ++i) {
    const std::vector<ColourBlob> blobs[2] = {ColourBlobs(i, 0), ColourBlobs(i, 1)};
    const std::string& name = marker_.spheres[i].name;
    if (blobs[0].empty() || blobs[1].empty()) {
      if (problem.empty())
        problem = "sphere " + name + " not found in the " + (blobs[0].empty() ? "left" : "right") + " image";
      continue;
    }
    for (const ColourBlob& left : blobs[0]) {
      const ColourBlob* match = nullptr;
      if (options_.epipolar_band_px > 0.0) {
        const Vec3 line = triangulator.EpipolarLine(left.centre_px);
        for (const ColourBlob& right : blobs[1]) {  // largest first: the first in the band wins
          if (triangulator.EpipolarDistancePx(line, right.centroid_px) <= options_.epipolar_band_px) {
            match = &right;
            break;
          }
        }
      } else {
        match = &blobs[1].front();
      }
      if (!match) {
        if (problem.empty()) problem = "sphere " + name + " not found in the right image";
        continue;
      }
      BlobCandidate cand;
      cand.sphere.found[0] = cand.sphere.found[1] = true;
      cand.sphere.area_px[0] = left.area;
      cand.sphere.area_px[1] = match->area;
      cand.sphere.centre_px[0] = left.centre_px;
      cand.sphere.centre_px[1] = match->centre_px;
      triangulator.TriangulateSphere(marker_.spheres[i], &cand);
      if (cand.sphere.triangulated) {
        cands[i].push_back(cand);
      } else {
        if (problem.empty()) problem = cand.problem;
        if (cands[i].empty()) detail.spheres[i] = cand.sphere;  // what was seen, for the detail
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (cands[i].empty()) {
      out.message = problem.empty() ? "sphere " + marker_.spheres[i].name + " not found" : problem;
      out.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
      return out;
    }
  }

  // 2. The candidates that together keep the marker's geometry best; 3. the rigid fit.
  std::vector<int> choice;
  ChooseConsistent(marker_, cands, &choice);
  for (int i = 0; i < n; ++i) detail.spheres[i] = cands[i][choice[i]].sphere;
  out.H_T_M = FitRigid(marker_, &detail);
  out.fitness = fitness_.Evaluate(codes_, out.H_T_M);
  if (detail.max_distance_error_m > options_.distance_tolerance_m) {
    out.message = "inter-centre distances off the model's by " +
                  std::to_string(detail.max_distance_error_m * 1e3) + " mm";
  } else if (detail.fit_rms_m > options_.max_fit_rms_m) {
    out.message = "rigid fit RMS " + std::to_string(detail.fit_rms_m * 1e3) + " mm";
  } else if (out.fitness < options_.detection_threshold) {
    out.message = "model fitness below the detection threshold";
  } else {
    out.detected = true;
  }
  out.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace stereodock::estimation
