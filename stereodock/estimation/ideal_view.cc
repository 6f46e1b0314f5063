// Ideal pinhole views of distorted cameras: the footprint, the ideal rig and the per-frame remap.
#include "stereodock/estimation/ideal_view.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "stereodock/common/check.h"
#include "stereodock/estimation/estimator_options_fields.h"

namespace stereodock::estimation {

using geometry::CameraIntrinsics;
using geometry::PinholeCamera;
using geometry::Vec2;

bool IdealViewOptions::IsValid(std::string* why) const {
  // Every range is the field table's (estimator_options_fields.cc); named as EstimatorOptions' member.
  std::string key, reason;
  if (params::CheckFields(IdealViewFields(), *this, &key, &reason)) return true;
  if (why) *why = "ideal_view." + key + " " + reason;
  return false;
}

namespace {

// The normalized box [x0, x1] x [y0, y1] holding the undistorted image of `camera`'s raster
// (pixel edges -0.5 .. size - 0.5), clipped as the options say.
struct Box {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
};

Box Footprint(const PinholeCamera& camera, const IdealViewOptions& o) {
  const CameraIntrinsics& k = camera.intrinsics();
  Box b;
  auto add = [&](double u, double v) {
    const Vec2 xn = camera.PixelToNormalized(Vec2(u, v));
    b.x0 = std::min(b.x0, xn.x());
    b.x1 = std::max(b.x1, xn.x());
    b.y0 = std::min(b.y0, xn.y());
    b.y1 = std::max(b.y1, xn.y());
  };
  // The image of the raster's border bounds that of the raster (the lens map is one to one
  // and continuous on it): the border every 0.25 px.
  const double left = -0.5, right = k.width - 0.5, top = -0.5, bottom = k.height - 0.5;
  for (int i = 0; i <= 4 * k.width; ++i) {
    const double u = left + 0.25 * i;
    add(u, top);
    add(u, bottom);
  }
  for (int i = 0; i <= 4 * k.height; ++i) {
    const double v = top + 0.25 * i;
    add(left, v);
    add(right, v);
  }
  const double t = std::tan(o.max_half_angle_deg * M_PI / 180.0);
  b.x0 = std::max(b.x0, -t), b.x1 = std::min(b.x1, t);
  b.y0 = std::max(b.y0, -t), b.y1 = std::min(b.y1, t);
  // At most max_scale times the image per axis, centred on the footprint.
  const double half_w = 0.5 * o.max_scale * k.width / k.fx, half_h = 0.5 * o.max_scale * k.height / k.fy;
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  b.x0 = std::max(b.x0, cx - half_w), b.x1 = std::min(b.x1, cx + half_w);
  b.y0 = std::max(b.y0, cy - half_h), b.y1 = std::min(b.y1, cy + half_h);
  return b;
}

// The ideal camera covering `b` with at least `width` x `height` pixels.
CameraIntrinsics IdealOf(const CameraIntrinsics& k, const Box& b, int width, int height) {
  CameraIntrinsics ideal;
  ideal.width = width;
  ideal.height = height;
  ideal.fx = k.fx;
  ideal.fy = k.fy;
  // The box's corner (x0, y0) at the outer edge of pixel (0, 0): u = fx x + cx = -0.5.
  ideal.cx = -0.5 - k.fx * b.x0;
  ideal.cy = -0.5 - k.fy * b.y0;
  return ideal;  // model plumb_bob, all coefficients 0: undistorted
}

int Pixels(double extent_normalized, double focal_px) {
  return std::max(1, static_cast<int>(std::ceil(extent_normalized * focal_px - 1e-9)));
}

}  // namespace

CameraIntrinsics IdealIntrinsics(const PinholeCamera& camera, const IdealViewOptions& options) {
  const CameraIntrinsics& k = camera.intrinsics();
  const Box b = Footprint(camera, options);
  return IdealOf(k, b, Pixels(b.x1 - b.x0, k.fx), Pixels(b.y1 - b.y0, k.fy));
}

IdealView::IdealView(const geometry::StereoRig& rig, const IdealViewOptions& options)
    : camera_rig_(rig), ideal_rig_(rig) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("estimator options: " + why);
  active_ = rig.camera(geometry::Side::kLeft).has_distortion() ||
            rig.camera(geometry::Side::kRight).has_distortion();
  if (!active_) return;
  // Both ideal cameras of one size (the fitness scores both codes at the rig's size): the
  // larger footprint's; the other camera's extra pixels lie off its image and read 0.
  Box boxes[2];
  int width = 1, height = 1;
  for (int c = 0; c < 2; ++c) {
    const PinholeCamera& cam = rig.camera(geometry::kSides[c]);
    boxes[c] = Footprint(cam, options);
    width = std::max(width, Pixels(boxes[c].x1 - boxes[c].x0, cam.intrinsics().fx));
    height = std::max(height, Pixels(boxes[c].y1 - boxes[c].y0, cam.intrinsics().fy));
  }
  STEREODOCK_CHECK(width < 32768 && height < 32768);
  CameraIntrinsics ideal[2];
  for (int c = 0; c < 2; ++c) ideal[c] = IdealOf(rig.camera(geometry::kSides[c]).intrinsics(), boxes[c], width, height);
  ideal_rig_ = geometry::StereoRig(ideal[0], ideal[1], rig.R_R_L(), rig.t_R_L());
  for (int c = 0; c < 2; ++c) BuildTable(c);
}

void IdealView::BuildTable(int c) {
  const geometry::Side side = geometry::kSides[c];
  const PinholeCamera& cam = camera_rig_.camera(side);
  const int width = ideal_rig_.width(), height = ideal_rig_.height();
  // The pull table first (the camera pixel each ideal pixel reads, -1 for none), counting
  // the readers of every camera pixel; then its inverse, in camera-pixel order.
  std::vector<std::int32_t> source(static_cast<std::size_t>(width) * height, -1);
  std::vector<std::int32_t>& first = first_[c];
  first.assign(static_cast<std::size_t>(cam.width()) * cam.height() + 1, 0);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const auto p = SourcePixel(side, Vec2(u, v));
      if (!p || !cam.InImage(*p)) continue;
      const int x = static_cast<int>(std::floor(p->x() + 0.5)), y = static_cast<int>(std::floor(p->y() + 0.5));
      const std::int32_t s = y * cam.width() + x;
      source[static_cast<std::size_t>(v) * width + u] = s;
      ++first[static_cast<std::size_t>(s) + 1];
    }
  for (std::size_t p = 1; p < first.size(); ++p) first[p] += first[p - 1];
  std::vector<std::int32_t>& targets = targets_[c];
  targets.assign(static_cast<std::size_t>(first.back()), 0);
  std::vector<std::int32_t> next(first.begin(), first.end() - 1);  // the next free slot per camera pixel
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (source[i] < 0) continue;
    std::int32_t& slot = next[static_cast<std::size_t>(source[i])];
    targets[static_cast<std::size_t>(slot++)] = static_cast<std::int32_t>(i);
  }
}

std::optional<Vec2> IdealView::SourcePixel(geometry::Side side, const Vec2& ideal_px) const {
  const CameraIntrinsics& k = ideal_rig_.camera(side).intrinsics();
  const Vec2 xn((ideal_px.x() - k.cx) / k.fx, (ideal_px.y() - k.cy) / k.fy);
  const PinholeCamera& cam = camera_rig_.camera(side);
  if (!(xn.norm() < cam.max_ideal_radius())) return std::nullopt;
  return cam.NormalizedToPixel(xn);
}

void IdealView::Remap(const vision::StereoCodes& codes, vision::StereoCodes* ideal) const {
  STEREODOCK_CHECK(active_);
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& src = codes.code[c];
    STEREODOCK_CHECK(src.type() == CV_8UC1 && src.cols == camera_rig_.width() && src.rows == camera_rig_.height());
    cv::Mat& dst = ideal->code[c];
    dst.create(ideal_rig_.height(), ideal_rig_.width(), CV_8UC1);
    STEREODOCK_CHECK(dst.isContinuous());
    dst.setTo(cv::Scalar(0));
    std::uint8_t* out = dst.data;
    const std::int32_t* first = first_[c].data();
    const std::int32_t* targets = targets_[c].data();
    for (int y = 0; y < src.rows; ++y) {
      const std::uint8_t* row = src.ptr<std::uint8_t>(y);
      const std::int32_t* row_first = first + static_cast<std::ptrdiff_t>(y) * src.cols;
      auto push = [&](int x) {
        const std::uint8_t v = row[x];
        if (v)
          for (std::int32_t t = row_first[x]; t < row_first[x + 1]; ++t) out[targets[t]] = v;
      };
      int x = 0;
      // Eight code bytes at a time: a zero word (water) costs one load and one test.
      for (; x + 8 <= src.cols; x += 8) {
        std::uint64_t word;
        std::memcpy(&word, row + x, sizeof word);
        if (word == 0) continue;
        for (int j = x; j < x + 8; ++j) push(j);
      }
      for (; x < src.cols; ++x) push(x);
    }
  }
}

}  // namespace stereodock::estimation
