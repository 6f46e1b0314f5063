// libFuzzer target: the stereo calibration reader (io::ParseStereoCalibration, which
// io::LoadStereoCalibration calls on the file's bytes; cv::FileStorage in MEMORY mode).
// Contract: a rig or stereodock::InputError; anything else is a bug. An accepted rig must
// write and read back as the same lenses (model, or rational_polynomial for a plumb_bob
// camera beside a rational one, and every coefficient).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "stereodock/common/errors.h"
#include "fuzz/roundtrip.h"
#include "stereodock/io/calibration_io.h"

namespace {

void ExpectSameLenses(const stereodock::geometry::StereoRig& a, const stereodock::geometry::StereoRig& b) {
  using stereodock::geometry::DistortionModel;
  for (const auto side : stereodock::geometry::kSides) {
    const auto& ka = a.camera(side).intrinsics();
    const auto& kb = b.camera(side).intrinsics();
    const bool promoted = ka.model == DistortionModel::kPlumbBob && kb.model == DistortionModel::kRational;
    if ((ka.model != kb.model && !promoted) || ka.distortion != kb.distortion) {
      std::fprintf(stderr, "round trip changed the %s lens\n", stereodock::geometry::SideName(side));
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stereodock::geometry::StereoRig rig =
        stereodock::io::ParseStereoCalibration(text, "fuzz_calib.yaml");
    // An accepted calibration must write and read back.
    stereodock::fuzz::ExpectRoundTrip(
        stereodock::io::FormatStereoCalibration(rig), [&](const std::string& t) {
          ExpectSameLenses(rig, stereodock::io::ParseStereoCalibration(t, "roundtrip.yaml"));
        });
  } catch (const stereodock::InputError&) {
    // Clean rejection.
  }
  return 0;
}
