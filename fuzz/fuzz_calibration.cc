// libFuzzer target: the stereo calibration reader (io::ParseStereoCalibration, which
// io::LoadStereoCalibration calls on the file's bytes; cv::FileStorage in MEMORY mode).
// Contract: a rig or stereodock::InputError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stereodock/common/errors.h"
#include "fuzz/roundtrip.h"
#include "stereodock/io/calibration_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stereodock::geometry::StereoRig rig =
        stereodock::io::ParseStereoCalibration(text, "fuzz_calib.yaml");
    // An accepted calibration must write and read back.
    stereodock::fuzz::ExpectRoundTrip(
        stereodock::io::FormatStereoCalibration(rig), [](const std::string& t) {
          (void)stereodock::io::ParseStereoCalibration(t, "roundtrip.yaml");
        });
  } catch (const stereodock::InputError&) {
    // Clean rejection.
  }
  return 0;
}
