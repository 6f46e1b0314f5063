// Procedural pool textures: tiles and grout, lane stripe and T targets, waterline band,
// static caustics on the floor, prefiltered into mip levels; the surface's ripple map.
#include "stereodock/render/pool_textures.h"

#include <cmath>

#include "stereodock/render/scene_renderer.h"

namespace stereodock::render::internal {
namespace {

constexpr float kTwoPi = 6.28318530718f;
constexpr int kLevels = 5;           // 1, 2, 4, 8, 16 cm
constexpr float kTexel0 = 0.01f;     // level-0 texel, m
constexpr int kSuper = 4;            // level-0 prefilter: kSuper² samples per texel
constexpr float kWaterlineBand = 0.08f;  // darker tile band below the surface, m
constexpr float kStripeEnd = 0.35f;  // lane line ends this far from the end walls, m

V3 FromVec(const cv::Vec3d& v) {
  return V3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
}

// A network of thin bright lines where a warped wave sum crosses zero (pool caustics).
float Caustic(float x, float y) {
  const float px = x / 0.35f, py = y / 0.35f;
  const float a = std::sin(2.1f * px + 1.7f * std::sin(1.3f * py)) +
                  std::sin(1.9f * py + 1.5f * std::sin(1.1f * px + 0.7f));
  const float b = std::sin(1.6f * (px + py) + 1.2f * std::sin(2.3f * px - 0.4f));
  const float s = a + 0.7f * b;
  return std::exp(-(s * s) / 0.08f);
}

}  // namespace

V3 PoolAlbedo(const world::Pool& pool, const AppearanceOptions& look, int face, float u, float v) {
  const float T = static_cast<float>(look.tile_size_m), g = static_cast<float>(look.grout_width_m);
  const float hl = static_cast<float>(0.5 * pool.length_m), hw = static_cast<float>(0.5 * pool.width_m);
  const float depth = static_cast<float>(pool.depth_m);
  const float sw = static_cast<float>(0.5 * look.stripe_width_m);
  // Tile grid: from the face's corner (walls: from the waterline down).
  const float fu = u - T * std::floor(u / T), fv = v - T * std::floor(v / T);
  const bool grout = fu < g || fv < g;
  V3 albedo = FromVec(look.tile_bgr);
  bool stripe = false;
  if (face == 5) {
    const float x = u - hl, y = v - hw;
    const float end = hl - kStripeEnd;
    stripe = (std::abs(y) < sw && std::abs(x) < end) ||
             (std::abs(std::abs(x) - end) < sw && std::abs(y) < 2.0f * sw + 0.15f);
  } else if (face == 0 || face == 1) {
    // The end walls' T target: a vertical bar from the floor, a cross bar at its top.
    const float y = u - hw, z = v;
    const float top = std::min(0.2f, 0.3f * depth);
    stripe = (std::abs(y) < sw && z > top) ||
             (std::abs(z - top - sw) < sw && std::abs(y) < 2.0f * sw + 0.05f);
  }
  if (stripe) albedo = FromVec(look.stripe_bgr);
  if (face <= 3 && v < kWaterlineBand) albedo = albedo * 0.45f;
  if (grout) albedo = FromVec(look.grout_bgr);
  if (face == 5 && look.caustics > 0.0) {
    const float x = u - hl, y = v - hw;
    albedo = albedo * (1.0f + static_cast<float>(look.caustics) * Caustic(x, y));
  }
  return albedo;
}

PoolTextures BuildPoolTextures(const world::Pool& pool, const AppearanceOptions& look) {
  PoolTextures out;
  out.texel0_m = kTexel0;
  out.levels = kLevels;
  const float L = static_cast<float>(pool.length_m), W = static_cast<float>(pool.width_m),
              D = static_cast<float>(pool.depth_m);
  const float sizes[6][2] = {{W, D}, {W, D}, {L, D}, {L, D}, {L, W}, {L, W}};
  for (int f = 0; f < 6; ++f) {
    if (f == 4) continue;  // the surface is shaded, not textured
    FaceTexture& ft = out.face[f];
    ft.levels.resize(kLevels);
    TextureLevel& l0 = ft.levels[0];
    l0.texel_m = kTexel0;
    l0.inv_texel_m = 1.0f / kTexel0;
    l0.w = std::max(1, static_cast<int>(std::ceil(sizes[f][0] / kTexel0)));
    l0.h = std::max(1, static_cast<int>(std::ceil(sizes[f][1] / kTexel0)));
    l0.bgr.assign(3 * static_cast<std::size_t>(l0.w) * l0.h, 0.f);
    for (int iv = 0; iv < l0.h; ++iv) {
      for (int iu = 0; iu < l0.w; ++iu) {
        V3 acc(0, 0, 0);
        for (int sv = 0; sv < kSuper; ++sv)
          for (int su = 0; su < kSuper; ++su)
            acc += PoolAlbedo(pool, look, f, (iu + (su + 0.5f) / kSuper) * kTexel0,
                              (iv + (sv + 0.5f) / kSuper) * kTexel0);
        acc = acc * (1.0f / (kSuper * kSuper));
        float* t = &l0.bgr[3 * (static_cast<std::size_t>(iv) * l0.w + iu)];
        t[0] = acc.x;
        t[1] = acc.y;
        t[2] = acc.z;
      }
    }
    for (int k = 1; k < kLevels; ++k) {  // (built unpadded, padded below)
      const TextureLevel& p = ft.levels[k - 1];
      TextureLevel& q = ft.levels[k];
      q.texel_m = 2.0f * p.texel_m;
      q.inv_texel_m = 1.0f / q.texel_m;
      q.w = std::max(1, (p.w + 1) / 2);
      q.h = std::max(1, (p.h + 1) / 2);
      q.bgr.assign(3 * static_cast<std::size_t>(q.w) * q.h, 0.f);
      for (int iv = 0; iv < q.h; ++iv) {
        for (int iu = 0; iu < q.w; ++iu) {
          for (int c = 0; c < 3; ++c) {
            float s = 0.f;
            for (int dv = 0; dv < 2; ++dv)
              for (int du = 0; du < 2; ++du) {
                const int su = std::min(p.w - 1, 2 * iu + du), sv = std::min(p.h - 1, 2 * iv + dv);
                s += p.bgr[3 * (static_cast<std::size_t>(sv) * p.w + su) + c];
              }
            q.bgr[3 * (static_cast<std::size_t>(iv) * q.w + iu) + c] = 0.25f * s;
          }
        }
      }
    }
  }

  // Pad every level with a replicated column and row (bilinear reads texel + 1), and one
  // float at the end.
  for (int f = 0; f < 6; ++f) {
    for (TextureLevel& lv : out.face[f].levels) {
      // One float more: 4-wide loads of a texel's 3 channels (scene renderer).
      std::vector<float> padded(3 * static_cast<std::size_t>(lv.w + 1) * (lv.h + 1) + 1, 0.f);
      for (int iv = 0; iv <= lv.h; ++iv)
        for (int iu = 0; iu <= lv.w; ++iu)
          for (int c = 0; c < 3; ++c)
            padded[3 * (static_cast<std::size_t>(iv) * (lv.w + 1) + iu) + c] =
                lv.bgr[3 * (static_cast<std::size_t>(std::min(iv, lv.h - 1)) * lv.w + std::min(iu, lv.w - 1)) + c];
      lv.bgr.swap(padded);
      lv.stride = lv.w + 1;
      lv.max_u = static_cast<float>(lv.w - 1);
      lv.max_v = static_cast<float>(lv.h - 1);
    }
  }

  // Ripples: a tileable sum of waves with integer wave numbers over the period.
  RippleMap& r = out.ripple;
  r.n = 64;
  r.period_m = 0.64f;
  r.inv_texel_m = r.n / r.period_m;
  r.data.assign(3 * static_cast<std::size_t>(r.n) * r.n, 0.f);
  struct Wave {
    int m, n;
    float amp_m, phase;
  };
  const Wave waves[] = {{3, 1, 0.0012f, 0.3f}, {-1, 4, 0.0010f, 1.9f}, {5, -3, 0.0006f, 4.1f},
                        {2, 6, 0.0005f, 2.6f}, {-7, 2, 0.0003f, 0.9f}};
  float max_h = 0.f;
  for (const Wave& w : waves) max_h += w.amp_m;
  for (int iy = 0; iy < r.n; ++iy) {
    for (int ix = 0; ix < r.n; ++ix) {
      const float x = (ix + 0.5f) / r.inv_texel_m, y = (iy + 0.5f) / r.inv_texel_m;
      float h = 0.f, gx = 0.f, gy = 0.f;
      for (const Wave& w : waves) {
        const float kx = kTwoPi * w.m / r.period_m, ky = kTwoPi * w.n / r.period_m;
        const float ph = kx * x + ky * y + w.phase;
        h += w.amp_m * std::sin(ph);
        gx += w.amp_m * kx * std::cos(ph);
        gy += w.amp_m * ky * std::cos(ph);
      }
      float* t = &r.data[3 * (static_cast<std::size_t>(iy) * r.n + ix)];
      t[0] = gx;
      t[1] = gy;
      t[2] = 1.0f + 0.12f * h / max_h;
    }
  }
  return out;
}

}  // namespace stereodock::render::internal
