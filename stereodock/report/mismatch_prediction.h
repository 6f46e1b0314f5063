// What a model mismatch should do to a pose estimate, from geometry alone (docs/mismatch.md
// "Predicted"): the true sphere centres are projected through the true rig, the rays through
// those pixels are cast with the estimator's rig and triangulated (midpoint of the closest
// points), and the estimator's marker model is fitted to them rigidly (Umeyama). This is the
// estimate of an ideal centre-based estimator that believes the estimator's models: no image
// noise, no silhouette effects. It predicts the calibration and sphere-centre mismatches; a
// radius or hue error changes no centre and predicts nothing (the page says what to expect).
#pragma once

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/marker/marker_model.h"

namespace stereodock::report {

/// The predicted estimate H'_T_M (in the estimator's frame H', the numbers the controller
/// would use as H) for the true pose `H_T_M`. Both marker models must have the same spheres
/// in the same order, every centre in front of both cameras.
geometry::Isometry3 PredictMismatchedPose(const geometry::StereoRig& true_rig, const geometry::StereoRig& estimator_rig,
                                          const marker::MarkerModel& true_marker,
                                          const marker::MarkerModel& estimator_marker,
                                          const geometry::Isometry3& H_T_M);

/// The point nearest to both rays o_k + t d_k (the midpoint of their closest points). Parallel
/// rays give the midpoint of the origins' feet.
geometry::Vec3 TriangulateMidpoint(const geometry::Vec3& o0, const geometry::Vec3& d0, const geometry::Vec3& o1,
                                   const geometry::Vec3& d1);

}  // namespace stereodock::report
