// Shared benchmark inputs, rendered once per rig with fixed seeds.
#include "bench/bench_scene.h"

#include <array>
#include <mutex>

namespace stereodock::bench {

namespace {

geometry::StereoRig MakeRig(BenchRig r) {
  using geometry::CameraIntrinsics;
  using geometry::DistortionModel;
  CameraIntrinsics k[2];
  geometry::Mat3 R = geometry::Mat3::Identity();
  geometry::Vec3 T(-0.16, 0.0, 0.0);
  switch (r) {
    case BenchRig::kPinhole: return geometry::StereoRig::Default();
    case BenchRig::kRadTan5:
      // The validation set's calib.yaml, copied as numbers (baseline 0.14 m, toed in 0.8°).
      k[0].fx = 452.6, k[0].fy = 450.9, k[0].cx = 317.2, k[0].cy = 244.8;
      k[0].distortion = {-0.14, 0.021, -0.0004, 0.0007, 0.0};
      k[1].fx = 448.1, k[1].fy = 447.4, k[1].cx = 323.9, k[1].cy = 236.1;
      k[1].distortion = {-0.155, 0.027, 0.0005, -0.0003, 0.0};
      R << 0.9998964322609517, -0.003490651415223732, 0.013962095276764654, 0.0034903111605188598,
          0.9999939076577904, 4.873710456044641e-05, -0.013962180339145272, 0.0, 0.9999025240093042;
      T = geometry::Vec3(-0.13998550051653325, -0.0004886435624726404, 0.0019547052474803385);
      break;
    case BenchRig::kRational8:
      for (int c = 0; c < 2; ++c) {
        k[c].model = DistortionModel::kRational;
        k[c].fx = c ? 405.0 : 410.0, k[c].fy = c ? 404.0 : 409.5, k[c].cx = c ? 321.0 : 318.0, k[c].cy = c ? 238.0 : 241.0;
        k[c].distortion = {c ? 0.16 : 0.15, c ? -0.012 : -0.01, 0.0006, -0.0004, 0.001, c ? 0.32 : 0.3, 0.02, 0.0};
      }
      break;
    case BenchRig::kFisheye:
      for (int c = 0; c < 2; ++c) {
        k[c].model = DistortionModel::kFisheye;
        k[c].fx = c ? 338.0 : 340.0, k[c].fy = c ? 337.5 : 339.0, k[c].cx = c ? 321.5 : 318.0, k[c].cy = c ? 238.5 : 241.0;
        k[c].distortion = {c ? 0.03 : 0.04, -0.01, 0.003, -0.001};
      }
      break;
  }
  return geometry::StereoRig(k[0], k[1], R, T);
}

BenchScene MakeScene(BenchRig r) {
  BenchScene s;
  s.rig = MakeRig(r);
  s.marker = marker::MarkerModel::Default();
  s.H_T_M_true = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.02, 0.03, 0.1),
                                        geometry::Vec3(0.6, 0.05, -0.067));
  render::RenderOptions ro;
  ro.noise_sigma = 2.0;
  ro.noise_seed = 1;
  s.images = render::MarkerRenderer(s.rig, ro).Render(s.marker, s.H_T_M_true);
  vision::HueMasker masker(s.marker);
  for (int c = 0; c < 2; ++c) masker.Compute(s.images.image[c], &s.codes.code[c]);
  return s;
}

}  // namespace

const char* BenchRigName(BenchRig r) {
  switch (r) {
    case BenchRig::kPinhole: return "pinhole";
    case BenchRig::kRadTan5: return "radtan5 (validation rig)";
    case BenchRig::kRational8: return "rational8";
    case BenchRig::kFisheye: return "fisheye";
  }
  return "unknown";
}

const BenchScene& Scene(BenchRig rig) {
  static std::array<std::once_flag, 4> once;
  static std::array<BenchScene, 4> scenes;
  const auto i = static_cast<std::size_t>(rig);
  std::call_once(once[i], [&] { scenes[i] = MakeScene(rig); });
  return scenes[i];
}

}  // namespace stereodock::bench
