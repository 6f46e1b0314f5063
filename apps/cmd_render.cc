// `stereodock render`: a synthetic stereo pair of the marker at a given pose, through the
// calibration the estimator uses: the marker on flat water (render::MarkerRenderer), or with
// --scene in the pool scene (render::SceneRenderer) with its look options (lighting, backing
// plate, shadows, greys, the cameras' tone curves and white balance; docs/rendering.md).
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
#include "stereodock/render/lighting_presets.h"
#include "stereodock/render/marker_renderer.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/world/world.h"

namespace stereodock::apps {

namespace {

struct RenderArgs {
  std::string calib, marker, pose, left, right;
  double noise = 0.0;
  std::uint64_t seed = 1;
  // --scene and its look options.
  bool scene = false;
  std::string lighting = "default", shadows = "none", tone_left = "linear", tone_right = "linear";
  double key_fraction = 0.8, gamma_left = 2.2, gamma_right = 2.2, warm_right = 0.0, warm_left = 0.0;
  double turbidity = 0.0, pale_pool = 0.0, plate_grey = -1.0, metal_grey = -1.0, metal_gloss = 1.0;
  bool backing_plate = false;
};

render::ToneCurve ParseTone(const std::string& s) {
  return s == "srgb" ? render::ToneCurve::kSrgb : s == "gamma" ? render::ToneCurve::kGamma : render::ToneCurve::kLinear;
}

// The scene renderer's options the arguments describe; InputError naming the option when invalid.
render::SceneRenderOptions SceneOptions(const RenderArgs& a) {
  render::SceneRenderOptions o;
  o.sensor.noise_sigma = a.noise;
  o.sensor.seed = a.seed;
  o.water.turbidity = a.turbidity;
  if (a.lighting == "flat") o.light = render::FlatLighting(o.light);
  if (a.lighting == "key") o.light = render::KeyLighting(a.key_fraction, o.light);
  o.look.backing_plate = a.backing_plate;
  if (a.plate_grey >= 0.0) o.look.plate_bgr = cv::Vec3d(a.plate_grey, a.plate_grey, a.plate_grey);
  if (a.metal_grey >= 0.0) o.look.metal_bgr = cv::Vec3d(a.metal_grey, a.metal_grey, a.metal_grey);
  o.look.metal_gloss = a.metal_gloss;
  if (a.pale_pool > 0.0) {
    o.look.tile_bgr = (1.0 - a.pale_pool) * o.look.tile_bgr + a.pale_pool * cv::Vec3d(0.92, 0.92, 0.92);
    o.look.grout_bgr = (1.0 - a.pale_pool) * o.look.grout_bgr + a.pale_pool * cv::Vec3d(0.85, 0.85, 0.85);
  }
  o.shadows.enabled = a.shadows != "none";
  if (a.shadows == "soft") {
    o.shadows.sky_angular_radius_deg = 2.0;
    o.shadows.led_radius_m = 0.02;
  }
  o.response[0].curve = ParseTone(a.tone_left);
  o.response[0].gamma = a.gamma_left;
  o.response[0].gain_bgr = render::WarmerGains(a.warm_left);
  o.response[1].curve = ParseTone(a.tone_right);
  o.response[1].gamma = a.gamma_right;
  o.response[1].gain_bgr = render::WarmerGains(a.warm_right);
  std::string why;
  if (!o.IsValid(&why)) throw InputError("command line", "--scene", why);
  return o;
}

int RunRender(const RenderArgs& a) {
  const geometry::Isometry3 H_T_M = io::ParsePoseString(a.pose, "command line", "--pose");
  const geometry::StereoRig rig =
      WithOption("--calib", [&] { return io::LoadStereoCalibration(a.calib); });
  const marker::MarkerModel marker =
      WithOption("--marker", [&] { return io::LoadMarker(a.marker); });
  render::StereoImages images;
  if (a.scene) {
    world::World w = world::DefaultWorld();
    w.marker = marker;
    std::string why;
    if (!w.IsValid(&why)) throw InputError(a.marker, "", "does not fit the default pool scene: " + why);
    const render::SceneRenderer r(rig, w, SceneOptions(a));
    render::FrameEffects fx;
    fx.noise_seed = a.seed;
    images = r.Render(r.VehiclePoseFor(H_T_M), fx);
  } else {
    render::RenderOptions options;
    options.noise_sigma = a.noise;
    options.noise_seed = a.seed;
    images = render::MarkerRenderer(rig, options).Render(marker, H_T_M);
  }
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
  CLI::Option* scene = sub->add_flag(
      "--scene", a->scene,
      "render the pool scene (render::SceneRenderer, docs/rendering.md) instead of the marker on flat "
      "water; --noise then defaults to 0 as well (the scene renderer's own default is 1.5)");
  auto scene_opt = [&](CLI::Option* o) { o->needs(scene)->capture_default_str(); };
  scene_opt(sub->add_option("--lighting", a->lighting, "--scene: default | flat (ambient only) | key (key light from the side and above)")
                ->check(CLI::IsMember({"default", "flat", "key"})));
  scene_opt(sub->add_option("--key-fraction", a->key_fraction,
                            "--scene --lighting key: share of the marker face's light from the key light")
                ->check(CLI::Range(0.0, 0.98)));
  scene_opt(sub->add_flag("--backing-plate", a->backing_plate,
                          "--scene: the mounting plate spans the marker too (a plate behind it)"));
  scene_opt(sub->add_option("--plate-grey", a->plate_grey, "--scene: albedo of the plate, 0..1 (default 0.5)")
                ->check(CLI::Range(0.0, 1.0)));
  scene_opt(sub->add_option("--shadows", a->shadows, "--scene: none | hard | soft shadows of the marker on the block and plate")
                ->check(CLI::IsMember({"none", "hard", "soft"})));
  scene_opt(sub->add_option("--metal-grey", a->metal_grey, "--scene: albedo of the arms, hub and post, 0..1 (default 0.55)")
                ->check(CLI::Range(0.0, 1.0)));
  scene_opt(sub->add_option("--metal-gloss", a->metal_gloss, "--scene: their specular weight × light.specular")
                ->check(CLI::Range(0.0, 10.0)));
  scene_opt(sub->add_option("--pale-pool", a->pale_pool, "--scene: pool tiles blended towards white, 0..1")
                ->check(CLI::Range(0.0, 1.0)));
  scene_opt(sub->add_option("--turbidity", a->turbidity, "--scene: water turbidity 0..1")->check(CLI::Range(0.0, 1.0)));
  for (const char* side : {"left", "right"}) {
    const bool l = side[0] == 'l';
    scene_opt(sub->add_option(std::string("--tone-") + side, l ? a->tone_left : a->tone_right,
                              std::string("--scene: tone curve of the ") + side + " camera: linear | srgb | gamma")
                  ->check(CLI::IsMember({"linear", "srgb", "gamma"})));
    scene_opt(sub->add_option(std::string("--gamma-") + side, l ? a->gamma_left : a->gamma_right,
                              "--scene --tone-* gamma: the gamma (encoding exponent 1/gamma)")
                  ->check(CLI::Range(0.2, 5.0)));
    scene_opt(sub->add_option(std::string("--warm-") + side, l ? a->warm_left : a->warm_right,
                              std::string("--scene: white balance of the ") + side +
                                  " camera, w warmer: gains B, G, R = 1 - w, 1, 1 + w")
                  ->check(CLI::Range(-0.5, 0.5)));
  }
  return {sub, [a] { return RunRender(*a); }};
}

}  // namespace stereodock::apps
