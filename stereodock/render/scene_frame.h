// The scene renderer's per-frame data (internal): constants, object ids, ray-table entries,
// the small objects and boxes of a frame and CameraFrame, everything one camera needs for one
// frame in float. Shared by the stage files of SceneRenderer (docs/rendering.md "Code layout").
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/geometry/pose.h"
#include "stereodock/render/render_math.h"

namespace stereodock::render::internal {

inline constexpr int kTile = 16;                // culling tile, px
inline constexpr int kBlock = 4;                // culling block inside a tile, px (kTile / kBlock blocks a side)
inline constexpr float kLutStep = 0.002f;       // transmittance table step, m
inline constexpr float kLutMax = 8.0f;          // longest path in the table (pool diagonal x 2), m
inline constexpr float kNear = 0.005f;          // nearest visible distance from a camera, m
inline constexpr float kWaterIor = 1.333f;
inline constexpr int kMaxSmall = 64;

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

inline V3 ToV3(const cv::Vec3d& v) {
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
  // Block culling (CameraPass::MarkPixelsToCast): a ray within angle θ of a block's axis a can reach the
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
  V3 depth_row;  // depth below the surface of p_C: o_W.z + depth_row·p_C
  Led led[2];
  int n_leds = 0;
  Led led_mid;  // both LEDs as one at their midpoint (pool walls: far compared to their spacing)
  float ambient = 0, sky = 0, led_power = 0, sky_radiance = 0;
  V3 led_bgr;
  V3 backscatter;  // B∞ (× gain), DN
  float led_veil = 0;
  const V3* transmittance = nullptr;  // per channel, index = d / kLutStep
  int transmittance_last = 0;
  std::vector<SmallObject> small;
  std::vector<std::pair<int, cv::Rect>> small_rects;  // (object, rectangle it may cover)
  std::vector<std::uint64_t> tile_small;  // bit k: small[k] may cover the tile
  std::vector<std::uint64_t> row_small, col_small;  // bit k: a rectangle of small[k] spans the row / column
  std::vector<std::uint8_t> tile_big;     // bit 0 block, bit 1 plate
  float pool_irradiance[6] = {0, 0, 0, 0, 0, 0};   // static irradiance of each pool face (× gain)
  geometry::Vec3 sky_M = geometry::Vec3::Zero();  // shadows only: towards the sky light, in M
  geometry::Vec3 led_M[2] = {geometry::Vec3::Zero(), geometry::Vec3::Zero()};  // shadows only: the LEDs, in M
  V3 env_up, env_side, env_down;          // bubble reflections

  const V3& Trans(float d) const {
    int i = static_cast<int>(d * (1.0f / kLutStep));
    i = std::clamp(i, 0, transmittance_last);
    return transmittance[i];
  }
};

// Visible fraction of the sky light and of each LED at a surface point (shadows.h); ShadeC
// without one takes every light as wholly visible.
struct LightVis {
  float sky = 1.f;
  float led[2] = {1.f, 1.f};
};

// Nearest box hit among the block (with its hole) and the plate: t, normal (C), albedo, id, ao.
struct BoxHit {
  float t = kNoHit;
  V3 n_C, albedo;
  std::uint8_t id = kIdNone;
  float ao = 1.f;
  bool in_hole = false;
};

}  // namespace stereodock::render::internal
