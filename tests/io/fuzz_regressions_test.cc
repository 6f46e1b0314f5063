// Regression tests for the bugs the libFuzzer targets in fuzz/ found in the io/ readers
// (docs/fuzzing.md). Each input must now be a clean stereodock::InputError rejection; the
// crashing inputs are inlined or stored under tests/data/fuzz/.
#include <gtest/gtest.h>

#include <string>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/image_io.h"
#include "tests/apps/cli_runner.h"
#include "tests/io/expect_input_error.h"

namespace stereodock::io {
namespace {

using testing::CatchInputError;
using testing::Contains;
using testing::DataPath;

// fuzz_calibration: OpenCV 4.6's YAML parser threw std::length_error (basic_string::_M_create)
// on an empty key inside a nested map; it escaped ParseStereoCalibration, which only caught
// cv::Exception.
TEST(FuzzRegressions, CalibrationEmptyNestedKeyIsAnInputError) {
  const std::string text = "%YAML:1.0\na:\n  b: 1\n  :x\n";
  const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "fuzz.yaml"); });
  EXPECT_EQ(e.file(), "fuzz.yaml");
  // Since the yaml-cpp check (CanonicalYaml), the empty key is named before OpenCV parses.
  EXPECT_EQ(e.field(), "a");
  EXPECT_TRUE(Contains(e.reason(), "node names must be plain names")) << e.what();
  EXPECT_TRUE(Contains(e.reason(), "line 4")) << e.what();
}

// The fuzzer's own input: config/stereo_calib.yaml with T's `cols: 1` mutated to `:lo sc1`.
TEST(FuzzRegressions, CalibrationMutatedMatrixKeyIsAnInputError) {
  std::string text = ReadFileBytes(testing::ConfigPath("stereo_calib.yaml"));
  const std::size_t t = text.find("\nT:");
  ASSERT_NE(t, std::string::npos);
  const std::size_t cols = text.find("cols: 1", t);
  ASSERT_NE(cols, std::string::npos);
  text.replace(cols, 7, ":lo sc1");
  const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "fuzz.yaml"); });
  EXPECT_TRUE(Contains(e.reason(), "malformed YAML")) << e.what();
}

// fuzz_calibration: OpenCV 4.6's YAML parser never returned (libFuzzer timeout) on this
// 78-byte input, minimised to 20 bytes; the reader now refuses an indented first top-level
// node before parsing. The test would hang without the fix (ctest's timeout catches it).
TEST(FuzzRegressions, CalibrationIndentedTopLevelDoesNotHang) {
  for (const std::string& text : {std::string("%YAML:1.\n r:L\n-:--\nm"),
                                 std::string("%YAML:1.0\n  r: L\n-:--\nm\n")}) {
    const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "fuzz.yaml"); });
    EXPECT_TRUE(Contains(e.reason(), "must start in column 1")) << e.what();
    EXPECT_TRUE(Contains(e.reason(), "line 2")) << e.what();
  }
  // The fuzzer's own input, stored as found.
  const InputError e = CatchInputError(
      [&] { LoadStereoCalibration(DataPath("fuzz/calib_hang_indented_top_level.yaml")); });
  EXPECT_TRUE(Contains(e.reason(), "malformed YAML")) << e.what();
}

// fuzz_calibration: OpenCV 4.6 looped forever decoding malformed base64 (`!!binary`) data
// (libFuzzer timeout; 555-byte input stored, minimised to 56 bytes). Base64 data is refused
// before parsing.
TEST(FuzzRegressions, CalibrationBase64DataDoesNotHang) {
  const std::string text = "%YAML:1.\nK:!!binary 0.,950000000000000e+02, 0., 040.,\n";
  const InputError e = CatchInputError([&] { ParseStereoCalibration(text, "fuzz.yaml"); });
  EXPECT_TRUE(Contains(e.reason(), "!!binary")) << e.what();
  EXPECT_TRUE(Contains(e.reason(), "line 2")) << e.what();
  const InputError f =
      CatchInputError([&] { LoadStereoCalibration(DataPath("fuzz/calib_hang_binary.yaml")); });
  EXPECT_TRUE(Contains(f.reason(), "!!binary")) << f.what();
}

// fuzz_calibration, CI run of stop 7 and again locally: OpenCV 4.6's YAML parser never
// returned on a mutated tests/data/calib_d4_column.yaml (a second `%YAML` line and bytes
// >= 0x80 inside the data list; stored as found, 316 bytes). The reader now lets yaml-cpp
// check the document and hands OpenCV only its canonical re-write (calibration_io.cc,
// CanonicalYaml), which closes the class rather than this one input.
TEST(FuzzRegressions, CalibrationSecondDirectiveDoesNotHang) {
  const std::string path = DataPath("fuzz/calib_hang_second_directive.yaml");
  const InputError e = CatchInputError([&] { LoadStereoCalibration(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_FALSE(e.reason().empty());
}

// Files as cv::FileStorage writes them (top level in column 1, comments and --- allowed)
// still load.
TEST(FuzzRegressions, CalibrationConfigStillLoads) {
  const geometry::StereoRig rig = LoadStereoCalibration(testing::ConfigPath("stereo_calib.yaml"));
  EXPECT_EQ(rig.width(), 640);
  const geometry::StereoRig back =
      ParseStereoCalibration(FormatStereoCalibration(rig), "written.yaml");
  EXPECT_EQ(back.height(), 480);
}

// fuzz_image_pair: a 632-byte JPEG whose SOF0 header claims 30000x30000 made cv::imdecode
// allocate 2.7 GB (libFuzzer out-of-memory at -rss_limit_mb=2048). The size is now read from
// the header and refused before decoding.
TEST(FuzzRegressions, JpegWithHugeHeaderSizeIsRefusedBeforeDecoding) {
  const std::string path = DataPath("fuzz/jpeg_30000x30000_header.jpg");
  const InputError e = CatchInputError([&] { LoadColorImage(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.field(), "image size");
  EXPECT_TRUE(Contains(e.reason(), "30000x30000")) << e.what();
}

// The same through a PNG IHDR (with a correct CRC, so libpng accepts the header).
TEST(FuzzRegressions, PngWithHugeHeaderSizeIsRefusedBeforeDecoding) {
  const std::string bytes = ReadFileBytes(DataPath("fuzz/png_30000x30000_header.png"));
  const InputError e = CatchInputError([&] { DecodeColorImage(bytes, "left.png"); });
  EXPECT_EQ(e.file(), "left.png");
  EXPECT_EQ(e.field(), "image size");
  EXPECT_TRUE(Contains(e.reason(), "30000x30000")) << e.what();
}

// The limit does not touch real images: the 640x480 fixtures still decode, and so does a
// pair from memory.
TEST(FuzzRegressions, NormalImagesStillDecodeFromMemory) {
  const std::string png = ReadFileBytes(DataPath("plain_640x480.png"));
  const geometry::StereoRig rig = geometry::StereoRig::Default();  // 640x480
  const StereoPair p = DecodeStereoPair(png, png, "L.png", "R.png", rig);
  EXPECT_EQ(p.left.cols, 640);
  EXPECT_EQ(p.right.rows, 480);
  EXPECT_EQ(p.left.type(), CV_8UC3);
}

}  // namespace
}  // namespace stereodock::io
