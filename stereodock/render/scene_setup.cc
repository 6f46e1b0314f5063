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
    : rig(r), world(wo), options(op) {
  width = rig.width();
  height = rig.height();
  STEREODOCK_CHECK(rig.camera(Side::kRight).width() == width && rig.camera(Side::kRight).height() == height);
  background_scale = options.background_scale;
  reduced_w = (width + background_scale - 1) / background_scale;
  reduced_h = (height + background_scale - 1) / background_scale;
  for (int c = 0; c < 2; ++c) BuildRayTables(c);
  BuildCulling();
  BuildReducedGrid();
  tex = internal::BuildPoolTextures(world.pool, options.look);
  FlattenPoolTextures();
  noise = internal::NoiseTexture(3 * width, height, options.sensor.noise_sigma, options.sensor.seed);
  BuildTransmittance(options.water.Attenuation(options.water.turbidity), &transmittance);
  const double half = options.light.led_half_angle_deg * M_PI / 180.0;
  beam_inv_se = static_cast<float>((1.0 - 1.0 / std::sqrt(2.0)) / (1.0 - std::cos(half)));
  shininess = static_cast<float>(options.light.shininess);
  BuildStation();
  for (int i = 0; i < world.marker.size(); ++i) {
    const cv::Vec3d bgr = HsvToBgr(world.marker.spheres[i].hue_deg, options.look.sphere_saturation,
                                   options.look.sphere_value);
    sphere_albedo[i] = ToV3(bgr * (1.0 / 255.0));
  }
  shadows_on = options.shadows.enabled;
  if (shadows_on) marker_shadows = internal::MarkerShadows(world);
  sky_alpha_rad = options.shadows.sky_angular_radius_deg * M_PI / 180.0;
}

void SceneRenderer::Impl::BuildRayTables(int c) {
  // Ray tables through the calibration (PixelRay inverts the distortion).
  const auto& cam = rig.camera(geometry::kSides[c]);
  const auto& K = cam.intrinsics();
  // Vignetting: 1 - v·ρ², ρ = distance from the principal point / to the farthest corner.
  const double rx = std::max(K.cx, width - 1 - K.cx), ry = std::max(K.cy, height - 1 - K.cy);
  const double inv_r2 = 1.0 / (rx * rx + ry * ry);
  auto entry = [&](double u, double v) {
    const Vec3 d = cam.PixelRay(Vec2(u, v));
    const double rho2 = ((u - K.cx) * (u - K.cx) + (v - K.cy) * (v - K.cy)) * inv_r2;
    return RayEntry{V3::From(d), static_cast<float>(1.0 - options.sensor.vignetting * rho2)};
  };
  rays[c].resize(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) rays[c][static_cast<std::size_t>(y) * width + x] = entry(x, y);
  // The view cone: bounds of the rays of the image border, 1 % wider.
  ViewCone& vc = view_cone[c];
  vc.x0 = vc.y0 = 1e9;
  vc.x1 = vc.y1 = -1e9;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (y != 0 && y != height - 1 && x != 0 && x != width - 1) continue;
      const V3& d = rays[c][static_cast<std::size_t>(y) * width + x].d;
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
  // The reduced samples: at the centres of background_scale² pixel squares.
  const int step = background_scale;
  reduced_rays[c].resize(static_cast<std::size_t>(reduced_w) * reduced_h);
  for (int i = 0; i < reduced_h; ++i)
    for (int j = 0; j < reduced_w; ++j)
      reduced_rays[c][static_cast<std::size_t>(i) * reduced_w + j] =
          entry(step * j + 0.5 * (step - 1), step * i + 0.5 * (step - 1));
  for (auto& a : reduced_ray_soa[c]) a.resize(reduced_rays[c].size());
  for (std::size_t k = 0; k < reduced_rays[c].size(); ++k) {
    reduced_ray_soa[c][0][k] = reduced_rays[c][k].d.x;
    reduced_ray_soa[c][1][k] = reduced_rays[c][k].d.y;
    reduced_ray_soa[c][2][k] = reduced_rays[c][k].d.z;
    reduced_ray_soa[c][3][k] = reduced_rays[c][k].vig;
  }
}

void SceneRenderer::Impl::BuildCulling() {
  // Culling tiles, and the reduced samples of each tile column.
  tiles_x = (width + kTile - 1) / kTile;
  tiles_y = (height + kTile - 1) / kTile;
  const int step = background_scale;
  tile_j0.assign(tiles_x + 1, reduced_w);
  for (int j = reduced_w - 1; j >= 0; --j) tile_j0[std::min(width - 1, step * j + (step - 1) / 2) / kTile] = j;
  for (int tx = tiles_x - 1; tx >= 0; --tx) tile_j0[tx] = std::min(tile_j0[tx], tile_j0[tx + 1]);
  // Culling blocks: the mean ray of each and the largest |d - axis| of its rays.
  blocks_x = (width + kBlock - 1) / kBlock;
  blocks_y = (height + kBlock - 1) / kBlock;
  for (int c = 0; c < 2; ++c) {
    block_axis[c].resize(static_cast<std::size_t>(blocks_x) * blocks_y);
    block_spread[c].resize(block_axis[c].size());
    for (int by = 0; by < blocks_y; ++by)
      for (int bx = 0; bx < blocks_x; ++bx) {
        const int x0 = bx * kBlock, y0 = by * kBlock;
        const int x1 = std::min(width, x0 + kBlock), y1 = std::min(height, y0 + kBlock);
        Vec3 sum = Vec3::Zero();
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const V3& d = rays[c][static_cast<std::size_t>(y) * width + x].d;
            sum += Vec3(d.x, d.y, d.z);
          }
        const Vec3 a = sum.normalized();
        double spread = 0.0;
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const V3& d = rays[c][static_cast<std::size_t>(y) * width + x].d;
            spread = std::max(spread, (Vec3(d.x, d.y, d.z) - a).norm());
          }
        const std::size_t b = static_cast<std::size_t>(by) * blocks_x + bx;
        block_axis[c][b] = V3::From(a);
        block_spread[c][b] = static_cast<float>(spread * 1.01 + 1e-6);
      }
  }
}

void SceneRenderer::Impl::BuildReducedGrid() {
  // Pixel <-> reduced grid (the mapping of bilinear resizing: x_src = (x + 0.5)/s - 0.5).
  auto axis = [&](int n, int ln, std::vector<int>* c, std::vector<float>* f, std::vector<int>* p0,
                  std::vector<int>* p1) {
    c->resize(n);
    f->resize(n);
    p0->assign(ln + 1, n);
    p1->assign(ln + 1, 0);
    for (int x = 0; x < n; ++x) {
      const double src = (x + 0.5) / background_scale - 0.5;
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
  axis(width, reduced_w, &sample_col, &sample_col_weight, &cell_px0, &cell_px1);
  axis(height, reduced_h, &sample_row, &sample_row_weight, &cell_py0, &cell_py1);
  hinterp_off0.resize(width);
  hinterp_off1.resize(width);
  hinterp_w1.resize(width);
  for (int x = 0; x < width; ++x) {
    hinterp_off0[x] = 3 * std::clamp(sample_col[x], 0, reduced_w - 1);
    hinterp_off1[x] = 3 * std::clamp(sample_col[x] + 1, 0, reduced_w - 1);
    hinterp_w1[x] = static_cast<std::int16_t>(std::lround(sample_col_weight[x] * 256.0f));
  }
  vinterp_row0.resize(height);
  vinterp_row1.resize(height);
  vinterp_w1.resize(height);
  for (int y = 0; y < height; ++y) {
    vinterp_row0[y] = std::clamp(sample_row[y], 0, reduced_h - 1);
    vinterp_row1[y] = std::clamp(sample_row[y] + 1, 0, reduced_h - 1);
    vinterp_w1[y] = static_cast<std::int16_t>(std::lround(sample_row_weight[y] * 16.0f));
  }
  sample_angle_rad = static_cast<float>(background_scale / rig.camera(Side::kLeft).intrinsics().fx);
}

void SceneRenderer::Impl::FlattenPoolTextures() {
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

void SceneRenderer::Impl::BuildStation() {
  // Station geometry in M (world.h): block with the hole, plate behind it and the post.
  const auto& st = world.station;
  block.lo = V3::From(Vec3(st.face_x_m, st.block_y_min_m, st.block_z_min_m));
  block.hi = V3::From(Vec3(st.back_x_m, st.block_y_max_m, st.block_z_max_m));
  block.albedo = ToV3(options.look.block_bgr);
  block.id0 = kIdBlock;
  double m = options.look.plate_margin_m;
  double py0 = std::min(st.block_y_min_m, -st.post_radius_m), py1 = std::max(st.block_y_max_m, st.post_radius_m);
  double pz0 = std::min(st.block_z_min_m, -st.post_radius_m), pz1 = std::max(st.block_z_max_m, st.post_radius_m);
  if (options.look.backing_plate) {
    for (const auto& sp : world.marker.spheres) {
      py0 = std::min(py0, sp.center_M.y() - sp.radius_m);
      py1 = std::max(py1, sp.center_M.y() + sp.radius_m);
      pz0 = std::min(pz0, sp.center_M.z() - sp.radius_m);
      pz1 = std::max(pz1, sp.center_M.z() + sp.radius_m);
    }
    m = options.look.backing_plate_margin_m;
  }
  plate.lo = V3::From(Vec3(st.back_x_m, py0 - m, pz0 - m));
  plate.hi = V3::From(Vec3(st.back_x_m + options.look.plate_thickness_m, py1 + m, pz1 + m));
  plate.albedo = ToV3(options.look.plate_bgr);
  plate.id0 = kIdPlate;
  hole_y = static_cast<float>(st.hole_y_m);
  hole_z = static_cast<float>(st.hole_z_m);
  hole_r = static_cast<float>(st.hole_radius_m);
  hole_depth = static_cast<float>(st.hole_depth_m);
  face_x = static_cast<float>(st.face_x_m);
}

}  // namespace stereodock::render
