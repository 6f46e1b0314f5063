// A calibrated camera with OpenCV's radial-tangential (5 or 8 coefficients) or fisheye lens model.
#include "stereodock/geometry/camera.h"

#include <algorithm>
#include <cmath>

namespace stereodock::geometry {

const char* DistortionModelName(DistortionModel m) {
  switch (m) {
    case DistortionModel::kPlumbBob: return "plumb_bob";
    case DistortionModel::kRational: return "rational_polynomial";
    case DistortionModel::kFisheye: return "equidistant";
  }
  return "unknown";
}

std::optional<DistortionModel> ParseDistortionModel(const std::string& name) {
  if (name == "plumb_bob") return DistortionModel::kPlumbBob;
  if (name == "rational_polynomial") return DistortionModel::kRational;
  if (name == "equidistant" || name == "fisheye") return DistortionModel::kFisheye;
  return std::nullopt;
}

int DistortionCoefficientCount(DistortionModel m) {
  switch (m) {
    case DistortionModel::kPlumbBob: return 5;
    case DistortionModel::kRational: return 8;
    case DistortionModel::kFisheye: return 4;
  }
  return 0;
}

bool CameraIntrinsics::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (width <= 0 || height <= 0) return fail("image size must be positive");
  for (double v : {fx, fy, cx, cy})
    if (!std::isfinite(v)) return fail("intrinsics must be finite");
  if (fx <= 0.0 || fy <= 0.0) return fail("focal lengths must be positive");
  if (model != DistortionModel::kPlumbBob && model != DistortionModel::kRational &&
      model != DistortionModel::kFisheye)
    return fail("unknown distortion model");
  for (double d : distortion)
    if (!std::isfinite(d)) return fail("distortion coefficients must be finite");
  const int n = DistortionCoefficientCount(model);
  for (int i = n; i < static_cast<int>(distortion.size()); ++i)
    if (distortion[static_cast<std::size_t>(i)] != 0.0)
      return fail("distortion coefficient " + std::to_string(i) + " must be 0: the " +
                  DistortionModelName(model) + " model has " + std::to_string(n));
  return true;
}

PinholeCamera::PinholeCamera(const CameraIntrinsics& intrinsics) : k_(intrinsics) {
  has_distortion_ = k_.model == DistortionModel::kFisheye;
  for (double d : k_.distortion) has_distortion_ |= (d != 0.0);
  if (!has_distortion_) return;
  // The one-to-one field: the radial map r -> r_d (fisheye: θ -> θd) scanned outwards in
  // steps of 0.05° of the ray's angle off the axis, up to the first step where it stops
  // increasing (or the rational model's denominator reaches 0), at most 89.9°.
  constexpr double kStepRad = 0.05 * M_PI / 180.0;
  double last = 0.0, theta_ok = 0.0;
  for (int i = 1; i <= 1798; ++i) {
    const double theta = i * kStepRad;
    double rd = 0.0;
    if (k_.model == DistortionModel::kFisheye) {
      rd = FisheyeThetaD(theta, nullptr);
    } else {
      const double r = std::tan(theta);
      rd = r * Radial(r * r, nullptr);
    }
    if (!(std::isfinite(rd) && rd > last)) break;
    last = rd;
    theta_ok = theta;
  }
  max_ideal_theta_ = theta_ok;
  max_ideal_radius_ = std::tan(theta_ok);
}

double PinholeCamera::Radial(double s, double* dg) const {
  const auto& d = k_.distortion;
  // Written as before the rational model existed, so that 5-coefficient results are unchanged.
  const double num = 1.0 + s * (d[0] + s * (d[1] + s * d[4]));
  if (k_.model != DistortionModel::kRational) {
    if (dg) *dg = d[0] + s * (2.0 * d[1] + 3.0 * s * d[4]);
    return num;
  }
  const double den = 1.0 + s * (d[5] + s * (d[6] + s * d[7]));
  if (!(den > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (dg) {
    const double dnum = d[0] + s * (2.0 * d[1] + 3.0 * s * d[4]);
    const double dden = d[5] + s * (2.0 * d[6] + 3.0 * s * d[7]);
    *dg = (dnum * den - num * dden) / (den * den);
  }
  return num / den;
}

double PinholeCamera::FisheyeThetaD(double theta, double* dtheta) const {
  const auto& k = k_.distortion;
  const double t2 = theta * theta;
  if (dtheta) *dtheta = 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
  return theta * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

double PinholeCamera::FisheyeTheta(double theta_d) const {
  if (!(theta_d > 0.0)) return 0.0;
  const double theta_max = max_ideal_theta_;
  if (theta_d >= FisheyeThetaD(theta_max, nullptr)) return theta_max;
  // Newton's method, kept inside the bracket [lo, hi] where θd is increasing (bisection when
  // a step would leave it).
  double lo = 0.0, hi = theta_max, theta = std::min(theta_d, theta_max);
  for (int it = 0; it < 60; ++it) {
    double slope = 0.0;
    const double f = FisheyeThetaD(theta, &slope) - theta_d;
    if (f == 0.0) break;
    (f > 0.0 ? hi : lo) = theta;
    double next = slope > 0.0 ? theta - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - theta);
    theta = next;
    if (step < 1e-15) break;
  }
  return theta;
}

Vec2 PinholeCamera::Distort(const Vec2& xn) const {
  if (!has_distortion_) return xn;
  const auto& d = k_.distortion;
  const double x = xn.x(), y = xn.y();
  if (k_.model == DistortionModel::kFisheye) {
    // cv::fisheye::projectPoints: scale θd / r, 1 on the axis.
    const double r = std::sqrt(x * x + y * y);
    const double scale = r > 1e-8 ? FisheyeThetaD(std::atan(r), nullptr) / r : 1.0;
    return Vec2(x * scale, y * scale);
  }
  const double r2 = x * x + y * y;
  const double radial = Radial(r2, nullptr);
  const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  return Vec2(xd, yd);
}

Vec2 PinholeCamera::Undistort(const Vec2& xd) const {
  if (!has_distortion_) return xd;
  if (k_.model == DistortionModel::kFisheye) {
    const double theta_d = xd.norm();
    if (!(theta_d > 1e-8)) return xd;  // the axis: the scale tends to 1
    return xd * (std::tan(FisheyeTheta(theta_d)) / theta_d);
  }
  // Newton's method on Distort(x) = xd from x = xd, with the analytic Jacobian; a step that
  // leaves the one-to-one disk is pulled back onto its rim. Quadratic convergence: once a
  // step is below 1e-10 the remaining error is at rounding level.
  const double p1 = k_.distortion[2], p2 = k_.distortion[3];
  const double r_max = max_ideal_radius_;
  Vec2 x = xd;
  if (x.norm() > r_max) x *= r_max / x.norm();
  for (int it = 0; it < 30; ++it) {
    const double X = x.x(), Y = x.y(), s = X * X + Y * Y;
    double dg = 0.0;
    const double g = Radial(s, &dg);
    const double fx = X * g + 2.0 * p1 * X * Y + p2 * (s + 2.0 * X * X) - xd.x();
    const double fy = Y * g + p1 * (s + 2.0 * Y * Y) + 2.0 * p2 * X * Y - xd.y();
    const double j00 = g + 2.0 * X * X * dg + 2.0 * p1 * Y + 6.0 * p2 * X;
    const double j01 = 2.0 * X * Y * dg + 2.0 * p1 * X + 2.0 * p2 * Y;
    const double j11 = g + 2.0 * Y * Y * dg + 6.0 * p1 * Y + 2.0 * p2 * X;
    const double det = j00 * j11 - j01 * j01;
    if (!(std::abs(det) > 1e-300) || !std::isfinite(det)) break;
    Vec2 next(X - (j11 * fx - j01 * fy) / det, Y - (j00 * fy - j01 * fx) / det);
    const double n = next.norm();
    if (n > r_max) next *= r_max / n;
    const double moved = (next - x).squaredNorm();
    x = next;
    if (moved < 1e-20) break;
  }
  return x;
}

Vec2 PinholeCamera::NormalizedToPixel(const Vec2& xn) const {
  const Vec2 xd = Distort(xn);
  return Vec2(k_.fx * xd.x() + k_.cx, k_.fy * xd.y() + k_.cy);
}

Vec2 PinholeCamera::PixelToNormalized(const Vec2& px) const {
  return Undistort(Vec2((px.x() - k_.cx) / k_.fx, (px.y() - k_.cy) / k_.fy));
}

std::optional<Vec2> PinholeCamera::Project(const Vec3& p_C) const {
  if (!(p_C.z() > 0.0)) return std::nullopt;
  return NormalizedToPixel(Vec2(p_C.x() / p_C.z(), p_C.y() / p_C.z()));
}

Vec3 PinholeCamera::PixelRay(const Vec2& px) const {
  if (k_.model == DistortionModel::kFisheye) {
    // From the angle off the axis: well conditioned up to max_ideal_theta (89.9°).
    const Vec2 xd((px.x() - k_.cx) / k_.fx, (px.y() - k_.cy) / k_.fy);
    const double theta_d = xd.norm();
    if (!(theta_d > 1e-8)) return Vec3(xd.x(), xd.y(), 1.0).normalized();
    const double theta = FisheyeTheta(theta_d);
    const Vec2 dir = xd / theta_d;
    return Vec3(std::sin(theta) * dir.x(), std::sin(theta) * dir.y(), std::cos(theta));
  }
  const Vec2 xn = PixelToNormalized(px);
  return Vec3(xn.x(), xn.y(), 1.0).normalized();
}

bool PinholeCamera::InImage(const Vec2& px) const {
  return px.x() >= -0.5 && px.y() >= -0.5 && px.x() < k_.width - 0.5 &&
         px.y() < k_.height - 0.5;
}

}  // namespace stereodock::geometry
