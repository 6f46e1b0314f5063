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
  std::vector<float> reduced_bgr;          // reduced-pass colour, 3 floats per sample
  std::vector<std::uint8_t> reduced_id;    // reduced-pass object id
  std::vector<std::uint8_t> reduced_id_ext;  // reduced ids with a replicated border
  std::vector<std::uint8_t> cell_differs;  // extended cells: 1 when their samples' ids differ
  std::vector<std::int16_t> wide_rows;     // reduced rows interpolated to full width, DN × 4
  std::vector<std::uint8_t> marks;         // full-res: which pixels to ray-cast (kNeed*, kHasSmall)
  std::vector<std::uint8_t> pixel_id;      // full-res object id where marks != 0
  std::vector<int> marks_x0, marks_x1;     // per row: marks set in [marks_x0, marks_x1)
  std::vector<V3> turbid_transmittance;    // transmittance for a per-frame turbidity
  cv::Vec3d turbid_attenuation{-1.0, -1.0, -1.0};  // the c it was built for
  cv::Mat bubble_src;
  std::vector<const std::int8_t*> noise_rows;
  // One reduced row of pool hits, structure of arrays (PoolRow): exit distance, depth of the
  // hit, texture coordinates, texture footprint, merged-LED irradiance and distance, LED veil,
  // the face hit; for the AVX2 gather the bilinear weights, the texel offsets of the two texel
  // rows and the transmittance table offsets of the depth, LED distance and path.
  std::vector<float> pool_exit_t, pool_hit_z, pool_tex_u, pool_tex_v, pool_footprint, pool_led_e,
      pool_led_dist, pool_veil;
  std::vector<std::int32_t> pool_face;
  std::vector<float> pool_w00, pool_w10, pool_w01, pool_w11;
  std::vector<std::int32_t> pool_texel_row0, pool_texel_row1, pool_trans_depth, pool_trans_led, pool_trans_path;
  std::vector<int> surface_rays;           // PoolRow: the row's rays that reach the water surface
  std::vector<std::pair<int, int>> edge_pixels;
  std::vector<cv::Vec3b> edge_colours;
  std::vector<std::uint64_t> block_small;  // per culling block: small objects that may reach it
  std::vector<std::int32_t> full_pixels;   // ray-cast pixels of disagreeing cells, row-major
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
  SceneRenderOptions options;
  int width = 0, height = 0;  // image size, px
  // The reduced background grid: one sample every `background_scale` pixels, reduced_w x
  // reduced_h samples; culling tiles of kTile x kTile pixels.
  int background_scale = 4, reduced_w = 0, reduced_h = 0, tiles_x = 0, tiles_y = 0;
  std::vector<int> tile_j0;  // reduced samples j in [tile_j0[tx], tile_j0[tx + 1]) lie in tile column tx
  std::vector<RayEntry> rays[2], reduced_rays[2];  // per pixel, per reduced sample (row-major)
  std::vector<float> reduced_ray_soa[2][4];  // reduced_rays as structure of arrays: d.x, d.y, d.z, vig
  ViewCone view_cone[2];  // bounds of every pixel ray, for culling
  // Culling blocks of kBlock x kBlock pixels: unit axis and max |d - axis| over their rays
  // (= 2 sin(θ/2), θ the largest angle between the axis and a pixel ray of the block).
  int blocks_x = 0, blocks_y = 0;
  std::vector<V3> block_axis[2];
  std::vector<float> block_spread[2];
  internal::PoolTextures tex;
  internal::NoiseTexture noise;
  std::vector<V3> transmittance;  // at the options' turbidity (BuildTransmittance)
  // Reduced grid <-> pixels: pixel column x interpolates the samples sample_col[x],
  // sample_col[x] + 1 (clamped) with weight sample_col_weight[x]; likewise rows. Extended
  // cell index = sample_col + 1 in 0..reduced_w.
  std::vector<int> sample_col, sample_row;
  std::vector<float> sample_col_weight, sample_row_weight;
  std::vector<int> cell_px0, cell_px1, cell_py0, cell_py1;  // pixel ranges per extended cell
  // The integer interpolation to full size: per pixel column the offsets (×3) of its two
  // samples in a reduced row and the weight of the second ×256; per pixel row its two
  // reduced rows and the weight of the second ×16.
  std::vector<int> hinterp_off0, hinterp_off1;
  std::vector<std::int16_t> hinterp_w1;
  std::vector<int> vinterp_row0, vinterp_row1;
  std::vector<std::int16_t> vinterp_w1;
  float sample_angle_rad = 0.01f;  // angle between reduced samples (texture level)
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
  // The constructor's steps (scene_setup.cc): camera c's ray tables, view cone and reduced
  // rays; the culling tiles and blocks; the reduced grid's interpolation weights; the pool
  // textures for PoolRow's AVX2 stage; the block, hole and plate.
  void BuildRayTables(int c);
  void BuildCulling();
  void BuildReducedGrid();
  void FlattenPoolTextures();
  void BuildStation();

  void BuildFrame(int cam, const geometry::Isometry3& W_T_H, const FrameEffects& fe, const V3* T,
                  CameraFrame* f) const;
  // BuildFrame's steps (frame_setup.cc): the lights at the frame's gain and turbidity, the
  // small objects with their rectangles, the culling tiles.
  void FrameLights(int cam, const geometry::Isometry3& W_T_H, const FrameEffects& fe, CameraFrame* f) const;
  void FrameSmallObjects(int cam, const geometry::Isometry3& C_T_W, const geometry::Isometry3& C_T_M,
                         const FrameEffects& fe, CameraFrame* f) const;
  void FrameCulling(int cam, const geometry::Isometry3& C_T_M, CameraFrame* f) const;
  // One camera's image: CameraPass's stages in order (scene_renderer.cc).
  void RenderCamera(int cam, const CameraFrame& f, const FrameEffects& fe, Scratch* sc,
                    cv::Mat* out, RenderStats* st) const;
  class CameraPass;  // camera_pass.h

  // Shading (shading.cc, water.cc; all return camera radiance in DN, before vignetting and
  // noise).
  float Beam(const V3& dir_from_led, const V3& axis) const {
    const float ca = Dot(dir_from_led, axis);
    const float g = 1.0f - (1.0f - ca) * beam_inv_se;
    return g > 0.f ? g * g : 0.f;
  }
  // Schlick's rational approximation of x^shininess (no pow in the inner loop).
  float Phong(float x) const { return x / (shininess - shininess * x + x); }
  // L seen through the water over distance t along the camera ray d_C.
  V3 Water(const CameraFrame& f, const V3& L, float t, const V3& d_C) const;
  V3 ShadeC(const CameraFrame& f, const V3& d, float t, const V3& n, const V3& albedo, float spec,
            float ao, bool hole_shadow) const;
  // ShadeC with the sky light and each LED scaled by their visible fractions `vis` (shadows);
  // ShadeC is ShadeLit<false> (no shadow terms in the default path's code).
  template <bool kShadows>
  V3 ShadeLit(const CameraFrame& f, const V3& d, float t, const V3& n, const V3& albedo, float spec, float ao,
              bool hole_shadow, const LightVis* vis) const;
  // Small object k hit at distance t along d (s: the position along a cylinder's axis).
  V3 ShadeSmall(const CameraFrame& f, const V3& d, float t, int k, float s) const;

  // The pool (pool_rays.cc, pool_surface.cc).
  // The pool along `n` reduced rays of one row (camera frame, structure of arrays), written
  // as colour (3 floats per ray, vignetted, clamped to 255) into `bgr`. Rays that reach the
  // surface go through TracePool.
  void PoolRow(const CameraFrame& f, const float* dxc, const float* dyc, const float* dzc,
               const float* vig, int n, Scratch* sc, float* bgr) const;
  // PoolRow's gather stage for rays [j, n) of the row, from the arithmetic stage's results in
  // `sc` (SSE2, or the scalar reference where there is no SSE2).
  void PoolGather(const CameraFrame& f, const float* dxc, const float* dyc, const float* dzc,
                  const float* vig, int j, int n, Scratch* sc, float* bgr) const;
#if defined(__x86_64__) && defined(__GNUC__)
  // PoolGather with AVX2 texel and table indices, 8 rays at a time, and the row's surface rays
  // through TracePoolRays; returns how many rays it took (a multiple of 8).
  int PoolGatherIndexed(const CameraFrame& f, const float* dxc, const float* dyc, const float* dzc,
                        const float* vig, int n, Scratch* sc, float* bgr) const;
#endif
  // Light on pool face `face` at p (W), seen over a path of length `path` at cosine cos_n.
  V3 ShadePoolFace(const CameraFrame& f, int face, const V3& p, float path, float cos_n) const;
  // The pool along one camera ray (the scalar reference; surface rays included).
  V3 TracePool(const CameraFrame& f, const V3& d_C) const;
  // TracePool for the rays j of `idx` (n of them; dxc.. their rays in C), 8 at a time with
  // AVX2, writing each one's colour times vig[j], clamped to 255, into bgr + 3 j (3 floats).
  void TracePoolRays(const CameraFrame& f, const float* dxc, const float* dyc, const float* dzc,
                     const float* vig, const int* idx, int n, float* bgr) const;

  // The block and the plate (boxes.cc, shading.cc).
  // Boxes in M: nearest hit among `bits`; fills t, normal (C), albedo, id, ao.
  void TraceBoxes(const CameraFrame& f, const V3& d_C, unsigned bits, BoxHit* hit) const;
  // ShadeBox with shadows (out of line: the default path's code stays as it was).
  V3 ShadeBoxShadowed(const CameraFrame& f, const V3& d_C, const BoxHit& b) const;
  V3 ShadeBox(const CameraFrame& f, const V3& d_C, const BoxHit& b) const {
    if (__builtin_expect(shadows_on, 0)) return ShadeBoxShadowed(f, d_C, b);
    return ShadeC(f, d_C, b.t, b.n_C, b.albedo, 0.f, b.ao, b.in_hole);
  }
  // Shadows: the lights' visible fractions at the box point p_C (normal n_C).
  LightVis BoxLightVis(const CameraFrame& f, const V3& p_C, const V3& n_C) const;

  // The reduced image read at pixel (u, v) (background_pass.cc), and the pixel ray at (u, v)
  // interpolated from the ray table (edges.cc, for supersampling).
  V3 BackgroundAt(const Scratch& sc, float u, float v) const;
  RayEntry RayAt(int cam, float u, float v) const;
};

}  // namespace stereodock::render
