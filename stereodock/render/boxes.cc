// The docking block (with its hole) and the mounting plate, boxes in M: the nearest hit
// along a ray (TraceBoxes; its 8-lane kernel for the rays that miss the hole is
// TraceBoxLanes, render/box_kernel.{h,cc}) and, with shadows on, the lights' visible
// fractions on them.
#include <algorithm>
#include <cmath>

#include "stereodock/render/scene_impl.h"
#include "stereodock/render/scene_lanes.h"

namespace stereodock::render {

using geometry::Vec3;
using internal::Dot;
using internal::M3;
using internal::ToV3;
using internal::kIdBlock;
using internal::kIdHole;
using internal::kIdPlate;
using internal::kNoHit;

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
        hit->albedo = ToV3(options.look.hole_bgr);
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
        marker_shadows.Visibility(p_M, to / dist, std::atan(options.shadows.led_radius_m / dist), dist));
  }
  return v;
}

}  // namespace stereodock::render
