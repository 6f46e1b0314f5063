// `stereodock render`: a synthetic stereo pair of the marker at a given pose, through the
// calibration the estimator uses (render::MarkerRenderer), for tests and demonstrations.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/image_io.h"
#include "stereodock/io/marker_io.h"
#include "stereodock/io/pose_io.h"
#include "stereodock/marker/marker_view.h"
#include "stereodock/render/marker_renderer.h"

namespace stereodock::apps {

namespace {

struct RenderArgs {
  std::string calib, marker, pose, left, right;
  double noise = 0.0;
  std::uint64_t seed = 1;
};

int RunRender(const RenderArgs& a) {
  const geometry::Isometry3 H_T_M = io::ParsePoseString(a.pose, "command line", "--pose");
  const geometry::StereoRig rig =
      WithOption("--calib", [&] { return io::LoadStereoCalibration(a.calib); });
  const marker::MarkerModel marker =
      WithOption("--marker", [&] { return io::LoadMarker(a.marker); });
  render::RenderOptions options;
  options.noise_sigma = a.noise;
  options.noise_seed = a.seed;
  const render::StereoImages images = render::MarkerRenderer(rig, options).Render(marker, H_T_M);
  io::SaveImage(a.left, images.image[0], "--left");
  io::SaveImage(a.right, images.image[1], "--right");
  for (geometry::Side side : geometry::kSides) {
    // margin -0.5 px: the image's pixel squares (PinholeCamera::InImage)
    if (const auto which = marker::FirstSphereOutside(rig, marker, H_T_M, side, -0.5))
      std::cerr << "warning: sphere '" << *which << "' is not wholly inside the "
                << geometry::SideName(side) << " image\n";
  }
  const geometry::Vec3 p = H_T_M.translation() * 1e3;
  const geometry::Vec3 rpy = geometry::RollPitchYaw(H_T_M.rotation()) * (180.0 / M_PI);
  std::printf("rendered the marker at x %.2f y %.2f z %.2f mm, roll %.2f pitch %.2f yaw %.2f deg\n",
              p.x(), p.y(), p.z(), rpy[0], rpy[1], rpy[2]);
  std::printf("wrote %s and %s (%dx%d)\n", a.left.c_str(), a.right.c_str(), rig.width(),
              rig.height());
  return 0;
}

}  // namespace

Command AddRenderCommand(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand(
      "render", "Render a synthetic stereo pair of the marker at a pose H_T_M (marker in H).");
  sub->add_option("--calib", a->calib, "stereo calibration, OpenCV FileStorage YAML")
      ->required()
      ->type_name("FILE");
  sub->add_option("--marker", a->marker, "marker model YAML")->required()->type_name("FILE");
  sub->add_option("--pose", a->pose,
                  "x,y,z,roll_deg,pitch_deg,yaw_deg of M in H (m, deg; R = Rz Ry Rx)")
      ->required()
      ->type_name("POSE");
  sub->add_option("--left", a->left, "output left image (PNG)")->required()->type_name("FILE");
  sub->add_option("--right", a->right, "output right image (PNG)")->required()->type_name("FILE");
  sub->add_option("--noise", a->noise, "Gaussian sensor noise sigma, digital numbers (0..255)")
      ->check(CLI::Range(0.0, 255.0))
      ->capture_default_str();
  sub->add_option("--seed", a->seed, "seed of the sensor noise")->capture_default_str();
  return {sub, [a] { return RunRender(*a); }};
}

}  // namespace stereodock::apps
