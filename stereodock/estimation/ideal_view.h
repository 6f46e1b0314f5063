// The ideal pinhole view of a distorted stereo rig (docs/fitness.md §2a). Each camera's colour
// codes are computed on its own, distorted image; once per frame a precomputed
// nearest-neighbour table remaps them into the image that an undistorted camera with the same
// focal lengths and extrinsics would see, enlarged so that it holds the whole image's
// undistorted footprint. The RM-GA scores its candidates there, through the ideal rig, on the
// fast affine path of FitnessFunction; a rig without distortion has no ideal view and its
// codes are scored as they are (bit for bit as before this existed).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/vision/hue_masks.h"

namespace stereodock::estimation {

struct IdealViewOptions {
  /// The ideal view is at most this many times the camera's image along each axis (a
  /// strong fisheye lens's footprint is unbounded towards 90°).
  double max_scale = 2.0;
  /// ... and reaches at most this far off the optical axis along x and along y, deg.
  double max_half_angle_deg = 80.0;

  bool IsValid(std::string* why) const;
};

/// The ideal camera of `camera`: its fx, fy, no distortion, and the principal point and size
/// of the smallest raster holding the undistorted footprint of `camera`'s image (its border
/// sampled every 0.25 px), clipped to the options' bounds.
geometry::CameraIntrinsics IdealIntrinsics(const geometry::PinholeCamera& camera,
                                           const IdealViewOptions& options);

/// The remap of one rig. Built once (the tables take a few ms per camera). Remap pushes
/// rather than pulls: colour codes are 0 almost everywhere (water, walls), so it clears the
/// ideal view and writes each non-zero camera pixel into the ideal pixels whose nearest
/// camera pixel it is (an inverse table); the result is the nearest-neighbour pull remap's,
/// at a cost of a clear and a scan instead of a gather per ideal pixel (docs/fitness.md §2a).
class IdealView {
 public:
  /// Throws std::invalid_argument when the options are invalid.
  IdealView(const geometry::StereoRig& rig, const IdealViewOptions& options);

  /// True when a camera of the rig distorts: codes are then remapped before scoring.
  bool active() const { return active_; }
  /// The rig candidates are scored through: the ideal cameras (both of one size, that of the
  /// larger footprint) with the rig's extrinsics, hence the same vehicle frame H; the rig
  /// itself when inactive.
  const geometry::StereoRig& rig() const { return ideal_rig_; }

  /// The ideal codes of one frame (CV_8UC1 at the camera rig's size): each ideal pixel
  /// copies the camera pixel nearest to where its ray meets the image, and is 0 where that
  /// falls off the image or outside the lens's one-to-one field. Only when active().
  void Remap(const vision::StereoCodes& codes, vision::StereoCodes* ideal) const;

  /// Where the ray of ideal pixel `ideal_px` (camera `side`) meets the camera's image, px;
  /// empty outside the lens's one-to-one field. The table holds its nearest pixel.
  std::optional<geometry::Vec2> SourcePixel(geometry::Side side, const geometry::Vec2& ideal_px) const;

 private:
  /// The inverse table of camera `c` (first_[c], targets_[c]), once ideal_rig_ is set.
  void BuildTable(int c);

  geometry::StereoRig camera_rig_;
  geometry::StereoRig ideal_rig_;
  bool active_ = false;
  /// Per camera, the inverse of the nearest-neighbour table: the ideal pixels (offsets in a
  /// continuous ideal raster) that read camera pixel p = y * width + x are
  /// targets_[first_[p]] .. targets_[first_[p + 1] - 1].
  std::vector<std::int32_t> first_[2], targets_[2];
};

}  // namespace stereodock::estimation
