// marker::FirstSphereOutside / AllSpheresInside against the rig's geometry.
#include "stereodock/marker/marker_view.h"

#include <gtest/gtest.h>

namespace stereodock::marker {
namespace {

using geometry::MakeIsometry;
using geometry::Mat3;
using geometry::Vec3;

TEST(MarkerViewTest, CentredMarkerIsInsideAndAShiftedOneNamesTheSphereThatLeaves) {
  const auto rig = geometry::StereoRig::Default();
  const MarkerModel m = MarkerModel::Default();
  EXPECT_TRUE(AllSpheresInside(rig, m, MakeIsometry(Mat3::Identity(), Vec3(0.6, 0.08, -0.067))));
  // Far down in the image (+z_H is down): the red sphere (z_M = -0.075, highest) stays, the
  // lower green and blue leave first.
  const auto low = MakeIsometry(Mat3::Identity(), Vec3(0.4, 0.08, 0.27));
  const auto which = FirstSphereOutside(rig, m, low, geometry::Side::kLeft);
  ASSERT_TRUE(which.has_value());
  EXPECT_NE(*which, "red");
  EXPECT_FALSE(AllSpheresInside(rig, m, low));
  // Behind the cameras: nothing is in view.
  EXPECT_FALSE(AllSpheresInside(rig, m, MakeIsometry(Mat3::Identity(), Vec3(-0.6, 0.0, 0.0))));
}

TEST(MarkerViewTest, MarginShrinksTheAcceptedRegionMonotonically) {
  const auto rig = geometry::StereoRig::Default();
  const MarkerModel m = MarkerModel::Default();
  // Slide the marker sideways: the largest y still inside never grows with the margin.
  double prev = 1e9;
  for (const double margin : {0.0, 5.0, 20.0, 60.0}) {
    double y_max = 0.0;
    for (double y = 0.0; y < 0.6; y += 0.002)
      if (AllSpheresInside(rig, m, MakeIsometry(Mat3::Identity(), Vec3(0.6, y, -0.067)), margin)) y_max = y;
    EXPECT_LE(y_max, prev) << margin;
    EXPECT_GT(y_max, 0.0) << margin;
    prev = y_max;
  }
}

}  // namespace
}  // namespace stereodock::marker
