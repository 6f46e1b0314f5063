// Stereo sources: image sequences (with missing and corrupt images), video files,
// side-by-side streams, and the errors for streams that cannot be opened.
#include "stereodock/io/stereo_source.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "stereodock/common/errors.h"
#include "tests/test_util.h"

namespace stereodock::io {
namespace {

namespace fs = std::filesystem;

// A distinct image per (frame, camera): its mean colour encodes both.
cv::Mat Image(int k, int cam, int w = 64, int h = 48) {
  return cv::Mat(h, w, CV_8UC3, cv::Scalar(10 + 3 * k, 100 + 50 * cam, 200));
}

TEST(StereoSourceTest, PatternsAndCameraNames) {
  EXPECT_TRUE(IsSequencePattern("left/%04d.png"));
  EXPECT_TRUE(IsSequencePattern("a%d.png"));
  EXPECT_TRUE(IsSequencePattern("100%%/f_%06d.jpg"));
  EXPECT_FALSE(IsSequencePattern("left.mp4"));
  EXPECT_FALSE(IsSequencePattern("%s.png"));
  EXPECT_FALSE(IsSequencePattern("%d_%d.png"));
  EXPECT_FALSE(IsSequencePattern("%ld.png"));
  EXPECT_EQ(CameraIndex("camera:0"), 0);
  EXPECT_EQ(CameraIndex("camera:12"), 12);
  EXPECT_EQ(CameraIndex("camera:"), -1);
  EXPECT_EQ(CameraIndex("camera:123"), -1);
  EXPECT_EQ(CameraIndex("cam0"), -1);
}

TEST(StereoSourceTest, ImageSequenceWithMissingAndCorruptImages) {
  const fs::path dir = testing::MakeTempDir("seq");
  fs::create_directories(dir / "l");
  fs::create_directories(dir / "r");
  for (int k = 0; k < 6; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "%03d.png", k + 5);
    if (k != 2) cv::imwrite((dir / "l" / name).string(), Image(k, 0));
    if (k == 3) {
      std::ofstream((dir / "r" / name).string()) << "not a png";
    } else {
      cv::imwrite((dir / "r" / name).string(), Image(k, 1));
    }
  }
  StereoSourceOptions o;
  o.left = (dir / "l" / "%03d.png").string();
  o.right = (dir / "r" / "%03d.png").string();
  o.first_index = 5;
  o.fps = 10.0;
  StereoSource src(o);
  EXPECT_FALSE(src.live());
  StereoFrame f;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(src.Next(&f)) << k;
    EXPECT_EQ(f.index, k);
    EXPECT_DOUBLE_EQ(f.t_s, k * 0.1);
    EXPECT_EQ(f.left.empty(), k == 2) << k;
    EXPECT_EQ(f.right.empty(), k == 3) << k;
    if (k == 2) {
      EXPECT_NE(f.problem.find("left: "), std::string::npos) << f.problem;
      EXPECT_NE(f.problem.find("007.png: missing"), std::string::npos) << f.problem;
    } else if (k == 3) {
      EXPECT_NE(f.problem.find("008.png: cannot decode"), std::string::npos) << f.problem;
    } else {
      EXPECT_EQ(f.problem, "");
      EXPECT_EQ(cv::mean(f.left)[0], 10 + 3 * k);
      EXPECT_EQ(cv::mean(f.right)[1], 150);
    }
  }
  EXPECT_FALSE(src.Next(&f)) << "neither image at index 11: the recording ends";
}

TEST(StereoSourceTest, VideoFilesAndSideBySide) {
  const fs::path dir = testing::MakeTempDir("vid");
  // Motion JPEG in AVI: OpenCV's own encoder, present in every build.
  const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  cv::VideoWriter l((dir / "l.avi").string(), cv::CAP_OPENCV_MJPEG, fourcc, 25.0, cv::Size(64, 48));
  cv::VideoWriter r((dir / "r.avi").string(), cv::CAP_OPENCV_MJPEG, fourcc, 25.0, cv::Size(64, 48));
  cv::VideoWriter sbs((dir / "sbs.avi").string(), cv::CAP_OPENCV_MJPEG, fourcc, 25.0, cv::Size(128, 48));
  ASSERT_TRUE(l.isOpened() && r.isOpened() && sbs.isOpened());
  for (int k = 0; k < 5; ++k) {
    l.write(Image(k, 0));
    r.write(Image(k, 1));
    cv::Mat both;
    cv::hconcat(Image(k, 0), Image(k, 1), both);
    sbs.write(both);
  }
  r.write(Image(5, 1));  // one frame more on the right: the recording ends with the left
  l.release();
  r.release();
  sbs.release();
  for (int mode = 0; mode < 2; ++mode) {
    StereoSourceOptions o;
    if (mode == 0) {
      o.left = (dir / "l.avi").string();
      o.right = (dir / "r.avi").string();
    } else {
      o.side_by_side = (dir / "sbs.avi").string();
    }
    StereoSource src(o);
    EXPECT_DOUBLE_EQ(src.fps(), 25.0) << "the container's rate";
    StereoFrame f;
    int n = 0;
    while (src.Next(&f)) {
      ASSERT_FALSE(f.left.empty());
      ASSERT_FALSE(f.right.empty());
      EXPECT_EQ(f.left.size(), cv::Size(64, 48));
      EXPECT_EQ(f.right.size(), cv::Size(64, 48));
      EXPECT_NEAR(cv::mean(f.left)[1], 100, 4) << "left half is the left image";
      EXPECT_NEAR(cv::mean(f.right)[1], 150, 4);
      EXPECT_NEAR(cv::mean(f.left)[0], 10 + 3 * n, 4);
      EXPECT_DOUBLE_EQ(f.t_s, n * (1.0 / 25.0));
      ++n;
    }
    EXPECT_EQ(n, 5) << "mode " << mode;
  }
}

TEST(StereoSourceTest, StreamsThatCannotBeOpenedNameTheirOption) {
  const fs::path dir = testing::MakeTempDir("bad");
  cv::imwrite((dir / "0.png").string(), Image(0, 0));
  auto expect_error = [](const StereoSourceOptions& o, const std::string& field, const std::string& text) {
    try {
      StereoSource src(o);
      ADD_FAILURE() << "no error for " << field << " (" << text << ")";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  StereoSourceOptions o;
  o.left = (dir / "missing.mp4").string();
  o.right = (dir / "%d.png").string();
  expect_error(o, "--left", "file not found");
  o.left = (dir / "%d.png").string();
  o.right = (dir / "%d.png").string();
  o.first_index = 3;
  expect_error(o, "--left", "first image");
  o.first_index = 0;
  o.right = (dir / "%s.png").string();
  expect_error(o, "--right", "integer conversion");
  std::ofstream((dir / "notes.txt").string()) << "not a video";
  o.right = (dir / "notes.txt").string();
  expect_error(o, "--right", "cannot open as a video");
  o.right = "";
  expect_error(o, "--right", "missing");
  StereoSourceOptions s;
  s.side_by_side = (dir / "none.avi").string();
  s.left = "x";
  expect_error(s, "--sbs", "not both");
}

}  // namespace
}  // namespace stereodock::io
