// The field table of BlobEstimatorOptions (docs/baseline.md has the method).
#include "stereodock/estimation/blob_fields.h"

namespace stereodock::estimation {

const params::Table<BlobEstimatorOptions>& BlobFields() {
  using params::Range;
  using O = BlobEstimatorOptions;
  static const params::Table<O> table = {
      params::Integer<O>("min_area_px", &O::min_area_px, "px²", Range::AtLeast(1),
                         "smallest accepted component (a 40 mm sphere at 1.0 m is ~200 px² on the default rig)")
          .NotInFile(),
      params::Integer<O>("candidates_per_colour", &O::candidates_per_colour, "–", Range::Closed(1, 8),
                         "blobs tried per sphere colour in the left image, largest first (1: the largest only)")
          .NotInFile(),
      params::Number<O>("epipolar_band_px", &O::epipolar_band_px, "px", Range::AtLeast(0),
                        "right-image components accepted within this of the left centre's epipolar line (0: no "
                        "gate)")
          .NotInFile(),
      params::Choice<O>("centre", &O::centre, {"moments", "enclosing_circle", "auto"},
                        "how a blob's centre is measured (auto: moments on whole blobs, the enclosing circle on "
                        "partly hidden ones)")
          .NotInFile(),
      params::Number<O>("auto_fill_ratio", &O::auto_fill_ratio, "–", Range::OpenClosed(0, 1),
                        "`auto` takes the enclosing circle below this fraction of a whole silhouette's fill")
          .NotInFile(),
      params::Integer<O>("bias_iterations", &O::bias_iterations, "–", Range::Closed(0, 20),
                         "rounds of the perspective-bias correction; 0 turns it off")
          .NotInFile(),
      params::Number<O>("distance_tolerance_m", &O::distance_tolerance_m, "m", Range::Above(0),
                        "largest accepted \\|measured − model\\| inter-centre distance")
          .NotInFile(),
      params::Number<O>("max_reprojection_px", &O::max_reprojection_px, "px", Range::Above(0),
                        "largest accepted reprojection error of a triangulated centre in either image")
          .NotInFile(),
      params::Number<O>("min_depth_m", &O::min_depth_m, "m", Range::Above(0),
                        "smallest accepted depth of a sphere centre in either camera")
          .NotInFile(),
      params::Number<O>("max_fit_rms_m", &O::max_fit_rms_m, "m", Range::Above(0),
                        "largest accepted RMS of the Umeyama fit (model centres against triangulated)")
          .NotInFile(),
      params::Number<O>("detection_threshold", &O::detection_threshold, "F", Range::OpenClosed(-1, 1),
                        "F ≥ this (and the checks above) means detected")
          .NotInFile(),
  };
  return table;
}

bool BlobEstimatorOptions::IsValid(std::string* why) const {
  // Every range is the field table's; the fitness's its own.
  return params::CheckFields(BlobFields(), *this, why) && fitness.IsValid(why);
}

}  // namespace stereodock::estimation
