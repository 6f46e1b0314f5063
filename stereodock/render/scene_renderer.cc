// Scene renderer: per-camera ray tables, a reduced-resolution background pass (pool, block,
// plate) interpolated to full size, full-resolution ray casting of small objects and of
// background edges, supersampled object edges, bubbles, then seeded noise (docs/rendering.md).
#include "stereodock/render/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "stereodock/common/check.h"
#include "stereodock/common/cpu_features.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/render/pool_textures.h"
#include "stereodock/render/render_math.h"
#include "stereodock/render/sensor_noise.h"

namespace stereodock::render {

using geometry::Isometry3;
using geometry::Side;
using geometry::Vec2;
using geometry::Vec3;
using internal::Cylinder;
using internal::Dot;
using internal::kNoHit;
using internal::M3;
using internal::Normalized;
using internal::V3;

namespace {

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}
bool FiniteNonNegative(const cv::Vec3d& v) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k]) || v[k] < 0.0) return false;
  return true;
}
bool Finite(double v) { return std::isfinite(v); }

}  // namespace

// ---------------------------------------------------------------------------------------
// Options
// ---------------------------------------------------------------------------------------

cv::Vec3d WaterOptions::Attenuation(double t) const {
  return attenuation_per_m + t * turbid_attenuation_per_m;
}

cv::Vec3d WaterOptions::Backscatter(double t) const {
  return backscatter_strength * ((1.0 - t) * backscatter_bgr + t * turbid_backscatter_bgr);
}

bool WaterOptions::IsValid(std::string* why) const {
  if (!FiniteNonNegative(attenuation_per_m)) return Fail(why, "water.attenuation_per_m must be >= 0");
  if (!FiniteNonNegative(turbid_attenuation_per_m))
    return Fail(why, "water.turbid_attenuation_per_m must be >= 0");
  if (!FiniteNonNegative(backscatter_bgr)) return Fail(why, "water.backscatter_bgr must be >= 0");
  if (!FiniteNonNegative(turbid_backscatter_bgr))
    return Fail(why, "water.turbid_backscatter_bgr must be >= 0");
  if (!(backscatter_strength >= 0.0 && Finite(backscatter_strength)))
    return Fail(why, "water.backscatter_strength must be >= 0");
  if (!(turbidity >= 0.0 && turbidity <= 1.0)) return Fail(why, "water.turbidity must be in 0..1");
  if (!(led_backscatter_dn >= 0.0 && Finite(led_backscatter_dn)))
    return Fail(why, "water.led_backscatter_dn must be >= 0");
  return true;
}

bool LightingOptions::IsValid(std::string* why) const {
  for (double v : {ambient, sky, sky_radiance, led_power, specular, gain})
    if (!(v >= 0.0 && Finite(v))) return Fail(why, "light: levels and gain must be finite and >= 0");
  if (!(ground_fraction >= 0.0 && ground_fraction <= 1.0))
    return Fail(why, "light.ground_fraction must be in 0..1");
  if (!(sky_dir_W.allFinite() && sky_dir_W.norm() > 0.0))
    return Fail(why, "light.sky_dir_W must be a non-zero vector");
  if (!(led_axis_H.allFinite() && led_axis_H.norm() > 0.0))
    return Fail(why, "light.led_axis_H must be a non-zero vector");
  if (!(led_half_angle_deg > 0.0 && led_half_angle_deg < 80.0))
    return Fail(why, "light.led_half_angle_deg must be in (0, 80)");
  if (!FiniteNonNegative(led_bgr)) return Fail(why, "light.led_bgr must be >= 0");
  if (!(shininess >= 1.0 && shininess <= 1000.0)) return Fail(why, "light.shininess must be in 1..1000");
  return true;
}

bool SensorOptions::IsValid(std::string* why) const {
  if (!(noise_sigma >= 0.0 && noise_sigma <= 40.0)) return Fail(why, "sensor.noise_sigma must be in 0..40 DN");
  if (!(vignetting >= 0.0 && vignetting < 1.0)) return Fail(why, "sensor.vignetting must be in [0, 1)");
  return true;
}

bool AppearanceOptions::IsValid(std::string* why) const {
  if (!(sphere_saturation >= 0.0 && sphere_saturation <= 1.0 && sphere_value >= 0.0 &&
        sphere_value <= 1.0))
    return Fail(why, "look.sphere_saturation and sphere_value must be in 0..1");
  if (!(tile_size_m > 0.0 && grout_width_m >= 0.0 && grout_width_m < tile_size_m))
    return Fail(why, "look.tile_size_m must be > 0 and grout_width_m in [0, tile size)");
  for (const cv::Vec3d& c : {tile_bgr, grout_bgr, stripe_bgr, block_bgr, hole_bgr, plate_bgr,
                             metal_bgr, rod_bgr, stand_bgr})
    if (!FiniteNonNegative(c)) return Fail(why, "look: colours must be finite and >= 0");
  if (!(stripe_width_m >= 0.0 && caustics >= 0.0 && Finite(caustics)))
    return Fail(why, "look.stripe_width_m and caustics must be >= 0");
  if (!(plate_thickness_m > 0.0 && plate_margin_m >= 0.0 && stand_radius_m > 0.0))
    return Fail(why, "look: plate thickness and stand radius must be > 0, plate margin >= 0");
  if (!(backing_plate_margin_m >= 0.0 && backing_plate_margin_m <= 1.0))
    return Fail(why, "look.backing_plate_margin_m must be in 0..1 m");
  if (!(metal_gloss >= 0.0 && metal_gloss <= 10.0)) return Fail(why, "look.metal_gloss must be in 0..10");
  return true;
}

bool SceneRenderOptions::IsValid(std::string* why) const {
  if (!water.IsValid(why) || !light.IsValid(why) || !sensor.IsValid(why) || !look.IsValid(why) ||
      !shadows.IsValid(why))
    return false;
  for (int c = 0; c < 2; ++c)
    if (!response[c].IsValid(why)) {
      if (why) *why = std::string(c == 0 ? "left " : "right ") + *why;
      return false;
    }
  if (supersample < 1 || supersample > 6) return Fail(why, "supersample must be in 1..6");
  if (background_scale < 1 || background_scale > 8) return Fail(why, "background_scale must be in 1..8");
  return true;
}

// ---------------------------------------------------------------------------------------
// Internals
// ---------------------------------------------------------------------------------------

namespace {

constexpr int kTile = 16;                // culling tile, px
constexpr int kBlock = 4;                // culling block inside a tile, px (kTile / kBlock blocks a side)
constexpr float kLutStep = 0.002f;       // transmittance table step, m
constexpr float kLutMax = 8.0f;          // longest path in the table (pool diagonal x 2), m
constexpr float kNear = 0.005f;          // nearest visible distance from a camera, m
constexpr float kWaterIor = 1.333f;
constexpr int kMaxSmall = 64;

// Object ids (uint8): < kFirstSmallId is background (interpolated from the reduced pass).
enum : std::uint8_t {
  kIdPool = 0,
  kIdBlock = 1,   // + box face 0..5
  kIdHole = 7,
  kIdPlate = 8,   // + box face 0..5
  kFirstSmallId = 16,
  kIdSphere = 16,  // + sphere index (<= 8)
  kIdMetal = 30,   // hub, arms, post
  kIdRod = 31,
  kIdStand = 32,
  kIdOccluder = 40,  // + occluder index
  kIdNone = 255,
};

// Every pixel ray of a camera lies in the cone x/z in [x0, x1], y/z in [y0, y1].
struct ViewCone {
  double x0 = -1, x1 = 1, y0 = -1, y1 = 1;
};

struct RayEntry {
  V3 d;       // unit ray in the camera frame
  float vig;  // vignetting factor
};

V3 ToV3(const cv::Vec3d& v) {
  return V3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
}

struct SmallObject {
  enum class Kind : std::uint8_t { kSphere, kCylinder };
  Kind kind = Kind::kSphere;
  std::uint8_t id = kIdNone;
  V3 albedo;
  float spec = 0.f;
  V3 c;  // sphere centre (C)
  float c2mr2 = 0.f, r = 0.f;
  float kappa = 0.f;  // sphere: pixels per metre of ray-to-centre distance at the limb
  float c2 = 0.f;     // sphere: |c|²
  float reach2 = 0.f; // sphere: (r + 1 px)², beyond it a ray neither hits nor covers
  unsigned occluders = 3;  // boxes that may be in front of it (bit 0 block, bit 1 plate)
  Cylinder cyl;
  // Block culling (RenderCamera): a ray within angle θ of a block's axis a can reach the
  // object only if some point p of it (sphere: the centre; cylinder: its axis segment) is
  // closer to the line of a than cull_r + cull_far · 2 sin(θ/2).
  float cull_r = 0.f, cull_far = 0.f;
};

struct Led {
  V3 pos_C, axis_C, pos_W, axis_W;
};

struct BoxM {
  V3 lo, hi;
  V3 albedo;
  std::uint8_t id0 = 0;
};

// Everything one camera needs for one frame, in float, in the camera frame C (rays start
// at the origin) or, for the pool, in W.
struct CameraFrame {
  int cam = 0;
  M3 R_WC, R_CW, R_MC, R_CM;
  V3 o_W, o_M;
  V3 up_C, sky_C, up_W, sky_W;
  V3 zrow;  // depth below the surface of p_C: o_W.z + zrow·p_C
  Led led[2];
  int n_leds = 0;
  Led led_mid;  // both LEDs as one at their midpoint (pool walls: far compared to their spacing)
  float ambient = 0, sky = 0, led_power = 0, sky_radiance = 0;
  V3 led_col;
  V3 binf;
  float led_veil = 0;
  const V3* T = nullptr;  // transmittance per channel, index = d / kLutStep
  int T_last = 0;
  std::vector<SmallObject> small;
  std::vector<std::pair<int, cv::Rect>> small_rect;  // (object, rectangle it may cover)
  std::vector<std::uint64_t> tile_small;  // bit k: small[k] may cover the tile
  std::vector<std::uint64_t> row_small, col_small;  // bit k: a rectangle of small[k] spans the row / column
  std::vector<std::uint8_t> tile_big;     // bit 0 block, bit 1 plate
  float pool_E[6] = {0, 0, 0, 0, 0, 0};   // static irradiance of each pool face (× gain)
  Vec3 sky_M = Vec3::Zero();              // shadows only: towards the sky light, in M
  Vec3 led_M[2] = {Vec3::Zero(), Vec3::Zero()};  // shadows only: the LEDs, in M
  V3 env_up, env_side, env_down;          // bubble reflections

  const V3& Trans(float d) const {
    int i = static_cast<int>(d * (1.0f / kLutStep));
    i = std::clamp(i, 0, T_last);
    return T[i];
  }
};

// Visible fraction of the sky light and of each LED at a surface point (shadows.h); ShadeC
// without one takes every light as wholly visible.
struct LightVis {
  float sky = 1.f;
  float led[2] = {1.f, 1.f};
};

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

enum : std::uint8_t {
  kNeedSmall = 1,   // in a small object's rectangle
  kNeedFull = 2,    // in a disagreeing cell: trace the background too
  kNeedEdge = 4,    // on an edge between background objects
  kHasSmall = 8,    // a small object contributes to the pixel
};

std::uint8_t Sat8(float v) {
  const int i = static_cast<int>(v + 0.5f);
  return static_cast<std::uint8_t>(std::clamp(i, 0, 255));
}

void BuildTransmittance(const cv::Vec3d& c, std::vector<V3>* lut) {
  const int n = static_cast<int>(kLutMax / kLutStep) + 1;
  // One entry more than indexed (a copy of the last): 4-wide loads of an entry's 3 floats.
  lut->resize(n + 1);
  // Recurrence in double: T(k+1) = T(k) · exp(-c·step).
  double q[3], t[3] = {1.0, 1.0, 1.0};
  for (int k = 0; k < 3; ++k) q[k] = std::exp(-c[k] * kLutStep);
  for (int i = 0; i < n; ++i) {
    (*lut)[i] = V3(static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2]));
    for (int k = 0; k < 3; ++k) t[k] *= q[k];
  }
  (*lut)[n] = (*lut)[n - 1];
}

// Can a ray of a culling block (unit axis a, spread sp = max |d - a| over its rays) reach
// the small object, i.e. pass within its coverage reach? Conservative: for any point p,
// dist(p, line d) >= dist(p, line a) - |p| |d - a|; for a cylinder the point of its axis
// segment nearest to the line of a (distance to a line is convex along the segment).
bool BlockMayReach(const SmallObject& ob, const V3& a, float sp) {
  V3 p = ob.c;
  if (ob.kind == SmallObject::Kind::kCylinder) {
    const Cylinder& k = ob.cyl;
    const float du = Dot(a, k.u), n2 = 1.f - du * du;
    if (!(n2 > 1e-6f)) return true;
    const float sc = std::clamp((Dot(a, k.b) * du - k.bu) / n2, 0.f, k.len);
    p = k.b + k.u * sc;
  }
  const V3 q = p - a * Dot(p, a);
  const float R = ob.cull_r + ob.cull_far * sp;
  return Dot(q, q) < R * R;
}

// One output row of the vertical interpolation: (h0·w0 + h1·w1 + 64·noise + 32) / 64,
// saturated to 8 bit (h in DN × 4, weights in 1/16). Returns how many bytes it wrote (a
// multiple of the vector width); the caller finishes the row.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) int VerticalRowAvx2(const std::int16_t* h0, const std::int16_t* h1,
                                                    std::int16_t w0, std::int16_t w1,
                                                    const std::int8_t* nz, std::uint8_t* dst, int n) {
  const __m256i vw0 = _mm256_set1_epi16(w0), vw1 = _mm256_set1_epi16(w1), round = _mm256_set1_epi16(32);
  int b = 0;
  for (; b + 32 <= n; b += 32) {
    const __m256i a0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h0 + b));
    const __m256i a1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h0 + b + 16));
    const __m256i c0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h1 + b));
    const __m256i c1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h1 + b + 16));
    const __m256i n0 = _mm256_slli_epi16(
        _mm256_cvtepi8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b))), 6);
    const __m256i n1 = _mm256_slli_epi16(
        _mm256_cvtepi8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b + 16))), 6);
    __m256i v0 = _mm256_add_epi16(_mm256_mullo_epi16(a0, vw0), _mm256_mullo_epi16(c0, vw1));
    __m256i v1 = _mm256_add_epi16(_mm256_mullo_epi16(a1, vw0), _mm256_mullo_epi16(c1, vw1));
    v0 = _mm256_srai_epi16(_mm256_add_epi16(_mm256_add_epi16(v0, n0), round), 6);
    v1 = _mm256_srai_epi16(_mm256_add_epi16(_mm256_add_epi16(v1, n1), round), 6);
    // packus works within 128-bit lanes: restore the order.
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(v0, v1), 0xd8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + b), packed);
  }
  return b;
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
// VerticalRowAvx2 64 bytes at a time (AVX512BW, chosen at run time): the same integer steps.
#pragma GCC diagnostic push  // GCC 12's AVX-512 headers trip -Wuninitialized (bug 105593)
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
__attribute__((target("avx512f,avx512bw"))) int VerticalRowAvx512(const std::int16_t* h0, const std::int16_t* h1,
                                                                std::int16_t w0, std::int16_t w1,
                                                                const std::int8_t* nz, std::uint8_t* dst, int n) {
  const __m512i vw0 = _mm512_set1_epi16(w0), vw1 = _mm512_set1_epi16(w1), round = _mm512_set1_epi16(32);
  const __m512i order = _mm512_setr_epi64(0, 2, 4, 6, 1, 3, 5, 7);
  int b = 0;
  for (; b + 64 <= n; b += 64) {
    const __m512i a0 = _mm512_loadu_si512(h0 + b), a1 = _mm512_loadu_si512(h0 + b + 32);
    const __m512i c0 = _mm512_loadu_si512(h1 + b), c1 = _mm512_loadu_si512(h1 + b + 32);
    const __m512i n0 = _mm512_slli_epi16(
        _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(nz + b))), 6);
    const __m512i n1 = _mm512_slli_epi16(
        _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(nz + b + 32))), 6);
    __m512i v0 = _mm512_add_epi16(_mm512_mullo_epi16(a0, vw0), _mm512_mullo_epi16(c0, vw1));
    __m512i v1 = _mm512_add_epi16(_mm512_mullo_epi16(a1, vw0), _mm512_mullo_epi16(c1, vw1));
    v0 = _mm512_srai_epi16(_mm512_add_epi16(_mm512_add_epi16(v0, n0), round), 6);
    v1 = _mm512_srai_epi16(_mm512_add_epi16(_mm512_add_epi16(v1, n1), round), 6);
    // packus works within 128-bit lanes: restore the order.
    _mm512_storeu_si512(dst + b, _mm512_permutexvar_epi64(order, _mm512_packus_epi16(v0, v1)));
  }
  return b;
}
#pragma GCC diagnostic pop
#endif

int VerticalRowSse2(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                    const std::int8_t* nz, std::uint8_t* dst, int n) {
  int b = 0;
#if defined(__SSE2__)
  const __m128i vw0 = _mm_set1_epi16(w0), vw1 = _mm_set1_epi16(w1), round = _mm_set1_epi16(32);
  for (; b + 16 <= n; b += 16) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h0 + b));
    const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h0 + b + 8));
    const __m128i c0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h1 + b));
    const __m128i c1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h1 + b + 8));
    const __m128i nn = _mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b));
    // int8 -> int16 (sign-extended), times 64.
    const __m128i n0 = _mm_slli_epi16(_mm_srai_epi16(_mm_unpacklo_epi8(nn, nn), 8), 6);
    const __m128i n1 = _mm_slli_epi16(_mm_srai_epi16(_mm_unpackhi_epi8(nn, nn), 8), 6);
    __m128i v0 = _mm_add_epi16(_mm_mullo_epi16(a0, vw0), _mm_mullo_epi16(c0, vw1));
    __m128i v1 = _mm_add_epi16(_mm_mullo_epi16(a1, vw0), _mm_mullo_epi16(c1, vw1));
    v0 = _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(v0, n0), round), 6);
    v1 = _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(v1, n1), round), 6);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + b), _mm_packus_epi16(v0, v1));
  }
#else
  (void)h0, (void)h1, (void)w0, (void)w1, (void)nz, (void)dst, (void)n;
#endif
  return b;
}

bool HasAvx2() { return stereodock::internal::CpuHasAvx2(); }
bool HasAvx512() { return stereodock::internal::CpuHasAvx512(); }

int VerticalRow(bool avx2, const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                const std::int8_t* nz, std::uint8_t* dst, int n) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (avx2) {
    const int b = HasAvx512() ? VerticalRowAvx512(h0, h1, w0, w1, nz, dst, n) : 0;
    return b + VerticalRowAvx2(h0 + b, h1 + b, w0, w1, nz + b, dst + b, n - b);
  }
#endif
  return VerticalRowSse2(h0, h1, w0, w1, nz, dst, n);
}


// The arithmetic stage of PoolRow (exit of the pool box, hit point, merged-LED term) for a
// run of rays, 8 at a time. The operations and their order are those of the SSE and
// scalar loops (no FMA: the same roundings, bit-identical results).
struct PoolArith {
  const float *dxc, *dyc, *dzc;
  float *T, *PZ, *U, *VV, *FP, *EL, *DI;
  std::int32_t* FA;
  M3 R;
  float ox, oy, oz, hx, hy, D, lx, ly, lz, ax, ay, az, P, kb, fps;
};

#if defined(__x86_64__) && defined(__GNUC__)
// (Helpers instead of lambdas: a lambda would not inherit the target attribute.)
__attribute__((target("avx2"))) inline __m256 Sel8(__m256 m, __m256 x, __m256 y) {
  return _mm256_blendv_ps(y, x, m);
}
__attribute__((target("avx2"))) inline __m256i TransIndex8(__m256 d, __m256 tscale, __m256i tlast) {
  __m256i i = _mm256_cvttps_epi32(_mm256_mul_ps(d, tscale));
  i = _mm256_min_epi32(_mm256_max_epi32(i, _mm256_setzero_si256()), tlast);
  return _mm256_mullo_epi32(i, _mm256_set1_epi32(3));
}

__attribute__((target("avx2"))) int PoolArithAvx2(const PoolArith& a, int n) {
#define sel Sel8
#define set _mm256_set1_ps
  const __m256 zero = _mm256_setzero_ps(), one = set(1.f), sign = set(-0.f);
  const M3& R = a.R;
  const __m256 r00 = set(R.r0.x), r01 = set(R.r0.y), r02 = set(R.r0.z);
  const __m256 r10 = set(R.r1.x), r11 = set(R.r1.y), r12 = set(R.r1.z);
  const __m256 r20 = set(R.r2.x), r21 = set(R.r2.y), r22 = set(R.r2.z);
  const __m256 vox = set(a.ox), voy = set(a.oy), voz = set(a.oz), vhx = set(a.hx), vhy = set(a.hy);
  const __m256 nxp = set(a.hx - a.ox), nxn = set(-a.hx - a.ox), nyp = set(a.hy - a.oy), nyn = set(-a.hy - a.oy);
  const __m256 nzp = set(a.D - a.oz), nzn = set(-a.oz);
  const __m256 vlx = set(a.lx), vly = set(a.ly), vlz = set(a.lz), vax = set(a.ax), vay = set(a.ay), vaz = set(a.az);
  const __m256 vkb = set(a.kb), vP = set(a.P), vfps = set(a.fps), cmin = set(0.05f);
  const __m256 f1 = one, f3 = set(3.f), f2 = set(2.f), f5 = set(5.f), f4 = set(4.f);
  int j = 0;
  for (; j + 8 <= n; j += 8) {
    const __m256 cx = _mm256_loadu_ps(a.dxc + j), cy = _mm256_loadu_ps(a.dyc + j), cz = _mm256_loadu_ps(a.dzc + j);
    const __m256 dx = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r00, cx), _mm256_mul_ps(r01, cy)), _mm256_mul_ps(r02, cz));
    const __m256 dy = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r10, cx), _mm256_mul_ps(r11, cy)), _mm256_mul_ps(r12, cz));
    const __m256 dz = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r20, cx), _mm256_mul_ps(r21, cy)), _mm256_mul_ps(r22, cz));
    const __m256 sx = _mm256_cmp_ps(dx, zero, _CMP_GE_OQ), sy = _mm256_cmp_ps(dy, zero, _CMP_GE_OQ),
                 sz = _mm256_cmp_ps(dz, zero, _CMP_GE_OQ);
    const __m256 tx = _mm256_div_ps(sel(sx, nxp, nxn), dx);
    const __m256 ty = _mm256_div_ps(sel(sy, nyp, nyn), dy);
    const __m256 tz = _mm256_div_ps(sel(sz, nzp, nzn), dz);
    const __m256 ym = _mm256_cmp_ps(ty, tz, _CMP_LE_OQ);
    const __m256 tyz = sel(ym, ty, tz);
    const __m256 xm = _mm256_cmp_ps(tx, tyz, _CMP_LE_OQ);
    const __m256 t = _mm256_max_ps(zero, sel(xm, tx, tyz));
    const __m256 face = sel(xm, sel(sx, f1, zero), sel(ym, sel(sy, f3, f2), sel(sz, f5, f4)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(a.FA + j), _mm256_cvttps_epi32(face));
    const __m256 px = _mm256_add_ps(vox, _mm256_mul_ps(t, dx));
    const __m256 py = _mm256_add_ps(voy, _mm256_mul_ps(t, dy));
    const __m256 pz = _mm256_add_ps(voz, _mm256_mul_ps(t, dz));
    _mm256_storeu_ps(a.T + j, t);
    _mm256_storeu_ps(a.PZ + j, pz);
    _mm256_storeu_ps(a.U + j, sel(xm, _mm256_add_ps(py, vhy), _mm256_add_ps(px, vhx)));
    _mm256_storeu_ps(a.VV + j, sel(_mm256_or_ps(xm, ym), pz, _mm256_add_ps(py, vhy)));
    const __m256 cosn = sel(xm, _mm256_andnot_ps(sign, dx), sel(ym, _mm256_andnot_ps(sign, dy), _mm256_andnot_ps(sign, dz)));
    _mm256_storeu_ps(a.FP + j, _mm256_div_ps(_mm256_mul_ps(t, vfps), _mm256_max_ps(cosn, cmin)));
    const __m256 vx = _mm256_sub_ps(vlx, px), vy = _mm256_sub_ps(vly, py), vz = _mm256_sub_ps(vlz, pz);
    const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(vx, vx), _mm256_mul_ps(vy, vy)), _mm256_mul_ps(vz, vz));
    const __m256 dist = _mm256_sqrt_ps(d2);
    const __m256 inv = _mm256_div_ps(one, dist);
    const __m256 nxv = _mm256_xor_ps(vx, _mm256_and_ps(sx, sign)), nyv = _mm256_xor_ps(vy, _mm256_and_ps(sy, sign));
    const __m256 nd = sel(xm, nxv, sel(ym, nyv, _mm256_xor_ps(vz, sign)));
    const __m256 ndl = _mm256_max_ps(zero, _mm256_mul_ps(nd, inv));
    const __m256 va = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(vx, vax), _mm256_mul_ps(vy, vay)), _mm256_mul_ps(vz, vaz));
    const __m256 ca = _mm256_xor_ps(_mm256_mul_ps(va, inv), sign);
    const __m256 g = _mm256_max_ps(zero, _mm256_sub_ps(one, _mm256_mul_ps(_mm256_sub_ps(one, ca), vkb)));
    _mm256_storeu_ps(a.EL + j, _mm256_div_ps(_mm256_mul_ps(_mm256_mul_ps(ndl, _mm256_mul_ps(g, g)), vP), d2));
    _mm256_storeu_ps(a.DI + j, dist);
  }
#undef sel
#undef set
  return j;
}
#endif

// The index stage of PoolRow's gather, 8 rays at a time: texture level, texel offsets and
// bilinear weights, transmittance table offsets (the scalar arithmetic of the SSE gather
// loop, same operations, so the same values). The loads stay 4-wide per ray (AVX2 gathers
// of single channels were slower). Lanes of surface rays (face 4) are left unused.
struct PoolIndex {
  const std::int32_t* rec_off;   // per face · levels + level: offset of the level in tex_flat
  const std::int32_t* rec_stride3;
  const float *rec_inv, *rec_maxu, *rec_maxv;
  int levels, T_last;
  const float *FP, *U, *VV, *PZ, *DI, *T;
  const std::int32_t* FA;
  float *w00, *w10, *w01, *w11;
  std::int32_t *p, *q, *iz, *id, *it;
};

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) int PoolIndexAvx2(const PoolIndex& g, int n) {
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f);
  const __m256 half = _mm256_set1_ps(0.5f), tscale = _mm256_set1_ps(1.0f / kLutStep);
  const __m256i izero = _mm256_setzero_si256(), lmax = _mm256_set1_epi32(g.levels - 1);
  const __m256i tlast = _mm256_set1_epi32(g.T_last), four = _mm256_set1_epi32(4);
  const __m256i vlev = _mm256_set1_epi32(g.levels), three = _mm256_set1_epi32(3);
  int j = 0;
  for (; j + 8 <= n; j += 8) {
    __m256i face = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.FA + j));
    face = _mm256_andnot_si256(_mm256_cmpeq_epi32(face, four), face);  // surface lanes: face 0
    const __m256i bits = _mm256_castps_si256(_mm256_loadu_ps(g.FP + j));
    __m256i level = _mm256_sub_epi32(_mm256_and_si256(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(0xff)),
                                     _mm256_set1_epi32(127));
    level = _mm256_min_epi32(_mm256_max_epi32(level, izero), lmax);
    const __m256i rec = _mm256_add_epi32(_mm256_mullo_epi32(face, vlev), level);
    const __m256 inv = _mm256_i32gather_ps(g.rec_inv, rec, 4);
    const __m256 maxu = _mm256_i32gather_ps(g.rec_maxu, rec, 4);
    const __m256 maxv = _mm256_i32gather_ps(g.rec_maxv, rec, 4);
    const __m256i off = _mm256_i32gather_epi32(g.rec_off, rec, 4);
    const __m256i stride3 = _mm256_i32gather_epi32(g.rec_stride3, rec, 4);
    // std::min(std::max(x, 0), m) = MINPS(m, MAXPS(0, x)) (the same operand on ties).
    const __m256 fu = _mm256_min_ps(maxu, _mm256_max_ps(zero, _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(g.U + j), inv), half)));
    const __m256 fv = _mm256_min_ps(maxv, _mm256_max_ps(zero, _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(g.VV + j), inv), half)));
    const __m256i iu = _mm256_cvttps_epi32(fu), iv = _mm256_cvttps_epi32(fv);
    const __m256 a = _mm256_sub_ps(fu, _mm256_cvtepi32_ps(iu)), b = _mm256_sub_ps(fv, _mm256_cvtepi32_ps(iv));
    // p = off + 3 (iv · stride + iu) = off + iv · stride3 + 3 iu; q = p + stride3.
    const __m256i p = _mm256_add_epi32(_mm256_add_epi32(off, _mm256_mullo_epi32(iv, stride3)),
                                       _mm256_mullo_epi32(iu, three));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.p + j), p);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.q + j), _mm256_add_epi32(p, stride3));
    const __m256 oma = _mm256_sub_ps(one, a), omb = _mm256_sub_ps(one, b);
    _mm256_storeu_ps(g.w00 + j, _mm256_mul_ps(oma, omb));
    _mm256_storeu_ps(g.w10 + j, _mm256_mul_ps(a, omb));
    _mm256_storeu_ps(g.w01 + j, _mm256_mul_ps(oma, b));
    _mm256_storeu_ps(g.w11 + j, _mm256_mul_ps(a, b));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.iz + j),
                        TransIndex8(_mm256_max_ps(_mm256_loadu_ps(g.PZ + j), zero), tscale, tlast));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.id + j), TransIndex8(_mm256_loadu_ps(g.DI + j), tscale, tlast));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.it + j), TransIndex8(_mm256_loadu_ps(g.T + j), tscale, tlast));
  }
  return j;
}
#endif

}  // namespace

// ---------------------------------------------------------------------------------------
// Small objects, 8 pixels at a time (AVX2)
// ---------------------------------------------------------------------------------------

// Eight pixels of one row for the small-object path of RenderCamera: per lane the object
// mask (0: not in the batch) and the pixel ray; then what SmallQueryAvx2 found (the front
// object and its sample, as `cast` would choose them) and what ShadeAvx2 made of it.
struct SmallLanes {
  std::uint64_t mask[8];
  alignas(32) float dx[8], dy[8], dz[8];
  alignas(32) float depth[8], t[8], s[8], cov[8];
  alignas(32) std::int32_t front[8], hit[8], nfound[8], nhit[8];
  alignas(32) float nx[8], ny[8], nz[8], ab[8], ag[8], ar[8], spec[8];  // shading inputs
  alignas(32) float cb[8], cg[8], cr[8];                                 // ShadeC's colour

  // ShadeAvx2's inputs of lane `from` into lane `to` (an unused lane: its colour is ignored,
  // the copy only keeps the lane's arithmetic finite).
  void CopyShadeInputs(int to, int from) {
    dx[to] = dx[from], dy[to] = dy[from], dz[to] = dz[from], t[to] = t[from];
    nx[to] = nx[from], ny[to] = ny[from], nz[to] = nz[from];
    ab[to] = ab[from], ag[to] = ag[from], ar[to] = ar[from], spec[to] = spec[from];
  }
};

// The frame's constants that ShadeC reads.
struct ShadeConsts {
  const CameraFrame* f;
  float ground_fraction, beam_inv_se, shininess;
};

#if defined(__x86_64__) && defined(__GNUC__)
#define STEREODOCK_AVX2 __attribute__((target("avx2")))
STEREODOCK_AVX2 inline __m256 Dot8(__m256 ax, __m256 ay, __m256 az, __m256 bx, __m256 by, __m256 bz) {
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ax, bx), _mm256_mul_ps(ay, by)), _mm256_mul_ps(az, bz));
}
// std::clamp(v, lo, hi): (v < lo) ? lo : (hi < v) ? hi : v.
STEREODOCK_AVX2 inline __m256 Clamp8(__m256 v, __m256 lo, __m256 hi) {
  return Sel8(_mm256_cmp_ps(v, lo, _CMP_LT_OQ), lo, Sel8(_mm256_cmp_ps(hi, v, _CMP_LT_OQ), hi, v));
}
// std::max(0.f, v): (0 < v) ? v : 0.
STEREODOCK_AVX2 inline __m256 Max0(__m256 v) {
  const __m256 zero = _mm256_setzero_ps();
  return Sel8(_mm256_cmp_ps(zero, v, _CMP_LT_OQ), v, zero);
}

// `cast`'s small_query and choice of the front object, for the lanes' masks at once: per
// lane the front sample (first minimum of depth over the found samples, in object order),
// how many samples were found and how many of them hit.
STEREODOCK_AVX2 void SmallQueryAvx2(const SmallObject* small, float fxp, SmallLanes* sl) {
#define set _mm256_set1_ps
  const __m256 zero = _mm256_setzero_ps(), one = set(1.f), half = set(0.5f);
  const __m256 dx = _mm256_load_ps(sl->dx), dy = _mm256_load_ps(sl->dy), dz = _mm256_load_ps(sl->dz);
  __m256 fdepth = zero, ft = zero, fs = zero, fcov = zero, fhit = zero, have = zero;
  __m256i fk = _mm256_set1_epi32(-1), nfound = _mm256_setzero_si256(), nhit = _mm256_setzero_si256();
  std::uint64_t any = 0;
  for (int i = 0; i < 8; ++i) any |= sl->mask[i];
  const __m256 vfxp = set(fxp);
  for (std::uint64_t mm = any; mm; mm &= mm - 1) {
    const int k = __builtin_ctzll(mm);
    const std::uint64_t bit = std::uint64_t{1} << k;
    auto on = [&](int i) { return (sl->mask[i] & bit) ? -1 : 0; };
    __m256 valid = _mm256_castsi256_ps(_mm256_setr_epi32(on(0), on(1), on(2), on(3), on(4), on(5), on(6), on(7)));
    const SmallObject& ob = small[k];
    __m256 cov, t, s, hit;
    if (ob.kind == SmallObject::Kind::kSphere) {
      const __m256 r = set(ob.r);
      const __m256 b = Dot8(dx, dy, dz, set(ob.c.x), set(ob.c.y), set(ob.c.z));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(b, zero, _CMP_NLE_UQ));
      const __m256 perp2 = Max0(_mm256_sub_ps(set(ob.c2), _mm256_mul_ps(b, b)));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(perp2, set(ob.reach2), _CMP_NGE_UQ));
      const __m256 perp = _mm256_sqrt_ps(perp2);
      cov = Clamp8(_mm256_sub_ps(half, _mm256_mul_ps(_mm256_sub_ps(perp, r), set(ob.kappa))), zero, one);
      const __m256 t2 = _mm256_sub_ps(b, _mm256_sqrt_ps(_mm256_sub_ps(set(ob.r * ob.r), perp2)));
      hit = _mm256_and_ps(_mm256_cmp_ps(perp, r, _CMP_LT_OQ), _mm256_cmp_ps(t2, zero, _CMP_GT_OQ));
      t = Sel8(hit, t2, b);
      s = zero;
    } else {
      const Cylinder& c = ob.cyl;
      const __m256 r = set(c.r), len = set(c.len), bu = set(c.bu);
      const __m256 ux = set(c.u.x), uy = set(c.u.y), uz = set(c.u.z);
      const __m256 bx = set(c.b.x), by = set(c.b.y), bz = set(c.b.z);
      const __m256 du = Dot8(dx, dy, dz, ux, uy, uz);
      const __m256 n2 = _mm256_sub_ps(one, _mm256_mul_ps(du, du));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(n2, set(1e-8f), _CMP_NLT_UQ));
      const __m256 db = Dot8(dx, dy, dz, bx, by, bz);
      const __m256 inv_n2 = _mm256_div_ps(one, n2);
      const __m256 tc = _mm256_mul_ps(_mm256_sub_ps(db, _mm256_mul_ps(du, bu)), inv_n2);
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(tc, zero, _CMP_NLE_UQ));
      const __m256 sc2 = _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(db, du), bu), inv_n2);
      const __m256 qx = _mm256_sub_ps(_mm256_mul_ps(dx, tc), _mm256_add_ps(bx, _mm256_mul_ps(ux, sc2)));
      const __m256 qy = _mm256_sub_ps(_mm256_mul_ps(dy, tc), _mm256_add_ps(by, _mm256_mul_ps(uy, sc2)));
      const __m256 qz = _mm256_sub_ps(_mm256_mul_ps(dz, tc), _mm256_add_ps(bz, _mm256_mul_ps(uz, sc2)));
      const __m256 perp2 = Dot8(qx, qy, qz, qx, qy, qz);
      const __m256 reach = _mm256_add_ps(r, _mm256_div_ps(tc, vfxp));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(perp2, _mm256_mul_ps(reach, reach), _CMP_NGE_UQ));
      const __m256 perp = _mm256_sqrt_ps(perp2);
      const __m256 inaxis = _mm256_and_ps(_mm256_cmp_ps(sc2, zero, _CMP_GE_OQ), _mm256_cmp_ps(sc2, len, _CMP_LE_OQ));
      cov = _mm256_and_ps(inaxis, Clamp8(_mm256_sub_ps(half, _mm256_mul_ps(_mm256_sub_ps(perp, r), _mm256_div_ps(vfxp, tc))), zero, one));
      s = Clamp8(sc2, zero, len);
      const __m256 t2 = _mm256_sub_ps(tc, _mm256_sqrt_ps(_mm256_mul_ps(_mm256_sub_ps(set(c.r * c.r), perp2), inv_n2)));
      const __m256 sh = _mm256_sub_ps(_mm256_mul_ps(t2, du), bu);
      hit = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(perp, r, _CMP_LT_OQ), _mm256_cmp_ps(t2, zero, _CMP_GT_OQ)),
                          _mm256_and_ps(_mm256_cmp_ps(sh, zero, _CMP_GE_OQ), _mm256_cmp_ps(sh, len, _CMP_LE_OQ)));
      t = Sel8(hit, t2, tc);
      s = Sel8(hit, sh, s);
      // std::max(cov, 0.5f): (cov < 0.5) ? 0.5 : cov.
      cov = Sel8(hit, Sel8(_mm256_cmp_ps(cov, half, _CMP_LT_OQ), half, cov), cov);
    }
    const __m256 found = _mm256_and_ps(valid, _mm256_or_ps(_mm256_cmp_ps(cov, zero, _CMP_GT_OQ), hit));
    const __m256 take = _mm256_and_ps(found, _mm256_or_ps(_mm256_cmp_ps(have, zero, _CMP_EQ_OQ),
                                                          _mm256_cmp_ps(t, fdepth, _CMP_LT_OQ)));
    // (`have` is 0 or all-ones bits, a NaN as a float: EQ_OQ is true only for 0.)
    fdepth = Sel8(take, t, fdepth);
    ft = Sel8(take, t, ft);
    fs = Sel8(take, s, fs);
    fcov = Sel8(take, cov, fcov);
    fhit = Sel8(take, hit, fhit);
    fk = _mm256_castps_si256(Sel8(take, _mm256_castsi256_ps(_mm256_set1_epi32(k)), _mm256_castsi256_ps(fk)));
    have = _mm256_or_ps(have, found);
    nfound = _mm256_sub_epi32(nfound, _mm256_castps_si256(found));
    nhit = _mm256_sub_epi32(nhit, _mm256_castps_si256(_mm256_and_ps(found, hit)));
  }
  _mm256_store_ps(sl->depth, fdepth);
  _mm256_store_ps(sl->t, ft);
  _mm256_store_ps(sl->s, fs);
  _mm256_store_ps(sl->cov, fcov);
  _mm256_store_si256(reinterpret_cast<__m256i*>(sl->front), fk);
  _mm256_store_si256(reinterpret_cast<__m256i*>(sl->hit), _mm256_castps_si256(fhit));
  _mm256_store_si256(reinterpret_cast<__m256i*>(sl->nfound), nfound);
  _mm256_store_si256(reinterpret_cast<__m256i*>(sl->nhit), nhit);
#undef set
}

// The transmittance table entry of each lane's distance (Trans), per channel.
STEREODOCK_AVX2 inline void Trans8(const float* Tf, __m256 d, __m256i tlast, __m256* tb, __m256* tg, __m256* tr) {
  const __m256i i = TransIndex8(d, _mm256_set1_ps(1.0f / kLutStep), tlast);
  *tb = _mm256_i32gather_ps(Tf, i, 4);
  *tg = _mm256_i32gather_ps(Tf + 1, i, 4);
  *tr = _mm256_i32gather_ps(Tf + 2, i, 4);
}
// Impl::Beam of the directions (x, y, z).
STEREODOCK_AVX2 inline __m256 Beam8(__m256 x, __m256 y, __m256 z, const V3& axis, float inv_se) {
  const __m256 one = _mm256_set1_ps(1.f);
  const __m256 ca = Dot8(x, y, z, _mm256_set1_ps(axis.x), _mm256_set1_ps(axis.y), _mm256_set1_ps(axis.z));
  const __m256 g = _mm256_sub_ps(one, _mm256_mul_ps(_mm256_sub_ps(one, ca), _mm256_set1_ps(inv_se)));
  return _mm256_and_ps(_mm256_cmp_ps(g, _mm256_setzero_ps(), _CMP_GT_OQ), _mm256_mul_ps(g, g));
}
// Impl::Phong.
STEREODOCK_AVX2 inline __m256 Phong8(__m256 x, __m256 shin) {
  return _mm256_div_ps(x, _mm256_add_ps(_mm256_sub_ps(shin, _mm256_mul_ps(shin, x)), x));
}

// Water's B (backscatter plus the LEDs' veil) along 8 camera rays (dx, dy, dz).
STEREODOCK_AVX2 inline void WaterVeil8(const CameraFrame& f, __m256 dx, __m256 dy, __m256 dz, float beam_inv_se,
                                       __m256* Bb, __m256* Bg, __m256* Br) {
  *Bb = _mm256_set1_ps(f.binf.x), *Bg = _mm256_set1_ps(f.binf.y), *Br = _mm256_set1_ps(f.binf.z);
  if (!(f.led_veil > 0.f)) return;
  __m256 b = _mm256_setzero_ps();
  for (int i = 0; i < f.n_leds; ++i) b = _mm256_add_ps(b, Beam8(dx, dy, dz, f.led[i].axis_C, beam_inv_se));
  const __m256 v = _mm256_mul_ps(_mm256_set1_ps(f.led_veil * 0.5f), b);
  *Bb = _mm256_add_ps(*Bb, _mm256_mul_ps(_mm256_set1_ps(f.led_col.x), v));
  *Bg = _mm256_add_ps(*Bg, _mm256_mul_ps(_mm256_set1_ps(f.led_col.y), v));
  *Br = _mm256_add_ps(*Br, _mm256_mul_ps(_mm256_set1_ps(f.led_col.z), v));
}

// ShadeC (ao 1, no hole shadow) and Water for the 8 lanes: ray d, distance t, normal n,
// albedo and specular weight per lane. The operations and their order are ShadeC's and
// Water's (no FMA): the same values.
STEREODOCK_AVX2 void ShadeAvx2(const ShadeConsts& k, SmallLanes* sl) {
#define set _mm256_set1_ps
  const CameraFrame& f = *k.f;
  const __m256 zero = _mm256_setzero_ps(), one = set(1.f);
  const __m256i tlast = _mm256_set1_epi32(f.T_last);
  const float* Tf = &f.T[0].x;
  const __m256 shin = set(k.shininess);
  const __m256 dx = _mm256_load_ps(sl->dx), dy = _mm256_load_ps(sl->dy), dz = _mm256_load_ps(sl->dz);
  const __m256 t = _mm256_load_ps(sl->t);
  const __m256 nx = _mm256_load_ps(sl->nx), ny = _mm256_load_ps(sl->ny), nz = _mm256_load_ps(sl->nz);
  const __m256 spec = _mm256_load_ps(sl->spec);
  const __m256 px = _mm256_mul_ps(dx, t), py = _mm256_mul_ps(dy, t), pz = _mm256_mul_ps(dz, t);
  const __m256 depth = Max0(_mm256_add_ps(set(f.o_W.z), Dot8(set(f.zrow.x), set(f.zrow.y), set(f.zrow.z), px, py, pz)));
  __m256 tzb, tzg, tzr;
  Trans8(Tf, depth, tlast, &tzb, &tzg, &tzr);
  const float g = k.ground_fraction;
  const __m256 hemi = _mm256_add_ps(set(g), _mm256_mul_ps(set(1.f - g), _mm256_add_ps(set(0.5f), _mm256_mul_ps(set(0.5f), Dot8(nx, ny, nz, set(f.up_C.x), set(f.up_C.y), set(f.up_C.z))))));
  const __m256 ns = Max0(Dot8(nx, ny, nz, set(f.sky_C.x), set(f.sky_C.y), set(f.sky_C.z)));
  const __m256 e_sky = _mm256_add_ps(_mm256_mul_ps(set(f.ambient), hemi), _mm256_mul_ps(set(f.sky), ns));
  __m256 eb = _mm256_mul_ps(tzb, e_sky), eg = _mm256_mul_ps(tzg, e_sky), er = _mm256_mul_ps(tzr, e_sky);
  __m256 sb = zero, sg = zero, sr = zero;
  const __m256 has_spec = _mm256_cmp_ps(spec, zero, _CMP_GT_OQ);
  {
    const __m256 hx0 = _mm256_sub_ps(set(f.sky_C.x), dx), hy0 = _mm256_sub_ps(set(f.sky_C.y), dy),
                 hz0 = _mm256_sub_ps(set(f.sky_C.z), dz);
    const __m256 inv = _mm256_div_ps(one, _mm256_sqrt_ps(Dot8(hx0, hy0, hz0, hx0, hy0, hz0)));
    const __m256 nh = Dot8(nx, ny, nz, _mm256_mul_ps(hx0, inv), _mm256_mul_ps(hy0, inv), _mm256_mul_ps(hz0, inv));
    const __m256 m = _mm256_and_ps(_mm256_and_ps(has_spec, _mm256_cmp_ps(ns, zero, _CMP_GT_OQ)),
                                   _mm256_cmp_ps(nh, zero, _CMP_GT_OQ));
    const __m256 a = _mm256_mul_ps(_mm256_mul_ps(spec, set(f.sky)), Phong8(nh, shin));
    sb = _mm256_and_ps(m, _mm256_mul_ps(tzb, a));
    sg = _mm256_and_ps(m, _mm256_mul_ps(tzg, a));
    sr = _mm256_and_ps(m, _mm256_mul_ps(tzr, a));
  }
  const __m256 lcb = set(f.led_col.x), lcg = set(f.led_col.y), lcr = set(f.led_col.z);
  for (int i = 0; i < f.n_leds; ++i) {
    const Led& led = f.led[i];
    const __m256 vx = _mm256_sub_ps(set(led.pos_C.x), px), vy = _mm256_sub_ps(set(led.pos_C.y), py),
                 vz = _mm256_sub_ps(set(led.pos_C.z), pz);
    const __m256 d2 = Dot8(vx, vy, vz, vx, vy, vz);
    const __m256 dist = _mm256_sqrt_ps(d2);
    const __m256 inv = _mm256_div_ps(one, dist);
    const __m256 lx = _mm256_mul_ps(vx, inv), ly = _mm256_mul_ps(vy, inv), lz = _mm256_mul_ps(vz, inv);
    const __m256 ndl = Dot8(nx, ny, nz, lx, ly, lz);
    const __m256 sign = set(-0.f);
    const __m256 bm = Beam8(_mm256_xor_ps(lx, sign), _mm256_xor_ps(ly, sign), _mm256_xor_ps(lz, sign), led.axis_C,
                            k.beam_inv_se);
    const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(ndl, zero, _CMP_NLE_UQ), _mm256_cmp_ps(bm, zero, _CMP_NLE_UQ));
    __m256 tb, tg, tr;
    Trans8(Tf, dist, tlast, &tb, &tg, &tr);
    const __m256 w = _mm256_div_ps(_mm256_mul_ps(set(f.led_power), bm), d2);
    tb = _mm256_mul_ps(tb, w);
    tg = _mm256_mul_ps(tg, w);
    tr = _mm256_mul_ps(tr, w);
    const __m256 cb = _mm256_mul_ps(lcb, tb), cg = _mm256_mul_ps(lcg, tg), cr = _mm256_mul_ps(lcr, tr);
    eb = _mm256_add_ps(eb, _mm256_and_ps(ok, _mm256_mul_ps(cb, ndl)));
    eg = _mm256_add_ps(eg, _mm256_and_ps(ok, _mm256_mul_ps(cg, ndl)));
    er = _mm256_add_ps(er, _mm256_and_ps(ok, _mm256_mul_ps(cr, ndl)));
    const __m256 hx0 = _mm256_sub_ps(lx, dx), hy0 = _mm256_sub_ps(ly, dy), hz0 = _mm256_sub_ps(lz, dz);
    const __m256 hinv = _mm256_div_ps(one, _mm256_sqrt_ps(Dot8(hx0, hy0, hz0, hx0, hy0, hz0)));
    const __m256 nh = Dot8(nx, ny, nz, _mm256_mul_ps(hx0, hinv), _mm256_mul_ps(hy0, hinv), _mm256_mul_ps(hz0, hinv));
    const __m256 m = _mm256_and_ps(_mm256_and_ps(ok, has_spec), _mm256_cmp_ps(nh, zero, _CMP_GT_OQ));
    const __m256 a = _mm256_mul_ps(spec, Phong8(nh, shin));
    sb = _mm256_add_ps(sb, _mm256_and_ps(m, _mm256_mul_ps(cb, a)));
    sg = _mm256_add_ps(sg, _mm256_and_ps(m, _mm256_mul_ps(cg, a)));
    sr = _mm256_add_ps(sr, _mm256_and_ps(m, _mm256_mul_ps(cr, a)));
  }
  const __m256 v255 = set(255.f);
  const __m256 Lb = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_load_ps(sl->ab), eb), sb), v255);
  const __m256 Lg = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_load_ps(sl->ag), eg), sg), v255);
  const __m256 Lr = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_load_ps(sl->ar), er), sr), v255);
  // Water.
  __m256 Bb, Bg, Br;
  WaterVeil8(f, dx, dy, dz, k.beam_inv_se, &Bb, &Bg, &Br);
  __m256 ttb, ttg, ttr;
  Trans8(Tf, t, tlast, &ttb, &ttg, &ttr);
  _mm256_store_ps(sl->cb, _mm256_add_ps(Bb, _mm256_mul_ps(_mm256_sub_ps(Lb, Bb), ttb)));
  _mm256_store_ps(sl->cg, _mm256_add_ps(Bg, _mm256_mul_ps(_mm256_sub_ps(Lg, Bg), ttg)));
  _mm256_store_ps(sl->cr, _mm256_add_ps(Br, _mm256_mul_ps(_mm256_sub_ps(Lr, Br), ttr)));
#undef set
}
#undef STEREODOCK_AVX2
#endif

// Eight pixels of one row whose background is ray-cast at full resolution and that no small
// object reaches: per lane the pixel ray and the boxes to test (bit 0 block, bit 1 plate;
// -1: not in the batch); TraceBoxesAvx2 gives the nearest box (1 block, 2 plate, 0 none),
// its entry t and face, and whether the ray enters the hole (then TraceBoxes decides).
struct BoxLanes {
  alignas(32) float dx[8], dy[8], dz[8], t[8];
  alignas(32) std::int32_t bits[8], which[8], face[8], hole[8];
};

// The boxes of TraceBoxes in M, for TraceBoxesAvx2.
struct BoxConsts {
  M3 R_MC;
  V3 o_M, block_lo, block_hi, plate_lo, plate_hi;
  float hole_y, hole_z, hole_r;
};

#if defined(__x86_64__) && defined(__GNUC__)
#define STEREODOCK_AVX2 __attribute__((target("avx2")))
// std::min(a, b): (b < a) ? b : a;  std::max(a, b): (a < b) ? b : a.
STEREODOCK_AVX2 inline __m256 Min8(__m256 a, __m256 b) { return Sel8(_mm256_cmp_ps(b, a, _CMP_LT_OQ), b, a); }
STEREODOCK_AVX2 inline __m256 Max8(__m256 a, __m256 b) { return Sel8(_mm256_cmp_ps(a, b, _CMP_LT_OQ), b, a); }

// internal::IntersectBox for 8 rays: entry t (kNoHit when missed) and face (as floats 0..5).
STEREODOCK_AVX2 inline __m256 IntersectBox8(__m256 ox, __m256 oy, __m256 oz, __m256 ix, __m256 iy, __m256 iz,
                                           const V3& lo, const V3& hi, __m256* face) {
  const __m256 tx0 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(lo.x), ox), ix);
  const __m256 tx1 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(hi.x), ox), ix);
  const __m256 ty0 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(lo.y), oy), iy);
  const __m256 ty1 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(hi.y), oy), iy);
  const __m256 tz0 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(lo.z), oz), iz);
  const __m256 tz1 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(hi.z), oz), iz);
  const __m256 nx = Min8(tx0, tx1), fx = Max8(tx0, tx1);
  const __m256 ny = Min8(ty0, ty1), fy = Max8(ty0, ty1);
  const __m256 nz = Min8(tz0, tz1), fz = Max8(tz0, tz1);
  const __m256 tin = Max8(nx, Max8(ny, nz));
  const __m256 tout = Min8(fx, Min8(fy, fz));
  const __m256 zero = _mm256_setzero_ps();
  const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(tin, tout, _CMP_LE_OQ), _mm256_cmp_ps(tin, zero, _CMP_NLE_UQ));
  const __m256 is_x = _mm256_cmp_ps(tin, nx, _CMP_EQ_OQ), is_y = _mm256_cmp_ps(tin, ny, _CMP_EQ_OQ);
  const __m256 fxs = Sel8(_mm256_cmp_ps(ix, zero, _CMP_GT_OQ), zero, _mm256_set1_ps(1.f));
  const __m256 fys = Sel8(_mm256_cmp_ps(iy, zero, _CMP_GT_OQ), _mm256_set1_ps(2.f), _mm256_set1_ps(3.f));
  const __m256 fzs = Sel8(_mm256_cmp_ps(iz, zero, _CMP_GT_OQ), _mm256_set1_ps(4.f), _mm256_set1_ps(5.f));
  *face = Sel8(is_x, fxs, Sel8(is_y, fys, fzs));
  return Sel8(ok, tin, _mm256_set1_ps(kNoHit));
}

// TraceBoxes for the lanes of `bl` (same operations): the nearest box among each lane's bits.
STEREODOCK_AVX2 void TraceBoxesAvx2(const BoxConsts& k, BoxLanes* bl) {
#define set _mm256_set1_ps
  const __m256 cx = _mm256_load_ps(bl->dx), cy = _mm256_load_ps(bl->dy), cz = _mm256_load_ps(bl->dz);
  const M3& R = k.R_MC;
  const __m256 dx = Dot8(set(R.r0.x), set(R.r0.y), set(R.r0.z), cx, cy, cz);
  const __m256 dy = Dot8(set(R.r1.x), set(R.r1.y), set(R.r1.z), cx, cy, cz);
  const __m256 dz = Dot8(set(R.r2.x), set(R.r2.y), set(R.r2.z), cx, cy, cz);
  const __m256 one = set(1.f);
  const __m256 ix = _mm256_div_ps(one, dx), iy = _mm256_div_ps(one, dy), iz = _mm256_div_ps(one, dz);
  const __m256 ox = set(k.o_M.x), oy = set(k.o_M.y), oz = set(k.o_M.z);
  const __m256i bits = _mm256_load_si256(reinterpret_cast<const __m256i*>(bl->bits));
  const __m256i zi = _mm256_setzero_si256();
  const __m256 want_block = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_and_si256(bits, _mm256_set1_epi32(1)), zi));
  const __m256 want_plate = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_and_si256(bits, _mm256_set1_epi32(2)), zi));
  __m256 fb, fp;
  const __m256 tb = IntersectBox8(ox, oy, oz, ix, iy, iz, k.block_lo, k.block_hi, &fb);
  const __m256 tp = IntersectBox8(ox, oy, oz, ix, iy, iz, k.plate_lo, k.plate_hi, &fp);
  const __m256 nohit = set(kNoHit);
  const __m256 use_b = _mm256_and_ps(want_block, _mm256_cmp_ps(tb, nohit, _CMP_LT_OQ));
  const __m256 t1 = Sel8(use_b, tb, nohit);
  // The hole: entering the block's face 0 within the hole's radius.
  const __m256 qy = _mm256_sub_ps(_mm256_add_ps(oy, _mm256_mul_ps(dy, tb)), set(k.hole_y));
  const __m256 qz = _mm256_sub_ps(_mm256_add_ps(oz, _mm256_mul_ps(dz, tb)), set(k.hole_z));
  const __m256 in_hole = _mm256_and_ps(
      _mm256_and_ps(use_b, _mm256_cmp_ps(fb, _mm256_setzero_ps(), _CMP_EQ_OQ)),
      _mm256_cmp_ps(_mm256_add_ps(_mm256_mul_ps(qy, qy), _mm256_mul_ps(qz, qz)), set(k.hole_r * k.hole_r), _CMP_LT_OQ));
  const __m256 use_p = _mm256_and_ps(want_plate, _mm256_cmp_ps(tp, t1, _CMP_LT_OQ));
  const __m256 t = Sel8(use_p, tp, t1);
  const __m256 face = Sel8(use_p, fp, fb);
  const __m256i which = _mm256_castps_si256(Sel8(use_p, _mm256_castsi256_ps(_mm256_set1_epi32(2)),
                                                 _mm256_and_ps(use_b, _mm256_castsi256_ps(_mm256_set1_epi32(1)))));
  _mm256_store_ps(bl->t, t);
  _mm256_store_si256(reinterpret_cast<__m256i*>(bl->face), _mm256_cvttps_epi32(face));
  _mm256_store_si256(reinterpret_cast<__m256i*>(bl->which), which);
  _mm256_store_si256(reinterpret_cast<__m256i*>(bl->hole), _mm256_castps_si256(in_hole));
#undef set
}
#undef STEREODOCK_AVX2
#endif

// Rays that leave the pool through the water surface (TracePool's face 4), 8 at a time:
// per lane the ray in C; the stages below fill in the rest. Between the vector stages the
// ripple map and the reflected leg's texture are read per lane, as TracePool reads them.
struct SurfaceLanes {
  alignas(32) float cx[8], cy[8], cz[8];   // ray in C
  alignas(32) float dx[8], dy[8], dz[8];   // ray in W
  alignas(32) float t[8], px[8], py[8], pz[8];
  alignas(32) std::int32_t face[8];
  alignas(32) float r0[8], r1[8], r2[8];   // ripple: slope x, slope y, brightness
  alignas(32) float R[8], t2[8], qx[8], qy[8], qz[8], path[8], cosn[8];  // reflected leg
  alignas(32) std::int32_t face2[8];
  alignas(32) float ab[8], ag[8], ar[8], pool_e[8];  // its albedo and face irradiance
  alignas(32) float ob[8], og[8], orr[8];            // TracePool's colour
};

// The pool box and the frame's lights, for the surface stages.
struct SurfaceConsts {
  const CameraFrame* f;
  V3 hi;  // half length, half width, 0
  float depth, beam_inv_se;
};

#if defined(__x86_64__) && defined(__GNUC__)
#define STEREODOCK_AVX2 __attribute__((target("avx2")))
// PoolExit for 8 rays o + t d: t and face (0..5).
STEREODOCK_AVX2 inline __m256 PoolExit8(__m256 ox, __m256 oy, __m256 oz, __m256 dx, __m256 dy, __m256 dz,
                                       const V3& hi, float depth, bool skip_top, __m256i* face) {
#define set _mm256_set1_ps
  const __m256 eps = set(1e-12f), neps = set(-1e-12f), nohit = set(kNoHit), zero = _mm256_setzero_ps();
  const __m256 tx = Sel8(_mm256_cmp_ps(dx, eps, _CMP_GT_OQ), _mm256_div_ps(_mm256_sub_ps(set(hi.x), ox), dx),
                         Sel8(_mm256_cmp_ps(dx, neps, _CMP_LT_OQ), _mm256_div_ps(_mm256_sub_ps(set(-hi.x), ox), dx), nohit));
  const __m256 ty = Sel8(_mm256_cmp_ps(dy, eps, _CMP_GT_OQ), _mm256_div_ps(_mm256_sub_ps(set(hi.y), oy), dy),
                         Sel8(_mm256_cmp_ps(dy, neps, _CMP_LT_OQ), _mm256_div_ps(_mm256_sub_ps(set(-hi.y), oy), dy), nohit));
  const __m256 down = _mm256_div_ps(_mm256_sub_ps(set(depth), oz), dz);
  const __m256 up = skip_top ? nohit : Sel8(_mm256_cmp_ps(dz, neps, _CMP_LT_OQ),
                                            _mm256_div_ps(_mm256_xor_ps(oz, set(-0.f)), dz), nohit);
  __m256 tz = Sel8(_mm256_cmp_ps(dz, eps, _CMP_GT_OQ), down, up);
  tz = Sel8(_mm256_cmp_ps(tz, zero, _CMP_GT_OQ), tz, nohit);
  __m256 t = tx;
  __m256 fc = Sel8(_mm256_cmp_ps(dx, zero, _CMP_GT_OQ), set(1.f), zero);
  const __m256 my = _mm256_cmp_ps(ty, t, _CMP_LT_OQ);
  t = Sel8(my, ty, t);
  fc = Sel8(my, Sel8(_mm256_cmp_ps(dy, zero, _CMP_GT_OQ), set(3.f), set(2.f)), fc);
  const __m256 mz = _mm256_cmp_ps(tz, t, _CMP_LT_OQ);
  t = Sel8(mz, tz, t);
  fc = Sel8(mz, Sel8(_mm256_cmp_ps(dz, zero, _CMP_GT_OQ), set(5.f), set(4.f)), fc);
  *face = _mm256_cvttps_epi32(fc);
  // std::max(t, 0.f): (t < 0) ? 0 : t.
  return Sel8(_mm256_cmp_ps(t, zero, _CMP_LT_OQ), zero, t);
#undef set
}

// TracePool up to the ripple: the ray in W, its exit from the pool box and the exit point.
STEREODOCK_AVX2 void SurfaceExitAvx2(const SurfaceConsts& k, SurfaceLanes* s) {
#define set _mm256_set1_ps
  const CameraFrame& f = *k.f;
  const M3& R = f.R_WC;
  const __m256 cx = _mm256_load_ps(s->cx), cy = _mm256_load_ps(s->cy), cz = _mm256_load_ps(s->cz);
  const __m256 dx = Dot8(set(R.r0.x), set(R.r0.y), set(R.r0.z), cx, cy, cz);
  const __m256 dy = Dot8(set(R.r1.x), set(R.r1.y), set(R.r1.z), cx, cy, cz);
  const __m256 dz = Dot8(set(R.r2.x), set(R.r2.y), set(R.r2.z), cx, cy, cz);
  const __m256 ox = set(f.o_W.x), oy = set(f.o_W.y), oz = set(f.o_W.z);
  __m256i face;
  const __m256 t = PoolExit8(ox, oy, oz, dx, dy, dz, k.hi, k.depth, false, &face);
  _mm256_store_ps(s->dx, dx);
  _mm256_store_ps(s->dy, dy);
  _mm256_store_ps(s->dz, dz);
  _mm256_store_ps(s->t, t);
  _mm256_store_si256(reinterpret_cast<__m256i*>(s->face), face);
  _mm256_store_ps(s->px, _mm256_add_ps(ox, _mm256_mul_ps(dx, t)));
  _mm256_store_ps(s->py, _mm256_add_ps(oy, _mm256_mul_ps(dy, t)));
  _mm256_store_ps(s->pz, _mm256_add_ps(oz, _mm256_mul_ps(dz, t)));
#undef set
}

// TracePool's surface branch from the ripple to the reflected leg's end: Fresnel R, the
// reflected ray, its exit from the pool (surface skipped), the exit point, path and cosine.
STEREODOCK_AVX2 void SurfaceReflectAvx2(const SurfaceConsts& k, SurfaceLanes* s) {
#define set _mm256_set1_ps
  const __m256 one = set(1.f);
  const __m256 dx = _mm256_load_ps(s->dx), dy = _mm256_load_ps(s->dy), dz = _mm256_load_ps(s->dz);
  const __m256 n0 = _mm256_load_ps(s->r0), n1 = _mm256_load_ps(s->r1);
  const __m256 ninv = _mm256_div_ps(one, _mm256_sqrt_ps(Dot8(n0, n1, one, n0, n1, one)));
  const __m256 nx = _mm256_mul_ps(n0, ninv), ny = _mm256_mul_ps(n1, ninv), nz = _mm256_mul_ps(one, ninv);
  const __m256 ci = _mm256_xor_ps(Dot8(dx, dy, dz, nx, ny, nz), set(-0.f));
  const __m256 s2t = _mm256_mul_ps(set(kWaterIor * kWaterIor), Max0(_mm256_sub_ps(one, _mm256_mul_ps(ci, ci))));
  const __m256 m = _mm256_sub_ps(one, _mm256_sqrt_ps(_mm256_sub_ps(one, s2t)));
  const float r0 = 0.02f;
  // r0 + (1 - r0) * m * m * m * m * m, multiplied left to right.
  __m256 fm = _mm256_mul_ps(set(1.f - r0), m);
  for (int i = 0; i < 4; ++i) fm = _mm256_mul_ps(fm, m);
  const __m256 Rf = Sel8(_mm256_cmp_ps(s2t, one, _CMP_LT_OQ), _mm256_add_ps(set(r0), fm), one);
  const __m256 ci2 = _mm256_mul_ps(set(2.f), ci);
  const __m256 rx0 = _mm256_add_ps(dx, _mm256_mul_ps(nx, ci2));
  const __m256 ry0 = _mm256_add_ps(dy, _mm256_mul_ps(ny, ci2));
  __m256 rz0 = _mm256_add_ps(dz, _mm256_mul_ps(nz, ci2));
  // std::max(rd.z, 0.02f): (rd.z < 0.02) ? 0.02 : rd.z.
  rz0 = Sel8(_mm256_cmp_ps(rz0, set(0.02f), _CMP_LT_OQ), set(0.02f), rz0);
  const __m256 rinv = _mm256_div_ps(one, _mm256_sqrt_ps(Dot8(rx0, ry0, rz0, rx0, ry0, rz0)));
  const __m256 rx = _mm256_mul_ps(rx0, rinv), ry = _mm256_mul_ps(ry0, rinv), rz = _mm256_mul_ps(rz0, rinv);
  const __m256 px = _mm256_load_ps(s->px), py = _mm256_load_ps(s->py), pz = _mm256_load_ps(s->pz);
  __m256i face2;
  const __m256 t2 = PoolExit8(px, py, pz, rx, ry, rz, k.hi, k.depth, true, &face2);
  _mm256_store_ps(s->R, Rf);
  _mm256_store_ps(s->t2, t2);
  _mm256_store_si256(reinterpret_cast<__m256i*>(s->face2), face2);
  _mm256_store_ps(s->qx, _mm256_add_ps(px, _mm256_mul_ps(rx, t2)));
  _mm256_store_ps(s->qy, _mm256_add_ps(py, _mm256_mul_ps(ry, t2)));
  _mm256_store_ps(s->qz, _mm256_add_ps(pz, _mm256_mul_ps(rz, t2)));
  _mm256_store_ps(s->path, _mm256_add_ps(_mm256_load_ps(s->t), t2));
  // cos_face(rd, face2) = |rd.x| (faces 0, 1), |rd.y| (2, 3), |rd.z| (4, 5).
  const __m256i f2 = face2;
  const __m256 is_x = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(2), f2));
  const __m256 is_y = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(4), f2));
  const __m256 sign = set(-0.f);
  _mm256_store_ps(s->cosn, _mm256_andnot_ps(sign, Sel8(is_x, rx, Sel8(is_y, ry, rz))));
#undef set
}

// The rest of TracePool: ShadePoolFace's light on the reflected leg's end (albedo and face
// irradiance per lane), the water along that leg, Fresnel with the sky, the water to the camera.
STEREODOCK_AVX2 void SurfaceShadeAvx2(const SurfaceConsts& k, SurfaceLanes* s) {
#define set _mm256_set1_ps
  const CameraFrame& f = *k.f;
  const __m256 zero = _mm256_setzero_ps(), one = set(1.f);
  const __m256i tlast = _mm256_set1_epi32(f.T_last);
  const float* Tf = &f.T[0].x;
  const __m256 qx = _mm256_load_ps(s->qx), qy = _mm256_load_ps(s->qy), qz = _mm256_load_ps(s->qz);
  __m256 tzb, tzg, tzr;
  Trans8(Tf, Max0(qz), tlast, &tzb, &tzg, &tzr);
  const __m256 pe = _mm256_load_ps(s->pool_e);
  __m256 eb = _mm256_mul_ps(tzb, pe), eg = _mm256_mul_ps(tzg, pe), er = _mm256_mul_ps(tzr, pe);
  const bool merged = f.n_leds == 2;
  const __m256i face = _mm256_load_si256(reinterpret_cast<const __m256i*>(s->face2));
  const __m256 lcb = set(f.led_col.x), lcg = set(f.led_col.y), lcr = set(f.led_col.z);
  const __m256 sign = set(-0.f);
  for (int i = 0; i < (merged ? 1 : f.n_leds); ++i) {
    const Led& led = merged ? f.led_mid : f.led[i];
    const __m256 vx = _mm256_sub_ps(set(led.pos_W.x), qx), vy = _mm256_sub_ps(set(led.pos_W.y), qy),
                 vz = _mm256_sub_ps(set(led.pos_W.z), qz);
    const __m256 d2 = Dot8(vx, vy, vz, vx, vy, vz);
    const __m256 dist = _mm256_sqrt_ps(d2);
    const __m256 inv = _mm256_div_ps(one, dist);
    const __m256 lx = _mm256_mul_ps(vx, inv), ly = _mm256_mul_ps(vy, inv), lz = _mm256_mul_ps(vz, inv);
    // The inward normal's component: faces 0 l.x, 1 -l.x, 2 l.y, 3 -l.y, else -l.z.
    const __m256 is0 = _mm256_castsi256_ps(_mm256_cmpeq_epi32(face, _mm256_set1_epi32(0)));
    const __m256 is1 = _mm256_castsi256_ps(_mm256_cmpeq_epi32(face, _mm256_set1_epi32(1)));
    const __m256 is2 = _mm256_castsi256_ps(_mm256_cmpeq_epi32(face, _mm256_set1_epi32(2)));
    const __m256 is3 = _mm256_castsi256_ps(_mm256_cmpeq_epi32(face, _mm256_set1_epi32(3)));
    const __m256 ndl = Sel8(is0, lx, Sel8(is1, _mm256_xor_ps(lx, sign),
                       Sel8(is2, ly, Sel8(is3, _mm256_xor_ps(ly, sign), _mm256_xor_ps(lz, sign)))));
    const __m256 bm = Beam8(_mm256_xor_ps(lx, sign), _mm256_xor_ps(ly, sign), _mm256_xor_ps(lz, sign), led.axis_W,
                            k.beam_inv_se);
    const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(ndl, zero, _CMP_NLE_UQ), _mm256_cmp_ps(bm, zero, _CMP_NLE_UQ));
    __m256 tb, tg, tr;
    Trans8(Tf, dist, tlast, &tb, &tg, &tr);
    const __m256 w = _mm256_div_ps(_mm256_mul_ps(_mm256_mul_ps(set((merged ? 2.f : 1.f) * f.led_power), bm), ndl), d2);
    eb = _mm256_add_ps(eb, _mm256_and_ps(ok, _mm256_mul_ps(_mm256_mul_ps(lcb, tb), w)));
    eg = _mm256_add_ps(eg, _mm256_and_ps(ok, _mm256_mul_ps(_mm256_mul_ps(lcg, tg), w)));
    er = _mm256_add_ps(er, _mm256_and_ps(ok, _mm256_mul_ps(_mm256_mul_ps(lcr, tr), w)));
  }
  const __m256 v255 = set(255.f);
  const __m256 Lb = _mm256_mul_ps(_mm256_mul_ps(_mm256_load_ps(s->ab), eb), v255);
  const __m256 Lg = _mm256_mul_ps(_mm256_mul_ps(_mm256_load_ps(s->ag), eg), v255);
  const __m256 Lr = _mm256_mul_ps(_mm256_mul_ps(_mm256_load_ps(s->ar), er), v255);
  // Water (the same B for both legs: it depends on the camera ray only).
  const __m256 cx = _mm256_load_ps(s->cx), cy = _mm256_load_ps(s->cy), cz = _mm256_load_ps(s->cz);
  __m256 Bb, Bg, Br;
  WaterVeil8(f, cx, cy, cz, k.beam_inv_se, &Bb, &Bg, &Br);
  __m256 ttb, ttg, ttr;
  Trans8(Tf, _mm256_load_ps(s->t2), tlast, &ttb, &ttg, &ttr);
  const __m256 fb = _mm256_add_ps(Bb, _mm256_mul_ps(_mm256_sub_ps(Lb, Bb), ttb));
  const __m256 fg = _mm256_add_ps(Bg, _mm256_mul_ps(_mm256_sub_ps(Lg, Bg), ttg));
  const __m256 fr = _mm256_add_ps(Br, _mm256_mul_ps(_mm256_sub_ps(Lr, Br), ttr));
  const V3 sky = V3(1.0f, 0.98f, 0.94f) * (f.sky_radiance * 255.f);
  const __m256 R = _mm256_load_ps(s->R), omr = _mm256_sub_ps(one, R), bright = _mm256_load_ps(s->r2);
  const __m256 Lsb = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(fb, R), _mm256_mul_ps(set(sky.x), omr)), bright);
  const __m256 Lsg = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(fg, R), _mm256_mul_ps(set(sky.y), omr)), bright);
  const __m256 Lsr = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(fr, R), _mm256_mul_ps(set(sky.z), omr)), bright);
  Trans8(Tf, _mm256_load_ps(s->t), tlast, &ttb, &ttg, &ttr);
  _mm256_store_ps(s->ob, _mm256_add_ps(Bb, _mm256_mul_ps(_mm256_sub_ps(Lsb, Bb), ttb)));
  _mm256_store_ps(s->og, _mm256_add_ps(Bg, _mm256_mul_ps(_mm256_sub_ps(Lsg, Bg), ttg)));
  _mm256_store_ps(s->orr, _mm256_add_ps(Br, _mm256_mul_ps(_mm256_sub_ps(Lsr, Br), ttr)));
#undef set
}
#undef STEREODOCK_AVX2
#endif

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

  void BuildFrame(int cam, const Isometry3& W_T_H, const FrameEffects& fe, const V3* T,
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
  struct BoxHit {
    float t = kNoHit;
    V3 n_C, albedo;
    std::uint8_t id = kIdNone;
    float ao = 1.f;
    bool in_hole = false;
  };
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

void SceneRenderer::Impl::PoolRow(const CameraFrame& f, const float* dxc, const float* dyc,
                                  const float* dzc, const float* vig, int n, Scratch* sc,
                                  float* bgr) const {
  for (auto* v : {&sc->r_t, &sc->r_pz, &sc->r_u, &sc->r_v, &sc->r_fp, &sc->r_eled, &sc->r_dist, &sc->r_veil})
    v->resize(n);
  sc->r_face.resize(n);
  float* __restrict T = sc->r_t.data();
  float* __restrict PZ = sc->r_pz.data();
  float* __restrict U = sc->r_u.data();
  float* __restrict VV = sc->r_v.data();
  float* __restrict FP = sc->r_fp.data();
  float* __restrict EL = sc->r_eled.data();
  float* __restrict DI = sc->r_dist.data();
  float* __restrict VE = sc->r_veil.data();
  std::int32_t* __restrict FA = sc->r_face.data();
  const M3& R = f.R_WC;
  const float ox = f.o_W.x, oy = f.o_W.y, oz = f.o_W.z;
  const float hx = static_cast<float>(0.5 * world.pool.length_m), hy = static_cast<float>(0.5 * world.pool.width_m);
  const float D = static_cast<float>(world.pool.depth_m);
  const bool led = f.n_leds > 0;
  const Led& L = f.n_leds == 2 ? f.led_mid : f.led[0];
  const float lx = L.pos_W.x, ly = L.pos_W.y, lz = L.pos_W.z;
  const float ax = L.axis_W.x, ay = L.axis_W.y, az = L.axis_W.z;
  const float P = led ? static_cast<float>(f.n_leds) * f.led_power : 0.f;
  const float kb = beam_inv_se;
  const float fps = fp_scale / tex.texel0_m;
  // Arithmetic stage: branch-free; eight rays at a time with AVX2 (when the CPU has it),
  // four with SSE, the rest scalar.
  int j = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  if (HasAvx2() && !force_sse2) {
    const PoolArith pa{dxc, dyc, dzc, T, PZ, U, VV, FP, EL, DI, FA, R, ox, oy, oz, hx, hy, D,
                       lx, ly, lz, ax, ay, az, P, kb, fps};
    j = PoolArithAvx2(pa, n);
  }
#endif
#if defined(__SSE2__)
  {
    auto sel = [](__m128 m, __m128 x, __m128 y) { return _mm_or_ps(_mm_and_ps(m, x), _mm_andnot_ps(m, y)); };
    auto set = [](float v) { return _mm_set1_ps(v); };
    const __m128 zero = _mm_setzero_ps(), one = set(1.f), sign = set(-0.f);
    const __m128 r00 = set(R.r0.x), r01 = set(R.r0.y), r02 = set(R.r0.z);
    const __m128 r10 = set(R.r1.x), r11 = set(R.r1.y), r12 = set(R.r1.z);
    const __m128 r20 = set(R.r2.x), r21 = set(R.r2.y), r22 = set(R.r2.z);
    const __m128 vox = set(ox), voy = set(oy), voz = set(oz), vhx = set(hx), vhy = set(hy);
    const __m128 nxp = set(hx - ox), nxn = set(-hx - ox), nyp = set(hy - oy), nyn = set(-hy - oy);
    const __m128 nzp = set(D - oz), nzn = set(-oz);
    const __m128 vlx = set(lx), vly = set(ly), vlz = set(lz), vax = set(ax), vay = set(ay), vaz = set(az);
    const __m128 vkb = set(kb), vP = set(P), vfps = set(fps), cmin = set(0.05f);
    for (; j + 4 <= n; j += 4) {
      const __m128 cx = _mm_loadu_ps(dxc + j), cy = _mm_loadu_ps(dyc + j), cz = _mm_loadu_ps(dzc + j);
      const __m128 dx = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r00, cx), _mm_mul_ps(r01, cy)), _mm_mul_ps(r02, cz));
      const __m128 dy = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r10, cx), _mm_mul_ps(r11, cy)), _mm_mul_ps(r12, cz));
      const __m128 dz = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r20, cx), _mm_mul_ps(r21, cy)), _mm_mul_ps(r22, cz));
      const __m128 sx = _mm_cmpge_ps(dx, zero), sy = _mm_cmpge_ps(dy, zero), sz = _mm_cmpge_ps(dz, zero);
      const __m128 tx = _mm_div_ps(sel(sx, nxp, nxn), dx);
      const __m128 ty = _mm_div_ps(sel(sy, nyp, nyn), dy);
      const __m128 tz = _mm_div_ps(sel(sz, nzp, nzn), dz);
      const __m128 ym = _mm_cmple_ps(ty, tz);
      const __m128 tyz = sel(ym, ty, tz);
      const __m128 xm = _mm_cmple_ps(tx, tyz);
      const __m128 t = _mm_max_ps(zero, sel(xm, tx, tyz));
      const __m128 face = sel(xm, sel(sx, one, zero), sel(ym, sel(sy, set(3.f), set(2.f)), sel(sz, set(5.f), set(4.f))));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(FA + j), _mm_cvttps_epi32(face));
      const __m128 px = _mm_add_ps(vox, _mm_mul_ps(t, dx));
      const __m128 py = _mm_add_ps(voy, _mm_mul_ps(t, dy));
      const __m128 pz = _mm_add_ps(voz, _mm_mul_ps(t, dz));
      _mm_storeu_ps(T + j, t);
      _mm_storeu_ps(PZ + j, pz);
      _mm_storeu_ps(U + j, sel(xm, _mm_add_ps(py, vhy), _mm_add_ps(px, vhx)));
      _mm_storeu_ps(VV + j, sel(_mm_or_ps(xm, ym), pz, _mm_add_ps(py, vhy)));
      const __m128 cosn = sel(xm, _mm_andnot_ps(sign, dx), sel(ym, _mm_andnot_ps(sign, dy), _mm_andnot_ps(sign, dz)));
      _mm_storeu_ps(FP + j, _mm_div_ps(_mm_mul_ps(t, vfps), _mm_max_ps(cosn, cmin)));
      const __m128 vx = _mm_sub_ps(vlx, px), vy = _mm_sub_ps(vly, py), vz = _mm_sub_ps(vlz, pz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, vx), _mm_mul_ps(vy, vy)), _mm_mul_ps(vz, vz));
      const __m128 dist = _mm_sqrt_ps(d2);
      const __m128 inv = _mm_div_ps(one, dist);
      const __m128 nxv = _mm_xor_ps(vx, _mm_and_ps(sx, sign)), nyv = _mm_xor_ps(vy, _mm_and_ps(sy, sign));
      const __m128 nd = sel(xm, nxv, sel(ym, nyv, _mm_xor_ps(vz, sign)));
      const __m128 ndl = _mm_max_ps(zero, _mm_mul_ps(nd, inv));
      const __m128 va = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, vax), _mm_mul_ps(vy, vay)), _mm_mul_ps(vz, vaz));
      const __m128 ca = _mm_xor_ps(_mm_mul_ps(va, inv), sign);
      const __m128 g = _mm_max_ps(zero, _mm_sub_ps(one, _mm_mul_ps(_mm_sub_ps(one, ca), vkb)));
      _mm_storeu_ps(EL + j, _mm_div_ps(_mm_mul_ps(_mm_mul_ps(ndl, _mm_mul_ps(g, g)), vP), d2));
      _mm_storeu_ps(DI + j, dist);
    }
  }
#endif
  for (; j < n; ++j) {
    const float cx = dxc[j], cy = dyc[j], cz = dzc[j];
    const float dx = R.r0.x * cx + R.r0.y * cy + R.r0.z * cz;
    const float dy = R.r1.x * cx + R.r1.y * cy + R.r1.z * cz;
    const float dz = R.r2.x * cx + R.r2.y * cy + R.r2.z * cz;
    const float tx = (dx >= 0.f ? hx - ox : -hx - ox) / dx;
    const float ty = (dy >= 0.f ? hy - oy : -hy - oy) / dy;
    const float tz = (dz >= 0.f ? D - oz : -oz) / dz;
    const bool ym = ty <= tz;
    const float tyz = ym ? ty : tz;
    const bool xm = tx <= tyz;
    const float t = std::max(0.f, xm ? tx : tyz);
    FA[j] = xm ? (dx >= 0.f ? 1 : 0) : (ym ? (dy >= 0.f ? 3 : 2) : (dz >= 0.f ? 5 : 4));
    const float px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
    T[j] = t;
    PZ[j] = pz;
    U[j] = xm ? py + hy : px + hx;
    VV[j] = (xm || ym) ? pz : py + hy;
    const float cosn = xm ? std::abs(dx) : (ym ? std::abs(dy) : std::abs(dz));
    FP[j] = t * fps / std::max(cosn, 0.05f);
    const float vx = lx - px, vy = ly - py, vz = lz - pz;
    const float d2 = vx * vx + vy * vy + vz * vz;
    const float dist = std::sqrt(d2);
    const float inv = 1.0f / dist;
    const float nd = xm ? (dx >= 0.f ? -vx : vx) : (ym ? (dy >= 0.f ? -vy : vy) : -vz);
    const float ndl = std::max(0.f, nd * inv);
    const float ca = -(vx * ax + vy * ay + vz * az) * inv;
    const float g = std::max(0.f, 1.0f - (1.0f - ca) * kb);
    EL[j] = ndl * g * g * P / d2;
    DI[j] = dist;
  }
  if (f.led_veil > 0.f) {
    for (j = 0; j < n; ++j) {
      const V3 d(dxc[j], dyc[j], dzc[j]);
      float b = 0.f;
      for (int k = 0; k < f.n_leds; ++k) b += Beam(d, f.led[k].axis_C);
      VE[j] = f.led_veil * 0.5f * b;
    }
  }
  // Gather stage: textures and transmittance tables.
#if defined(__SSE2__)
  {
    // One ray's (B, G, R, -) in a register: the same operations in the same order as the
    // scalar loop below (bit-identical). Loads and stores of 4 floats read/write one float
    // past the 3 of a texel, table entry or output sample: the texture levels and the
    // transmittance table carry a padding float, the caller's buffer one sample more.
    auto load3 = [](const float* p) { return _mm_loadu_ps(p); };
    const float* Tf = &f.T[0].x;
    const float tscale = 1.0f / kLutStep;
    auto trans = [&](float d) {
      int i = static_cast<int>(d * tscale);
      i = std::clamp(i, 0, f.T_last);
      return load3(Tf + 3 * static_cast<std::size_t>(i));
    };
    const __m128 v255 = _mm_set1_ps(255.f);
    const __m128 ledc = _mm_setr_ps(f.led_col.x, f.led_col.y, f.led_col.z, 0.f);
    const __m128 binf = _mm_setr_ps(f.binf.x, f.binf.y, f.binf.z, 0.f);
    const bool veil = f.led_veil > 0.f;
    j = 0;
#if defined(__x86_64__) && defined(__GNUC__)
    if (HasAvx2() && !force_sse2) {
      for (auto* v : {&sc->r_w00, &sc->r_w10, &sc->r_w01, &sc->r_w11}) v->resize(n);
      for (auto* v : {&sc->r_p, &sc->r_q, &sc->r_iz, &sc->r_id, &sc->r_it}) v->resize(n);
      const PoolIndex pi{tex_off.data(), tex_stride3.data(), tex_inv.data(), tex_maxu.data(),
                         tex_maxv.data(), tex.levels, f.T_last, FP, U, VV, PZ, DI, T, FA,
                         sc->r_w00.data(), sc->r_w10.data(), sc->r_w01.data(), sc->r_w11.data(),
                         sc->r_p.data(), sc->r_q.data(), sc->r_iz.data(), sc->r_id.data(), sc->r_it.data()};
      const int m = PoolIndexAvx2(pi, n);
      const float* tx = tex_flat.data();
      sc->surface_px.clear();
      for (; j < m; ++j) {
        float* out = bgr + 3 * j;
        const int face = FA[j];
        __m128 c;
        if (face == 4) {
          // Surface rays after the loop, 8 at a time; for now the 4-wide store below writes
          // the next sample's first float first, as for every other sample.
          sc->surface_px.push_back(j);
          c = _mm_setzero_ps();
        } else {
          const float* p = tx + sc->r_p[j];
          const float* q = tx + sc->r_q[j];
          const __m128 albedo = _mm_add_ps(
              _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(sc->r_w00[j]), load3(p)),
                                    _mm_mul_ps(_mm_set1_ps(sc->r_w10[j]), load3(p + 3))),
                         _mm_mul_ps(_mm_set1_ps(sc->r_w01[j]), load3(q))),
              _mm_mul_ps(_mm_set1_ps(sc->r_w11[j]), load3(q + 3)));
          const __m128 Tz = load3(Tf + sc->r_iz[j]);
          const __m128 Td = load3(Tf + sc->r_id[j]);
          const __m128 Tt = load3(Tf + sc->r_it[j]);
          const __m128 E = _mm_add_ps(_mm_mul_ps(Tz, _mm_set1_ps(f.pool_E[face])),
                                      _mm_mul_ps(_mm_mul_ps(ledc, Td), _mm_set1_ps(EL[j])));
          const __m128 Lr = _mm_mul_ps(_mm_mul_ps(albedo, E), v255);
          __m128 B = binf;
          if (veil) B = _mm_add_ps(B, _mm_mul_ps(ledc, _mm_set1_ps(VE[j])));
          c = _mm_add_ps(B, _mm_mul_ps(_mm_sub_ps(Lr, B), Tt));
        }
        c = _mm_mul_ps(c, _mm_set1_ps(vig[j]));
        _mm_storeu_ps(out, _mm_min_ps(c, v255));
      }
      TracePoolRays(f, dxc, dyc, dzc, vig, sc->surface_px.data(), static_cast<int>(sc->surface_px.size()), bgr);
    }
#endif
    for (; j < n; ++j) {
      float* out = bgr + 3 * j;
      const int face = FA[j];
      __m128 c;
      if (face == 4) {
        const V3 cs = TracePool(f, V3(dxc[j], dyc[j], dzc[j]));
        c = _mm_setr_ps(cs.x, cs.y, cs.z, 0.f);
      } else {
        const int level = std::clamp(internal::FloorLog2(FP[j]), 0, tex.levels - 1);
        const internal::TextureLevel& Lv = tex.face[face].levels[level];
        const float fu = std::min(std::max(U[j] * Lv.inv_texel_m - 0.5f, 0.f), Lv.max_u);
        const float fv = std::min(std::max(VV[j] * Lv.inv_texel_m - 0.5f, 0.f), Lv.max_v);
        const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
        const float a = fu - iu, b = fv - iv;
        const float* p = &Lv.bgr[3 * (static_cast<std::size_t>(iv) * Lv.stride + iu)];
        const float* q = p + 3 * static_cast<std::size_t>(Lv.stride);
        const __m128 w00 = _mm_set1_ps((1 - a) * (1 - b)), w10 = _mm_set1_ps(a * (1 - b));
        const __m128 w01 = _mm_set1_ps((1 - a) * b), w11 = _mm_set1_ps(a * b);
        const __m128 albedo = _mm_add_ps(
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(w00, load3(p)), _mm_mul_ps(w10, load3(p + 3))),
                       _mm_mul_ps(w01, load3(q))),
            _mm_mul_ps(w11, load3(q + 3)));
        const __m128 Tz = trans(std::max(0.f, PZ[j]));
        const __m128 Td = trans(DI[j]);
        const __m128 Tt = trans(T[j]);
        const __m128 E = _mm_add_ps(_mm_mul_ps(Tz, _mm_set1_ps(f.pool_E[face])),
                                    _mm_mul_ps(_mm_mul_ps(ledc, Td), _mm_set1_ps(EL[j])));
        const __m128 Lr = _mm_mul_ps(_mm_mul_ps(albedo, E), v255);
        __m128 B = binf;
        if (veil) B = _mm_add_ps(B, _mm_mul_ps(ledc, _mm_set1_ps(VE[j])));
        c = _mm_add_ps(B, _mm_mul_ps(_mm_sub_ps(Lr, B), Tt));
      }
      c = _mm_mul_ps(c, _mm_set1_ps(vig[j]));
      _mm_storeu_ps(out, _mm_min_ps(c, v255));
    }
    return;
  }
#endif
  for (j = 0; j < n; ++j) {
    float* out = bgr + 3 * j;
    const int face = FA[j];
    V3 c;
    if (face == 4) {
      c = TracePool(f, V3(dxc[j], dyc[j], dzc[j]));
    } else {
      const int level = std::clamp(internal::FloorLog2(FP[j]), 0, tex.levels - 1);
      const V3 albedo = tex.face[face].Bilinear(U[j], VV[j], level);
      const V3& Tz = f.Trans(std::max(0.f, PZ[j]));
      const V3& Td = f.Trans(DI[j]);
      const V3& Tt = f.Trans(T[j]);
      const V3 E = Tz * f.pool_E[face] + f.led_col * Td * EL[j];
      const V3 Lr = albedo * E * 255.f;
      V3 B = f.binf;
      if (f.led_veil > 0.f) B += f.led_col * VE[j];
      c = B + (Lr - B) * Tt;
    }
    c = c * vig[j];
    out[0] = std::min(c.x, 255.f);
    out[1] = std::min(c.y, 255.f);
    out[2] = std::min(c.z, 255.f);
  }
}

SceneRenderer::Impl::Impl(const geometry::StereoRig& r, const world::World& wo,
                          const SceneRenderOptions& op)
    : rig(r), world(wo), o(op) {
  w = rig.width();
  h = rig.height();
  s = o.background_scale;
  lw = (w + s - 1) / s;
  lh = (h + s - 1) / s;
  tiles_x = (w + kTile - 1) / kTile;
  tiles_y = (h + kTile - 1) / kTile;
  tile_j0.assign(tiles_x + 1, lw);
  for (int j = lw - 1; j >= 0; --j) tile_j0[std::min(w - 1, s * j + (s - 1) / 2) / kTile] = j;
  for (int tx = tiles_x - 1; tx >= 0; --tx) tile_j0[tx] = std::min(tile_j0[tx], tile_j0[tx + 1]);
  STEREODOCK_CHECK(rig.camera(Side::kRight).width() == w && rig.camera(Side::kRight).height() == h);

  // Ray tables through the calibration (PixelRay inverts the distortion).
  for (int c = 0; c < 2; ++c) {
    const auto& cam = rig.camera(geometry::kSides[c]);
    const auto& K = cam.intrinsics();
    // Vignetting: 1 - v·ρ², ρ = distance from the principal point / to the farthest corner.
    const double rx = std::max(K.cx, w - 1 - K.cx), ry = std::max(K.cy, h - 1 - K.cy);
    const double inv_r2 = 1.0 / (rx * rx + ry * ry);
    auto entry = [&](double u, double v) {
      const Vec3 d = cam.PixelRay(Vec2(u, v));
      const double rho2 = ((u - K.cx) * (u - K.cx) + (v - K.cy) * (v - K.cy)) * inv_r2;
      return RayEntry{V3::From(d), static_cast<float>(1.0 - o.sensor.vignetting * rho2)};
    };
    rays[c].resize(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) rays[c][static_cast<std::size_t>(y) * w + x] = entry(x, y);
    ViewCone& vc = cone[c];
    vc.x0 = vc.y0 = 1e9;
    vc.x1 = vc.y1 = -1e9;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (y != 0 && y != h - 1 && x != 0 && x != w - 1) continue;
        const V3& d = rays[c][static_cast<std::size_t>(y) * w + x].d;
        vc.x0 = std::min(vc.x0, double(d.x / d.z));
        vc.x1 = std::max(vc.x1, double(d.x / d.z));
        vc.y0 = std::min(vc.y0, double(d.y / d.z));
        vc.y1 = std::max(vc.y1, double(d.y / d.z));
      }
    const double mx = 0.01 * (vc.x1 - vc.x0), my = 0.01 * (vc.y1 - vc.y0);
    vc.x0 -= mx;
    vc.x1 += mx;
    vc.y0 -= my;
    vc.y1 += my;
    low_rays[c].resize(static_cast<std::size_t>(lw) * lh);
    for (int i = 0; i < lh; ++i)
      for (int j = 0; j < lw; ++j)
        low_rays[c][static_cast<std::size_t>(i) * lw + j] =
            entry(s * j + 0.5 * (s - 1), s * i + 0.5 * (s - 1));
  }
  for (int c = 0; c < 2; ++c) {
    for (auto& a : low_soa[c]) a.resize(low_rays[c].size());
    for (std::size_t k = 0; k < low_rays[c].size(); ++k) {
      low_soa[c][0][k] = low_rays[c][k].d.x;
      low_soa[c][1][k] = low_rays[c][k].d.y;
      low_soa[c][2][k] = low_rays[c][k].d.z;
      low_soa[c][3][k] = low_rays[c][k].vig;
    }
  }
  fp_scale = static_cast<float>(s / rig.camera(Side::kLeft).intrinsics().fx);
  blocks_x = (w + kBlock - 1) / kBlock;
  blocks_y = (h + kBlock - 1) / kBlock;
  for (int c = 0; c < 2; ++c) {
    block_axis[c].resize(static_cast<std::size_t>(blocks_x) * blocks_y);
    block_spread[c].resize(block_axis[c].size());
    for (int by = 0; by < blocks_y; ++by)
      for (int bx = 0; bx < blocks_x; ++bx) {
        const int x0 = bx * kBlock, y0 = by * kBlock;
        const int x1 = std::min(w, x0 + kBlock), y1 = std::min(h, y0 + kBlock);
        Vec3 sum = Vec3::Zero();
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const V3& d = rays[c][static_cast<std::size_t>(y) * w + x].d;
            sum += Vec3(d.x, d.y, d.z);
          }
        const Vec3 a = sum.normalized();
        double spread = 0.0;
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const V3& d = rays[c][static_cast<std::size_t>(y) * w + x].d;
            spread = std::max(spread, (Vec3(d.x, d.y, d.z) - a).norm());
          }
        const std::size_t b = static_cast<std::size_t>(by) * blocks_x + bx;
        block_axis[c][b] = V3::From(a);
        block_spread[c][b] = static_cast<float>(spread * 1.01 + 1e-6);
      }
  }

  // Pixel <-> reduced grid (the mapping of bilinear resizing: x_src = (x + 0.5)/s - 0.5).
  auto axis = [&](int n, int ln, std::vector<int>* c, std::vector<float>* f, std::vector<int>* p0,
                  std::vector<int>* p1) {
    c->resize(n);
    f->resize(n);
    p0->assign(ln + 1, n);
    p1->assign(ln + 1, 0);
    for (int x = 0; x < n; ++x) {
      const double src = (x + 0.5) / s - 0.5;
      int j = static_cast<int>(std::floor(src));
      double wgt = src - j;
      if (j < 0) {
        j = -1;
        wgt = 1.0;  // left of the first sample: the first sample only
      } else if (j >= ln - 1) {
        j = ln - 1;
        wgt = 0.0;
      }
      (*c)[x] = j;
      (*f)[x] = static_cast<float>(wgt);
      (*p0)[j + 1] = std::min((*p0)[j + 1], x);
      (*p1)[j + 1] = std::max((*p1)[j + 1], x + 1);
    }
  };
  axis(w, lw, &cx, &fx, &cell_px0, &cell_px1);
  axis(h, lh, &cy, &fy, &cell_py0, &cell_py1);
  hx0.resize(w);
  hx1.resize(w);
  hw1.resize(w);
  for (int x = 0; x < w; ++x) {
    hx0[x] = 3 * std::clamp(cx[x], 0, lw - 1);
    hx1[x] = 3 * std::clamp(cx[x] + 1, 0, lw - 1);
    hw1[x] = static_cast<std::int16_t>(std::lround(fx[x] * 256.0f));
  }
  vr0.resize(h);
  vr1.resize(h);
  vw1.resize(h);
  for (int y = 0; y < h; ++y) {
    vr0[y] = std::clamp(cy[y], 0, lh - 1);
    vr1[y] = std::clamp(cy[y] + 1, 0, lh - 1);
    vw1[y] = static_cast<std::int16_t>(std::lround(fy[y] * 16.0f));
  }

  tex = internal::BuildPoolTextures(world.pool, o.look);
  {
    const int nrec = 6 * tex.levels;
    tex_off.assign(nrec, 0);
    tex_stride3.assign(nrec, 0);
    tex_inv.assign(nrec, 0.f);
    tex_maxu.assign(nrec, 0.f);
    tex_maxv.assign(nrec, 0.f);
    tex_flat.clear();
    for (int fc = 0; fc < 6; ++fc)
      for (int l = 0; l < tex.levels && l < static_cast<int>(tex.face[fc].levels.size()); ++l) {
        const internal::TextureLevel& L = tex.face[fc].levels[l];
        const int rc = fc * tex.levels + l;
        tex_off[rc] = static_cast<std::int32_t>(tex_flat.size());
        tex_stride3[rc] = 3 * L.stride;
        tex_inv[rc] = L.inv_texel_m;
        tex_maxu[rc] = L.max_u;
        tex_maxv[rc] = L.max_v;
        tex_flat.insert(tex_flat.end(), L.bgr.begin(), L.bgr.end());
      }
  }
  noise = internal::NoiseTexture(3 * w, h, o.sensor.noise_sigma, o.sensor.seed);
  BuildTransmittance(o.water.Attenuation(o.water.turbidity), &lut);

  const double half = o.light.led_half_angle_deg * M_PI / 180.0;
  beam_inv_se = static_cast<float>((1.0 - 1.0 / std::sqrt(2.0)) / (1.0 - std::cos(half)));
  shininess = static_cast<float>(o.light.shininess);

  // Station geometry in M (world.h): block with the hole, plate behind it and the post.
  const auto& st = world.station;
  block.lo = V3::From(Vec3(st.face_x_m, st.block_y_min_m, st.block_z_min_m));
  block.hi = V3::From(Vec3(st.back_x_m, st.block_y_max_m, st.block_z_max_m));
  block.albedo = ToV3(o.look.block_bgr);
  block.id0 = kIdBlock;
  double m = o.look.plate_margin_m;
  double py0 = std::min(st.block_y_min_m, -st.post_radius_m), py1 = std::max(st.block_y_max_m, st.post_radius_m);
  double pz0 = std::min(st.block_z_min_m, -st.post_radius_m), pz1 = std::max(st.block_z_max_m, st.post_radius_m);
  if (o.look.backing_plate) {
    for (const auto& sp : world.marker.spheres) {
      py0 = std::min(py0, sp.center_M.y() - sp.radius_m);
      py1 = std::max(py1, sp.center_M.y() + sp.radius_m);
      pz0 = std::min(pz0, sp.center_M.z() - sp.radius_m);
      pz1 = std::max(pz1, sp.center_M.z() + sp.radius_m);
    }
    m = o.look.backing_plate_margin_m;
  }
  plate.lo = V3::From(Vec3(st.back_x_m, py0 - m, pz0 - m));
  plate.hi = V3::From(Vec3(st.back_x_m + o.look.plate_thickness_m, py1 + m, pz1 + m));
  plate.albedo = ToV3(o.look.plate_bgr);
  plate.id0 = kIdPlate;
  hole_y = static_cast<float>(st.hole_y_m);
  hole_z = static_cast<float>(st.hole_z_m);
  hole_r = static_cast<float>(st.hole_radius_m);
  hole_depth = static_cast<float>(st.hole_depth_m);
  face_x = static_cast<float>(st.face_x_m);
  for (int i = 0; i < world.marker.size(); ++i) {
    const cv::Vec3d bgr = HsvToBgr(world.marker.spheres[i].hue_deg, o.look.sphere_saturation,
                                   o.look.sphere_value);
    sphere_albedo[i] = ToV3(bgr * (1.0 / 255.0));
  }
  shadows_on = o.shadows.enabled;
  if (shadows_on) marker_shadows = internal::MarkerShadows(world);
  sky_alpha_rad = o.shadows.sky_angular_radius_deg * M_PI / 180.0;
}

V3 SceneRenderer::Impl::Water(const CameraFrame& f, const V3& L, float t, const V3& d_C) const {
  V3 B = f.binf;
  if (f.led_veil > 0.f) {
    float beam = 0.f;
    for (int k = 0; k < f.n_leds; ++k) beam += Beam(d_C, f.led[k].axis_C);
    B += f.led_col * (f.led_veil * 0.5f * beam);
  }
  const V3& Tt = f.Trans(t);
  return B + (L - B) * Tt;
}

V3 SceneRenderer::Impl::ShadeC(const CameraFrame& f, const V3& d, float t, const V3& n,
                               const V3& albedo, float spec, float ao, bool hole_shadow) const {
  return ShadeLit<false>(f, d, t, n, albedo, spec, ao, hole_shadow, nullptr);
}

template <bool kShadows>
V3 SceneRenderer::Impl::ShadeLit(const CameraFrame& f, const V3& d, float t, const V3& n, const V3& albedo,
                                 float spec, float ao, bool hole_shadow, const LightVis* vis) const {
  const V3 p = d * t;
  const float depth = std::max(0.f, f.o_W.z + Dot(f.zrow, p));
  const V3& Tz = f.Trans(depth);
  const float g = static_cast<float>(o.light.ground_fraction);
  const float hemi = g + (1.f - g) * (0.5f + 0.5f * Dot(n, f.up_C));
  const float ns = std::max(0.f, Dot(n, f.sky_C));
  float e_sky_dir = f.sky * ns * (hole_shadow ? ao : 1.f);
  if constexpr (kShadows) e_sky_dir *= vis->sky;
  const float e_sky = f.ambient * hemi * ao + e_sky_dir;
  V3 E = Tz * e_sky;
  V3 S(0, 0, 0);
  if (spec > 0.f && ns > 0.f) {
    const V3 hv = Normalized(f.sky_C - d);
    const float nh = Dot(n, hv);
    if (nh > 0.f) {
      float sky_spec = spec * f.sky * Phong(nh);
      if constexpr (kShadows) sky_spec *= vis->sky;
      S += Tz * sky_spec;
    }
  }
  for (int k = 0; k < f.n_leds; ++k) {
    const Led& led = f.led[k];
    const V3 v = led.pos_C - p;
    const float d2 = Dot(v, v);
    const float dist = std::sqrt(d2);
    const V3 l = v * (1.0f / dist);
    const float ndl = Dot(n, l);
    if (ndl <= 0.f) continue;
    const float beam = Beam(-l, led.axis_C);
    if (beam <= 0.f) continue;
    if (hole_shadow) {
      // Inside the hole the LED is seen only through the entrance: does the segment to the
      // LED cross the face plane within the hole's radius? (in M)
      const V3 p_M = f.o_M + f.R_MC * p, led_M = f.o_M + f.R_MC * led.pos_C;
      const float a = (face_x - p_M.x) / (led_M.x - p_M.x);
      const float y = p_M.y + a * (led_M.y - p_M.y) - hole_y, z = p_M.z + a * (led_M.z - p_M.z) - hole_z;
      if (!(a > 0.f && a < 1.f) || y * y + z * z > hole_r * hole_r) continue;
    }
    float e_led = f.led_power * beam / d2;
    if constexpr (kShadows) e_led *= vis->led[k];
    const V3 Tl = f.Trans(dist) * e_led;
    E += f.led_col * Tl * ndl;
    if (spec > 0.f) {
      const V3 hv = Normalized(l - d);
      const float nh = Dot(n, hv);
      if (nh > 0.f) S += f.led_col * Tl * (spec * Phong(nh));
    }
  }
  const V3 L = (albedo * E + S) * 255.f;
  return Water(f, L, t, d);
}

V3 SceneRenderer::Impl::ShadeBoxShadowed(const CameraFrame& f, const V3& d_C, const BoxHit& b) const {
  if (b.in_hole) return ShadeC(f, d_C, b.t, b.n_C, b.albedo, 0.f, b.ao, b.in_hole);  // no shadows inside
  const LightVis vis = BoxLightVis(f, d_C * b.t, b.n_C);
  return ShadeLit<true>(f, d_C, b.t, b.n_C, b.albedo, 0.f, b.ao, b.in_hole, &vis);
}

LightVis SceneRenderer::Impl::BoxLightVis(const CameraFrame& f, const V3& p_C, const V3& n_C) const {
  LightVis v;
  const V3 q = f.o_M + f.R_MC * p_C;
  const Vec3 p_M(q.x, q.y, q.z);
  if (f.sky > 0.f && Dot(n_C, f.sky_C) > 0.f)
    v.sky = static_cast<float>(marker_shadows.Visibility(p_M, f.sky_M, sky_alpha_rad, HUGE_VAL));
  for (int k = 0; k < f.n_leds; ++k) {
    const Vec3 to = f.led_M[k] - p_M;
    const double dist = to.norm();
    if (!(dist > 0.0) || Dot(n_C, f.led[k].pos_C - p_C) <= 0.f) continue;
    v.led[k] = static_cast<float>(
        marker_shadows.Visibility(p_M, to / dist, std::atan(o.shadows.led_radius_m / dist), dist));
  }
  return v;
}

V3 SceneRenderer::Impl::ShadePoolFace(const CameraFrame& f, int face, const V3& p, float path,
                                      float cos_n) const {
  float u, v;
  internal::PoolFaceUv(world.pool, face, p, &u, &v);
  const float fp = path * fp_scale / std::max(cos_n, 0.05f);
  const int level = std::clamp(internal::FloorLog2(fp / tex.texel0_m), 0, tex.levels - 1);
  const V3 albedo = tex.face[face].Bilinear(u, v, level);
  const V3& Tz = f.Trans(std::max(0.f, p.z));
  V3 E = Tz * f.pool_E[face];
  const bool merged = f.n_leds == 2;
  for (int k = 0; k < (merged ? 1 : f.n_leds); ++k) {
    const Led& led = merged ? f.led_mid : f.led[k];
    const V3 vv = led.pos_W - p;
    const float d2 = Dot(vv, vv);
    const float dist = std::sqrt(d2);
    const V3 l = vv * (1.0f / dist);
    // Inward normal of the face: the component of l along it.
    float ndl;
    switch (face) {
      case 0: ndl = l.x; break;
      case 1: ndl = -l.x; break;
      case 2: ndl = l.y; break;
      case 3: ndl = -l.y; break;
      default: ndl = -l.z; break;  // floor (normal -z_W)
    }
    if (ndl <= 0.f) continue;
    const float beam = Beam(-l, led.axis_W);
    if (beam <= 0.f) continue;
    E += f.led_col * f.Trans(dist) * ((merged ? 2.f : 1.f) * f.led_power * beam * ndl / d2);
  }
  return albedo * E * 255.f;
}

namespace {

// Leaving the pool box from inside: t and face (box face numbering) of ray o + t d.
// `skip_top` ignores the surface (for rays reflected down from it).
float PoolExit(const V3& o, const V3& d, const V3& hi, float depth, bool skip_top, int* face) {
  constexpr float kEps = 1e-12f;
  const float tx = d.x > kEps ? (hi.x - o.x) / d.x : (d.x < -kEps ? (-hi.x - o.x) / d.x : kNoHit);
  const float ty = d.y > kEps ? (hi.y - o.y) / d.y : (d.y < -kEps ? (-hi.y - o.y) / d.y : kNoHit);
  float tz = d.z > kEps ? (depth - o.z) / d.z : (d.z < -kEps && !skip_top ? -o.z / d.z : kNoHit);
  if (!(tz > 0.f)) tz = kNoHit;
  float t = tx;
  int f = d.x > 0.f ? 1 : 0;
  if (ty < t) {
    t = ty;
    f = d.y > 0.f ? 3 : 2;
  }
  if (tz < t) {
    t = tz;
    f = d.z > 0.f ? 5 : 4;
  }
  *face = f;
  return std::max(t, 0.f);
}

}  // namespace

V3 SceneRenderer::Impl::TracePool(const CameraFrame& f, const V3& d_C) const {
  const V3 d = f.R_WC * d_C;
  const V3 hi(static_cast<float>(0.5 * world.pool.length_m), static_cast<float>(0.5 * world.pool.width_m), 0.f);
  const float depth = static_cast<float>(world.pool.depth_m);
  int face;
  const float t = PoolExit(f.o_W, d, hi, depth, false, &face);
  const V3 p = f.o_W + d * t;
  auto cos_face = [&](const V3& dir, int fc) {
    return std::abs(fc <= 1 ? dir.x : (fc <= 3 ? dir.y : dir.z));
  };
  V3 L;
  if (face != 4) {
    L = ShadePoolFace(f, face, p, t, cos_face(d, face));
  } else {
    // The surface from below: Snell's window (sky) inside the critical angle, total
    // internal reflection of the pool outside it; ripples tilt the normal.
    const float* rp = tex.ripple.Fetch(p.x, p.y);
    const V3 n = Normalized(V3(rp[0], rp[1], 1.f));  // towards the water (down is +z_W)
    const float ci = -Dot(d, n);  // cos of incidence
    const float s2t = kWaterIor * kWaterIor * std::max(0.f, 1.f - ci * ci);
    float R = 1.f;
    if (s2t < 1.f) {
      const float ct = std::sqrt(1.f - s2t);
      const float r0 = 0.02f;
      const float m = 1.f - ct;
      R = r0 + (1.f - r0) * m * m * m * m * m;
    }
    V3 rd = d + n * (2.f * ci);
    rd.z = std::max(rd.z, 0.02f);
    rd = Normalized(rd);
    int face2;
    const float t2 = PoolExit(p, rd, hi, depth, true, &face2);
    const V3 p2 = p + rd * t2;
    const V3 L2 = ShadePoolFace(f, face2, p2, t + t2, cos_face(rd, face2));
    const V3 refl = Water(f, L2, t2, d_C);  // along the reflected leg
    const V3 sky = V3(1.0f, 0.98f, 0.94f) * (f.sky_radiance * 255.f);
    L = (refl * R + sky * (1.f - R)) * rp[2];
  }
  return Water(f, L, t, d_C);
}

void SceneRenderer::Impl::TracePoolRays(const CameraFrame& f, const float* dxc, const float* dyc,
                                        const float* dzc, const float* vig, const int* idx, int n,
                                        float* bgr) const {
  auto put = [&](int j, const V3& cs) {  // PoolRow's vignetting and clamp, 3 floats
#if defined(__SSE2__)
    alignas(16) float c4[4];
    _mm_store_ps(c4, _mm_min_ps(_mm_mul_ps(_mm_setr_ps(cs.x, cs.y, cs.z, 0.f), _mm_set1_ps(vig[j])),
                                _mm_set1_ps(255.f)));
    std::copy(c4, c4 + 3, bgr + 3 * j);
#else
    const V3 c = cs * vig[j];
    bgr[3 * j] = std::min(c.x, 255.f), bgr[3 * j + 1] = std::min(c.y, 255.f), bgr[3 * j + 2] = std::min(c.z, 255.f);
#endif
  };
  int i0 = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  const SurfaceConsts k{&f,
                        V3(static_cast<float>(0.5 * world.pool.length_m), static_cast<float>(0.5 * world.pool.width_m), 0.f),
                        static_cast<float>(world.pool.depth_m), beam_inv_se};
  for (; n - i0 >= 2; i0 += 8) {  // batches of 8, the last of at least 2
    const int lanes = std::min(8, n - i0);
    SurfaceLanes s;
    for (int i = 0; i < 8; ++i) {
      const int j = idx[i0 + std::min(i, lanes - 1)];  // unused lanes: a copy of the last
      s.cx[i] = dxc[j], s.cy[i] = dyc[j], s.cz[i] = dzc[j];
    }
    SurfaceExitAvx2(k, &s);
    for (int i = 0; i < 8; ++i) {
      const float* rp = tex.ripple.Fetch(s.px[i], s.py[i]);
      s.r0[i] = rp[0], s.r1[i] = rp[1], s.r2[i] = rp[2];
    }
    SurfaceReflectAvx2(k, &s);
    for (int i = 0; i < 8; ++i) {
      // ShadePoolFace's texture read (not for lanes that TracePool redoes: their leg is
      // not a surface reflection and may be anything).
      if (s.face[i] != 4) {
        s.ab[i] = s.ag[i] = s.ar[i] = s.pool_e[i] = 0.f;
        continue;
      }
      const int face2 = s.face2[i];
      float u, v;
      internal::PoolFaceUv(world.pool, face2, V3(s.qx[i], s.qy[i], s.qz[i]), &u, &v);
      const float fp = s.path[i] * fp_scale / std::max(s.cosn[i], 0.05f);
      const int level = std::clamp(internal::FloorLog2(fp / tex.texel0_m), 0, tex.levels - 1);
      const V3 albedo = tex.face[face2].Bilinear(u, v, level);
      s.ab[i] = albedo.x, s.ag[i] = albedo.y, s.ar[i] = albedo.z;
      s.pool_e[i] = f.pool_E[face2];
    }
    SurfaceShadeAvx2(k, &s);
    for (int i = 0; i < lanes; ++i) {
      const int j = idx[i0 + i];
      // TracePool's own exit decides; a ray it sees leave elsewhere goes through it.
      put(j, s.face[i] == 4 ? V3(s.ob[i], s.og[i], s.orr[i]) : TracePool(f, V3(dxc[j], dyc[j], dzc[j])));
    }
  }
#endif
  for (int i = i0; i < n; ++i) put(idx[i], TracePool(f, V3(dxc[idx[i]], dyc[idx[i]], dzc[idx[i]])));
}

void SceneRenderer::Impl::TraceBoxes(const CameraFrame& f, const V3& d_C, unsigned bits,
                                     BoxHit* hit) const {
  const V3 d = f.R_MC * d_C;
  const V3 inv(1.f / d.x, 1.f / d.y, 1.f / d.z);
  if (bits & 1u) {
    int face = 0;
    const float t = internal::IntersectBox(f.o_M, inv, block.lo, block.hi, &face);
    if (t < hit->t) {
      const V3 q = f.o_M + d * t;
      const float qy = q.y - hole_y, qz = q.z - hole_z;
      if (face == 0 && qy * qy + qz * qz < hole_r * hole_r) {
        // Into the hole: its wall (ray leaving the cylinder) or its bottom.
        const float a = d.y * d.y + d.z * d.z;
        float tw = kNoHit;
        if (a > 1e-12f) {
          const float b = qy * d.y + qz * d.z, c = qy * qy + qz * qz - hole_r * hole_r;
          tw = (-b + std::sqrt(std::max(0.f, b * b - a * c))) / a;
        }
        const float tb = d.x > 1e-6f ? hole_depth / d.x : kNoHit;
        const float ts = std::min(tw, tb);
        const V3 p = q + d * ts;
        V3 n_M;
        if (tw < tb) n_M = V3(0.f, -(p.y - hole_y) / hole_r, -(p.z - hole_z) / hole_r);
        else n_M = V3(-1.f, 0.f, 0.f);
        const float inside = p.x - face_x;
        hit->t = t + ts;
        hit->n_C = f.R_CM * n_M;
        hit->albedo = ToV3(o.look.hole_bgr);
        hit->id = kIdHole;
        // Ambient reaches the inside only through the entrance.
        hit->ao = 0.6f * std::exp(-inside / hole_r);
        hit->in_hole = true;
      } else {
        hit->t = t;
        hit->n_C = f.R_CM * internal::BoxFaceNormal(face);
        hit->albedo = block.albedo;
        hit->id = static_cast<std::uint8_t>(kIdBlock + face);
        hit->ao = 1.f;
        hit->in_hole = false;
      }
    }
  }
  if (bits & 2u) {
    int face = 0;
    const float t = internal::IntersectBox(f.o_M, inv, plate.lo, plate.hi, &face);
    if (t < hit->t) {
      hit->t = t;
      hit->n_C = f.R_CM * internal::BoxFaceNormal(face);
      hit->albedo = plate.albedo;
      hit->id = static_cast<std::uint8_t>(kIdPlate + face);
      hit->ao = 1.f;
      hit->in_hole = false;
    }
  }
}

V3 SceneRenderer::Impl::ShadeSmall(const CameraFrame& f, const V3& d, float t, int k, float s) const {
  const SmallObject& ob = f.small[k];
  const V3 p = d * t;
  V3 n = ob.kind == SmallObject::Kind::kSphere ? (p - ob.c) * (1.0f / ob.r)
                                               : internal::CylinderNormal(p, ob.cyl, s);
  if (Dot(n, d) > 0.f) n = -n;  // inside of an open cylinder end
  return ShadeC(f, d, t, n, ob.albedo, ob.spec, 1.f, false);
}

RayEntry SceneRenderer::Impl::RayAt(int cam, float u, float v) const {
  const float uc = std::clamp(u, 0.f, static_cast<float>(w - 1));
  const float vc = std::clamp(v, 0.f, static_cast<float>(h - 1));
  const int x0 = std::min(static_cast<int>(uc), w - 2), y0 = std::min(static_cast<int>(vc), h - 2);
  const float a = uc - x0, b = vc - y0;
  const RayEntry* r = &rays[cam][static_cast<std::size_t>(y0) * w + x0];
  auto lerp = [](const RayEntry& p, const RayEntry& q, float t) {
    return RayEntry{p.d + (q.d - p.d) * t, p.vig + (q.vig - p.vig) * t};
  };
  const RayEntry top = lerp(r[0], r[1], a), bot = lerp(r[w], r[w + 1], a);
  RayEntry e = lerp(top, bot, b);
  e.d = Normalized(e.d);
  return e;
}

V3 SceneRenderer::Impl::BackgroundAt(const Scratch& sc, float u, float v) const {
  const float su = std::clamp((u + 0.5f) / s - 0.5f, 0.f, static_cast<float>(lw - 1));
  const float sv = std::clamp((v + 0.5f) / s - 0.5f, 0.f, static_cast<float>(lh - 1));
  const int j0 = std::min(static_cast<int>(su), std::max(0, lw - 2));
  const int i0 = std::min(static_cast<int>(sv), std::max(0, lh - 2));
  const int j1 = std::min(j0 + 1, lw - 1), i1 = std::min(i0 + 1, lh - 1);
  const float a = su - j0, b = sv - i0;
  auto at = [&](int i, int j) {
    const float* p = &sc.low[3 * (static_cast<std::size_t>(i) * lw + j)];
    return V3(p[0], p[1], p[2]);
  };
  const V3 top = at(i0, j0) + (at(i0, j1) - at(i0, j0)) * a;
  const V3 bot = at(i1, j0) + (at(i1, j1) - at(i1, j0)) * a;
  return top + (bot - top) * b;
}

// ---------------------------------------------------------------------------------------
// Per-frame setup
// ---------------------------------------------------------------------------------------

namespace {

// Culling rectangles of objects (conservative).
cv::Rect Clip(double x0, double y0, double x1, double y1, int w, int h) {
  x0 = std::max(-1.0, x0);
  y0 = std::max(-1.0, y0);
  x1 = std::min(w + 1.0, x1);
  y1 = std::min(h + 1.0, y1);
  if (!(x1 > x0 && y1 > y0)) return {};
  const cv::Rect r(cv::Point(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0))),
                   cv::Point(static_cast<int>(std::ceil(x1)) + 1, static_cast<int>(std::ceil(y1)) + 1));
  return r & cv::Rect(0, 0, w, h);
}

// Rectangle of the convex hull of `n` points (camera frame): empty when outside the view
// cone, the whole image when it reaches the camera plane, else the distorted image of its
// normalized-plane bounding box (which contains the projection of a convex set).
cv::Rect HullRect(const geometry::PinholeCamera& cam, const ViewCone& vc, const Vec3* pts, int n) {
  const cv::Rect image(0, 0, cam.width(), cam.height());
  bool out_l = true, out_r = true, out_t = true, out_b = true, behind = true, near = false;
  double nx0 = 1e9, nx1 = -1e9, ny0 = 1e9, ny1 = -1e9;
  for (int k = 0; k < n; ++k) {
    const Vec3& p = pts[k];
    out_l &= p.x() < vc.x0 * p.z();
    out_r &= p.x() > vc.x1 * p.z();
    out_t &= p.y() < vc.y0 * p.z();
    out_b &= p.y() > vc.y1 * p.z();
    behind &= p.z() <= 0.0;
    near |= p.z() <= kNear;
    if (p.z() > 0.0) {
      nx0 = std::min(nx0, p.x() / p.z());
      nx1 = std::max(nx1, p.x() / p.z());
      ny0 = std::min(ny0, p.y() / p.z());
      ny1 = std::max(ny1, p.y() / p.z());
    }
  }
  if (out_l || out_r || out_t || out_b || behind) return {};
  if (near) return image;
  const double mx = 0.02 * (vc.x1 - vc.x0), my = 0.02 * (vc.y1 - vc.y0);
  nx0 = std::max(nx0, vc.x0 - mx);
  nx1 = std::min(nx1, vc.x1 + mx);
  ny0 = std::max(ny0, vc.y0 - my);
  ny1 = std::min(ny1, vc.y1 + my);
  if (!(nx1 >= nx0 && ny1 >= ny0)) return {};
  // Distortion bends the rectangle's edges: sample them (densely only for large ones).
  const int steps = (nx1 - nx0) + (ny1 - ny0) > 0.2 ? 8 : 2;
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (int k = 0; k <= steps; ++k) {
    const double a = k / double(steps);
    for (const Vec2& q : {Vec2(nx0 + a * (nx1 - nx0), ny0), Vec2(nx0 + a * (nx1 - nx0), ny1),
                          Vec2(nx0, ny0 + a * (ny1 - ny0)), Vec2(nx1, ny0 + a * (ny1 - ny0))}) {
      const Vec2 px = cam.NormalizedToPixel(q);
      x0 = std::min(x0, px.x());
      x1 = std::max(x1, px.x());
      y0 = std::min(y0, px.y());
      y1 = std::max(y1, px.y());
    }
  }
  return Clip(x0 - 2.0, y0 - 2.0, x1 + 2.0, y1 + 2.0, cam.width(), cam.height());
}

// Rectangle of the axis-aligned box [lo, hi] (camera frame).
cv::Rect AabbRect(const geometry::PinholeCamera& cam, const ViewCone& vc, const Vec3& lo, const Vec3& hi) {
  Vec3 c[8];
  for (int k = 0; k < 8; ++k)
    c[k] = Vec3((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
  return HullRect(cam, vc, c, 8);
}

// Rectangle of a sphere (camera frame): its exact silhouette when wholly in front.
cv::Rect SphereRect(const geometry::PinholeCamera& cam, const ViewCone& vc, const Vec3& c_C, double r) {
  const Vec3 rr(r, r, r);
  if (c_C.z() <= r + kNear) return AabbRect(cam, vc, c_C - rr, c_C + rr);
  if (AabbRect(cam, vc, c_C - rr, c_C + rr).area() <= 0) return {};
  const auto e = geometry::SphereSilhouette(c_C, r);
  if (!e) return AabbRect(cam, vc, c_C - rr, c_C + rr);
  const auto poly = geometry::SilhouettePolyline(cam, *e, 1.0, 24);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Vec2& p : poly) {
    if (!p.allFinite()) return AabbRect(cam, vc, c_C - rr, c_C + rr);
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  const double m = 2.0 + 0.02 * std::max(x1 - x0, y1 - y0);
  return Clip(x0 - m, y0 - m, x1 + m, y1 + m, cam.width(), cam.height());
}

// Rectangles of a capsule (axis a-b, radius r): one per piece of the axis (8 pieces), each
// bounding the piece's axis-aligned box, appended as (index, rectangle).
void CapsuleRects(const geometry::PinholeCamera& cam, const ViewCone& vc, const Vec3& a,
                  const Vec3& b, double r, int index, std::vector<std::pair<int, cv::Rect>>* out) {
  constexpr int kPieces = 8;
  const Vec3 rr(r, r, r);
  for (int k = 0; k < kPieces; ++k) {
    const Vec3 p = a + (b - a) * (k / double(kPieces)), q = a + (b - a) * ((k + 1) / double(kPieces));
    const cv::Rect pr = AabbRect(cam, vc, p.cwiseMin(q) - rr, p.cwiseMax(q) + rr);
    if (pr.area() > 0) out->emplace_back(index, pr);
  }
}

// Rectangle of a box given in M: its 8 corners when wholly in front of the camera; else in
// 4 x 4 x 4 parts, so that a box reaching past the camera plane still gets a useful bound.
cv::Rect BoxRect(const geometry::PinholeCamera& cam, const ViewCone& vc, const Isometry3& C_T_M,
                 const V3& lo, const V3& hi) {
  const Vec3 L(lo.x, lo.y, lo.z), H(hi.x, hi.y, hi.z);
  auto corners = [&](const Vec3& a, const Vec3& b, Vec3* c) {
    double zmin = 1e9;
    for (int k = 0; k < 8; ++k) {
      c[k] = C_T_M * Vec3((k & 1) ? b.x() : a.x(), (k & 2) ? b.y() : a.y(), (k & 4) ? b.z() : a.z());
      zmin = std::min(zmin, c[k].z());
    }
    return zmin;
  };
  Vec3 c[8];
  if (corners(L, H, c) > kNear) return HullRect(cam, vc, c, 8);
  cv::Rect out;
  constexpr int kParts = 4;
  for (int i = 0; i < kParts; ++i)
    for (int j = 0; j < kParts; ++j)
      for (int k = 0; k < kParts; ++k) {
        const Vec3 a = L + (H - L).cwiseProduct(Vec3(i, j, k) / kParts);
        const Vec3 b = L + (H - L).cwiseProduct(Vec3(i + 1, j + 1, k + 1) / kParts);
        corners(a, b, c);
        const cv::Rect pr = HullRect(cam, vc, c, 8);
        if (pr.area() > 0) out = out.area() > 0 ? (out | pr) : pr;
      }
  return out;
}

}  // namespace

void SceneRenderer::Impl::BuildFrame(int cam, const Isometry3& W_T_H, const FrameEffects& fe,
                                     const V3* T, CameraFrame* f) const {
  const Side side = geometry::kSides[cam];
  const auto& camera = rig.camera(side);
  const Isometry3 W_T_C = W_T_H * rig.H_T_C(side);
  const Isometry3 C_T_W = W_T_C.inverse();
  const Isometry3 C_T_H = rig.C_T_H(side);
  const Isometry3 C_T_M = C_T_W * world.station.W_T_M;
  const Isometry3 M_T_C = C_T_M.inverse();
  f->cam = cam;
  f->R_WC = M3::From(W_T_C.linear());
  f->R_CW = f->R_WC.Transposed();
  f->o_W = V3::From(W_T_C.translation());
  f->R_MC = M3::From(M_T_C.linear());
  f->R_CM = f->R_MC.Transposed();
  f->o_M = V3::From(M_T_C.translation());
  f->up_W = V3(0.f, 0.f, -1.f);
  f->sky_W = V3::From(o.light.sky_dir_W.normalized());
  f->up_C = f->R_CW * f->up_W;
  f->sky_C = f->R_CW * f->sky_W;
  f->zrow = f->R_WC.r2;
  f->T = T;
  f->T_last = static_cast<int>(kLutMax / kLutStep);

  const double gain = o.light.gain * fe.light_gain;
  const float g = static_cast<float>(gain);
  f->ambient = static_cast<float>(o.light.ambient) * g;
  f->sky = static_cast<float>(o.light.sky) * g;
  f->sky_radiance = static_cast<float>(o.light.sky_radiance) * g;
  f->led_power = static_cast<float>(o.light.led_power) * g;
  f->led_col = ToV3(o.light.led_bgr);
  const double turbidity = fe.turbidity ? std::clamp(*fe.turbidity, 0.0, 1.0) : o.water.turbidity;
  f->binf = ToV3(o.water.Backscatter(turbidity) * gain);
  f->n_leds = 0;
  if (o.light.leds_on && o.light.led_power > 0.0) {
    const Vec3 axis_H = o.light.led_axis_H.normalized();
    for (const Vec3& p_H : {world.vehicle.led_left_H, world.vehicle.led_right_H}) {
      Led& l = f->led[f->n_leds++];
      l.pos_C = V3::From(C_T_H * p_H);
      l.axis_C = V3::From(C_T_H.linear() * axis_H);
      l.pos_W = V3::From(W_T_H * p_H);
      l.axis_W = V3::From(W_T_H.linear() * axis_H);
    }
  }
  if (f->n_leds == 2) {
    f->led_mid.pos_W = (f->led[0].pos_W + f->led[1].pos_W) * 0.5f;
    f->led_mid.axis_W = Normalized(f->led[0].axis_W + f->led[1].axis_W);
  }
  f->led_veil = f->n_leds > 0 ? static_cast<float>(o.water.led_backscatter_dn * turbidity * gain) : 0.f;
  if (shadows_on) {
    const Isometry3 M_T_W = world.station.W_T_M.inverse();
    f->sky_M = M_T_W.linear() * o.light.sky_dir_W.normalized();
    const Vec3 leds_H[2] = {world.vehicle.led_left_H, world.vehicle.led_right_H};
    for (int k = 0; k < f->n_leds; ++k) f->led_M[k] = M_T_W * (W_T_H * leds_H[k]);
  }

  // Static irradiance of the pool faces (inward normals), before the depth dimming.
  const V3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const float gf = static_cast<float>(o.light.ground_fraction);
  for (int k = 0; k < 6; ++k) {
    const float hemi = gf + (1.f - gf) * (0.5f + 0.5f * Dot(normals[k], f->up_W));
    f->pool_E[k] = f->ambient * hemi + f->sky * std::max(0.f, Dot(normals[k], f->sky_W));
  }
  // What a bubble reflects: the bright surface above, the lit floor below, water aside.
  const float a_tile = static_cast<float>((o.look.tile_bgr[0] + o.look.tile_bgr[1] + o.look.tile_bgr[2]) / 3.0);
  f->env_up = V3(1.0f, 0.98f, 0.94f) * (std::min(f->sky_radiance, 1.2f) * 255.f * 0.8f);
  f->env_down = (T[static_cast<int>(0.75f / kLutStep)] * (f->pool_E[5] * a_tile * 255.f));
  f->env_side = (f->binf + f->env_up) * 0.5f;

  // Small objects.
  f->small.clear();
  f->small_rect.clear();
  const float spec = static_cast<float>(o.light.specular);
  auto add_sphere = [&](const Vec3& c_C, double r, std::uint8_t id, const V3& albedo, float sp) {
    const cv::Rect rect = SphereRect(camera, cone[cam], c_C, r);
    if (rect.area() <= 0 || static_cast<int>(f->small.size()) >= kMaxSmall) return;
    SmallObject ob;
    ob.kind = SmallObject::Kind::kSphere;
    ob.id = id;
    ob.albedo = albedo;
    ob.spec = sp;
    ob.c = V3::From(c_C);
    ob.r = static_cast<float>(r);
    ob.c2mr2 = static_cast<float>(c_C.squaredNorm() - r * r);
    ob.kappa = static_cast<float>(camera.intrinsics().fx / std::sqrt(std::max(1e-12, c_C.squaredNorm() - r * r)));
    ob.c2 = static_cast<float>(c_C.squaredNorm());
    ob.reach2 = (ob.r + 1.5f / ob.kappa) * (ob.r + 1.5f / ob.kappa);
    ob.cull_r = std::sqrt(ob.reach2) * 1.01f + 1e-5f;
    ob.cull_far = std::sqrt(ob.c2);
    f->small_rect.emplace_back(static_cast<int>(f->small.size()), rect);
    f->small.push_back(ob);
  };
  auto add_cylinder = [&](const Vec3& a_C, const Vec3& b_C, double r, std::uint8_t id,
                          const V3& albedo, float sp) {
    if ((b_C - a_C).norm() < 1e-9 || static_cast<int>(f->small.size()) >= kMaxSmall) return;
    const int index = static_cast<int>(f->small.size());
    const std::size_t before = f->small_rect.size();
    CapsuleRects(camera, cone[cam], a_C, b_C, r, index, &f->small_rect);
    if (f->small_rect.size() == before) return;
    SmallObject ob;
    ob.kind = SmallObject::Kind::kCylinder;
    ob.id = id;
    ob.albedo = albedo;
    ob.spec = sp;
    ob.cyl = Cylinder::Make(V3::From(a_C), V3::From(b_C), static_cast<float>(r));
    ob.cull_far = static_cast<float>(std::max(a_C.norm(), b_C.norm())) * 1.001f;
    ob.cull_r = ob.cyl.r + ob.cull_far * 1.05f / static_cast<float>(camera.intrinsics().fx) + 1e-5f;
    f->small.push_back(ob);
  };
  const auto& st = world.station;
  const V3 metal = ToV3(o.look.metal_bgr);
  const float metal_spec = spec * static_cast<float>(o.look.metal_gloss);
  for (int i = 0; i < world.marker.size(); ++i) {
    const auto& sp = world.marker.spheres[i];
    add_sphere(C_T_M * sp.center_M, sp.radius_m, static_cast<std::uint8_t>(kIdSphere + i),
               sphere_albedo[i], spec);
    add_cylinder(C_T_M * Vec3::Zero(), C_T_M * sp.center_M, st.arm_radius_m, kIdMetal, metal, metal_spec);
  }
  add_sphere(C_T_M * Vec3::Zero(), st.post_radius_m, kIdMetal, metal, metal_spec);  // hub
  add_cylinder(C_T_M * Vec3::Zero(), C_T_M * Vec3(st.back_x_m, 0, 0), st.post_radius_m, kIdMetal, metal,
               metal_spec);
  {
    // Stand: from under the plate straight down (z_W) to the floor.
    const Vec3 top_M(st.back_x_m + 0.5 * o.look.plate_thickness_m, 0.5 * (plate.lo.y + plate.hi.y), plate.hi.z);
    const Vec3 top_W = world.station.W_T_M * top_M;
    const Vec3 bottom_W(top_W.x(), top_W.y(), world.pool.depth_m);
    if (bottom_W.z() > top_W.z())
      add_cylinder(C_T_W * top_W, C_T_W * bottom_W, o.look.stand_radius_m, kIdStand,
                   ToV3(o.look.stand_bgr), 0.f);
  }
  const V3 rod = ToV3(o.look.rod_bgr);
  add_cylinder(C_T_H * world.vehicle.rod_base_H, C_T_H * world.vehicle.rod_tip_H,
               world.vehicle.rod_radius_m, kIdRod, rod, 2.f * spec);
  add_sphere(C_T_H * world.vehicle.rod_tip_H, world.vehicle.rod_radius_m, kIdRod, rod, 2.f * spec);
  for (int k = 0; k < static_cast<int>(fe.occluders.size()); ++k) {
    const Occluder& oc = fe.occluders[k];
    add_sphere(C_T_W * oc.center_W, oc.radius_m, static_cast<std::uint8_t>(kIdOccluder + k),
               ToV3(oc.bgr), 0.f);
  }

  // Which boxes can be in front of each small object: compare the object's farthest point
  // with each box's nearest point (distance from the camera centre).
  auto box_min_dist = [&](const BoxM& b) {
    const V3 q(std::clamp(f->o_M.x, b.lo.x, b.hi.x), std::clamp(f->o_M.y, b.lo.y, b.hi.y),
               std::clamp(f->o_M.z, b.lo.z, b.hi.z));
    const V3 v = q - f->o_M;
    return std::sqrt(Dot(v, v));
  };
  const float block_near = box_min_dist(block), plate_near = box_min_dist(plate);
  for (SmallObject& ob : f->small) {
    float far_m;
    if (ob.kind == SmallObject::Kind::kSphere) {
      far_m = std::sqrt(Dot(ob.c, ob.c)) + ob.r;
    } else {
      const V3 tip = ob.cyl.b + ob.cyl.u * ob.cyl.len;
      far_m = std::max(std::sqrt(Dot(ob.cyl.b, ob.cyl.b)), std::sqrt(Dot(tip, tip))) + ob.cyl.r;
    }
    ob.occluders = (block_near < far_m ? 1u : 0u) | (plate_near < far_m ? 2u : 0u);
  }

  // Culling tiles.
  f->tile_small.assign(static_cast<std::size_t>(tiles_x) * tiles_y, 0);
  f->tile_big.assign(static_cast<std::size_t>(tiles_x) * tiles_y, 0);
  auto mark = [&](const cv::Rect& r, auto&& fn) {
    if (r.area() <= 0) return;
    for (int ty = r.y / kTile; ty <= (r.y + r.height - 1) / kTile; ++ty)
      for (int tx = r.x / kTile; tx <= (r.x + r.width - 1) / kTile; ++tx) fn(ty * tiles_x + tx);
  };
  for (const auto& kr : f->small_rect)
    mark(kr.second, [&](int t) { f->tile_small[t] |= (std::uint64_t{1} << kr.first); });
  f->row_small.assign(h, 0);
  f->col_small.assign(w, 0);
  for (const auto& kr : f->small_rect) {
    const std::uint64_t bit = std::uint64_t{1} << kr.first;
    const cv::Rect& r = kr.second;
    for (int y = r.y; y < r.y + r.height; ++y) f->row_small[y] |= bit;
    for (int x = r.x; x < r.x + r.width; ++x) f->col_small[x] |= bit;
  }
  mark(BoxRect(camera, cone[cam], C_T_M, block.lo, block.hi), [&](int t) { f->tile_big[t] |= 1; });
  mark(BoxRect(camera, cone[cam], C_T_M, plate.lo, plate.hi), [&](int t) { f->tile_big[t] |= 2; });
}

// ---------------------------------------------------------------------------------------
// Rendering one camera
// ---------------------------------------------------------------------------------------

void SceneRenderer::Impl::RenderCamera(int cam, const CameraFrame& f, const FrameEffects& fe,
                                       Scratch* sc, cv::Mat* out, RenderStats* st) const {
  const bool use_avx2 = HasAvx2() && !force_sse2;
#if defined(__x86_64__) && defined(__GNUC__)
  const ShadeConsts shade_k{&f, static_cast<float>(o.light.ground_fraction), beam_inv_se, shininess};
#endif
  const internal::NoiseTexture::Offsets noff = noise.For(fe.noise_seed, cam);
  const bool noisy = noise.enabled();
  sc->noise_rows.resize(h);
  for (int y = 0; y < h; ++y) sc->noise_rows[y] = noisy ? noise.Row(noff, y) : nullptr;
  auto noise_row = [&](int y) -> const std::int8_t* { return sc->noise_rows[y]; };

  // 1. Reduced background pass: pool, block, plate.
  sc->low.resize(3 * static_cast<std::size_t>(lw) * lh + 1);  // + 1: PoolRow's 4-wide stores
  sc->low_id.resize(static_cast<std::size_t>(lw) * lh);
  const RayEntry* lr = low_rays[cam].data();
  // Box samples outside the hole are shaded 8 at a time with AVX2 (ShadeAvx2: ShadeC's
  // operations, spec 0 and ao 1 as for every box face, so the same values).
  SmallLanes boxes;
  int nbox = 0;
  std::size_t box_k[8];
  float box_vig[8];
  auto flush_boxes = [&] {
#if defined(__x86_64__) && defined(__GNUC__)
    if (nbox == 0) return;
    for (int i = nbox; i < 8; ++i) boxes.CopyShadeInputs(i, 0);
    ShadeAvx2(shade_k, &boxes);
    for (int i = 0; i < nbox; ++i) {
      const V3 c = V3(boxes.cb[i], boxes.cg[i], boxes.cr[i]) * box_vig[i];
      float* p = &sc->low[3 * box_k[i]];
      p[0] = std::min(c.x, 255.f);
      p[1] = std::min(c.y, 255.f);
      p[2] = std::min(c.z, 255.f);
    }
    nbox = 0;
#endif
  };
  for (int i = 0; i < lh; ++i) {
    const std::size_t k0 = static_cast<std::size_t>(i) * lw;
    PoolRow(f, &low_soa[cam][0][k0], &low_soa[cam][1][k0], &low_soa[cam][2][k0], &low_soa[cam][3][k0], lw, sc,
            &sc->low[3 * k0]);
    std::fill(&sc->low_id[k0], &sc->low_id[k0] + lw, std::uint8_t{kIdPool});
    // Samples in tiles with boxes: the block and plate in front of the pool.
    const int ys = std::min(h - 1, s * i + (s - 1) / 2);
    const std::uint8_t* tb = &f.tile_big[static_cast<std::size_t>(ys / kTile) * tiles_x];
    for (int tx = 0; tx < tiles_x; ++tx) {
      const unsigned bits = tb[tx];
      if (!bits) continue;
      for (int j = tile_j0[tx]; j < tile_j0[tx + 1]; ++j) {
        const std::size_t k = k0 + j;
        const RayEntry& r = lr[k];
        BoxHit bh;
        TraceBoxes(f, r.d, bits, &bh);
        if (!(bh.t < kNoHit)) continue;
        sc->low_id[k] = bh.id;
        if (use_avx2 && !bh.in_hole && !shadows_on) {
          boxes.dx[nbox] = r.d.x, boxes.dy[nbox] = r.d.y, boxes.dz[nbox] = r.d.z, boxes.t[nbox] = bh.t;
          boxes.nx[nbox] = bh.n_C.x, boxes.ny[nbox] = bh.n_C.y, boxes.nz[nbox] = bh.n_C.z;
          boxes.ab[nbox] = bh.albedo.x, boxes.ag[nbox] = bh.albedo.y, boxes.ar[nbox] = bh.albedo.z;
          boxes.spec[nbox] = 0.f;
          box_k[nbox] = k;
          box_vig[nbox] = r.vig;
          if (++nbox == 8) flush_boxes();
          continue;
        }
        V3 c = ShadeBox(f, r.d, bh) * r.vig;
        float* p = &sc->low[3 * k];
        p[0] = std::min(c.x, 255.f);
        p[1] = std::min(c.y, 255.f);
        p[2] = std::min(c.z, 255.f);
      }
    }
  }
  flush_boxes();
  if (st) st->background_samples += static_cast<long>(lw) * lh;

  // 2. Cells whose samples disagree on the object: ray-cast at full resolution.
  const int ew = lw + 1, eh = lh + 1;
  sc->cell.assign(static_cast<std::size_t>(ew) * eh, 0);
  auto lid = [&](int i, int j) {
    return sc->low_id[static_cast<std::size_t>(std::clamp(i, 0, lh - 1)) * lw + std::clamp(j, 0, lw - 1)];
  };
  {
    // Extended id grid (replicated border): extended cell (ci, cj) spans ids (ci..ci+1, cj..cj+1).
    const int xw = lw + 2;
    sc->ext_id.resize(static_cast<std::size_t>(xw) * (lh + 2));
    for (int i = -1; i <= lh; ++i) {
      std::uint8_t* row = &sc->ext_id[static_cast<std::size_t>(i + 1) * xw];
      const std::uint8_t* src = &sc->low_id[static_cast<std::size_t>(std::clamp(i, 0, lh - 1)) * lw];
      row[0] = src[0];
      std::copy(src, src + lw, row + 1);
      row[lw + 1] = src[lw - 1];
    }
    for (int ci = 0; ci < eh; ++ci) {
      const std::uint8_t* r0 = &sc->ext_id[static_cast<std::size_t>(ci) * xw];
      const std::uint8_t* r1 = r0 + xw;
      std::uint8_t* cell = &sc->cell[static_cast<std::size_t>(ci) * ew];
      for (int cj = 0; cj < ew; ++cj) {
        const std::uint8_t a = r0[cj];
        cell[cj] = static_cast<std::uint8_t>((r0[cj + 1] != a) | (r1[cj] != a) | (r1[cj + 1] != a));
      }
    }
  }
  // 3. Interpolate to full size: horizontally at the reduced rows (DN × 4, int16), then
  // vertically with the noise fused in (saturating to 8 bit).
  const int rowb = 3 * w;
  sc->hrows.resize(static_cast<std::size_t>(lh) * rowb);
  for (int i = 0; i < lh; ++i) {
    const float* src = &sc->low[3 * static_cast<std::size_t>(i) * lw];
    std::int16_t* dst = &sc->hrows[static_cast<std::size_t>(i) * rowb];
    int x = 0;
#if defined(__SSE2__)
    if (s == 4) {
      // Pixels 4j+2 .. 4j+9 lie between samples j, j+1, j+2 with weights 1/8, 3/8, 5/8,
      // 7/8: 24 values from 4 loads and shuffles per two intervals.
      for (; x < 2; ++x)
        for (int c = 0; c < 3; ++c) dst[3 * x + c] = static_cast<std::int16_t>(4.0f * src[c] + 0.5f);
      const __m128 k4 = _mm_set1_ps(4.0f / 8.0f);
      const __m128 wa0 = _mm_mul_ps(_mm_setr_ps(7, 7, 7, 5), k4), wb0 = _mm_mul_ps(_mm_setr_ps(1, 1, 1, 3), k4);
      const __m128 wa1 = _mm_mul_ps(_mm_setr_ps(5, 5, 3, 3), k4), wb1 = _mm_mul_ps(_mm_setr_ps(3, 3, 5, 5), k4);
      const __m128 wa2 = _mm_mul_ps(_mm_setr_ps(3, 1, 1, 1), k4), wb2 = _mm_mul_ps(_mm_setr_ps(5, 7, 7, 7), k4);
      auto interval = [&](const float* v, __m128i* o0, __m128i* o1, __m128i* o2) {
        const __m128 a = _mm_loadu_ps(v), b = _mm_loadu_ps(v + 3);
        const __m128 r0 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(0, 2, 1, 0)), wa0),
                                     _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(0, 2, 1, 0)), wb0));
        const __m128 r1 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 0, 2, 1)), wa1),
                                     _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(1, 0, 2, 1)), wb1));
        const __m128 r2 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 1, 0, 2)), wa2),
                                     _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(2, 1, 0, 2)), wb2));
        *o0 = _mm_cvtps_epi32(r0);
        *o1 = _mm_cvtps_epi32(r1);
        *o2 = _mm_cvtps_epi32(r2);
      };
      // Loads read 4 floats at 3j + 3: the last interval with a full load is j = lw - 3.
      int j = 0;
      for (; j + 2 <= lw - 2; j += 2) {
        __m128i p[6];
        interval(src + 3 * j, &p[0], &p[1], &p[2]);
        interval(src + 3 * j + 3, &p[3], &p[4], &p[5]);
        std::int16_t* o = dst + 3 * (4 * j + 2);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o), _mm_packs_epi32(p[0], p[1]));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 8), _mm_packs_epi32(p[2], p[3]));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 16), _mm_packs_epi32(p[4], p[5]));
      }
      x = 4 * j + 2;
    }
#endif
    for (; x < w; ++x) {
      const float* a = src + hx0[x];
      const float* b = src + hx1[x];
      const float t = hw1[x] * (1.0f / 256.0f);
      for (int c = 0; c < 3; ++c)
        dst[3 * x + c] = static_cast<std::int16_t>(4.0f * (a[c] + (b[c] - a[c]) * t) + 0.5f);
    }
  }
  out->create(h, w, CV_8UC3);
  static const std::int8_t kZeros[4096 * 3] = {};
  for (int y = 0; y < h; ++y) {
    const std::int16_t* h0 = &sc->hrows[static_cast<std::size_t>(vr0[y]) * rowb];
    const std::int16_t* h1 = &sc->hrows[static_cast<std::size_t>(vr1[y]) * rowb];
    const std::int16_t w1 = vw1[y], w0 = static_cast<std::int16_t>(16 - w1);
    const std::int8_t* nz = noisy ? noise_row(y) : kZeros;
    std::uint8_t* dst = out->ptr<std::uint8_t>(y);
    const int b = VerticalRow(use_avx2, h0, h1, w0, w1, nz, dst, rowb);
    for (int k = b; k < rowb; ++k) {
      const int v = (h0[k] * w0 + h1[k] * w1 + nz[k] * 64 + 32) >> 6;
      dst[k] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  }

  // 4. Which pixels to ray-cast: small objects' rectangles and disagreeing cells.
  const std::size_t npx = static_cast<std::size_t>(w) * h;
  if (sc->need.size() != npx) sc->need.assign(npx, 0);
  sc->id.resize(npx);
  sc->span0.assign(h, w);
  sc->span1.assign(h, 0);
  auto mark_rect = [&](int x0, int y0, int x1, int y1, std::uint8_t bit) {
    for (int y = y0; y < y1; ++y) {
      std::uint8_t* n = &sc->need[static_cast<std::size_t>(y) * w];
      for (int x = x0; x < x1; ++x) n[x] |= bit;
      sc->span0[y] = std::min(sc->span0[y], x0);
      sc->span1[y] = std::max(sc->span1[y], x1);
    }
  };
  // Culling blocks: the small objects of a tile that may reach each of its blocks' rays;
  // only the parts of the objects' rectangles in such blocks are ray-cast.
  sc->block_small.assign(static_cast<std::size_t>(blocks_x) * blocks_y, 0);
  {
    constexpr int bpt = kTile / kBlock;
    const V3* ba = block_axis[cam].data();
    const float* bs = block_spread[cam].data();
    for (int ty = 0; ty < tiles_y; ++ty)
      for (int tx = 0; tx < tiles_x; ++tx) {
        const std::uint64_t m = f.tile_small[static_cast<std::size_t>(ty) * tiles_x + tx];
        if (!m) continue;
        for (int by = ty * bpt; by < std::min(blocks_y, (ty + 1) * bpt); ++by)
          for (int bx = tx * bpt; bx < std::min(blocks_x, (tx + 1) * bpt); ++bx) {
            const std::size_t b = static_cast<std::size_t>(by) * blocks_x + bx;
            std::uint64_t bm = 0;
            for (std::uint64_t mm = m; mm; mm &= mm - 1) {
              const int k = __builtin_ctzll(mm);
              if (BlockMayReach(f.small[k], ba[b], bs[b])) bm |= std::uint64_t{1} << k;
            }
            sc->block_small[b] = bm;
          }
      }
  }
  for (const auto& kr : f.small_rect) {
    const cv::Rect& r = kr.second;
    const std::uint64_t bit = std::uint64_t{1} << kr.first;
    const int rx1 = r.x + r.width, ry1 = r.y + r.height;
    for (int by = r.y / kBlock; by <= (ry1 - 1) / kBlock; ++by) {
      const std::uint64_t* bm = &sc->block_small[static_cast<std::size_t>(by) * blocks_x];
      const int y0 = std::max(r.y, by * kBlock), y1 = std::min(ry1, (by + 1) * kBlock);
      for (int bx = r.x / kBlock; bx <= (rx1 - 1) / kBlock; ++bx) {
        if (!(bm[bx] & bit)) continue;
        int bx1 = bx + 1;  // a run of blocks that may see the object
        while (bx1 <= (rx1 - 1) / kBlock && (bm[bx1] & bit)) ++bx1;
        mark_rect(std::max(r.x, bx * kBlock), y0, std::min(rx1, bx1 * kBlock), y1, kNeedSmall);
        bx = bx1;
      }
    }
  }
  for (int ci = 0; ci < eh; ++ci)
    for (int cj = 0; cj < ew; ++cj)
      if (sc->cell[static_cast<std::size_t>(ci) * ew + cj] && cell_px0[cj] < cell_px1[cj] &&
          cell_py0[ci] < cell_py1[ci])
        mark_rect(cell_px0[cj], cell_py0[ci], cell_px1[cj], cell_py1[ci], kNeedFull);

  // 5. Ray-cast the marked pixels. Background: in agreeing cells the interpolated value;
  // in disagreeing cells the object hit decides which samples to interpolate (shaded
  // afresh when none of them saw it). Small objects: exact hits plus analytic edge
  // coverage, composited over what is behind them.
  const RayEntry* fr = rays[cam].data();
  const float fxp = static_cast<float>(rig.camera(geometry::kSides[cam]).intrinsics().fx);
  // Colour of the background object `bh` (or the pool) at (u, v): the reduced samples that
  // saw the same object, interpolated; shaded afresh when none did.
  auto same_id_colour = [&](const BoxHit& bh, const V3& d, float vig, float u, float v) -> V3 {
    const std::uint8_t id = bh.t < kNoHit ? bh.id : std::uint8_t{kIdPool};
    const float su = std::clamp((u + 0.5f) / s - 0.5f, 0.f, static_cast<float>(lw - 1));
    const float sv = std::clamp((v + 0.5f) / s - 0.5f, 0.f, static_cast<float>(lh - 1));
    const int j0 = std::min(static_cast<int>(su), std::max(0, lw - 2)), j1 = std::min(j0 + 1, lw - 1);
    const int i0 = std::min(static_cast<int>(sv), std::max(0, lh - 2)), i1 = std::min(i0 + 1, lh - 1);
    const float a = su - j0, b = sv - i0;
    const int ii[4] = {i0, i0, i1, i1}, jj[4] = {j0, j1, j0, j1};
    const float ww[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
    V3 acc(0, 0, 0);
    float wsum = 0.f;
    for (int q = 0; q < 4; ++q) {
      const std::size_t k = static_cast<std::size_t>(ii[q]) * lw + jj[q];
      if (sc->low_id[k] != id) continue;
      const float* p = &sc->low[3 * k];
      acc += V3(p[0], p[1], p[2]) * (ww[q] + 1e-4f);
      wsum += ww[q] + 1e-4f;
    }
    if (wsum > 0.f) return acc * (1.0f / wsum);
    return (bh.t < kNoHit ? ShadeBox(f, d, bh) : TracePool(f, d)) * vig;
  };
  // The background (pool or box) along ray d at pixel (x, y): colour and id.
  // `may_occlude`: the boxes that can be in front of the small object in question (the
  // depth test in agreeing cells).
  auto background = [&](const V3& d, float vig, int x, int y, float u, float v, bool full,
                        std::uint8_t* id_out, float* t_out, unsigned may_occlude = 3u) -> V3 {
    if (!full) {
      const std::uint8_t bg = lid(cy[y], cx[x]);
      *id_out = bg;
      *t_out = kNoHit;
      const unsigned bit = bg == kIdPool ? 0u : (bg >= kIdPlate ? 2u : 1u);
      if (bit & may_occlude) {
        BoxHit bh;
        TraceBoxes(f, d, bit, &bh);
        *t_out = bh.t;
      }
      return BackgroundAt(*sc, u, v);
    }
    // Only the boxes that the cell's samples saw (ids 1..7 block, 8..13 plate).
    const std::size_t xw = static_cast<std::size_t>(lw) + 2;
    const std::uint8_t* e0 = &sc->ext_id[static_cast<std::size_t>(cy[y] + 1) * xw + (cx[x] + 1)];
    unsigned bits = 0;
    for (const std::uint8_t id : {e0[0], e0[1], e0[xw], e0[xw + 1]})
      bits |= id == kIdPool ? 0u : (id >= kIdPlate ? 2u : 1u);
    BoxHit bh;
    if (bits) TraceBoxes(f, d, bits, &bh);
    *id_out = bh.t < kNoHit ? bh.id : std::uint8_t{kIdPool};
    *t_out = bh.t;
    return same_id_colour(bh, d, vig, u, v);
  };
  struct SmallSample {
    int k;
    float depth, cov, t, s;
    bool hit;
  };
  // Small objects along d with their coverage of the pixel: returns how many (<= 8).
  auto small_query = [&](const V3& d, std::uint64_t mask, SmallSample* found) {
    int n = 0;
    while (mask && n < 8) {
      const int k = __builtin_ctzll(mask);
      mask &= mask - 1;
      const SmallObject& ob = f.small[k];
      SmallSample q{k, kNoHit, 0.f, kNoHit, 0.f, false};
      if (ob.kind == SmallObject::Kind::kSphere) {
        const float b = Dot(d, ob.c);
        if (b <= 0.f) continue;
        const float perp2 = std::max(0.f, ob.c2 - b * b);
        if (perp2 >= ob.reach2) continue;  // more than a pixel outside the silhouette
        const float perp = std::sqrt(perp2);
        q.cov = std::clamp(0.5f - (perp - ob.r) * ob.kappa, 0.f, 1.f);
        q.depth = b;
        q.t = b;
        if (perp < ob.r) {
          const float t = b - std::sqrt(ob.r * ob.r - perp2);
          if (t > 0.f) {
            q.t = q.depth = t;
            q.hit = true;
          }
        }
      } else {
        const Cylinder& k2 = ob.cyl;
        const float du = Dot(d, k2.u);
        const float n2 = 1.f - du * du;
        if (n2 < 1e-8f) continue;
        const float db = Dot(d, k2.b);
        const float inv_n2 = 1.f / n2;
        const float tc = (db - du * k2.bu) * inv_n2;   // closest approach along the ray
        if (tc <= 0.f) continue;
        const float sc2 = (db * du - k2.bu) * inv_n2;  // ... and along the axis
        const V3 q3 = d * tc - (k2.b + k2.u * sc2);
        const float perp2 = Dot(q3, q3);
        const float reach = k2.r + tc / fxp;  // a pixel beyond the radius at that distance
        if (perp2 >= reach * reach) continue;
        const float perp = std::sqrt(perp2);
        if (sc2 >= 0.f && sc2 <= k2.len) q.cov = std::clamp(0.5f - (perp - k2.r) * (fxp / tc), 0.f, 1.f);
        q.depth = q.t = tc;
        q.s = std::clamp(sc2, 0.f, k2.len);
        if (perp < k2.r) {
          // Distance to the axis grows as sqrt(perp² + n2 (t - tc)²).
          const float t = tc - std::sqrt((k2.r * k2.r - perp2) * inv_n2);
          const float sh = t * du - k2.bu;
          if (t > 0.f && sh >= 0.f && sh <= k2.len) {
            q.t = q.depth = t;
            q.s = sh;
            q.hit = true;
            q.cov = std::max(q.cov, 0.5f);
          }
        }
      }
      if (q.cov > 0.f || q.hit) found[n++] = q;
    }
    return n;
  };
  auto shade_small = [&](const V3& d, const SmallSample& q) -> V3 {
    if (q.hit) return ShadeSmall(f, d, q.t, q.k, q.s);
    // Just outside the silhouette: shade the limb at the closest approach.
    const SmallObject& ob = f.small[q.k];
    const V3 p = d * q.t;
    const V3 axis = ob.kind == SmallObject::Kind::kSphere ? ob.c : ob.cyl.b + ob.cyl.u * q.s;
    const V3 n = Normalized(p - axis);
    return ShadeC(f, d, q.t, n, ob.albedo, ob.spec, 1.f, false);
  };
  auto write = [&](int x, int y, const V3& c) {
    std::uint8_t* p = out->ptr<std::uint8_t>(y) + 3 * x;
    const std::int8_t* nz = noisy ? noise_row(y) + 3 * x : nullptr;
    p[0] = Sat8(c.x + (nz ? nz[0] : 0));
    p[1] = Sat8(c.y + (nz ? nz[1] : 0));
    p[2] = Sat8(c.z + (nz ? nz[2] : 0));
  };
  // One marked pixel: the small objects along its ray (`mask`), composited over the
  // background.
  auto cast = [&](int x, int y, bool full, std::uint64_t mask) {
    std::uint8_t* ids = &sc->id[static_cast<std::size_t>(y) * w];
    const RayEntry& re = fr[static_cast<std::size_t>(y) * w + x];
    SmallSample qs[8];
    const int nq = mask ? small_query(re.d, mask, qs) : 0;
    if (nq == 0) {
      std::uint8_t id;
      float tb;
      if (!full) {
        ids[x] = lid(cy[y], cx[x]);
        return;  // the interpolated background stays
      }
      write(x, y, background(re.d, re.vig, x, y, float(x), float(y), true, &id, &tb));
      ids[x] = id;
      return;
    }
    int front = 0;
    for (int i = 1; i < nq; ++i)
      if (qs[i].depth < qs[front].depth) front = i;
    const SmallSample& q = qs[front];
    // The background matters when a box may be in front or the object covers partly.
    std::uint8_t bid = lid(cy[y], cx[x]);
    float tb = kNoHit;
    V3 bg;
    const unsigned may = f.small[q.k].occluders;
    const unsigned bid_bit = bid == kIdPool ? 0u : (bid >= kIdPlate ? 2u : 1u);
    const bool need_bg = full || (bid_bit & may) || q.cov < 1.f;
    if (need_bg) bg = background(re.d, re.vig, x, y, float(x), float(y), full, &bid, &tb, may);
    if (tb < q.depth) {  // a box in front of the small object
      ids[x] = bid;
      if (full) write(x, y, bg);
      return;
    }
    sc->need[static_cast<std::size_t>(y) * w + x] |= kHasSmall;
    const V3 cf = shade_small(re.d, q) * re.vig;
    V3 c = cf;
    if (q.cov < 1.f) {
      // What the pixel sees beside the object: the nearest other hit, or the background.
      int second = -1;
      for (int i = 0; i < nq; ++i)
        if (i != front && qs[i].hit && qs[i].t < tb && (second < 0 || qs[i].t < qs[second].t)) second = i;
      const V3 behind = second >= 0 ? shade_small(re.d, qs[second]) * re.vig : bg;
      c = behind + (cf - behind) * q.cov;
      ids[x] = q.cov >= 0.5f ? f.small[q.k].id : (second >= 0 ? f.small[qs[second].k].id : bid);
    } else {
      ids[x] = f.small[q.k].id;
    }
    write(x, y, c);
  };
  // The rays of pixels x0 .. x0 + 7 of a row (`rr`) into lane arrays; lanes past the row's
  // end get its last ray (unused).
  auto lane_rays = [&](const RayEntry* rr, int x0, float* dx, float* dy, float* dz) {
    for (int i = 0; i < 8; ++i) {
      const RayEntry& re = rr[std::min(x0 + i, w - 1)];
      dx[i] = re.d.x, dy[i] = re.d.y, dz[i] = re.d.z;
    }
  };
  // `cast` for the lanes of `sl` (pixels x0.., row y; mask 0: not in the batch) that see
  // small objects over the interpolated background only, with the query and the shading
  // 8 lanes at a time; lanes where a box may be in front, where a second small object
  // shows beside the front one, or with more than 8 objects go through `cast` itself.
  auto small_lanes = [&](int x0, int y, SmallLanes* sl) {
#if defined(__x86_64__) && defined(__GNUC__)
    const RayEntry* rr = fr + static_cast<std::size_t>(y) * w;
    lane_rays(rr, x0, sl->dx, sl->dy, sl->dz);
    SmallQueryAvx2(f.small.data(), fxp, sl);
    std::uint8_t* ids = &sc->id[static_cast<std::size_t>(y) * w];
    unsigned shade = 0;
    int first = -1;
    for (int i = 0; i < 8; ++i) {
      if (!sl->mask[i]) continue;
      const int x = x0 + i;
      if (sl->nfound[i] == 0) {
        ids[x] = lid(cy[y], cx[x]);
        continue;
      }
      const SmallObject& ob = f.small[sl->front[i]];
      const std::uint8_t bid = lid(cy[y], cx[x]);
      const unsigned bid_bit = bid == kIdPool ? 0u : (bid >= kIdPlate ? 2u : 1u);
      const bool hit = sl->hit[i] != 0;
      if (sl->nfound[i] > 8 || (sl->cov[i] < 1.f && sl->nhit[i] > (hit ? 1 : 0))) {
        cast(x, y, false, sl->mask[i]);
        continue;
      }
      const V3 d(sl->dx[i], sl->dy[i], sl->dz[i]);
      if (bid_bit & ob.occluders) {  // `background`'s depth test: a box in front?
        BoxHit bh;
        TraceBoxes(f, d, bid_bit, &bh);
        if (bh.t < sl->depth[i]) {
          ids[x] = bid;
          continue;
        }
      }
      // shade_small's normal.
      const V3 p = d * sl->t[i];
      const bool sphere = ob.kind == SmallObject::Kind::kSphere;
      V3 n;
      if (hit) {
        n = sphere ? (p - ob.c) * (1.0f / ob.r) : internal::CylinderNormal(p, ob.cyl, sl->s[i]);
        if (Dot(n, d) > 0.f) n = -n;
      } else {
        n = Normalized(p - (sphere ? ob.c : ob.cyl.b + ob.cyl.u * sl->s[i]));
      }
      sl->nx[i] = n.x;
      sl->ny[i] = n.y;
      sl->nz[i] = n.z;
      sl->ab[i] = ob.albedo.x;
      sl->ag[i] = ob.albedo.y;
      sl->ar[i] = ob.albedo.z;
      sl->spec[i] = ob.spec;
      shade |= 1u << i;
      if (first < 0) first = i;
    }
    if (!shade) return;
    for (int i = 0; i < 8; ++i)
      if (!(shade & (1u << i))) sl->CopyShadeInputs(i, first);
    ShadeAvx2(shade_k, sl);
    for (unsigned m = shade; m; m &= m - 1) {
      const int i = __builtin_ctz(m);
      const int x = x0 + i;
      const SmallObject& ob = f.small[sl->front[i]];
      const V3 cf = V3(sl->cb[i], sl->cg[i], sl->cr[i]) * rr[x].vig;
      V3 c = cf;
      if (sl->cov[i] < 1.f) {
        const V3 behind = BackgroundAt(*sc, float(x), float(y));
        c = behind + (cf - behind) * sl->cov[i];
        ids[x] = sl->cov[i] >= 0.5f ? ob.id : lid(cy[y], cx[x]);
      } else {
        ids[x] = ob.id;
      }
      sc->need[static_cast<std::size_t>(y) * w + x] |= kHasSmall;
      write(x, y, c);
    }
#else
    for (int i = 0; i < 8; ++i)
      if (sl->mask[i]) cast(x0 + i, y, false, sl->mask[i]);
#endif
  };
  // `cast` of full-resolution background pixels that no small object reaches (lanes of `bl`
  // with bits >= 0), their boxes traced 8 at a time; rays into the hole go through `cast`.
  BoxLanes full_lanes;
  const std::size_t xw_ext = static_cast<std::size_t>(lw) + 2;
  V3 face_n[6];
  for (int k = 0; k < 6; ++k) face_n[k] = f.R_CM * internal::BoxFaceNormal(k);
#if defined(__x86_64__) && defined(__GNUC__)
  const BoxConsts trace_k{f.R_MC, f.o_M, block.lo, block.hi, plate.lo, plate.hi, hole_y, hole_z, hole_r};
#endif
  auto full_box_lanes = [&](int x0, int y, BoxLanes* bl) {
#if defined(__x86_64__) && defined(__GNUC__)
    const RayEntry* rr = fr + static_cast<std::size_t>(y) * w;
    lane_rays(rr, x0, bl->dx, bl->dy, bl->dz);
    TraceBoxesAvx2(trace_k, bl);
    std::uint8_t* ids = &sc->id[static_cast<std::size_t>(y) * w];
    for (int i = 0; i < 8; ++i) {
      if (bl->bits[i] < 0) continue;
      const int x = x0 + i;
      if (bl->hole[i]) {
        cast(x, y, true, 0);
        continue;
      }
      BoxHit bh;
      if (bl->which[i]) {
        const bool is_block = bl->which[i] == 1;
        bh.t = bl->t[i];
        bh.n_C = face_n[bl->face[i]];
        bh.albedo = is_block ? block.albedo : plate.albedo;
        bh.id = static_cast<std::uint8_t>((is_block ? kIdBlock : kIdPlate) + bl->face[i]);
        bh.ao = 1.f;
        bh.in_hole = false;
      }
      const RayEntry& re = rr[x];
      write(x, y, same_id_colour(bh, re.d, re.vig, float(x), float(y)));
      ids[x] = bh.t < kNoHit ? bh.id : std::uint8_t{kIdPool};
    }
#else
    for (int i = 0; i < 8; ++i)
      if (bl->bits[i] >= 0) cast(x0 + i, y, true, 0);
#endif
  };
  // Every marked pixel, row by row (full_px stays row-major). With AVX2, the pixels of an
  // 8-pixel group that need only small objects over the interpolated background go through
  // SmallLanesAvx2 together (the same operations as `cast`, so the same values); the
  // others, and the lanes it hands back, through `cast`.
  long detail = 0;
  sc->full_px.clear();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* n = &sc->need[static_cast<std::size_t>(y) * w];
    const std::uint64_t* brow = &sc->block_small[static_cast<std::size_t>(y / kBlock) * blocks_x];
    const std::uint64_t rmask = f.row_small[y];
    std::uint8_t* ids = &sc->id[static_cast<std::size_t>(y) * w];
    const int x_end = sc->span1[y];
    for (int x0 = sc->span0[y] & ~7; x0 < x_end; x0 += 8) {
      const int lanes = std::min(8, x_end - x0);
      if (lanes == 8) {
        std::uint64_t eight;
        std::memcpy(&eight, n + x0, 8);
        if (eight == 0) continue;
      }
      SmallLanes sl;
      int nvec = 0, nfull = 0;
      for (int i = 0; i < lanes; ++i) {
        const int x = x0 + i;
        sl.mask[i] = 0;
        full_lanes.bits[i] = -1;
        if (!n[x]) continue;
        ++detail;
        const bool full = (n[x] & kNeedFull) != 0;
        const std::uint64_t mask = brow[x / kBlock] & rmask & f.col_small[x];
        if (full) {
          sc->full_px.push_back(y * w + x);
          if (mask || !use_avx2) {
            cast(x, y, true, mask);
            continue;
          }
          // `background`'s boxes: those that the cell's samples saw.
          const std::uint8_t* e0 = &sc->ext_id[static_cast<std::size_t>(cy[y] + 1) * xw_ext + (cx[x] + 1)];
          unsigned bits = 0;
          for (const std::uint8_t id : {e0[0], e0[1], e0[xw_ext], e0[xw_ext + 1]})
            bits |= id == kIdPool ? 0u : (id >= kIdPlate ? 2u : 1u);
          full_lanes.bits[i] = static_cast<std::int32_t>(bits);
          ++nfull;
        } else if (!mask) {
          ids[x] = lid(cy[y], cx[x]);
        } else {
          sl.mask[i] = mask;
          ++nvec;
        }
      }
      if (nfull) {
        for (int i = lanes; i < 8; ++i) full_lanes.bits[i] = -1;
        full_box_lanes(x0, y, &full_lanes);
      }
      if (!nvec) continue;
      for (int i = lanes; i < 8; ++i) sl.mask[i] = 0;
      if (!use_avx2 || nvec < 2) {
        for (int i = 0; i < 8; ++i)
          if (sl.mask[i]) cast(x0 + i, y, false, sl.mask[i]);
        continue;
      }
      small_lanes(x0, y, &sl);
    }
  }
  if (st) st->detail_pixels += detail;

  // 6. Antialias the edges between background objects (box faces, hole, pool) in the
  // disagreeing cells: supersampled, or (supersample = 1) blended with the neighbours
  // across the edge. Small objects' edges are already antialiased analytically.
  const int ss = o.supersample;
  long edges = 0;
  {
    // Both pixels of a differing pair in disagreeing cells; pixels with a small object
    // keep their (already antialiased) colour.
    auto is_edge = [&](std::size_t i, std::size_t j) {
      return (sc->need[i] & kNeedFull) && (sc->need[j] & kNeedFull) && sc->id[i] != sc->id[j];
    };
    auto mark_edge = [&](std::size_t i) {
      if (!(sc->need[i] & kHasSmall)) sc->need[i] |= kNeedEdge;
    };
    for (const std::int32_t px : sc->full_px) {
      const int y = px / w, x = px - y * w;
      const std::size_t i = static_cast<std::size_t>(px);
      if (x + 1 < w && is_edge(i, i + 1)) {
        mark_edge(i);
        mark_edge(i + 1);
      }
      if (y + 1 < h && is_edge(i, i + w)) {
        mark_edge(i);
        mark_edge(i + w);
      }
    }
    const float inv_n = 1.0f / (ss * ss);
    sc->edge_px.clear();
    for (std::size_t e = 0; ss > 1 && e < sc->full_px.size(); ++e) {
      const int y = sc->full_px[e] / w, x = sc->full_px[e] - y * w;
      {
        if (!(sc->need[sc->full_px[e]] & kNeedEdge)) continue;
        ++edges;
        const float vig = fr[static_cast<std::size_t>(y) * w + x].vig;
        const std::size_t tile = static_cast<std::size_t>(y / kTile) * tiles_x + x / kTile;
        // Which object each sub-ray sees; each distinct one coloured once.
        struct Slot {
          BoxHit bh;
          V3 d;
          int count;
        } slots[4];
        int nslots = 0;
        for (int sy = 0; sy < ss; ++sy) {
          for (int sx = 0; sx < ss; ++sx) {
            const RayEntry re = RayAt(cam, x - 0.5f + (sx + 0.5f) / ss, y - 0.5f + (sy + 0.5f) / ss);
            BoxHit bh;
            if (f.tile_big[tile]) TraceBoxes(f, re.d, f.tile_big[tile], &bh);
            int i = 0;
            while (i < nslots && slots[i].bh.id != bh.id) ++i;
            if (i == nslots) {
              if (nslots == 4) i = 3;
              else slots[nslots++] = Slot{bh, re.d, 0};
            }
            ++slots[i].count;
          }
        }
        V3 c(0, 0, 0);
        for (int i = 0; i < nslots; ++i)
          c += same_id_colour(slots[i].bh, slots[i].d, vig, float(x), float(y)) * float(slots[i].count);
        write(x, y, c * inv_n);
      }
    }
    if (ss == 1) {
      for (const std::int32_t px : sc->full_px)
        if (sc->need[px] & kNeedEdge) sc->edge_px.emplace_back(px % w, px / w);
      // 70 % own colour, 30 % the mean of the 4-neighbours with another id.
      sc->edge_col.resize(sc->edge_px.size());
      for (std::size_t e = 0; e < sc->edge_px.size(); ++e) {
        const int x = sc->edge_px[e].first, y = sc->edge_px[e].second;
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        const cv::Vec3b own = out->at<cv::Vec3b>(y, x);
        int acc[3] = {0, 0, 0}, cnt = 0;
        const int dx[4] = {-1, 1, 0, 0}, dy[4] = {0, 0, -1, 1};
        for (int q = 0; q < 4; ++q) {
          const int xn = x + dx[q], yn = y + dy[q];
          if (xn < 0 || yn < 0 || xn >= w || yn >= h) continue;
          const std::size_t j = static_cast<std::size_t>(yn) * w + xn;
          if (!(sc->need[j] & kNeedFull) || sc->id[j] == sc->id[i]) continue;
          const cv::Vec3b& v = out->at<cv::Vec3b>(yn, xn);
          for (int c = 0; c < 3; ++c) acc[c] += v[c];
          ++cnt;
        }
        cv::Vec3b blended = own;
        // (7 cnt own + 3 acc + 5 cnt) / (10 cnt), with constant divisors.
        auto blend = [&](auto div) {
          for (int c = 0; c < 3; ++c)
            blended[c] = static_cast<std::uint8_t>((7 * cnt * own[c] + 3 * acc[c] + 5 * cnt) / div);
        };
        switch (cnt) {
          case 1: blend(10); break;
          case 2: blend(20); break;
          case 3: blend(30); break;
          case 4: blend(40); break;
          default: break;
        }
        sc->edge_col[e] = blended;
      }
      for (std::size_t e = 0; e < sc->edge_px.size(); ++e)
        out->at<cv::Vec3b>(sc->edge_px[e].second, sc->edge_px[e].first) = sc->edge_col[e];
      edges += static_cast<long>(sc->edge_px.size());
    }
  }
  if (st) st->supersampled_pixels += edges;

  // Reset the marks (only where set).
  for (int y = 0; y < h; ++y)
    if (sc->span1[y] > sc->span0[y])
      std::fill(&sc->need[static_cast<std::size_t>(y) * w + sc->span0[y]],
                &sc->need[static_cast<std::size_t>(y) * w + sc->span1[y]], 0);

  // 7. Bubbles, composited over everything: reflective rim (total internal reflection
  // beyond the critical angle), demagnified and whitened view through the middle.
  const auto& camera = rig.camera(geometry::kSides[cam]);
  long bubble_px = 0;
  for (const Bubble& b : fe.bubbles) {
    const Vec3 c_C = rig.C_T_H(geometry::kSides[cam]) * b.center_H;
    const double r = b.radius_m;
    if (!(r > 0.0) || c_C.z() <= r + kNear) continue;
    const cv::Rect rect = SphereRect(camera, cone[cam], c_C, r);
    if (rect.area() <= 0) continue;
    const auto cpx = camera.Project(c_C);
    if (!cpx) continue;
    constexpr float kDemag = 2.0f;
    const float ucx = static_cast<float>(cpx->x()), ucy = static_cast<float>(cpx->y());
    // Source region, copied before writing: the bubble's own pixels (what it is blended
    // over) and the magnified region its refracted view comes from. The two differ when the
    // bubble's centre lies outside the image and its rectangle is clipped: the refracted
    // region can then end before the visible part does.
    const int sx0 = std::clamp(std::min(rect.x, static_cast<int>(std::floor(ucx + (rect.x - ucx) * kDemag)) - 1), 0, w - 1);
    const int sy0 = std::clamp(std::min(rect.y, static_cast<int>(std::floor(ucy + (rect.y - ucy) * kDemag)) - 1), 0, h - 1);
    const int sx1 = std::clamp(std::max(rect.x + rect.width, static_cast<int>(std::ceil(ucx + (rect.x + rect.width - ucx) * kDemag)) + 1), 1, w);
    const int sy1 = std::clamp(std::max(rect.y + rect.height, static_cast<int>(std::ceil(ucy + (rect.y + rect.height - ucy) * kDemag)) + 1), 1, h);
    const cv::Rect src_rect(sx0, sy0, sx1 - sx0, sy1 - sy0);
    (*out)(src_rect).copyTo(sc->bubble_src);
    auto clean = [&](int x, int y) {  // pixel without its noise, from the copy
      const std::uint8_t* p = sc->bubble_src.ptr<std::uint8_t>(y - sy0) + 3 * (x - sx0);
      const std::int8_t* nz = noisy ? noise_row(y) + 3 * x : nullptr;
      return V3(p[0] - (nz ? nz[0] : 0), p[1] - (nz ? nz[1] : 0), p[2] - (nz ? nz[2] : 0));
    };
    const V3 c = V3::From(c_C);
    const float cn = std::sqrt(Dot(c, c));
    const float rf = static_cast<float>(r);
    const float cone = std::asin(std::min(1.f, rf / cn));
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
      for (int x = rect.x; x < rect.x + rect.width; ++x) {
        const V3 d = fr[static_cast<std::size_t>(y) * w + x].d;
        const float bq = Dot(d, c);
        if (bq <= 0.f) continue;
        const float perp2 = std::max(0.f, cn * cn - bq * bq);
        const float theta = std::asin(std::min(1.f, std::sqrt(perp2) / cn));
        const float cov = std::clamp(0.5f - (theta - cone) * fxp, 0.f, 1.f);
        if (cov <= 0.f) continue;
        ++bubble_px;
        const float rho = std::min(1.f, std::sqrt(perp2) / rf);  // sin of incidence
        const float th = bq - std::sqrt(std::max(0.f, rf * rf - perp2));
        const V3 nrm = (d * th - c) * (1.f / rf);
        V3 rd = d - nrm * (2.f * Dot(d, nrm));
        const V3 rW = f.R_WC * rd;
        const float up = -rW.z;
        V3 env = up > 0.f ? f.env_side + (f.env_up - f.env_side) * std::min(1.f, up / 0.8f)
                          : f.env_side + (f.env_down - f.env_side) * std::min(1.f, -up / 0.8f);
        for (int k = 0; k < f.n_leds; ++k) {
          const V3 l = Normalized(f.led[k].pos_C - d * th);
          const float a = std::max(0.f, Dot(rd, l));
          const float a2 = a * a, a4 = a2 * a2, a8 = a4 * a4, a16 = a8 * a8, a32 = a16 * a16;
          env += f.led_col * (a32 * a32 * f.led_power * 4000.f);
        }
        float R = 1.f;
        const float s2t = rho * rho * kWaterIor * kWaterIor;
        if (s2t < 1.f) {
          const float m = 1.f - std::sqrt(1.f - s2t);
          R = 0.02f + 0.98f * m * m * m * m * m;
        }
        const int srcx = std::clamp(static_cast<int>(std::lround(ucx + (x - ucx) * kDemag)), sx0, sx1 - 1);
        const int srcy = std::clamp(static_cast<int>(std::lround(ucy + (y - ucy) * kDemag)), sy0, sy1 - 1);
        const V3 behind = clean(srcx, srcy);
        const V3 through = behind * 0.75f + f.env_up * 0.25f;
        const V3 col = env * R + through * (1.f - R);
        const V3 here = clean(x, y);
        write(x, y, here + (col - here) * cov);
      }
    }
  }
  if (st) st->bubble_pixels += bubble_px;
}

// ---------------------------------------------------------------------------------------
// Public
// ---------------------------------------------------------------------------------------

SceneRenderer::SceneRenderer(const geometry::StereoRig& rig, const world::World& world,
                             const SceneRenderOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SceneRenderOptions: " + why);
  if (!world.IsValid(&why)) throw std::invalid_argument("World: " + why);
  for (int c = 0; c < 2; ++c)
    if (!rig.camera(geometry::kSides[c]).intrinsics().IsValid(&why))
      throw std::invalid_argument("StereoRig: " + why);
  if (rig.camera(Side::kLeft).width() != rig.camera(Side::kRight).width() ||
      rig.camera(Side::kLeft).height() != rig.camera(Side::kRight).height())
    throw std::invalid_argument("StereoRig: both cameras must have the same image size");
  if (rig.width() < 16 || rig.height() < 16 || rig.width() > 4096)
    throw std::invalid_argument("StereoRig: image width must be in 16..4096, height >= 16");
  impl_ = std::make_unique<Impl>(rig, world, options);
}

SceneRenderer::~SceneRenderer() = default;
SceneRenderer::SceneRenderer(SceneRenderer&&) noexcept = default;
SceneRenderer& SceneRenderer::operator=(SceneRenderer&&) noexcept = default;

const SceneRenderOptions& SceneRenderer::options() const { return impl_->o; }
void SceneRenderer::ForceSse2(bool on) { impl_->force_sse2 = on; }
bool SceneRenderer::UsesAvx2() const { return HasAvx2() && !impl_->force_sse2; }
const world::World& SceneRenderer::world() const { return impl_->world; }
const geometry::StereoRig& SceneRenderer::rig() const { return impl_->rig; }

Isometry3 SceneRenderer::VehiclePoseFor(const Isometry3& H_T_M) const {
  return impl_->world.station.W_T_M * H_T_M.inverse();
}

StereoImages SceneRenderer::Render(const Isometry3& W_T_H, const FrameEffects& effects,
                                   RenderStats* stats) const {
  StereoImages out;
  RenderInto(W_T_H, effects, &out, stats);
  return out;
}

void SceneRenderer::RenderInto(const Isometry3& W_T_H, const FrameEffects& effects,
                               StereoImages* out, RenderStats* stats) const {
  STEREODOCK_CHECK(out != nullptr);
  STEREODOCK_CHECK_MSG(static_cast<int>(effects.occluders.size()) <= kMaxOccluders,
                       "at most " << kMaxOccluders << " occluders per frame");
  thread_local Scratch scratch;
  thread_local CameraFrame frame;
  const Impl& im = *impl_;
  const V3* T = im.lut.data();
  if (effects.turbidity && std::clamp(*effects.turbidity, 0.0, 1.0) != im.o.water.turbidity) {
    const cv::Vec3d c = im.o.water.Attenuation(std::clamp(*effects.turbidity, 0.0, 1.0));
    if (scratch.lut_attenuation != c || scratch.lut.empty()) {
      BuildTransmittance(c, &scratch.lut);
      scratch.lut_attenuation = c;
    }
    T = scratch.lut.data();
  }
  for (int c = 0; c < 2; ++c) {
    im.BuildFrame(c, W_T_H, effects, T, &frame);
    im.RenderCamera(c, frame, effects, &scratch, &out->image[c], stats);
    ApplyCameraResponse(im.o.response[c], &out->image[c]);  // nothing at the default (linear)
  }
}

}  // namespace stereodock::render
