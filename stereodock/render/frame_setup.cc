// Per-frame setup of one camera (BuildFrame): the camera's pose in W and M, the lights at
// this frame's gain, the small objects (spheres, arms, hub, post, stand, rod, occluders) with
// the image rectangles they may cover, and the culling tiles (docs/rendering.md "How it is fast").
#include <algorithm>
#include <cmath>

#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/render/scene_impl.h"

namespace stereodock::render {

using geometry::Isometry3;
using geometry::Side;
using geometry::Vec2;
using geometry::Vec3;
using internal::Cylinder;
using internal::Dot;
using internal::Led;
using internal::M3;
using internal::Normalized;
using internal::SmallObject;
using internal::SphereRect;
using internal::ToV3;
using internal::kIdMetal;
using internal::kIdOccluder;
using internal::kIdRod;
using internal::kIdSphere;
using internal::kIdStand;
using internal::kLutMax;
using internal::kLutStep;
using internal::kMaxSmall;
using internal::kNear;
using internal::kTile;

namespace internal {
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

}  // namespace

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

namespace {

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

// The small objects of a frame as they are added: each with the image rectangles it may
// cover (none: not added), at most kMaxSmall.
class SmallObjectList {
 public:
  SmallObjectList(const geometry::PinholeCamera& camera, const ViewCone& cone, CameraFrame* f)
      : camera_(camera), cone_(cone), f_(f) {
    f_->small.clear();
    f_->small_rects.clear();
  }
  void AddSphere(const Vec3& c_C, double r, std::uint8_t id, const V3& albedo, float spec) {
    const cv::Rect rect = SphereRect(camera_, cone_, c_C, r);
    if (rect.area() <= 0 || static_cast<int>(f_->small.size()) >= kMaxSmall) return;
    SmallObject ob;
    ob.kind = SmallObject::Kind::kSphere;
    ob.id = id;
    ob.albedo = albedo;
    ob.spec = spec;
    ob.c = V3::From(c_C);
    ob.r = static_cast<float>(r);
    ob.c2mr2 = static_cast<float>(c_C.squaredNorm() - r * r);
    ob.kappa = static_cast<float>(camera_.intrinsics().fx / std::sqrt(std::max(1e-12, c_C.squaredNorm() - r * r)));
    ob.c2 = static_cast<float>(c_C.squaredNorm());
    ob.reach2 = (ob.r + 1.5f / ob.kappa) * (ob.r + 1.5f / ob.kappa);
    ob.cull_r = std::sqrt(ob.reach2) * 1.01f + 1e-5f;
    ob.cull_far = std::sqrt(ob.c2);
    f_->small_rects.emplace_back(static_cast<int>(f_->small.size()), rect);
    f_->small.push_back(ob);
  }
  void AddCylinder(const Vec3& a_C, const Vec3& b_C, double r, std::uint8_t id, const V3& albedo, float spec) {
    if ((b_C - a_C).norm() < 1e-9 || static_cast<int>(f_->small.size()) >= kMaxSmall) return;
    const int index = static_cast<int>(f_->small.size());
    const std::size_t before = f_->small_rects.size();
    CapsuleRects(camera_, cone_, a_C, b_C, r, index, &f_->small_rects);
    if (f_->small_rects.size() == before) return;
    SmallObject ob;
    ob.kind = SmallObject::Kind::kCylinder;
    ob.id = id;
    ob.albedo = albedo;
    ob.spec = spec;
    ob.cyl = Cylinder::Make(V3::From(a_C), V3::From(b_C), static_cast<float>(r));
    ob.cull_far = static_cast<float>(std::max(a_C.norm(), b_C.norm())) * 1.001f;
    ob.cull_r = ob.cyl.r + ob.cull_far * 1.05f / static_cast<float>(camera_.intrinsics().fx) + 1e-5f;
    f_->small.push_back(ob);
  }

 private:
  const geometry::PinholeCamera& camera_;
  const ViewCone& cone_;
  CameraFrame* f_;
};

// Which boxes can be in front of each small object: compare the object's farthest point
// with each box's nearest point (distance from the camera centre).
void FindBoxesInFront(const BoxM& block, const BoxM& plate, CameraFrame* f) {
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
}

}  // namespace
}  // namespace internal

void SceneRenderer::Impl::BuildFrame(int cam, const Isometry3& W_T_H, const FrameEffects& fe,
                                     const V3* T, CameraFrame* f) const {
  const Side side = geometry::kSides[cam];
  const Isometry3 W_T_C = W_T_H * rig.H_T_C(side);
  const Isometry3 C_T_W = W_T_C.inverse();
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
  f->sky_W = V3::From(options.light.sky_dir_W.normalized());
  f->up_C = f->R_CW * f->up_W;
  f->sky_C = f->R_CW * f->sky_W;
  f->depth_row = f->R_WC.r2;
  f->transmittance = T;
  f->transmittance_last = static_cast<int>(kLutMax / kLutStep);
  FrameLights(cam, W_T_H, fe, f);
  FrameSmallObjects(cam, C_T_W, C_T_M, fe, f);
  internal::FindBoxesInFront(block, plate, f);
  FrameCulling(cam, C_T_M, f);
}

void SceneRenderer::Impl::FrameLights(int cam, const Isometry3& W_T_H, const FrameEffects& fe,
                                      CameraFrame* f) const {
  const Isometry3& C_T_H = rig.C_T_H(geometry::kSides[cam]);
  const double gain = options.light.gain * fe.light_gain;
  const float g = static_cast<float>(gain);
  f->ambient = static_cast<float>(options.light.ambient) * g;
  f->sky = static_cast<float>(options.light.sky) * g;
  f->sky_radiance = static_cast<float>(options.light.sky_radiance) * g;
  f->led_power = static_cast<float>(options.light.led_power) * g;
  f->led_bgr = ToV3(options.light.led_bgr);
  const double turbidity = fe.turbidity ? std::clamp(*fe.turbidity, 0.0, 1.0) : options.water.turbidity;
  f->backscatter = ToV3(options.water.Backscatter(turbidity) * gain);
  f->n_leds = 0;
  if (options.light.leds_on && options.light.led_power > 0.0) {
    const Vec3 axis_H = options.light.led_axis_H.normalized();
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
  f->led_veil = f->n_leds > 0 ? static_cast<float>(options.water.led_backscatter_dn * turbidity * gain) : 0.f;
  if (shadows_on) {
    const Isometry3 M_T_W = world.station.W_T_M.inverse();
    f->sky_M = M_T_W.linear() * options.light.sky_dir_W.normalized();
    const Vec3 leds_H[2] = {world.vehicle.led_left_H, world.vehicle.led_right_H};
    for (int k = 0; k < f->n_leds; ++k) f->led_M[k] = M_T_W * (W_T_H * leds_H[k]);
  }

  // Static irradiance of the pool faces (inward normals), before the depth dimming.
  const V3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const float gf = static_cast<float>(options.light.ground_fraction);
  for (int k = 0; k < 6; ++k) {
    const float hemi = gf + (1.f - gf) * (0.5f + 0.5f * Dot(normals[k], f->up_W));
    f->pool_irradiance[k] = f->ambient * hemi + f->sky * std::max(0.f, Dot(normals[k], f->sky_W));
  }
  // What a bubble reflects: the bright surface above, the lit floor below, water aside.
  const cv::Vec3d& tile = options.look.tile_bgr;
  const float a_tile = static_cast<float>((tile[0] + tile[1] + tile[2]) / 3.0);
  f->env_up = V3(1.0f, 0.98f, 0.94f) * (std::min(f->sky_radiance, 1.2f) * 255.f * 0.8f);
  f->env_down = (f->transmittance[static_cast<int>(0.75f / kLutStep)] * (f->pool_irradiance[5] * a_tile * 255.f));
  f->env_side = (f->backscatter + f->env_up) * 0.5f;
}

void SceneRenderer::Impl::FrameSmallObjects(int cam, const Isometry3& C_T_W, const Isometry3& C_T_M,
                                            const FrameEffects& fe, CameraFrame* f) const {
  const Isometry3& C_T_H = rig.C_T_H(geometry::kSides[cam]);
  internal::SmallObjectList list(rig.camera(geometry::kSides[cam]), view_cone[cam], f);
  const float spec = static_cast<float>(options.light.specular);
  const auto& st = world.station;
  const V3 metal = ToV3(options.look.metal_bgr);
  const float metal_spec = spec * static_cast<float>(options.look.metal_gloss);
  for (int i = 0; i < world.marker.size(); ++i) {
    const auto& sp = world.marker.spheres[i];
    list.AddSphere(C_T_M * sp.center_M, sp.radius_m, static_cast<std::uint8_t>(kIdSphere + i), sphere_albedo[i],
                   spec);
    list.AddCylinder(C_T_M * Vec3::Zero(), C_T_M * sp.center_M, st.arm_radius_m, kIdMetal, metal, metal_spec);
  }
  list.AddSphere(C_T_M * Vec3::Zero(), st.post_radius_m, kIdMetal, metal, metal_spec);  // hub
  list.AddCylinder(C_T_M * Vec3::Zero(), C_T_M * Vec3(st.back_x_m, 0, 0), st.post_radius_m, kIdMetal, metal,
                   metal_spec);
  {
    // Stand: from under the plate straight down (z_W) to the floor.
    const Vec3 top_M(st.back_x_m + 0.5 * options.look.plate_thickness_m, 0.5 * (plate.lo.y + plate.hi.y), plate.hi.z);
    const Vec3 top_W = world.station.W_T_M * top_M;
    const Vec3 bottom_W(top_W.x(), top_W.y(), world.pool.depth_m);
    if (bottom_W.z() > top_W.z())
      list.AddCylinder(C_T_W * top_W, C_T_W * bottom_W, options.look.stand_radius_m, kIdStand,
                       ToV3(options.look.stand_bgr), 0.f);
  }
  const V3 rod = ToV3(options.look.rod_bgr);
  list.AddCylinder(C_T_H * world.vehicle.rod_base_H, C_T_H * world.vehicle.rod_tip_H, world.vehicle.rod_radius_m,
                   kIdRod, rod, 2.f * spec);
  list.AddSphere(C_T_H * world.vehicle.rod_tip_H, world.vehicle.rod_radius_m, kIdRod, rod, 2.f * spec);
  for (int k = 0; k < static_cast<int>(fe.occluders.size()); ++k) {
    const Occluder& oc = fe.occluders[k];
    list.AddSphere(C_T_W * oc.center_W, oc.radius_m, static_cast<std::uint8_t>(kIdOccluder + k), ToV3(oc.bgr), 0.f);
  }
}

void SceneRenderer::Impl::FrameCulling(int cam, const Isometry3& C_T_M, CameraFrame* f) const {
  const auto& camera = rig.camera(geometry::kSides[cam]);
  f->tile_small.assign(static_cast<std::size_t>(tiles_x) * tiles_y, 0);
  f->tile_big.assign(static_cast<std::size_t>(tiles_x) * tiles_y, 0);
  auto mark = [&](const cv::Rect& r, auto&& fn) {
    if (r.area() <= 0) return;
    for (int ty = r.y / kTile; ty <= (r.y + r.height - 1) / kTile; ++ty)
      for (int tx = r.x / kTile; tx <= (r.x + r.width - 1) / kTile; ++tx) fn(ty * tiles_x + tx);
  };
  for (const auto& kr : f->small_rects)
    mark(kr.second, [&](int t) { f->tile_small[t] |= (std::uint64_t{1} << kr.first); });
  f->row_small.assign(height, 0);
  f->col_small.assign(width, 0);
  for (const auto& kr : f->small_rects) {
    const std::uint64_t bit = std::uint64_t{1} << kr.first;
    const cv::Rect& r = kr.second;
    for (int y = r.y; y < r.y + r.height; ++y) f->row_small[y] |= bit;
    for (int x = r.x; x < r.x + r.width; ++x) f->col_small[x] |= bit;
  }
  mark(internal::BoxRect(camera, view_cone[cam], C_T_M, block.lo, block.hi), [&](int t) { f->tile_big[t] |= 1; });
  mark(internal::BoxRect(camera, view_cone[cam], C_T_M, plate.lo, plate.hi), [&](int t) { f->tile_big[t] |= 2; });
}

}  // namespace stereodock::render
