// Tests of io/calibration_io: round trips of every lens model, the shipped default, OpenCV's
// cv::FileStorage reading what we write, distortion against cv::projectPoints and
// cv::fisheye::projectPoints, the distortion_model key, and one test per bad calibration
// fixture in tests/data/.
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/file_util.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>

#include "tests/apps/cli_runner.h"
#include "tests/geometry/lens_samples.h"
#include "tests/io/expect_input_error.h"
#include "tests/test_util.h"

namespace stereodock::io {
namespace {

using geometry::CameraIntrinsics;
using geometry::Side;
using geometry::StereoRig;
using geometry::Vec3;
using testing::CatchInputError;
using testing::Contains;
using testing::DataPath;

StereoRig DistortedRotatedRig() {
  CameraIntrinsics l, r;
  l.fx = 402.5, l.fy = 401.0, l.cx = 321.2, l.cy = 238.7;
  l.distortion = {-0.28, 0.09, 0.0012, -0.0007, -0.012};
  r.fx = 398.0, r.fy = 399.3, r.cx = 318.1, r.cy = 241.4;
  r.distortion = {-0.26, 0.075, -0.0009, 0.0005, -0.008};
  return StereoRig(l, r, geometry::RotationFromRollPitchYaw(0.004, -0.009, 0.003),
                   Vec3(-0.1605, 0.0012, -0.0021));
}

void ExpectSameRig(const StereoRig& a, const StereoRig& b) {
  for (Side s : geometry::kSides) {
    const auto& ka = a.camera(s).intrinsics();
    const auto& kb = b.camera(s).intrinsics();
    EXPECT_EQ(ka.width, kb.width);
    EXPECT_EQ(ka.height, kb.height);
    EXPECT_EQ(ka.fx, kb.fx);
    EXPECT_EQ(ka.fy, kb.fy);
    EXPECT_EQ(ka.cx, kb.cx);
    EXPECT_EQ(ka.cy, kb.cy);
    EXPECT_EQ(ka.model, kb.model) << SideName(s);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(ka.distortion[i], kb.distortion[i]) << "D[" << i << "]";
    EXPECT_TRUE(a.C_T_H(s).matrix().isApprox(b.C_T_H(s).matrix(), 1e-12)) << SideName(s);
  }
  EXPECT_TRUE(a.R_R_L().isApprox(b.R_R_L(), 1e-15));
  EXPECT_TRUE(a.t_R_L().isApprox(b.t_R_L(), 1e-15));
}

TEST(CalibrationIo, SaveThenLoadRoundTripsIntrinsicsExtrinsicsAndVehicleFrame) {
  const std::string path = testing::MakeTempDir("calib_io") + "/rig.yaml";
  const StereoRig rig = DistortedRotatedRig();
  SaveStereoCalibration(path, rig);
  ExpectSameRig(LoadStereoCalibration(path), rig);
}

TEST(CalibrationIo, SavedDefaultRigLoadsAsStereoRigDefault) {
  const std::string path = testing::MakeTempDir("calib_io") + "/default.yaml";
  SaveStereoCalibration(path, StereoRig::Default());
  ExpectSameRig(LoadStereoCalibration(path), StereoRig::Default());
}

TEST(CalibrationIo, SavedFileIsOpenCvStereoYaml) {
  const std::string text = FormatStereoCalibration(StereoRig::Default());
  EXPECT_EQ(text.rfind("%YAML:1.0", 0), 0u);
  cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  cv::Mat T, K1;
  fs["T"] >> T;
  fs["K1"] >> K1;
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
  EXPECT_DOUBLE_EQ(T.at<double>(0), -0.16);
  EXPECT_DOUBLE_EQ(K1.at<double>(0, 2), 319.5);
}

TEST(CalibrationIo, ShippedConfigEqualsDefaultRig) {
  ExpectSameRig(LoadStereoCalibration(testing::ConfigPath("stereo_calib.yaml")),
                StereoRig::Default());
}

TEST(CalibrationIo, DefaultRigPutsTheRightCameraAtPlusHalfBaselineInH) {
  const StereoRig rig = LoadStereoCalibration(testing::ConfigPath("stereo_calib.yaml"));
  EXPECT_TRUE(rig.H_T_C(Side::kLeft).translation().isApprox(Vec3(0, -0.08, 0), 1e-12));
  EXPECT_TRUE(rig.H_T_C(Side::kRight).translation().isApprox(Vec3(0, 0.08, 0), 1e-12));
}

// The loader must honour distortion exactly as OpenCV does: project random points of H
// through the loaded rig and through cv::projectPoints with the file's own K, D, R, T.
TEST(CalibrationIo, DistortedCalibrationProjectsLikeCvProjectPoints) {
  const std::string path = DataPath("calib_distorted.yaml");
  const StereoRig rig = LoadStereoCalibration(path);
  cv::FileStorage fs(path, cv::FileStorage::READ);
  cv::Mat K[2], D[2], R, T;
  fs["K1"] >> K[0];
  fs["D1"] >> D[0];
  fs["K2"] >> K[1];
  fs["D2"] >> D[1];
  fs["R"] >> R;
  fs["T"] >> T;
  cv::Mat rvec[2] = {cv::Mat::zeros(3, 1, CV_64F), cv::Mat()};
  cv::Mat tvec[2] = {cv::Mat::zeros(3, 1, CV_64F), T};
  cv::Rodrigues(R, rvec[1]);

  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> ux(0.3, 1.5), uyz(-0.3, 0.3);
  int compared = 0;
  for (int n = 0; n < 200; ++n) {
    const Vec3 p_H(ux(rng), uyz(rng), uyz(rng));
    // OpenCV projects left-camera coordinates: identity for the left, (R, T) for the right.
    const Vec3 p_L = rig.C_T_H(Side::kLeft) * p_H;
    for (int c = 0; c < 2; ++c) {
      const Vec3 p_C = c == 0 ? p_L : rig.C_T_H(Side::kRight) * p_H;
      if (p_C.z() < 0.2 || std::hypot(p_C.x(), p_C.y()) / p_C.z() > 0.8) continue;  // in view
      std::vector<cv::Point3d> obj = {cv::Point3d(p_L.x(), p_L.y(), p_L.z())};
      std::vector<cv::Point2d> img;
      cv::projectPoints(obj, rvec[c], tvec[c], K[c], D[c], img);
      const auto px = rig.Project(geometry::kSides[c], p_H);
      ASSERT_TRUE(px.has_value());
      EXPECT_NEAR(px->x(), img[0].x, 1e-6) << "camera " << c << " point " << n;
      EXPECT_NEAR(px->y(), img[0].y, 1e-6) << "camera " << c << " point " << n;
      ++compared;
    }
  }
  EXPECT_GT(compared, 200);
}

constexpr geometry::DistortionModel kModels[] = {geometry::DistortionModel::kPlumbBob,
                                                 geometry::DistortionModel::kRational,
                                                 geometry::DistortionModel::kFisheye};

// A random rig of one lens model (both cameras of it) with random extrinsics.
StereoRig RandomRig(geometry::DistortionModel model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const CameraIntrinsics l = testing::RandomLens(model, rng), r = testing::RandomLens(model, rng);
  return StereoRig(l, r, geometry::RotationFromRollPitchYaw(0.01 * u(rng), 0.02 * u(rng), 0.01 * u(rng)),
                   Vec3(-0.16 + 0.02 * u(rng), 0.003 * u(rng), 0.003 * u(rng)));
}

TEST(CalibrationIo, EveryLensModelRoundTripsBitForBit) {
  std::mt19937_64 rng(31);
  const std::string dir = testing::MakeTempDir("calib_io_models");
  for (const auto model : kModels) {
    for (int k = 0; k < 5; ++k) {
      const StereoRig rig = RandomRig(model, rng);
      const std::string path = dir + "/rig.yaml";
      SaveStereoCalibration(path, rig);
      EXPECT_TRUE(Contains(ReadFileBytes(path), std::string("distortion_model: ") + geometry::DistortionModelName(model)));
      ExpectSameRig(LoadStereoCalibration(path), rig);
    }
  }
}

// What we write, OpenCV's own reader reads: the same K, D (the model's count), R and T, and
// the model's name.
TEST(CalibrationIo, OpenCvFileStorageReadsOurFilesForEveryModel) {
  std::mt19937_64 rng(32);
  for (const auto model : kModels) {
    const StereoRig rig = RandomRig(model, rng);
    cv::FileStorage fs(FormatStereoCalibration(rig), cv::FileStorage::READ | cv::FileStorage::MEMORY);
    ASSERT_TRUE(fs.isOpened());
    EXPECT_EQ(fs["distortion_model"].string(), geometry::DistortionModelName(model));
    EXPECT_EQ(static_cast<int>(fs["image_width"]), rig.width());
    EXPECT_EQ(static_cast<int>(fs["image_height"]), rig.height());
    const char* Kname[2] = {"K1", "K2"};
    const char* Dname[2] = {"D1", "D2"};
    for (int c = 0; c < 2; ++c) {
      const CameraIntrinsics& k = rig.camera(geometry::kSides[c]).intrinsics();
      cv::Mat K, D;
      fs[Kname[c]] >> K;
      fs[Dname[c]] >> D;
      ASSERT_EQ(K.rows, 3);
      ASSERT_EQ(K.cols, 3);
      EXPECT_EQ(cv::norm(K, cv::Mat(testing::CvK(k)), cv::NORM_INF), 0.0);
      const std::vector<double> d = testing::CvD(k);
      ASSERT_EQ(static_cast<int>(D.total()), static_cast<int>(d.size())) << Dname[c];
      for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(D.at<double>(static_cast<int>(i)), d[i]) << Dname[c] << i;
    }
    cv::Mat R, T;
    fs["R"] >> R;
    fs["T"] >> T;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(T.at<double>(i), rig.t_R_L()(i));
      for (int j = 0; j < 3; ++j) EXPECT_EQ(R.at<double>(i, j), rig.R_R_L()(i, j));
    }
  }
}

// Written files project, through OpenCV's K, D, R, T and its projection of the model
// (cv::projectPoints with 5 or 8 coefficients, cv::fisheye::projectPoints), as the loaded rig.
TEST(CalibrationIo, WrittenFilesOfEveryModelProjectLikeOpenCv) {
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> ux(0.3, 1.5), uyz(-0.3, 0.3);
  for (const auto model : kModels) {
    const StereoRig written = RandomRig(model, rng);
    const std::string text = FormatStereoCalibration(written);
    const StereoRig rig = ParseStereoCalibration(text, "mem.yaml");
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    cv::Mat K[2], D[2], R, T;
    fs["K1"] >> K[0];
    fs["D1"] >> D[0];
    fs["K2"] >> K[1];
    fs["D2"] >> D[1];
    fs["R"] >> R;
    fs["T"] >> T;
    cv::Mat rvec[2] = {cv::Mat::zeros(3, 1, CV_64F), cv::Mat()};
    cv::Mat tvec[2] = {cv::Mat::zeros(3, 1, CV_64F), T};
    cv::Rodrigues(R, rvec[1]);
    int compared = 0;
    for (int n = 0; n < 300; ++n) {
      const Vec3 p_H(ux(rng), uyz(rng), uyz(rng));
      const Vec3 p_L = rig.C_T_H(Side::kLeft) * p_H;
      for (int c = 0; c < 2; ++c) {
        const Vec3 p_C = rig.C_T_H(geometry::kSides[c]) * p_H;
        if (p_C.z() < 0.2 || std::hypot(p_C.x(), p_C.y()) / p_C.z() > 0.8) continue;  // in view
        std::vector<cv::Point3d> obj = {cv::Point3d(p_L.x(), p_L.y(), p_L.z())};
        std::vector<cv::Point2d> img;
        if (model == geometry::DistortionModel::kFisheye)
          cv::fisheye::projectPoints(obj, img, rvec[c], tvec[c], K[c], D[c]);
        else
          cv::projectPoints(obj, rvec[c], tvec[c], K[c], D[c], img);
        const auto px = rig.Project(geometry::kSides[c], p_H);
        ASSERT_TRUE(px.has_value());
        EXPECT_NEAR(px->x(), img[0].x, 1e-6) << geometry::DistortionModelName(model) << " camera " << c;
        EXPECT_NEAR(px->y(), img[0].y, 1e-6) << geometry::DistortionModelName(model) << " camera " << c;
        ++compared;
      }
    }
    EXPECT_GT(compared, 300) << geometry::DistortionModelName(model);
  }
}

// One model per file: a plumb_bob camera beside a rational one is written as
// rational_polynomial (the same lens, k4 = k5 = k6 = 0).
TEST(CalibrationIo, APlumbBobCameraBesideARationalOneIsWrittenAsRational) {
  std::mt19937_64 rng(34);
  const StereoRig mixed(testing::RandomLens(geometry::DistortionModel::kPlumbBob, rng),
                        testing::RandomLens(geometry::DistortionModel::kRational, rng), geometry::Mat3::Identity(),
                        Vec3(-0.16, 0, 0));
  const std::string text = FormatStereoCalibration(mixed);
  EXPECT_TRUE(Contains(text, "distortion_model: rational_polynomial")) << text;
  const StereoRig back = ParseStereoCalibration(text, "mem.yaml");
  for (const Side s : geometry::kSides) {
    EXPECT_EQ(back.camera(s).model(), geometry::DistortionModel::kRational);
    EXPECT_EQ(back.camera(s).intrinsics().distortion, mixed.camera(s).intrinsics().distortion);
  }
  const Vec3 p(0.05, -0.03, 0.7);
  EXPECT_EQ(*back.camera(Side::kLeft).Project(p), *mixed.camera(Side::kLeft).Project(p));
}

TEST(CalibrationIo, EightCoefficientsWithoutTheKeyAreTheRationalModel) {
  const StereoRig rig = LoadStereoCalibration(DataPath("calib_d8.yaml"));
  const auto& l = rig.camera(Side::kLeft).intrinsics();
  EXPECT_EQ(l.model, geometry::DistortionModel::kRational);
  EXPECT_DOUBLE_EQ(l.distortion[5], 0.3);  // k4
  EXPECT_EQ(rig.camera(Side::kRight).model(), geometry::DistortionModel::kPlumbBob);  // its D2 has 5
}

TEST(CalibrationIo, AFisheyeFileNamesItsModel) {
  const StereoRig rig = LoadStereoCalibration(DataPath("calib_fisheye.yaml"));  // distortion_model: fisheye
  for (const Side s : geometry::kSides) EXPECT_EQ(rig.camera(s).model(), geometry::DistortionModel::kFisheye);
  EXPECT_DOUBLE_EQ(rig.camera(Side::kLeft).intrinsics().distortion[3], -0.001);  // k4
  // The same file without the key: 4 coefficients are k1 k2 p1 p2.
  std::string text = ReadFileBytes(DataPath("calib_fisheye.yaml"));
  text.replace(text.find("distortion_model: fisheye\n"), 26, "");
  const StereoRig plumb = ParseStereoCalibration(text, "mem.yaml");
  EXPECT_EQ(plumb.camera(Side::kLeft).model(), geometry::DistortionModel::kPlumbBob);
  EXPECT_DOUBLE_EQ(plumb.camera(Side::kLeft).intrinsics().distortion[2], 0.003);  // p1
}

TEST(CalibrationIo, FourCoefficientColumnDistortionIsAccepted) {
  const StereoRig rig = LoadStereoCalibration(DataPath("calib_d4_column.yaml"));
  const auto& d = rig.camera(Side::kLeft).intrinsics().distortion;
  EXPECT_DOUBLE_EQ(d[0], -0.1);
  EXPECT_DOUBLE_EQ(d[1], 0.01);
  EXPECT_DOUBLE_EQ(d[2], 0.001);
  EXPECT_DOUBLE_EQ(d[3], -0.001);
  EXPECT_DOUBLE_EQ(d[4], 0.0);
}

TEST(CalibrationIo, ExtraStereoCalibrateNodesAreIgnored) {
  std::string text = FormatStereoCalibration(StereoRig::Default());
  text +=
      "E: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 0., 0., 0., 0., 0., "
      "0.16, 0., -0.16, 0. ]\n";
  ExpectSameRig(ParseStereoCalibration(text, "mem.yaml"), StereoRig::Default());
}

// --- bad input: one fixture each -------------------------------------------------------

TEST(CalibrationIoBadInput, MissingFileNamesTheFile) {
  const std::string path = DataPath("no_such_calibration.yaml");
  const InputError e = CatchInputError([&] { LoadStereoCalibration(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.reason(), "file not found");
}

TEST(CalibrationIoBadInput, MissingNodeNamesTheNode) {
  const InputError e =
      CatchInputError([] { LoadStereoCalibration(DataPath("calib_missing_node.yaml")); });
  EXPECT_EQ(e.file(), DataPath("calib_missing_node.yaml"));
  EXPECT_EQ(e.field(), "T");
  EXPECT_EQ(e.reason(), "missing node");
}

TEST(CalibrationIoBadInput, NanNamesTheMatrixAndElement) {
  const InputError e = CatchInputError([] { LoadStereoCalibration(DataPath("calib_nan.yaml")); });
  EXPECT_EQ(e.file(), DataPath("calib_nan.yaml"));
  EXPECT_EQ(e.field(), "K1");
  EXPECT_TRUE(Contains(e.reason(), "data[0] is not finite")) << e.reason();
}

TEST(CalibrationIoBadInput, MalformedYamlReportsTheLine) {
  const InputError e =
      CatchInputError([] { LoadStereoCalibration(DataPath("calib_malformed.yaml")); });
  EXPECT_EQ(e.file(), DataPath("calib_malformed.yaml"));
  EXPECT_EQ(e.field(), "");
  EXPECT_TRUE(Contains(e.reason(), "malformed YAML at line 9")) << e.reason();
}

TEST(CalibrationIoBadInput, NonOrthonormalRIsNotARotation) {
  const InputError e =
      CatchInputError([] { LoadStereoCalibration(DataPath("calib_bad_rotation.yaml")); });
  EXPECT_EQ(e.field(), "R");
  EXPECT_TRUE(Contains(e.reason(), "not a rotation")) << e.reason();
}

TEST(CalibrationIoBadInput, ReflectionRIsNotARotation) {
  std::string text = FormatStereoCalibration(StereoRig::Default());
  const std::string identity = "data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]";
  ASSERT_NE(text.find(identity), std::string::npos);
  text.replace(text.find(identity), identity.size(),
               "data: [ 1., 0., 0., 0., 1., 0., 0., 0., -1. ]");
  const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "mem.yaml"); });
  EXPECT_EQ(e.field(), "R");
  EXPECT_TRUE(Contains(e.reason(), "det(R)")) << e.reason();
}

TEST(CalibrationIoBadInput, ThinPrismAndTiltedModelsAreNotSupported) {
  const InputError e = CatchInputError([] { LoadStereoCalibration(DataPath("calib_d12.yaml")); });
  EXPECT_EQ(e.field(), "D1");
  EXPECT_TRUE(Contains(e.reason(), "12 coefficients")) << e.reason();
  EXPECT_TRUE(Contains(e.reason(), "thin prism")) << e.reason();
  EXPECT_TRUE(Contains(e.reason(), "not supported")) << e.reason();
  std::string text = ReadFileBytes(DataPath("calib_d12.yaml"));
  text.replace(text.find("cols: 12"), 8, "cols: 14");
  text.replace(text.find("0., 0., 0., 0. ]"), 16, "0., 0., 0., 0., 0., 0. ]");
  const InputError t = CatchInputError([&] { ParseStereoCalibration(text, "mem.yaml"); });
  EXPECT_EQ(t.field(), "D1");
  EXPECT_TRUE(Contains(t.reason(), "tilted")) << t.reason();
}

TEST(CalibrationIoBadInput, UnknownDistortionModelIsRejected) {
  const InputError e = CatchInputError([] { LoadStereoCalibration(DataPath("calib_model_unknown.yaml")); });
  EXPECT_EQ(e.field(), "distortion_model");
  EXPECT_TRUE(Contains(e.reason(), "'kannala_brandt' is not a supported model")) << e.reason();
  std::string text = FormatStereoCalibration(StereoRig::Default());
  text.replace(text.find("distortion_model: plumb_bob"), 27, "distortion_model: 3");
  const InputError n = CatchInputError([&] { ParseStereoCalibration(text, "mem.yaml"); });
  EXPECT_EQ(n.field(), "distortion_model");
  EXPECT_TRUE(Contains(n.reason(), "must be a model name")) << n.reason();
}

// The key and the coefficient count must agree: each model takes its own count.
TEST(CalibrationIoBadInput, ACountTheNamedModelDoesNotTakeIsRejected) {
  struct Case {
    const char* model;
    int count;
    const char* says;
  };
  for (const Case& c : {Case{"plumb_bob", 8, "plumb_bob takes 4 or 5"}, Case{"rational_polynomial", 5, "takes 8"},
                        Case{"equidistant", 5, "takes 4 (k1, k2, k3, k4)"}, Case{"fisheye", 8, "fisheye (cv::fisheye)"}}) {
    std::string text = FormatStereoCalibration(StereoRig::Default());
    text.replace(text.find("distortion_model: plumb_bob"), 27, std::string("distortion_model: ") + c.model);
    const std::string d1 = text.substr(text.find("D1:"), text.find("K2:") - text.find("D1:"));
    std::string data = "   rows: 1\n   cols: " + std::to_string(c.count) + "\n   dt: d\n   data: [ 0.";
    for (int i = 1; i < c.count; ++i) data += ", 0.";
    text.replace(text.find("D1:"), d1.size(), "D1: !!opencv-matrix\n" + data + " ]\n");
    const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "mem.yaml"); });
    EXPECT_EQ(e.field(), "D1") << c.model;
    EXPECT_TRUE(Contains(e.reason(), c.says)) << e.reason();
  }
}

TEST(CalibrationIoBadInput, NonPinholeKIsRejected) {
  const InputError e =
      CatchInputError([] { LoadStereoCalibration(DataPath("calib_k_not_pinhole.yaml")); });
  EXPECT_EQ(e.field(), "K2");
  EXPECT_TRUE(Contains(e.reason(), "pinhole")) << e.reason();
}

TEST(CalibrationIoBadInput, BaselineInMillimetresIsRejected) {
  const InputError e = CatchInputError([] { LoadStereoCalibration(DataPath("calib_t_mm.yaml")); });
  EXPECT_EQ(e.field(), "T");
  EXPECT_TRUE(Contains(e.reason(), "metres")) << e.reason();
}

TEST(CalibrationIoBadInput, NonIntegerImageWidthIsRejected) {
  const InputError e =
      CatchInputError([] { LoadStereoCalibration(DataPath("calib_width_string.yaml")); });
  EXPECT_EQ(e.field(), "image_width");
  EXPECT_TRUE(Contains(e.reason(), "integer")) << e.reason();
}

TEST(CalibrationIoBadInput, NonPositiveImageHeightIsRejected) {
  std::string text = FormatStereoCalibration(StereoRig::Default());
  text.replace(text.find("image_height: 480"), 17, "image_height: 0");
  const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "mem.yaml"); });
  EXPECT_EQ(e.field(), "image_height");
  EXPECT_TRUE(Contains(e.reason(), "positive")) << e.reason();
}

TEST(CalibrationIoBadInput, WrongMatrixShapeIsRejected) {
  std::string text = FormatStereoCalibration(StereoRig::Default());
  const std::string t = "T: !!opencv-matrix\n   rows: 3\n   cols: 1";
  ASSERT_NE(text.find(t), std::string::npos);
  text.replace(text.find(t), t.size(), "T: !!opencv-matrix\n   rows: 2\n   cols: 1");
  const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "mem.yaml"); });
  EXPECT_EQ(e.field(), "T");
  EXPECT_TRUE(Contains(e.reason(), "3 elements")) << e.reason();
}

TEST(CalibrationIoBadInput, NonNumericElementIsRejected) {
  std::string text = FormatStereoCalibration(StereoRig::Default());
  text.replace(text.find("data: [ 1., 0., 0.,"), 19, "data: [ one, 0., 0.,");
  const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "mem.yaml"); });
  EXPECT_EQ(e.field(), "R");
  EXPECT_TRUE(Contains(e.reason(), "data[0] is not a number")) << e.reason();
}

TEST(CalibrationIoBadInput, DuplicateNodeIsRejected) {
  const std::string text = FormatStereoCalibration(StereoRig::Default()) + "image_width: 320\n";
  const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "mem.yaml"); });
  EXPECT_EQ(e.field(), "image_width");
  EXPECT_EQ(e.reason(), "duplicate node");
}

TEST(CalibrationIoBadInput, BinaryFileIsNotACalibration) {
  const InputError e = CatchInputError([] { LoadStereoCalibration(DataPath("garbage.png")); });
  EXPECT_EQ(e.field(), "");
  EXPECT_TRUE(Contains(e.reason(), "not an OpenCV FileStorage file")) << e.reason();
}

TEST(CalibrationIoBadInput, EmptyFileIsRejected) {
  const InputError e = CatchInputError([] { ParseStereoCalibration("\n", "empty.yaml"); });
  EXPECT_EQ(e.file(), "empty.yaml");
  EXPECT_EQ(e.reason(), "file is empty");
}

TEST(CalibrationIoBadInput, UnwritablePathThrowsInputError) {
  const InputError e = CatchInputError(
      [] { SaveStereoCalibration("/nonexistent_dir_stereodock/x.yaml", StereoRig::Default()); });
  EXPECT_EQ(e.file(), "/nonexistent_dir_stereodock/x.yaml");
}

// The layouts yaml-cpp accepts and OpenCV writes differently still load, to the same rig:
// block sequences, two-space matrix indentation, comments between the lines, quoted keys.
TEST(CalibrationIoCanonical, EquivalentLayoutsGiveTheSameRig) {
  const StereoRig want = LoadStereoCalibration(testing::ConfigPath("stereo_calib.yaml"));
  const std::string text = FormatStereoCalibration(want);
  std::string reindented = text;
  for (std::size_t p = 0; (p = reindented.find("\n   ", p)) != std::string::npos; p += 3)
    reindented.replace(p, 4, "\n  ");
  std::string block = text;
  const std::size_t at = block.find("\nT:");
  ASSERT_NE(at, std::string::npos);
  const std::size_t d = block.find("data: [", at);
  const std::size_t e = block.find(']', d);
  std::string list = block.substr(d + 7, e - d - 7);
  std::string seq = "data:\n";
  for (std::size_t p = 0, q; p < list.size(); p = q + 1) {
    q = std::min(list.find(',', p), list.size());
    std::string item = list.substr(p, q - p);
    item.erase(0, item.find_first_not_of(" \n"));
    item.erase(item.find_last_not_of(" \n") + 1);
    seq += "     - " + item + "\n";
  }
  block.replace(d, e - d + 1, seq.substr(0, seq.size() - 1));
  std::string commented = text;
  commented.replace(commented.find("\nK2:"), 1, "\n# the right camera\n");
  std::string quoted = text;
  quoted.replace(quoted.find("image_width:"), 12, "\"image_width\":");
  for (const std::string& variant : {reindented, block, commented, quoted}) {
    const StereoRig got = ParseStereoCalibration(variant, "variant.yaml");
    EXPECT_EQ(got.width(), want.width());
    EXPECT_TRUE(got.t_R_L().isApprox(want.t_R_L())) << variant;
    EXPECT_TRUE(got.R_R_L().isApprox(want.R_R_L())) << variant;
    EXPECT_DOUBLE_EQ(got.camera(Side::kRight).intrinsics().fx, want.camera(Side::kRight).intrinsics().fx);
  }
}

// What the canonical form refuses, each with the node or line named.
TEST(CalibrationIoCanonical, RefusesWhatOpenCvShouldNotParse) {
  const std::string good = FormatStereoCalibration(StereoRig::Default());
  struct Case {
    std::string text, field, reason;
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    EXPECT_NE(s.find(from), std::string::npos) << from;
    if (s.find(from) != std::string::npos) s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::vector<Case> cases = {
      {"<?xml version=\"1.0\"?>\n<opencv_storage>\n<image_width>640</image_width>\n",
       "", "YAML form"},
      {"{ \"image_width\": 640 }", "", "YAML form"},
      {with("image_width: 640", "image_width: 6 40"), "image_width", "neither a number nor a name"},
      {with("image_width: 640", "image width: 640"), "", "plain names"},
      {with("dt: d", "dt: !!str d"), "K1", "tag"},
      {with("K1: !!opencv-matrix", "K1: !!opencv-nd-matrix"), "K1", "not supported"},
      {with("rows: 3", "rows: { a: 1 }"), "K1", "nested too deep"},
      {with("data: [ 4", "data: [ [ 4 ], 4"), "K1", "numbers only"},
      {with("image_height: 480", "image_height: [ 480"), "", "malformed YAML at line"},
  };
  for (const Case& c : cases) {
    const InputError e = CatchInputError([&] { ParseStereoCalibration(c.text, "bad.yaml"); });
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.field(), c.field) << c.text;
    EXPECT_TRUE(Contains(e.reason(), c.reason)) << e.reason() << "\n" << c.text;
  }
}

// Property: byte-level mutations of real calibration files (flips, deletions, insertions of
// YAML syntax and of the format's words, as the fuzzer makes them) always end in a rig or an
// InputError, never in another exception or a hang (ctest's timeout). 3000 seeded cases.
TEST(CalibrationIoCanonical, MutatedFilesAreARigOrAnInputError) {
  const std::vector<std::string> seeds = {
      ReadFileBytes(testing::ConfigPath("stereo_calib.yaml")),
      ReadFileBytes(DataPath("calib_d4_column.yaml")),
      ReadFileBytes(DataPath("calib_distorted.yaml"))};
  const std::vector<std::string> words = {"%YAML", "%YAML:1.0\n", "---\n", "!!opencv-matrix",
                                          "!!binary ", ": ", "\n  ", "\n   ", "[", "]", "{", "}",
                                          ",", "- ", "&a ", "*a", "? ", "|\n", "\"", "'", "#",
                                          "\t", "\xb3\x00\xff", ".Nan", "1e999", "dt: u"};
  std::mt19937 rng(20261215);
  int parsed = 0, rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string s = seeds[static_cast<std::size_t>(i) % seeds.size()];
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < edits && !s.empty(); ++k) {
      const std::size_t p = rng() % s.size();
      switch (rng() % 4) {
        case 0: s[p] = static_cast<char>(rng() % 256); break;
        case 1: s.erase(p, 1 + rng() % 8); break;
        case 2: s.insert(p, words[rng() % words.size()]); break;
        default: s.insert(p, s.substr(rng() % s.size(), 1 + rng() % 16)); break;
      }
    }
    try {
      (void)ParseStereoCalibration(s, "mutated.yaml");
      ++parsed;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "mutated.yaml");
      ++rejected;
    }
  }
  EXPECT_GT(parsed, 0);    // some mutations are harmless (inside comments)
  EXPECT_GT(rejected, 0);  // and most are not
}

}  // namespace
}  // namespace stereodock::io
