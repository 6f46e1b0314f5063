// The box-tracing kernel (render/box_kernel.h): the scalar reference and one Highway kernel,
// compiled for every target of common/simd_targets.h (hwy/foreach_target.h re-includes this
// file once per target). Compiled with -ffp-contract=off (stereodock/CMakeLists.txt): every
// product and sum rounds as in the reference. The lanes are the batch's 8, in vectors of up
// to 8 floats (two of 4 on the 128-bit targets); min and max are std::min / std::max
// exactly (NaNs go where the scalar code sends them: MinOf, MaxOf), the reciprocal an IEEE
// division, the faces integer lanes.
#include "stereodock/common/simd_targets.h"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "stereodock/render/box_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "stereodock/render/box_kernel.h"

#ifndef STEREODOCK_RENDER_BOX_KERNEL_ONCE_
#define STEREODOCK_RENDER_BOX_KERNEL_ONCE_
namespace stereodock::render::internal {
namespace {

// IntersectBox's entry t (kNoHit when missed) and its face rule, also for a miss.
float IntersectBoxLane(const V3& o, const V3& inv, const V3& lo, const V3& hi, int* face) {
  const float tx0 = (lo.x - o.x) * inv.x, tx1 = (hi.x - o.x) * inv.x;
  const float ty0 = (lo.y - o.y) * inv.y, ty1 = (hi.y - o.y) * inv.y;
  const float tz0 = (lo.z - o.z) * inv.z, tz1 = (hi.z - o.z) * inv.z;
  const float nx = std::min(tx0, tx1), fx = std::max(tx0, tx1);
  const float ny = std::min(ty0, ty1), fy = std::max(ty0, ty1);
  const float nz = std::min(tz0, tz1), fz = std::max(tz0, tz1);
  const float tin = std::max(nx, std::max(ny, nz));
  const float tout = std::min(fx, std::min(fy, fz));
  if (tin == nx) *face = inv.x > 0.f ? 0 : 1;
  else if (tin == ny) *face = inv.y > 0.f ? 2 : 3;
  else *face = inv.z > 0.f ? 4 : 5;
  return tin <= tout && !(tin <= 0.f) ? tin : kNoHit;
}

}  // namespace

void TraceBoxLanesScalar(const BoxConsts& k, BoxLanes* bl) {
  for (int i = 0; i < 8; ++i) {
    const V3 d = k.R_MC * V3(bl->dx[i], bl->dy[i], bl->dz[i]);
    const V3 inv(1.f / d.x, 1.f / d.y, 1.f / d.z);
    int fb = 0, fp = 0;
    const float tb = IntersectBoxLane(k.o_M, inv, k.block_lo, k.block_hi, &fb);
    const float tp = IntersectBoxLane(k.o_M, inv, k.plate_lo, k.plate_hi, &fp);
    const bool use_b = (bl->bits[i] & 1) > 0 && tb < kNoHit;
    const float t1 = use_b ? tb : kNoHit;
    const float qy = (k.o_M.y + d.y * tb) - k.hole_y, qz = (k.o_M.z + d.z * tb) - k.hole_z;
    const bool in_hole = use_b && fb == 0 && qy * qy + qz * qz < k.hole_r * k.hole_r;
    const bool use_p = (bl->bits[i] & 2) > 0 && tp < t1;
    bl->t[i] = use_p ? tp : t1;
    bl->face[i] = use_p ? fp : fb;
    bl->which[i] = use_p ? 2 : use_b ? 1 : 0;
    bl->hole[i] = in_hole ? -1 : 0;
  }
}

}  // namespace stereodock::render::internal
#endif

HWY_BEFORE_NAMESPACE();
namespace stereodock::render::internal::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
using DF = hn::CappedTag<float, 8>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using MF = hn::Mask<DF>;

// std::min(a, b) = (b < a) ? b : a; std::max(a, b) = (a < b) ? b : a. On x86 these are
// minps(b, a) and maxps(b, a) exactly (NaNs and signed zeros included: both return their
// second operand unless the comparison holds), which is how Highway's Min and Max compile
// there; elsewhere (NEON's fmin/fmax propagate NaNs) a compare and a select.
HWY_INLINE VF MinOf(VF a, VF b) {
#if HWY_ARCH_X86
  return hn::Min(b, a);
#else
  return hn::IfThenElse(hn::Lt(b, a), b, a);
#endif
}
HWY_INLINE VF MaxOf(VF a, VF b) {
#if HWY_ARCH_X86
  return hn::Max(b, a);
#else
  return hn::IfThenElse(hn::Lt(a, b), b, a);
#endif
}

HWY_INLINE VF Dot(const V3& r, VF x, VF y, VF z) {
  const DF df;
  return hn::Add(hn::Add(hn::Mul(hn::Set(df, r.x), x), hn::Mul(hn::Set(df, r.y), y)), hn::Mul(hn::Set(df, r.z), z));
}

// IntersectBoxLane for a vector of rays: entry t (kNoHit when missed) and face.
HWY_INLINE VF IntersectBox(VF ox, VF oy, VF oz, VF ix, VF iy, VF iz, const V3& lo, const V3& hi, hn::Vec<DI>* face) {
  const DF df;
  const DI di;
  const VF tx0 = hn::Mul(hn::Sub(hn::Set(df, lo.x), ox), ix), tx1 = hn::Mul(hn::Sub(hn::Set(df, hi.x), ox), ix);
  const VF ty0 = hn::Mul(hn::Sub(hn::Set(df, lo.y), oy), iy), ty1 = hn::Mul(hn::Sub(hn::Set(df, hi.y), oy), iy);
  const VF tz0 = hn::Mul(hn::Sub(hn::Set(df, lo.z), oz), iz), tz1 = hn::Mul(hn::Sub(hn::Set(df, hi.z), oz), iz);
  const VF nx = MinOf(tx0, tx1), fx = MaxOf(tx0, tx1);
  const VF ny = MinOf(ty0, ty1), fy = MaxOf(ty0, ty1);
  const VF nz = MinOf(tz0, tz1), fz = MaxOf(tz0, tz1);
  const VF tin = MaxOf(nx, MaxOf(ny, nz));
  const VF tout = MinOf(fx, MinOf(fy, fz));
  const VF zero = hn::Zero(df);
  // !(tin <= tout) || tin <= 0 is a miss; with tin <= tout (false for a NaN tin), !(tin <= 0)
  // is tin > 0.
  const MF ok = hn::And(hn::Le(tin, tout), hn::Gt(tin, zero));
  // Faces 1, 3, 5 less 1 where the reciprocal is positive (all-ones mask lanes are -1).
  const auto fxs = hn::Add(hn::Set(di, 1), hn::VecFromMask(di, hn::RebindMask(di, hn::Gt(ix, zero))));
  const auto fys = hn::Add(hn::Set(di, 3), hn::VecFromMask(di, hn::RebindMask(di, hn::Gt(iy, zero))));
  const auto fzs = hn::Add(hn::Set(di, 5), hn::VecFromMask(di, hn::RebindMask(di, hn::Gt(iz, zero))));
  *face = hn::IfThenElse(hn::RebindMask(di, hn::Eq(tin, nx)), fxs,
                         hn::IfThenElse(hn::RebindMask(di, hn::Eq(tin, ny)), fys, fzs));
  return hn::IfThenElse(ok, tin, hn::Set(df, kNoHit));
}

// The lanes i .. i + N - 1 of the batch.
HWY_INLINE void TraceVector(const BoxConsts& k, BoxLanes* bl, size_t i) {
  const DF df;
  const DI di;
  const VF cx = hn::Load(df, bl->dx + i), cy = hn::Load(df, bl->dy + i), cz = hn::Load(df, bl->dz + i);
  const VF dx = Dot(k.R_MC.r0, cx, cy, cz), dy = Dot(k.R_MC.r1, cx, cy, cz), dz = Dot(k.R_MC.r2, cx, cy, cz);
  const VF one = hn::Set(df, 1.f);
  const VF ix = hn::Div(one, dx), iy = hn::Div(one, dy), iz = hn::Div(one, dz);
  const VF ox = hn::Set(df, k.o_M.x), oy = hn::Set(df, k.o_M.y), oz = hn::Set(df, k.o_M.z);
  const auto bits = hn::Load(di, bl->bits + i);
  const MF want_block = hn::RebindMask(df, hn::Gt(hn::And(bits, hn::Set(di, 1)), hn::Zero(di)));
  const MF want_plate = hn::RebindMask(df, hn::Gt(hn::And(bits, hn::Set(di, 2)), hn::Zero(di)));
  hn::Vec<DI> fb, fp;
  const VF tb = IntersectBox(ox, oy, oz, ix, iy, iz, k.block_lo, k.block_hi, &fb);
  const VF tp = IntersectBox(ox, oy, oz, ix, iy, iz, k.plate_lo, k.plate_hi, &fp);
  const VF nohit = hn::Set(df, kNoHit);
  const MF use_b = hn::And(want_block, hn::Lt(tb, nohit));
  const VF t1 = hn::IfThenElse(use_b, tb, nohit);
  // The hole: entering the block's face 0 within the hole's radius.
  const VF qy = hn::Sub(hn::Add(oy, hn::Mul(dy, tb)), hn::Set(df, k.hole_y));
  const VF qz = hn::Sub(hn::Add(oz, hn::Mul(dz, tb)), hn::Set(df, k.hole_z));
  const MF in_hole = hn::And(hn::And(use_b, hn::RebindMask(df, hn::Eq(fb, hn::Zero(di)))),
                             hn::Lt(hn::Add(hn::Mul(qy, qy), hn::Mul(qz, qz)), hn::Set(df, k.hole_r * k.hole_r)));
  const MF use_p = hn::And(want_plate, hn::Lt(tp, t1));
  hn::Store(hn::IfThenElse(use_p, tp, t1), df, bl->t + i);
  hn::Store(hn::IfThenElse(hn::RebindMask(di, use_p), fp, fb), di, bl->face + i);
  const auto which = hn::IfThenElse(hn::RebindMask(di, use_p), hn::Set(di, 2),
                                    hn::IfThenElseZero(hn::RebindMask(di, use_b), hn::Set(di, 1)));
  hn::Store(which, di, bl->which + i);
  hn::Store(hn::VecFromMask(di, hn::RebindMask(di, in_hole)), di, bl->hole + i);
}
#endif

void TraceBoxLanesHwy(const BoxConsts* k, BoxLanes* bl) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  // Highway's fallback (CPUs without SSSE3) runs the reference (common/simd.h).
  TraceBoxLanesScalar(*k, bl);
#else
  const size_t n = hn::Lanes(DF());
  for (size_t i = 0; i < 8; i += n) TraceVector(*k, bl, i);
#endif
}

}  // namespace stereodock::render::internal::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "stereodock/common/simd.h"

namespace stereodock::render::internal {

HWY_EXPORT(TraceBoxLanesHwy);

void TraceBoxLanes(const BoxConsts& k, BoxLanes* bl) {
  if (simd::ActiveTarget() == simd::Target::kScalar) return TraceBoxLanesScalar(k, bl);
  HWY_DYNAMIC_DISPATCH(TraceBoxLanesHwy)(&k, bl);
}

}  // namespace stereodock::render::internal
#endif  // HWY_ONCE
