// Lane batches of the scene renderer's AVX2 kernels that more than one stage uses (internal):
// eight pixels of a row with their rays and what the kernels give back, and the kernels
// themselves (each defined beside the scalar code it reproduces: ShadeAvx2 in shading.cc,
// WaterVeil8 in water.cc; the box lanes' kernel is render/box_kernel.h's Highway one).
#pragma once

#include <cstdint>

#include "stereodock/render/avx2_math.h"
#include "stereodock/render/box_kernel.h"
#include "stereodock/render/scene_frame.h"

namespace stereodock::render::internal {

// Eight pixels of one row for the small objects (CameraPass::CastSmallLanes), or eight box
// samples of the reduced pass: per lane the object mask (0: not in the batch) and the pixel
// ray; then what SmallQueryAvx2 found (the front object and its sample, as Cast would choose
// them) and what ShadeAvx2 made of it.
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
STEREODOCK_AVX2 void ShadeAvx2(const ShadeConsts& k, SmallLanes* sl);
// Water's B (backscatter plus the LEDs' veil) along 8 camera rays (dx, dy, dz).
STEREODOCK_AVX2 void WaterVeil8(const CameraFrame& f, __m256 dx, __m256 dy, __m256 dz, float beam_inv_se,
                                __m256* Bb, __m256* Bg, __m256* Br);
#endif

}  // namespace stereodock::render::internal
