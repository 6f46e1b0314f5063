// The renderer's box-tracing kernel (render/boxes.cc, docs/simd.md): TraceBoxes, the nearest
// of the docking block and the mounting plate along a camera ray, for the 8 rays of a lane
// batch (CameraPass::CastBoxLanes), as one Highway kernel beside its plain C++ reference,
// the same values on every target of common/simd.h (tests/common/simd_equivalence_test.cc).
// No OpenCV, so that it builds for the aarch64 harness (scripts/cross-aarch64.sh).
#pragma once

#include <cstdint>

#include "stereodock/render/render_math.h"

namespace stereodock::render::internal {

// Eight pixels of one row whose background is ray-cast at full resolution and that no small
// object reaches: per lane the pixel ray and the boxes to test (bit 0 block, bit 1 plate;
// -1: not in the batch); TraceBoxLanes gives the nearest box (1 block, 2 plate, 0 none),
// its entry t and face, and whether the ray enters the hole (then TraceBoxes decides).
struct BoxLanes {
  alignas(32) float dx[8], dy[8], dz[8], t[8];
  alignas(32) std::int32_t bits[8], which[8], face[8], hole[8];
};
// The boxes of TraceBoxes in M, for TraceBoxLanes.
struct BoxConsts {
  M3 R_MC;
  V3 o_M, block_lo, block_hi, plate_lo, plate_hi;
  float hole_y, hole_z, hole_r;
};

/// TraceBoxes' operations for every lane of `bl` (also those with bits -1): d = R_MC d_C,
/// its reciprocal, internal::IntersectBox with both boxes, the block where its bit is set
/// and it is hit, the plate where its bit is set and it is nearer; `hole` (-1 or 0) where
/// the block is entered through face 0 within the hole's radius. `t` is kNoHit and
/// `which` 0 where no box is hit; `face` is the chosen box's (the block's when none) face
/// from the rule of IntersectBox, also for a box it misses.
void TraceBoxLanes(const BoxConsts& k, BoxLanes* bl);
void TraceBoxLanesScalar(const BoxConsts& k, BoxLanes* bl);

}  // namespace stereodock::render::internal
