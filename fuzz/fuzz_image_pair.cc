// libFuzzer target: the stereo image pair loader (io::DecodeStereoPair, which
// io::LoadStereoPair calls on the two files' bytes: structure check, cv::imdecode, type and
// size checks). Input layout: 4 bytes little-endian n, then n bytes of the left image (n is
// clamped to what is there), then the right image. The rig is 640x480 (config/).
// Contract: a pair or stereodock::InputError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stereodock/common/errors.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/io/image_io.h"

namespace {

const stereodock::geometry::StereoRig& Rig() {
  static const stereodock::geometry::StereoRig rig = [] {
    stereodock::geometry::CameraIntrinsics k;
    k.width = 640;
    k.height = 480;
    k.fx = k.fy = 500.0;
    k.cx = 320.0;
    k.cy = 240.0;
    return stereodock::geometry::StereoRig(k, k, stereodock::geometry::Mat3::Identity(),
                                           stereodock::geometry::Vec3(-0.16, 0.0, 0.0));
  }();
  return rig;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  std::size_t n = std::size_t(data[0]) | std::size_t(data[1]) << 8 | std::size_t(data[2]) << 16 |
                  std::size_t(data[3]) << 24;
  const char* bytes = reinterpret_cast<const char*>(data + 4);
  const std::size_t rest = size - 4;
  if (n > rest) n = rest;
  const std::string left(bytes, n), right(bytes + n, rest - n);
  try {
    const stereodock::io::StereoPair p =
        stereodock::io::DecodeStereoPair(left, right, "left.png", "right.png", Rig());
    if (p.left.type() != CV_8UC3 || p.right.type() != CV_8UC3 || p.left.size() != p.right.size())
      __builtin_trap();
  } catch (const stereodock::InputError&) {
    // Clean rejection.
  }
  return 0;
}
