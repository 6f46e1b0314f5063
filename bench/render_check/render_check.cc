// stereodock_render_check: renders a fixed set of stereo pairs of the pool scene, to compare
// two builds of the renderer image for image (scripts/compare-render.sh) or to count and
// time its work on the two set points (docs/rendering.md).
//   stereodock_render_check --out DIR      45 pairs -> DIR/c<i>_l.png, DIR/c<i>_r.png
//   stereodock_render_check --repeat N     the servoing and docked set points, N times each
// The set: the servoing (0.60 m) and docked (0.35 m) set points, 10 poses along the
// approach, 30 random marker poses (seed 7), turbidity 0.5 with 12 bubbles, a light step with
// other noise, two occluders (one coloured), and the docked pose under the light step.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "stereodock/render/scene_renderer.h"

namespace {

using stereodock::geometry::Isometry3;
using stereodock::geometry::Vec3;
namespace render = stereodock::render;

Isometry3 MarkerPose(double x, double y, double z, double yaw) {
  return stereodock::geometry::MakeIsometry(stereodock::geometry::RotationFromRollPitchYaw(0.0, 0.0, yaw),
                                            Vec3(x, y, z));
}

int Usage() {
  std::fprintf(stderr, "usage: stereodock_render_check --out DIR | --repeat N\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return Usage();
  const bool write = std::strcmp(argv[1], "--out") == 0;
  if (!write && std::strcmp(argv[1], "--repeat") != 0) return Usage();
  const std::string dir = argv[2];
  int repeat = 1;
  if (!write) {
    try {
      repeat = std::stoi(argv[2]);
    } catch (const std::exception&) {
      return Usage();
    }
    if (repeat < 1) return Usage();
  }
  render::SceneRenderer r(stereodock::geometry::StereoRig::Default(), stereodock::world::DefaultWorld(),
                                render::SceneRenderOptions{});
  // STEREODOCK_FORCE_SSE2=1: the SSE2/scalar code even where the CPU has AVX2 (same images).
  if (const char* e = std::getenv("STEREODOCK_FORCE_SSE2"); e && std::strcmp(e, "1") == 0) r.ForceSse2(true);
  std::vector<std::pair<Isometry3, render::FrameEffects>> cases;
  cases.push_back({MarkerPose(0.600, 0.01, -0.067, 0.03), {}});
  cases.push_back({MarkerPose(0.350, 0.01, -0.067, 0.03), {}});
  if (write) {
    for (int k = 0; k < 10; ++k) cases.push_back({MarkerPose(0.4 + 0.1 * k, 0.02 - 0.004 * k, -0.06, 0.01 * k), {}});
    std::mt19937 g(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 30; ++k)
      cases.push_back({MarkerPose(0.7 + 0.35 * u(g), 0.12 * u(g), -0.067 + 0.08 * u(g), 0.25 * u(g)), {}});
    render::FrameEffects turbid;
    turbid.turbidity = 0.5;
    for (int k = 0; k < 12; ++k)
      turbid.bubbles.push_back({Vec3(0.10 + 0.02 * k, -0.15 + 0.025 * k, 0.10 - 0.012 * k), 0.002 + 0.0004 * k});
    cases.push_back({MarkerPose(0.600, 0.01, -0.067, 0.03), turbid});
    render::FrameEffects step;
    step.light_gain = 0.6;
    step.noise_seed = 5;
    cases.push_back({MarkerPose(0.600, 0.01, -0.067, 0.03), step});
    render::FrameEffects occluded = step;
    const Isometry3 W_T_H = r.VehiclePoseFor(MarkerPose(0.600, 0.01, -0.067, 0.03));
    occluded.occluders.push_back({W_T_H * Vec3(0.45, 0.03, -0.05), 0.02, {0.3, 0.3, 0.3}});
    occluded.occluders.push_back({W_T_H * Vec3(0.62, -0.08, -0.02), 0.03, {0.1, 0.2, 0.8}});
    cases.push_back({MarkerPose(0.600, 0.01, -0.067, 0.03), occluded});
    cases.push_back({MarkerPose(0.350, 0.0, -0.06, -0.05), step});
  }
  render::StereoImages out;
  for (int rep = 0; rep < repeat; ++rep) {
    for (std::size_t i = 0; i < cases.size(); ++i) {
      r.RenderInto(r.VehiclePoseFor(cases[i].first), cases[i].second, &out);
      if (!write) continue;
      for (int c = 0; c < 2; ++c) {
        const std::string path = dir + "/c" + std::to_string(i) + (c == 0 ? "_l" : "_r") + ".png";
        if (!cv::imwrite(path, out.image[c])) {
          std::fprintf(stderr, "stereodock_render_check: cannot write %s\n", path.c_str());
          return 1;
        }
      }
    }
  }
  if (write) std::printf("%zu pairs written to %s\n", cases.size(), dir.c_str());
  return 0;
}
