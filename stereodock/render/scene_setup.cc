// SceneRenderer's precomputed tables (Impl's constructor): per-camera ray tables through the
// lens distortion, view cones and culling blocks, the reduced background grid and its
// interpolation weights, the pool textures (also flattened for PoolRow's AVX2 stage), the
// noise texture, the transmittance table and the station's boxes in M.
#include <algorithm>
#include <cmath>

#include "stereodock/common/check.h"
#include "stereodock/render/marker_renderer.h"
#include "stereodock/render/scene_impl.h"

namespace stereodock::render {

using geometry::Side;
using geometry::Vec2;
using geometry::Vec3;
using internal::BuildTransmittance;
using internal::ToV3;
using internal::kBlock;
using internal::kIdBlock;
using internal::kIdPlate;
using internal::kTile;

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

}  // namespace stereodock::render
