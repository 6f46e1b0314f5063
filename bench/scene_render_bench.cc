// BM_SceneRender: one 640x480 stereo pair of the pool scene (render/scene_renderer.h) on one
// core, at the servoing (marker 0.6 m ahead) and docked (0.35 m) set points; variants with
// the AVX2 kernels off (SSE2 baseline), with turbidity and bubbles, with the fidelity options
// (backing plate, key light, soft shadows, sRGB right camera), and the renderer's construction.
// Figures in docs/rendering.md.
#include <benchmark/benchmark.h>

#include "stereodock/render/lighting_presets.h"
#include "stereodock/render/scene_renderer.h"

namespace stereodock::bench {
namespace {

using geometry::Isometry3;
using geometry::Vec3;

// Marker pose in H for the benchmark argument: 0 servoing, 1 docked.
Isometry3 SetPoint(int which) {
  return geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0.0, 0.0, 0.03),
                                Vec3(which == 0 ? 0.600 : 0.350, 0.01, -0.067));
}

const render::SceneRenderer& Renderer() {
  static const render::SceneRenderer r(geometry::StereoRig::Default(), world::DefaultWorld(),
                                       render::SceneRenderOptions{});
  return r;
}

// The same renderer with its AVX2 kernels off (the SSE2/scalar code; the same images).
const render::SceneRenderer& RendererSse2() {
  static const render::SceneRenderer r = [] {
    render::SceneRenderer x(geometry::StereoRig::Default(), world::DefaultWorld(), render::SceneRenderOptions{});
    x.ForceSse2(true);
    return x;
  }();
  return r;
}

void Run(benchmark::State& state, const render::FrameEffects& base,
         const render::SceneRenderer& r = Renderer()) {
  const Isometry3 W_T_H = r.VehiclePoseFor(SetPoint(static_cast<int>(state.range(0))));
  render::StereoImages out;
  render::FrameEffects fx = base;
  render::RenderStats stats;
  r.RenderInto(W_T_H, fx, &out, &stats);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    fx.noise_seed = ++seed;  // a new noise draw each frame, as in the closed loop
    r.RenderInto(W_T_H, fx, &out);
    benchmark::DoNotOptimize(out.image[1].data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
  state.counters["detail_px"] = static_cast<double>(stats.detail_pixels);
  state.counters["edge_px"] = static_cast<double>(stats.supersampled_pixels);
  state.SetLabel(state.range(0) == 0 ? "servoing 0.60 m" : "docked 0.35 m");
}

void BM_SceneRender(benchmark::State& state) { Run(state, {}); }
BENCHMARK(BM_SceneRender)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Baseline in the same run: the SSE2 path (what a CPU without AVX2 renders).
void BM_SceneRenderSse2(benchmark::State& state) { Run(state, {}, RendererSse2()); }
BENCHMARK(BM_SceneRenderSse2)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SceneRenderTurbidBubbles(benchmark::State& state) {
  render::FrameEffects fx;
  fx.turbidity = 0.5;
  for (int k = 0; k < 12; ++k)
    fx.bubbles.push_back({Vec3(0.10 + 0.02 * k, -0.15 + 0.025 * k, 0.10 - 0.012 * k), 0.002 + 0.0004 * k});
  Run(state, fx);
}
BENCHMARK(BM_SceneRenderTurbidBubbles)->Arg(0)->Unit(benchmark::kMicrosecond);

// The fidelity options that cost time: the backing plate (more box samples), soft shadows
// on it (their box samples shaded by the scalar ShadeC with a shadow test per light), a key
// light, and a tone curve on the right camera (one table pass).
const render::SceneRenderer& RendererFidelity() {
  static const render::SceneRenderer r = [] {
    render::SceneRenderOptions o;
    o.look.backing_plate = true;
    o.light = render::KeyLighting(0.6, o.light);
    o.shadows.enabled = true;
    o.shadows.sky_angular_radius_deg = 2.0;
    o.shadows.led_radius_m = 0.02;
    o.response[1].curve = render::ToneCurve::kSrgb;
    return render::SceneRenderer(geometry::StereoRig::Default(), world::DefaultWorld(), o);
  }();
  return r;
}
void BM_SceneRenderPlateShadows(benchmark::State& state) { Run(state, {}, RendererFidelity()); }
BENCHMARK(BM_SceneRenderPlateShadows)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Construction: ray tables through the calibration, pool textures, noise textures.
void BM_SceneRendererConstruct(benchmark::State& state) {
  const auto rig = geometry::StereoRig::Default();
  const auto world = world::DefaultWorld();
  for (auto _ : state) {
    render::SceneRenderer r(rig, world, render::SceneRenderOptions{});
    benchmark::DoNotOptimize(&r);
  }
}
BENCHMARK(BM_SceneRendererConstruct)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace stereodock::bench
