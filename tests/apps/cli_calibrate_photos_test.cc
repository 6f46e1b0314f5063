// `stereodock calibrate` on real photographs: OpenCV's own stereo chessboard pairs
// (left01.jpg ... right14.jpg, no pair 10; 640 x 480 grey JPEGs of a 9 x 6 board) from
// Debian's opencv-doc, which scripts/install-deps.sh --test-data installs (CI does). The file
// the CLI writes, read back with cv::FileStorage, is compared with OpenCV's plain pipeline
// run here on the same photographs: with stereodock's settings to rounding, with those of
// OpenCV's stereo_calib.cpp sample within tolerances that docs/cameras.md explains.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereodock/io/calibration_io.h"
#include "tests/apps/cli_runner.h"
#include "tests/test_util.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

constexpr double kSquareM = 0.025;  // the side OpenCV's left_intrinsics.yml gives; only T scales with it

/// Where the photographs are: STEREODOCK_OPENCV_DATA_DIR, else where Debian's opencv-doc puts them.
std::string PhotoDir() {
  const char* env = std::getenv("STEREODOCK_OPENCV_DATA_DIR");
  return env ? env : "/usr/share/doc/opencv-doc/examples/data";
}

/// One calibration's figures, in the units of the calibration file (T in metres).
struct Figures {
  int pairs_found = 0;
  double rms_px = 0.0;
  cv::Mat K1, D1, K2, D2, R, T;
  double worst_corner_px = 0.0;  ///< largest corner residual of the two single-camera calibrations
  double smallest_square_px = 0.0;  ///< shortest distance between neighbouring corners in any photograph
  std::string smallest_square_in;   ///< ... in this one
};

/// The settings of one run of OpenCV's plain pipeline; the calibration flags are always
/// stereodock's (k1 k2 p1 p2, k3 fixed; stereoCalibrate refining both cameras).
struct PlainSettings {
  int board_flags = 0;
  int subpix_half_window_px = 0;
  cv::TermCriteria subpix;
  cv::TermCriteria calibrate;  ///< for both calibrateCamera and stereoCalibrate; type 0: OpenCV's defaults
};

/// stereodock's settings (stereodock/vision/stereo_calibration.cc), as docs/cameras.md states them.
PlainSettings Stereodock() {
  return {cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK, 5,
          cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3),
          cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10)};
}

/// OpenCV's samples/cpp/stereo_calib.cpp (the program these photographs came with): its
/// board flags and 11 px half window (23 x 23 px), OpenCV's default solver criteria.
PlainSettings OpenCvSample() {
  return {cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE, 11,
          cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01), cv::TermCriteria()};
}

/// The shortest distance between neighbouring corners of a 9 x 6 board's corners.
double SmallestSquarePx(const std::vector<cv::Point2f>& c) {
  double d = 1e9;
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 9; ++k) {
      if (k < 8) d = std::min(d, static_cast<double>(cv::norm(c[r * 9 + k] - c[r * 9 + k + 1])));
      if (r < 5) d = std::min(d, static_cast<double>(cv::norm(c[r * 9 + k] - c[(r + 1) * 9 + k])));
    }
  return d;
}

struct Photos {
  std::vector<std::string> left, right;  ///< paths, pair k in both
};

/// The largest distance between a board corner and its reprojection through one camera's calibration.
double WorstCornerPx(const std::vector<std::vector<cv::Point3f>>& obj,
                     const std::vector<std::vector<cv::Point2f>>& img, const cv::Mat& K, const cv::Mat& D,
                     const std::vector<cv::Mat>& rvecs, const std::vector<cv::Mat>& tvecs) {
  double worst = 0.0;
  for (std::size_t v = 0; v < obj.size(); ++v) {
    std::vector<cv::Point2f> p;
    cv::projectPoints(obj[v], rvecs[v], tvecs[v], K, D, p);
    for (std::size_t k = 0; k < p.size(); ++k) worst = std::max(worst, static_cast<double>(cv::norm(p[k] - img[v][k])));
  }
  return worst;
}

/// cv::findChessboardCorners + cv::cornerSubPix in every photograph, cv::calibrateCamera for
/// each camera, cv::stereoCalibrate from those guesses: the pipeline of OpenCV's documentation.
Figures PlainPipeline(const Photos& photos, const PlainSettings& s) {
  const cv::Size pattern(9, 6), half(s.subpix_half_window_px, s.subpix_half_window_px);
  std::vector<std::vector<cv::Point2f>> left, right;
  cv::Size size;
  Figures f;
  f.smallest_square_px = 1e9;
  for (std::size_t k = 0; k < photos.left.size(); ++k) {
    const cv::Mat l = cv::imread(photos.left[k], cv::IMREAD_GRAYSCALE), r = cv::imread(photos.right[k], cv::IMREAD_GRAYSCALE);
    std::vector<cv::Point2f> cl, cr;
    if (!cv::findChessboardCorners(l, pattern, cl, s.board_flags) || !cv::findChessboardCorners(r, pattern, cr, s.board_flags))
      continue;
    cv::cornerSubPix(l, cl, half, cv::Size(-1, -1), s.subpix);
    cv::cornerSubPix(r, cr, half, cv::Size(-1, -1), s.subpix);
    left.push_back(cl);
    right.push_back(cr);
    size = l.size();
    for (const auto& [corners, path] : {std::pair{&cl, &photos.left[k]}, {&cr, &photos.right[k]}})
      if (const double d = SmallestSquarePx(*corners); d < f.smallest_square_px) {
        f.smallest_square_px = d;
        f.smallest_square_in = fs::path(*path).filename().string();
      }
  }
  std::vector<cv::Point3f> board;
  for (int r = 0; r < pattern.height; ++r)
    for (int c = 0; c < pattern.width; ++c)
      board.emplace_back(static_cast<float>(c * kSquareM), static_cast<float>(r * kSquareM), 0.f);
  const std::vector<std::vector<cv::Point3f>> obj(left.size(), board);
  f.pairs_found = static_cast<int>(left.size());
  if (f.pairs_found < 3) return f;
  const bool defaults = s.calibrate.type == 0;
  const cv::TermCriteria mono = defaults ? cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, DBL_EPSILON)
                                         : s.calibrate;
  const cv::TermCriteria stereo = defaults ? cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 1e-6)
                                           : s.calibrate;
  std::vector<cv::Mat> rl, tl, rr, tr;
  cv::calibrateCamera(obj, left, size, f.K1, f.D1, rl, tl, cv::CALIB_FIX_K3, mono);
  cv::calibrateCamera(obj, right, size, f.K2, f.D2, rr, tr, cv::CALIB_FIX_K3, mono);
  f.worst_corner_px = std::max(WorstCornerPx(obj, left, f.K1, f.D1, rl, tl), WorstCornerPx(obj, right, f.K2, f.D2, rr, tr));
  cv::Mat E, F;
  f.rms_px = cv::stereoCalibrate(obj, left, right, f.K1, f.D1, f.K2, f.D2, size, f.R, f.T, E, F,
                                 cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3, stereo);
  return f;
}

void Print(const char* name, const Figures& f) {
  auto k = [](const cv::Mat& K, int r, int c) { return K.at<double>(r, c); };
  char worst[48] = "";
  if (f.worst_corner_px > 0.0) std::snprintf(worst, sizeof worst, ", worst corner %.2f px", f.worst_corner_px);
  std::printf("%-22s %d pairs, RMS %.3f px%s; left fx %.2f fy %.2f cx %.2f cy %.2f; "
              "right fx %.2f fy %.2f cx %.2f cy %.2f; baseline %.4f squares\n",
              name, f.pairs_found, f.rms_px, worst, k(f.K1, 0, 0), k(f.K1, 1, 1), k(f.K1, 0, 2),
              k(f.K1, 1, 2), k(f.K2, 0, 0), k(f.K2, 1, 1), k(f.K2, 0, 2), k(f.K2, 1, 2), cv::norm(f.T) / kSquareM);
}

class CliCalibratePhotos : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string src = PhotoDir();
    if (!fs::exists(src + "/left01.jpg"))
      GTEST_SKIP() << "OpenCV's stereo chessboard photographs (left01.jpg ... right14.jpg) are not in " << src
                   << ": install Debian's opencv-doc (scripts/install-deps.sh --test-data; scripts/run-tests.sh "
                      "does) or set STEREODOCK_OPENCV_DATA_DIR";
    // `calibrate` reads an image sequence up to the first index where neither image exists;
    // OpenCV's numbering skips 10, so the pairs are linked renumbered 00, 01, ...
    dir_ = MakeTempDir("calibrate_photos");
    for (const char* side : {"left", "right"}) fs::create_directories(dir_ + "/" + side);
    for (int i = 1; i <= 14; ++i) {
      char l[64], r[64], n[16];
      std::snprintf(l, sizeof l, "/left%02d.jpg", i);
      std::snprintf(r, sizeof r, "/right%02d.jpg", i);
      if (!fs::exists(src + l) || !fs::exists(src + r)) continue;
      std::snprintf(n, sizeof n, "/%02zu.jpg", photos_.left.size());
      photos_.left.push_back(src + l);
      photos_.right.push_back(src + r);
      fs::create_symlink(src + l, dir_ + "/left" + n);
      fs::create_symlink(src + r, dir_ + "/right" + n);
    }
  }
  std::string dir_;
  Photos photos_;
};

TEST_F(CliCalibratePhotos, AgreesWithOpenCvsPlainPipelineOnOpenCvsStereoPhotographs) {
  ASSERT_GE(photos_.left.size(), 8u) << "opencv-doc ships 13 pairs";
  const std::string out = dir_ + "/rig.yaml";
  const CliResult r = RunCli({"calibrate", "--left", dir_ + "/left/%02d.jpg", "--right", dir_ + "/right/%02d.jpg",
                              "--board", "9x6", "--square", "0.025", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::printf("%s", r.out.c_str());

  // What the CLI printed.
  std::size_t found = 0, seen = 0;
  double rms_px = 0.0, printed[2][4] = {};
  for (const std::string& line : Lines(r.out)) {
    const auto of = line.find("found in both images of ");
    if (of != std::string::npos) std::sscanf(line.c_str() + of, "found in both images of %zu of %zu", &found, &seen);
    std::sscanf(line.c_str(), "RMS reprojection error %lf", &rms_px);
    for (int side = 0; side < 2; ++side) {
      if (line.rfind(side == 0 ? "left " : "right", 0) != 0) continue;
      ASSERT_EQ(std::sscanf(line.c_str() + 5, " fx %lf fy %lf cx %lf cy %lf", &printed[side][0], &printed[side][1],
                            &printed[side][2], &printed[side][3]),
                4)
          << line;
    }
  }
  EXPECT_EQ(seen, photos_.left.size());

  // The file, read by OpenCV itself; and by stereodock's reader, as --calib reads it.
  cv::FileStorage fsr(out, cv::FileStorage::READ);
  ASSERT_TRUE(fsr.isOpened()) << out;
  Figures ours;
  ours.pairs_found = static_cast<int>(found);
  ours.rms_px = rms_px;
  fsr["K1"] >> ours.K1;
  fsr["D1"] >> ours.D1;
  fsr["K2"] >> ours.K2;
  fsr["D2"] >> ours.D2;
  fsr["R"] >> ours.R;
  fsr["T"] >> ours.T;
  ASSERT_EQ(ours.K1.size(), cv::Size(3, 3));
  ASSERT_EQ(ours.K2.size(), cv::Size(3, 3));
  ASSERT_EQ(ours.T.total(), 3u);
  EXPECT_EQ(static_cast<int>(fsr["image_width"]), 640);
  EXPECT_EQ(static_cast<int>(fsr["image_height"]), 480);
  const geometry::StereoRig rig = io::LoadStereoCalibration(out);
  EXPECT_NEAR(rig.baseline_m(), cv::norm(ours.T), 1e-12);
  const int at[4][2] = {{0, 0}, {1, 1}, {0, 2}, {1, 2}};  // fx fy cx cy
  for (int i = 0; i < 4; ++i) {  // the printed figures are the file's, rounded to 0.01 px
    EXPECT_NEAR(printed[0][i], ours.K1.at<double>(at[i][0], at[i][1]), 0.0051) << i;
    EXPECT_NEAR(printed[1][i], ours.K2.at<double>(at[i][0], at[i][1]), 0.0051) << i;
  }

  const Figures same = PlainPipeline(photos_, Stereodock());
  const Figures sample = PlainPipeline(photos_, OpenCvSample());
  PlainSettings wide = Stereodock();
  wide.subpix_half_window_px = OpenCvSample().subpix_half_window_px;
  const Figures window11 = PlainPipeline(photos_, wide);
  Print("stereodock calibrate", ours);
  Print("plain, our settings", same);
  Print("plain, OpenCV sample", sample);
  Print("plain, ours, 11 px", window11);
  std::printf("smallest square in the photographs: %.1f px (%s)\n", same.smallest_square_px,
              same.smallest_square_in.c_str());

  // 1. The same settings: the CLI (JPEG sequences through io::StereoSource, BGR to grey, the
  // file) changes nothing: the figures agree to relative 1e-6 (bit for bit when written; then
  // a 6 px half window instead of 5 moved K by 3e-4, cornerSubPix stopping at (30, 0.01)
  // instead of (50, 1e-3) by 3e-6 to 9e-6, so 1e-6 catches a change of settings).
  EXPECT_EQ(ours.pairs_found, same.pairs_found);
  EXPECT_NEAR(ours.rms_px, same.rms_px, 0.0005);  // printed with 3 decimals
  auto rel = [](const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF) / cv::norm(b, cv::NORM_INF); };
  for (const auto& [a, b] : {std::pair{ours.K1, same.K1}, {ours.K2, same.K2}, {ours.D1, same.D1}, {ours.D2, same.D2},
                             {ours.R, same.R}, {ours.T, same.T}})
    EXPECT_LT(rel(a.reshape(1, 1), b.reshape(1, 1)), 1e-6) << a << "\n" << b;

  // 2. OpenCV's sample settings: the same boards, the same rig within 1 % in focal length and
  // baseline (0.43-0.51 % and 0.32 % at this commit) and 2 px in principal point (up to
  // 1.1 px), because its 23 x 23 px sub-pixel window is wider than the smallest squares in
  // these photographs (20.8 px in right02.jpg): it takes in the neighbouring corners
  // and pulls some corners off by pixels, which our 11 x 11 px window does not (worst corner
  // residuals 4.8 px against 0.56 px), so its RMS is twice ours. The window is the whole
  // difference: ours with the sample's window gives the sample's rig (within 1e-4; 1e-5 now:
  // our other settings, FAST_CHECK and the iteration criteria, hardly matter).
  EXPECT_EQ(ours.pairs_found, sample.pairs_found);
  EXPECT_EQ(ours.pairs_found, static_cast<int>(photos_.left.size()));  // every pair shows the whole board
  EXPECT_LT(same.smallest_square_px, 2 * OpenCvSample().subpix_half_window_px + 1);
  EXPECT_GT(same.smallest_square_px, 2 * Stereodock().subpix_half_window_px + 1);
  EXPECT_LT(same.worst_corner_px, 1.0);
  EXPECT_GT(sample.worst_corner_px, 2.0);
  std::printf("ours with the 11 px window against the sample: relative difference K1 %.1e, K2 %.1e, T %.1e\n",
              rel(window11.K1.reshape(1, 1), sample.K1.reshape(1, 1)), rel(window11.K2.reshape(1, 1), sample.K2.reshape(1, 1)),
              rel(window11.T.reshape(1, 1), sample.T.reshape(1, 1)));
  EXPECT_LT(rel(window11.K1.reshape(1, 1), sample.K1.reshape(1, 1)), 1e-4);
  EXPECT_LT(rel(window11.K2.reshape(1, 1), sample.K2.reshape(1, 1)), 1e-4);
  EXPECT_LT(rel(window11.T.reshape(1, 1), sample.T.reshape(1, 1)), 1e-4);
  EXPECT_LT(ours.rms_px, 0.3);
  EXPECT_GT(sample.rms_px, 1.5 * ours.rms_px);
  for (const auto& [a, b] : {std::pair{ours.K1, sample.K1}, {ours.K2, sample.K2}}) {
    EXPECT_NEAR(a.at<double>(0, 0) / b.at<double>(0, 0), 1.0, 0.01);
    EXPECT_NEAR(a.at<double>(1, 1) / b.at<double>(1, 1), 1.0, 0.01);
    EXPECT_NEAR(a.at<double>(0, 2), b.at<double>(0, 2), 2.0);
    EXPECT_NEAR(a.at<double>(1, 2), b.at<double>(1, 2), 2.0);
  }
  EXPECT_NEAR(cv::norm(ours.T) / cv::norm(sample.T), 1.0, 0.01);
}

TEST_F(CliCalibratePhotos, OpenCvsOwnNumberingEndsTheSequenceAtTheMissingPair10) {
  // What a user who points --left at OpenCV's names gets: the sequence ends where neither
  // image exists, so pairs 01-09 only (docs/cameras.md says to renumber).
  if (fs::exists(PhotoDir() + "/left10.jpg")) GTEST_SKIP() << "this copy of the photographs has a pair 10";
  const CliResult r = RunCli({"calibrate", "--left", PhotoDir() + "/left%02d.jpg", "--right",
                              PhotoDir() + "/right%02d.jpg", "--first-index", "1", "--board", "9x6", "--out",
                              dir_ + "/rig9.yaml"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("found in both images of 9 of 9 pairs"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace stereodock::testing
