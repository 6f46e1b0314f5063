// SceneRenderer's implementation (internal): the tables its constructor precomputes (ray
// tables, culling blocks, the reduced grid, textures, the station's boxes) and the functions
// of its stages, each defined in its stage's file (docs/rendering.md "Code layout"); the
// per-thread scratch memory of a Render call.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/render/pool_textures.h"
#include "stereodock/render/scene_frame.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/render/sensor_noise.h"
#include "stereodock/render/shadows.h"
#include "stereodock/world/world.h"

namespace stereodock::render {

namespace internal {

// Per-thread scratch memory, reused between calls.
struct Scratch {
  std::vector<float> low;            // reduced-pass colour, 3 floats per sample
  std::vector<std::uint8_t> low_id;  // reduced-pass object id
  std::vector<std::uint8_t> cell;    // extended cells: 1 when their samples' ids differ
  std::vector<std::int16_t> hrows;   // reduced rows interpolated to full width, DN × 4
  std::vector<std::uint8_t> need;    // full-res: which pixels to ray-cast
  std::vector<std::uint8_t> id;      // full-res object id where need != 0
  std::vector<int> span0, span1;     // per row: need set in [span0, span1)
  std::vector<V3> lut;               // transmittance for a per-frame turbidity
  cv::Vec3d lut_attenuation{-1.0, -1.0, -1.0};  // the c it was built for
  cv::Mat bubble_src;
  std::vector<const std::int8_t*> noise_rows;
  // One reduced row of pool hits, structure of arrays (PoolRow).
  std::vector<float> r_t, r_pz, r_u, r_v, r_fp, r_eled, r_dist, r_veil;
  std::vector<std::int32_t> r_face;
  std::vector<float> r_w00, r_w10, r_w01, r_w11;             // PoolRow's bilinear weights (AVX2)
  std::vector<std::int32_t> r_p, r_q, r_iz, r_id, r_it;      // ... texel and table offsets
  std::vector<std::uint8_t> ext_id;  // reduced ids with a replicated border
  std::vector<std::pair<int, int>> edge_px;
  std::vector<cv::Vec3b> edge_col;
  std::vector<std::uint64_t> block_small;  // per culling block: small objects that may reach it
  std::vector<std::int32_t> full_px;       // ray-cast pixels of disagreeing cells, row-major
  std::vector<int> surface_px;             // PoolRow: the row's rays that reach the water surface
};

// The transmittance table of attenuation c (1/m, B G R): entry i is exp(-c · i · kLutStep).
void BuildTransmittance(const cv::Vec3d& c, std::vector<V3>* lut);

// The image rectangle that a sphere (centre c_C in the camera frame, radius r) may cover:
// its exact silhouette's bounds when wholly in front, empty outside the view cone
// (frame_setup.cc).
cv::Rect SphereRect(const geometry::PinholeCamera& cam, const ViewCone& vc, const geometry::Vec3& c_C, double r);

}  // namespace internal

// The internal types the stage files share (this header is included by them only).
using internal::BoxHit;
using internal::BoxM;
using internal::CameraFrame;
using internal::LightVis;
using internal::RayEntry;
using internal::Scratch;
using internal::V3;
using internal::ViewCone;

struct SceneRenderer::Impl {
  geometry::StereoRig rig;
  world::World world;
  SceneRenderOptions o;
  int w = 0, h = 0, s = 4, lw = 0, lh = 0, tiles_x = 0, tiles_y = 0;
  std::vector<int> tile_j0;  // reduced samples j in [tile_j0[tx], tile_j0[tx + 1]) lie in tile column tx
  std::vector<RayEntry> rays[2], low_rays[2];
  std::vector<float> low_soa[2][4];  // low_rays as structure of arrays: d.x, d.y, d.z, vig
  ViewCone cone[2];  // bounds of every pixel ray, for culling
  // Culling blocks of kBlock x kBlock pixels: unit axis and max |d - axis| over their rays
  // (= 2 sin(θ/2), θ the largest angle between the axis and a pixel ray of the block).
  int blocks_x = 0, blocks_y = 0;
  std::vector<V3> block_axis[2];
  std::vector<float> block_spread[2];
  internal::PoolTextures tex;
  internal::NoiseTexture noise;
  std::vector<V3> lut;  // transmittance at options' turbidity
  // Reduced grid <-> pixels: pixel x interpolates samples cx[x], cx[x]+1 (clamped) with
  // weight fx[x]; extended cell index = cx + 1 in 0..lw.
  std::vector<int> cx, cy;
  std::vector<float> fx, fy;
  std::vector<int> cell_px0, cell_px1, cell_py0, cell_py1;  // pixel ranges per extended cell
  std::vector<int> hx0, hx1;        // horizontal expansion: sample offsets (×3) per pixel
  std::vector<std::int16_t> hw1;    // weight of the second sample ×256
  std::vector<std::int16_t> vw1;    // vertical weight of the second row ×16, per pixel row
  std::vector<int> vr0, vr1;        // rows of the reduced image per pixel row
  float fp_scale = 0.01f;           // angle between reduced samples, rad (texture level)
  // The pool textures for PoolRow's 8-wide index stage: every face's levels concatenated, and
  // per (face, level) the level's offset, 3 × stride, 1 / texel and clamps.
  std::vector<float> tex_flat;
  std::vector<std::int32_t> tex_off, tex_stride3;
  std::vector<float> tex_inv, tex_maxu, tex_maxv;
  float beam_inv_se = 1.f;          // LED beam: f = max(0, 1 - (1 - cos a) · inv_se)²
  float shininess = 40.f;
  bool force_sse2 = false;          // ForceSse2: no AVX2 kernels (the same images)
  BoxM block, plate;
  bool shadows_on = false;              // SceneRenderOptions::shadows.enabled
  internal::MarkerShadows marker_shadows;
  double sky_alpha_rad = 0.0;           // angular radius of the sky light (shadows)
  float hole_y = 0, hole_z = 0, hole_r = 0, hole_depth = 0, face_x = 0;
  V3 sphere_albedo[marker::MarkerModel::kMaxSpheres];

  Impl(const geometry::StereoRig& r, const world::World& wo, const SceneRenderOptions& op);

  void BuildFrame(int cam, const geometry::Isometry3& W_T_H, const FrameEffects& fe, const V3* T,
                  CameraFrame* f) const;
  void RenderCamera(int cam, const CameraFrame& f, const FrameEffects& fe, Scratch* sc,
                    cv::Mat* out, RenderStats* st) const;

  // Shading (all return camera radiance in DN, before vignetting and noise).
  float Beam(const V3& dir_from_led, const V3& axis) const {
    const float ca = Dot(dir_from_led, axis);
    const float g = 1.0f - (1.0f - ca) * beam_inv_se;
    return g > 0.f ? g * g : 0.f;
  }
  // Schlick's rational approximation of x^shininess (no pow in the inner loop).
  float Phong(float x) const { return x / (shininess - shininess * x + x); }
  V3 Water(const CameraFrame& f, const V3& L, float t, const V3& d_C) const;
  V3 ShadeC(const CameraFrame& f, const V3& d, float t, const V3& n, const V3& albedo, float spec,
            float ao, bool hole_shadow) const;
  // ShadeC with the sky light and each LED scaled by their visible fractions `vis` (shadows);
  // ShadeC is ShadeLit<false> (no shadow terms in the default path's code).
  template <bool kShadows>
  V3 ShadeLit(const CameraFrame& f, const V3& d, float t, const V3& n, const V3& albedo, float spec, float ao,
              bool hole_shadow, const LightVis* vis) const;
  // Shadows: the lights' visible fractions at the box point p_C (normal n_C).
  LightVis BoxLightVis(const CameraFrame& f, const V3& p_C, const V3& n_C) const;
  V3 ShadePoolFace(const CameraFrame& f, int face, const V3& p, float path, float cos_n) const;
  V3 TracePool(const CameraFrame& f, const V3& d_C) const;
  // TracePool for the rays j of `idx` (n of them; dxc.. their rays in C), 8 at a time with
  // AVX2, writing each one's colour times vig[j], clamped to 255, into bgr + 3 j (3 floats).
  void TracePoolRays(const CameraFrame& f, const float* dxc, const float* dyc, const float* dzc,
                     const float* vig, const int* idx, int n, float* bgr) const;
  // The pool along `n` reduced rays of one row (camera frame, structure of arrays), written
  // as colour (3 floats per ray, vignetted, clamped to 255) into `bgr`. Rays that reach the
  // surface go through TracePool.
  void PoolRow(const CameraFrame& f, const float* dxc, const float* dyc, const float* dzc,
               const float* vig, int n, Scratch* sc, float* bgr) const;
  // Boxes in M: nearest hit among `bits`; fills t, normal (C), albedo, id, ao.
  void TraceBoxes(const CameraFrame& f, const V3& d_C, unsigned bits, BoxHit* hit) const;
  // ShadeBox with shadows (out of line: the default path's code stays as it was).
  V3 ShadeBoxShadowed(const CameraFrame& f, const V3& d_C, const BoxHit& b) const;
  V3 ShadeBox(const CameraFrame& f, const V3& d_C, const BoxHit& b) const {
    if (__builtin_expect(shadows_on, 0)) return ShadeBoxShadowed(f, d_C, b);
    return ShadeC(f, d_C, b.t, b.n_C, b.albedo, 0.f, b.ao, b.in_hole);
  }
  V3 ShadeSmall(const CameraFrame& f, const V3& d, float t, int k, float s) const;
  RayEntry RayAt(int cam, float u, float v) const;
  V3 BackgroundAt(const Scratch& sc, float u, float v) const;
};

}  // namespace stereodock::render
