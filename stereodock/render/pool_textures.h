// Procedural, prefiltered textures of the pool (internal to the scene renderer): albedo of
// the tiled walls and floor (grout, lane stripe, far-wall T, waterline band, baked caustics)
// as mip levels, and the ripple map of the water surface. Built once per renderer.
#pragma once

#include <array>
#include <vector>

#include "stereodock/render/render_math.h"
#include "stereodock/world/world.h"

namespace stereodock::render {
struct AppearanceOptions;
}

namespace stereodock::render::internal {

/// One mip level: w x h texels of `texel_m` metres, 3 floats (B G R albedo) per texel.
struct TextureLevel {
  int w = 0, h = 0;
  int stride = 0;  ///< texels per stored row: w + 1 (a replicated border column)
  float texel_m = 0.f, inv_texel_m = 0.f;
  float max_u = 0.f, max_v = 0.f;  ///< w - 1, h - 1 (clamp of texel coordinates)
  std::vector<float> bgr;          ///< (h + 1) rows of `stride` texels
};

/// Texture of one pool face in face coordinates (u, v) in metres from the face's corner.
struct FaceTexture {
  std::vector<TextureLevel> levels;  ///< level k has texels 2^k times level 0's
  /// Nearest texel of `level` (clamped to the face): pointer to 3 floats.
  const float* Fetch(float u, float v, int level) const {
    const TextureLevel& L = levels[level];
    int iu = static_cast<int>(u * L.inv_texel_m), iv = static_cast<int>(v * L.inv_texel_m);
    iu = std::clamp(iu, 0, L.w - 1);
    iv = std::clamp(iv, 0, L.h - 1);
    return &L.bgr[3 * (static_cast<std::size_t>(iv) * L.stride + iu)];
  }
  /// Bilinear between the 4 texels of `level` around (u, v) (clamped to the face).
  V3 Bilinear(float u, float v, int level) const {
    const TextureLevel& L = levels[level];
    const float fu = std::min(std::max(u * L.inv_texel_m - 0.5f, 0.f), L.max_u);
    const float fv = std::min(std::max(v * L.inv_texel_m - 0.5f, 0.f), L.max_v);
    const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
    const float a = fu - iu, b = fv - iv;
    // Levels carry one extra (replicated) texel column and row, so +1 is always valid.
    const float* p = &L.bgr[3 * (static_cast<std::size_t>(iv) * L.stride + iu)];
    const float* q = p + 3 * static_cast<std::size_t>(L.stride);
    const float w00 = (1 - a) * (1 - b), w10 = a * (1 - b), w01 = (1 - a) * b, w11 = a * b;
    return V3(w00 * p[0] + w10 * p[3] + w01 * q[0] + w11 * q[3],
              w00 * p[1] + w10 * p[4] + w01 * q[1] + w11 * q[4],
              w00 * p[2] + w10 * p[5] + w01 * q[2] + w11 * q[5]);
  }
};

/// Tileable ripple map of the water surface: slope (dz/dx, dz/dy) and a brightness factor.
struct RippleMap {
  int n = 0;          ///< n x n texels
  float period_m = 0.f, inv_texel_m = 0.f;
  std::vector<float> data;  ///< 3 floats per texel: slope x, slope y, brightness
  const float* Fetch(float x, float y) const {
    int ix = static_cast<int>(std::floor(x * inv_texel_m));
    int iy = static_cast<int>(std::floor(y * inv_texel_m));
    if ((n & (n - 1)) == 0) {  // power of two (the default): wrap with a mask, no division
      ix &= n - 1;
      iy &= n - 1;
    } else {
      ix %= n;
      iy %= n;
      if (ix < 0) ix += n;
      if (iy < 0) iy += n;
    }
    return &data[3 * (static_cast<std::size_t>(iy) * n + ix)];
  }
};

/// Face order as box faces: 0 -x wall, 1 +x wall (station side), 2 -y wall, 3 +y wall,
/// 4 surface (no texture), 5 floor. Face coordinates: walls x: (y + W/2, z); walls y:
/// (x + L/2, z); floor: (x + L/2, y + W/2).
struct PoolTextures {
  std::array<FaceTexture, 6> face;
  RippleMap ripple;
  float texel0_m = 0.01f;
  int levels = 0;
};

/// Face coordinates (u, v) of a point of face `f` (W frame).
inline void PoolFaceUv(const world::Pool& pool, int f, const V3& p_W, float* u, float* v) {
  const float hl = static_cast<float>(0.5 * pool.length_m), hw = static_cast<float>(0.5 * pool.width_m);
  switch (f) {
    case 0: case 1: *u = p_W.y + hw; *v = p_W.z; break;
    case 2: case 3: *u = p_W.x + hl; *v = p_W.z; break;
    default: *u = p_W.x + hl; *v = p_W.y + hw; break;
  }
}

PoolTextures BuildPoolTextures(const world::Pool& pool, const AppearanceOptions& look);

/// The procedural albedo (B G R, 0..1) at a point of a face, unfiltered (tests, textures).
V3 PoolAlbedo(const world::Pool& pool, const AppearanceOptions& look, int face, float u, float v);

}  // namespace stereodock::render::internal
