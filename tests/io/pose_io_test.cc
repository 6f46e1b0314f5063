// Tests of io/pose_io: the "x,y,z,roll_deg,pitch_deg,yaw_deg" string (good and malformed)
// and the pose JSON of docs/files.md.
#include "stereodock/io/pose_io.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/io/expect_input_error.h"

namespace stereodock::io {
namespace {

using geometry::Isometry3;
using geometry::Vec3;
using testing::CatchInputError;
using testing::Contains;

constexpr double kD2R = M_PI / 180.0;

TEST(PoseString, ParsesMetresAndDegreesWithZyxRotation) {
  const Isometry3 T = ParsePoseString("0.6,0.1,-0.05,10,-5,30");
  EXPECT_TRUE(T.translation().isApprox(Vec3(0.6, 0.1, -0.05), 1e-15));
  const geometry::Mat3 R =
      (Eigen::AngleAxisd(30 * kD2R, Vec3::UnitZ()) * Eigen::AngleAxisd(-5 * kD2R, Vec3::UnitY()) *
       Eigen::AngleAxisd(10 * kD2R, Vec3::UnitX()))
          .toRotationMatrix();
  EXPECT_TRUE(T.rotation().isApprox(R, 1e-12));
}

TEST(PoseString, AcceptsSpacesSignsAndExponents) {
  const Isometry3 T = ParsePoseString(" +0.6 , -1e-2, 0 ,0,0, 0 ");
  EXPECT_TRUE(T.translation().isApprox(Vec3(0.6, -0.01, 0.0), 1e-15));
}

TEST(PoseString, FormatRoundTrips) {
  const Isometry3 T = ParsePoseString("0.55,-0.123,0.04,3,-7,12.5");
  const Isometry3 U = ParsePoseString(FormatPoseString(T));
  EXPECT_TRUE(U.matrix().isApprox(T.matrix(), 1e-12));
}

TEST(PoseStringBadInput, TooFewNumbersNameTheFieldAndCount) {
  const InputError e = CatchInputError([] { ParsePoseString("0.6,0,0,0,0"); });
  EXPECT_EQ(e.file(), "command line");
  EXPECT_EQ(e.field(), "--pose");
  EXPECT_TRUE(Contains(e.reason(), "expected 6")) << e.reason();
  EXPECT_TRUE(Contains(e.reason(), "got 5")) << e.reason();
}

TEST(PoseStringBadInput, TooManyNumbersAreRejected) {
  const InputError e = CatchInputError([] { ParsePoseString("0.6,0,0,0,0,0,0"); });
  EXPECT_TRUE(Contains(e.reason(), "got 7")) << e.reason();
}

TEST(PoseStringBadInput, NonNumericValueNamesTheComponent) {
  const InputError e = CatchInputError([] { ParsePoseString("0.6,0,0,0,abc,0"); });
  EXPECT_EQ(e.field(), "--pose");
  EXPECT_TRUE(Contains(e.reason(), "pitch_deg: 'abc' is not a number")) << e.reason();
}

TEST(PoseStringBadInput, TrailingCharactersAreRejected) {
  const InputError e = CatchInputError([] { ParsePoseString("0.6m,0,0,0,0,0"); });
  EXPECT_TRUE(Contains(e.reason(), "x: '0.6m' is not a number")) << e.reason();
}

TEST(PoseStringBadInput, NanIsRejected) {
  const InputError e = CatchInputError([] { ParsePoseString("0.6,0,nan,0,0,0"); });
  EXPECT_TRUE(Contains(e.reason(), "z: 'nan' is not finite")) << e.reason();
}

TEST(PoseStringBadInput, InfinityIsRejected) {
  const InputError e = CatchInputError([] { ParsePoseString("0.6,0,0,inf,0,0"); });
  EXPECT_TRUE(Contains(e.reason(), "roll_deg: 'inf' is not finite")) << e.reason();
}

TEST(PoseStringBadInput, EmptyComponentIsRejected) {
  const InputError e = CatchInputError([] { ParsePoseString("0.6,,0,0,0,0"); });
  EXPECT_TRUE(Contains(e.reason(), "y: '' is not a number")) << e.reason();
}

TEST(PoseStringBadInput, SourceAndFieldAreTheCallers) {
  const InputError e = CatchInputError([] { ParsePoseString("1", "scenario.yaml", "start_pose"); });
  EXPECT_EQ(e.file(), "scenario.yaml");
  EXPECT_EQ(e.field(), "start_pose");
}

TEST(PoseJson, QuaternionHasNonNegativeW) {
  // A rotation of nearly 180 deg, where Eigen may return w < 0.
  const Isometry3 T = geometry::MakeIsometry(
      Eigen::AngleAxisd(3.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix(), Vec3::Zero());
  for (double sign : {1.0, -1.0}) {
    Isometry3 U = T;
    U.linear() =
        Eigen::Quaterniond(sign * Eigen::Quaterniond(T.rotation()).coeffs()).toRotationMatrix();
    const auto j = PoseToJson(U);
    EXPECT_GE(j["quaternion_wxyz"][0].get<double>(), 0.0);
  }
}

TEST(PoseJson, EstimateJsonHasTheSpecKeysFirstAndInOrder) {
  estimation::FrameEstimate e;
  e.status = estimation::FrameStatus::kOk;
  e.H_T_M = ParsePoseString("0.6,0.01,-0.067,1,2,3");
  e.fitness = 0.9;
  e.detected = true;
  e.generations = 9;
  const auto j = EstimateToJson(e);
  const std::vector<std::string> spec = {"position_m", "quaternion_wxyz", "yaw_deg",
                                         "fitness",    "detected",        "generations"};
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  ASSERT_GE(keys.size(), spec.size());
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + 6), spec);
  EXPECT_NEAR(j["yaw_deg"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(j["roll_deg"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["position_m"][2].get<double>(), -0.067, 1e-15);
  EXPECT_EQ(j["generations"].get<int>(), 9);
  EXPECT_TRUE(j["detected"].get<bool>());
}

TEST(PoseJson, ParseReadsBackWhatEstimateToJsonWrites) {
  estimation::FrameEstimate e;
  e.H_T_M = ParsePoseString("0.45,-0.2,0.1,-4,6,-12");
  e.fitness = 0.75;
  e.detected = true;
  e.generations = 40;
  const PoseRecord r = ParsePoseJson(nlohmann::json::parse(EstimateToJson(e).dump()), "mem.json");
  EXPECT_TRUE(r.H_T_M.matrix().isApprox(e.H_T_M.matrix(), 1e-12));
  EXPECT_EQ(r.fitness, 0.75);
  EXPECT_TRUE(r.detected);
  EXPECT_EQ(r.generations, 40);
}

TEST(PoseJson, ParseNamesAMissingKey) {
  const InputError e = CatchInputError(
      [] { ParsePoseJson(nlohmann::json::parse(R"({"position_m": [0, 0, 1]})"), "p.json"); });
  EXPECT_EQ(e.file(), "p.json");
  EXPECT_EQ(e.field(), "quaternion_wxyz");
}

}  // namespace
}  // namespace stereodock::io
