// The SIMD layer's equivalence harness (docs/simd.md): every kernel written with the layer
// runs on every target this build and CPU have (common/simd.h) and must give its scalar
// reference's bytes, on seeded random inputs of random shapes (row tails, strides, sizes of
// zero; colour kernels with every gate). Builds without OpenCV: scripts/cross-aarch64.sh runs it under qemu-aarch64 too.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/common/check.h"
#include "stereodock/common/simd.h"
#include "stereodock/estimation/fitness_section.h"
#include "stereodock/estimation/frame_digest.h"
#include "stereodock/render/box_kernel.h"
#include "stereodock/render/upsample_kernel.h"
#include "stereodock/vision/hue_kernel.h"

namespace stereodock {
namespace {

using simd::Target;

std::string Names(const std::vector<Target>& targets) {
  std::string s;
  for (const Target t : targets) s += std::string(s.empty() ? "" : " ") + simd::TargetName(t);
  return s;
}

TEST(SimdLayerTest, ListsScalarLastAndTheActiveTarget) {
  const std::vector<Target>& targets = simd::AvailableTargets();
  std::printf("SIMD targets of this build and CPU: %s; active: %s\n", Names(targets).c_str(),
              simd::TargetName(simd::ActiveTarget()));
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(targets.back(), Target::kScalar);
  EXPECT_TRUE(simd::IsAvailable(simd::ActiveTarget()));
#if defined(__x86_64__)
  EXPECT_FALSE(simd::IsAvailable(Target::kNeon));
#elif defined(__aarch64__)
  EXPECT_TRUE(simd::IsAvailable(Target::kNeon));
#endif
}

TEST(SimdLayerTest, NamesRoundTripAndUnknownNamesAreRefused) {
  for (const Target t : {Target::kScalar, Target::kSsse3, Target::kSse4, Target::kAvx2,
                         Target::kAvx512, Target::kNeon}) {
    Target back = Target::kScalar;
    ASSERT_TRUE(simd::ParseTarget(simd::TargetName(t), &back)) << simd::TargetName(t);
    EXPECT_EQ(back, t);
  }
  Target t;
  EXPECT_FALSE(simd::ParseTarget("sse2", &t));
  EXPECT_FALSE(simd::ParseTarget("AVX2", &t));
  EXPECT_FALSE(simd::ParseTarget("", &t));
}

TEST(SimdLayerTest, TheSwitchForcesAndRestores) {
  const Target before = simd::ActiveTarget();
  const bool was_forced = simd::TargetIsForced();
  for (const Target t : simd::AvailableTargets()) {
    simd::ScopedTarget scoped(t);
    EXPECT_EQ(simd::ActiveTarget(), t);
    EXPECT_TRUE(simd::TargetIsForced());
  }
  EXPECT_EQ(simd::ActiveTarget(), before);
  EXPECT_EQ(simd::TargetIsForced(), was_forced);
#if defined(__x86_64__)
  EXPECT_THROW(simd::SetTarget(Target::kNeon), InvariantError);
#else
  EXPECT_THROW(simd::SetTarget(Target::kAvx2), InvariantError);
#endif
  EXPECT_EQ(simd::ActiveTarget(), before);
}

// Runs `check` (which compares one random case on the active target with the reference) on
// `cases` seeded cases for every available target.
template <class Check>
void OnEveryTarget(std::uint64_t seed, int cases, Check check) {
  for (const Target t : simd::AvailableTargets()) {
    simd::ScopedTarget scoped(t);
    std::mt19937_64 rng(seed);
    for (int c = 0; c < cases; ++c) {
      SCOPED_TRACE(std::string("target ") + simd::TargetName(t) + ", case " + std::to_string(c));
      check(rng);
      if (testing::Test::HasFailure()) return;
    }
  }
}

std::vector<unsigned char> RandomBytes(std::mt19937_64& rng, std::size_t n) {
  std::vector<unsigned char> v(n);
  // Uniform bytes, or a few levels (long runs of equal words, as in a flat image).
  const bool flat = rng() % 4 == 0;
  for (auto& b : v) b = static_cast<unsigned char>(flat ? 0x40 * (rng() % 4) : rng());
  return v;
}

TEST(SimdEquivalenceTest, FrameDigestOnEveryTargetIsTheReferences) {
  OnEveryTarget(17, 200, [](std::mt19937_64& rng) {
    const std::size_t row_bytes = rng() % 3 == 0 ? rng() % 64 : rng() % 2500;
    const int rows = static_cast<int>(rng() % 9);
    const std::size_t stride = row_bytes + rng() % 70;
    const std::size_t offset = rng() % 64;  // unaligned rows
    const std::vector<unsigned char> bytes = RandomBytes(rng, offset + stride * rows + 1);
    const unsigned char* data = bytes.data() + offset;
    const auto want = estimation::internal::DigestRowsScalar(data, stride, rows, row_bytes);
    const auto got = estimation::internal::DigestRows(data, stride, rows, row_bytes);
    EXPECT_EQ(got.hash, want.hash) << row_bytes << " x " << rows << ", stride " << stride;
    EXPECT_EQ(got.total, want.total) << row_bytes << " x " << rows << ", stride " << stride;
  });
}

// Random pattern sections through random affine maps onto random code images, clipped or
// (when the footprint fits) not; the maps keep every local coordinate in [0, 32768), as the
// fitness does.
TEST(SimdEquivalenceTest, FitnessSectionSumOnEveryTargetIsTheReferences) {
  OnEveryTarget(18, 300, [](std::mt19937_64& rng) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const int n = static_cast<int>(rng() % 200);
    const int padded = (n + estimation::internal::kSectionPadding - 1) / estimation::internal::kSectionPadding *
                       estimation::internal::kSectionPadding;
    std::vector<float> u(padded, 0.0f), v(padded, 0.0f);
    for (int j = 0; j < n; ++j) {
      u[j] = unit(rng);
      v[j] = unit(rng);
    }
    estimation::internal::SectionMap m{};
    const float scale = static_cast<float>(1 + rng() % 60);
    m.m00 = scale * unit(rng);
    m.m01 = scale * unit(rng);
    m.m10 = scale * unit(rng);
    m.m11 = scale * unit(rng);
    // Local coordinates lie in [ox - ext_x, ox + ext_x]: at least 0.5 from 0.
    const float ext_x = std::abs(m.m00) + std::abs(m.m01), ext_y = std::abs(m.m10) + std::abs(m.m11);
    m.ox = ext_x + 0.5f + 3.0f * (unit(rng) + 1.0f);
    m.oy = ext_y + 0.5f + 3.0f * (unit(rng) + 1.0f);
    const int span_x = static_cast<int>(m.ox + ext_x) + 1, span_y = static_cast<int>(m.oy + ext_y) + 1;
    const bool clip = rng() % 3 != 0;
    const int width = (clip ? 1 : span_x) + static_cast<int>(rng() % 150);
    const int height = (clip ? 1 : span_y) + static_cast<int>(rng() % 150);
    const int step = width + static_cast<int>(rng() % 40);
    if (clip) {  // anywhere, also wholly off the raster
      m.x0 = static_cast<int>(rng() % (width + 2 * span_x)) - span_x;
      m.y0 = static_cast<int>(rng() % (height + 2 * span_y)) - span_y;
    } else {  // the whole footprint on the raster
      m.x0 = static_cast<int>(rng() % (width - span_x + 1));
      m.y0 = static_cast<int>(rng() % (height - span_y + 1));
    }
    const std::vector<unsigned char> code = RandomBytes(rng, static_cast<std::size_t>(step) * height);
    const estimation::internal::CodeRaster raster{code.data(), step, width, height};
    const std::uint32_t mask = 1u << (rng() % 8);
    // The section, and its first half as a second one; the job twice, the second with
    // another bit.
    const estimation::internal::SectionPoints sections[2] = {{u.data(), v.data(), n}, {u.data(), v.data(), n / 2}};
    const estimation::internal::SectionJob jobs[2] = {{m, raster, mask, clip}, {m, raster, mask ^ 0x81u, clip}};
    std::uint32_t want[4], got[4];
    estimation::internal::SumSectionsScalar(jobs, 2, sections, 2, want);
    estimation::internal::SumSections(jobs, 2, sections, 2, got);
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(got[k], want[k]) << "sum " << k << ", " << n << " points, " << width << " x " << height
                                 << (clip ? ", clipped" : "");
  });
}

// Random colour-code parameters: tables from random hue windows (a few arcs, wrap-around,
// overlaps) or of random bytes (too many arcs: every target runs the reference) or flat;
// every saturation test, with and without white balance, with and without grey spheres.
vision::internal::HueKernelParams RandomHueParams(std::mt19937_64& rng) {
  vision::internal::HueKernelParams p;
  const int table_kind = static_cast<int>(rng() % 8);
  if (table_kind == 0) {
    for (auto& e : p.table) e = static_cast<std::uint8_t>(rng() % 4 == 0 ? rng() : 0);
  } else if (table_kind == 1) {
    p.table.fill(static_cast<std::uint8_t>(rng() % 2 ? rng() : 0));
  } else {
    const int windows = 1 + static_cast<int>(rng() % 8);
    for (int i = 0; i < windows; ++i) {
      const int lo = static_cast<int>(rng() % 256), len = 1 + static_cast<int>(rng() % 80);
      for (int h = lo; h < lo + len; ++h) p.table[h % 256] |= static_cast<std::uint8_t>(1u << i);
    }
  }
  vision::internal::BuildHueArcs(&p);
  p.balance = rng() % 2 == 0;
  for (int& g : p.gain_q7) g = rng() % 4 == 0 ? 128 : 1 + static_cast<int>(rng() % 255);
  p.saturation = static_cast<vision::internal::SaturationTest>(rng() % 3);
  p.line_a = static_cast<std::int16_t>(rng() % 32768);
  p.grey_line_a = static_cast<std::int16_t>(rng() % 32768);
  p.line_b = static_cast<std::int16_t>(rng() % 2 ? rng() % 256 : rng());  // any 16-bit value
  p.grey_bits = static_cast<std::uint8_t>(rng() % 3 == 0 ? 0 : rng());
  p.s_min = static_cast<std::uint8_t>(rng() % 3 == 0 ? rng() : rng() % 40);
  p.v_min = static_cast<std::uint8_t>(rng() % 3 == 0 ? rng() : rng() % 40);
  return p;
}

// Random BGR bytes: uniform, or channels from a few levels (many ties between the channels,
// greys, black and white), or near-grey pixels (small d).
std::vector<unsigned char> RandomColours(std::mt19937_64& rng, std::size_t n) {
  std::vector<unsigned char> v(n);
  const int kind = static_cast<int>(rng() % 3);
  const unsigned char levels[4] = {0, static_cast<unsigned char>(rng()), static_cast<unsigned char>(rng()), 255};
  for (std::size_t i = 0; i < n; ++i) {
    if (kind == 0) {
      v[i] = static_cast<unsigned char>(rng());
    } else if (kind == 1) {
      v[i] = levels[rng() % 4];
    } else {
      v[i] = static_cast<unsigned char>(i % 3 == 0 ? rng() : std::clamp<int>(v[i - i % 3] + static_cast<int>(rng() % 7) - 3, 0, 255));
    }
  }
  return v;
}

// Random images of every width class (below one vector, whole vectors, tails), in rows with
// padding at unaligned addresses; the codes' padding must stay untouched.
TEST(SimdEquivalenceTest, HueCodesOnEveryTargetAreTheReferences) {
  OnEveryTarget(19, 400, [](std::mt19937_64& rng) {
    const vision::internal::HueKernelParams p = RandomHueParams(rng);
    const int width = static_cast<int>(rng() % 3 == 0 ? rng() % 70 : rng() % 300);
    const int rows = static_cast<int>(rng() % 6);
    const std::size_t bgr_step = 3 * static_cast<std::size_t>(width) + rng() % 50;
    const std::size_t codes_step = static_cast<std::size_t>(width) + rng() % 20;
    const std::size_t offset = rng() % 64;
    const std::vector<unsigned char> bgr = RandomColours(rng, offset + bgr_step * rows + 1);
    std::vector<unsigned char> want(codes_step * rows + 1, 0xA5), got = want;
    vision::internal::CodeRowsScalar(p, bgr.data() + offset, bgr_step, want.data(), codes_step, rows, width);
    vision::internal::CodeRows(p, bgr.data() + offset, bgr_step, got.data(), codes_step, rows, width);
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(int(got[i]), int(want[i]))
          << "byte " << i << " (row " << i / codes_step << ", x " << i % codes_step << ") of " << width << " x "
          << rows << "; saturation test " << int(p.saturation) << ", balance " << p.balance << ", arcs "
          << p.num_arcs << (p.use_arcs ? "" : " (reference)") << ", grey bits " << int(p.grey_bits);
    }
  });
}

// Random reduced rows: DN in [0, 255] (the renderer's), multiples of 1/4 (many products
// that end in .5: ties), or large and negative values (saturation); unaligned rows; the
// output's padding must stay untouched.
TEST(SimdEquivalenceTest, WidenIntervalsX4OnEveryTargetIsTheReferences) {
  OnEveryTarget(20, 300, [](std::mt19937_64& rng) {
    const int intervals = static_cast<int>(rng() % 4 == 0 ? rng() % 12 : rng() % 200);
    const int kind = static_cast<int>(rng() % 3);
    std::uniform_real_distribution<float> dn(0.0f, 255.0f), wide(-12000.0f, 12000.0f);
    const std::size_t offset = rng() % 16;
    std::vector<float> src(offset + 3 * static_cast<std::size_t>(intervals) + 3);
    for (std::size_t i = offset; i < src.size(); ++i)
      src[i] = kind == 0 ? dn(rng) : kind == 1 ? 0.25f * static_cast<float>(rng() % 1024) : wide(rng);
    const std::size_t out_offset = rng() % 8;
    std::vector<std::int16_t> want(out_offset + 12 * static_cast<std::size_t>(intervals) + 9, 0x5A5A), got = want;
    render::internal::WidenIntervalsX4Scalar(src.data() + offset, intervals, want.data() + out_offset);
    render::internal::WidenIntervalsX4(src.data() + offset, intervals, got.data() + out_offset);
    for (std::size_t i = 0; i < want.size(); ++i)
      ASSERT_EQ(got[i], want[i]) << "output " << i << " (offset " << out_offset << ") of " << intervals
                                 << " intervals, input kind " << kind;
  });
}

// Random widened rows within the kernel's contract (h in [-500, 1500], w0 + w1 = 16, any
// noise; results below 0 and above 255), rows of every length at unaligned addresses.
TEST(SimdEquivalenceTest, VerticalRowOnEveryTargetIsTheReferences) {
  OnEveryTarget(21, 300, [](std::mt19937_64& rng) {
    const int n = static_cast<int>(rng() % 3 == 0 ? rng() % 100 : rng() % 2500);
    const std::size_t offset = rng() % 32;
    const bool realistic = rng() % 2 == 0;  // h <= 1020, as the renderer's
    std::vector<std::int16_t> h0(offset + n), h1(offset + n);
    for (std::size_t i = offset; i < h0.size(); ++i) {
      h0[i] = static_cast<std::int16_t>(realistic ? rng() % 1021 : static_cast<int>(rng() % 2001) - 500);
      h1[i] = static_cast<std::int16_t>(realistic ? rng() % 1021 : static_cast<int>(rng() % 2001) - 500);
    }
    std::vector<std::int8_t> nz(offset + n);
    const bool noisy = rng() % 4 != 0;
    for (std::size_t i = offset; i < nz.size(); ++i) nz[i] = static_cast<std::int8_t>(noisy ? rng() : 0);
    const std::int16_t w1 = static_cast<std::int16_t>(rng() % 17), w0 = static_cast<std::int16_t>(16 - w1);
    std::vector<std::uint8_t> want(offset + n + 7, 0xA5), got = want;
    render::internal::VerticalRowScalar(h0.data() + offset, h1.data() + offset, w0, w1, nz.data() + offset,
                                        want.data() + offset, n);
    render::internal::VerticalRow(h0.data() + offset, h1.data() + offset, w0, w1, nz.data() + offset,
                                  got.data() + offset, n);
    for (std::size_t i = 0; i < want.size(); ++i)
      ASSERT_EQ(int(got[i]), int(want[i])) << "byte " << i << " (offset " << offset << ") of " << n << ", w1 " << w1;
  });
}

// Random boxes (the block with its hole, the plate) seen from a random camera pose, and 8
// rays aimed at points in or near the boxes (many hits, the hole, edges), in random
// directions, or along axes (zero components: infinite reciprocals and NaN slabs), with
// every combination of box bits and lanes outside the batch. Every output bit for bit.
TEST(SimdEquivalenceTest, TraceBoxLanesOnEveryTargetIsTheReferences) {
  using render::internal::V3;
  int counts[4] = {};  // lanes that hit the block, the plate, the hole, nothing (in the batch)
  OnEveryTarget(22, 400, [&counts](std::mt19937_64& rng) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), pos(0.05f, 0.5f);
    render::internal::BoxConsts k{};
    const float a = 3.2f * unit(rng), b = 1.6f * unit(rng), c = 3.2f * unit(rng);
    const float ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c),
                sc = std::sin(c);
    k.R_MC.r0 = V3(ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc);
    k.R_MC.r1 = V3(sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc);
    k.R_MC.r2 = V3(-sb, cb * sc, cb * cc);
    k.o_M = V3(-0.8f + 0.3f * unit(rng), 0.4f * unit(rng), 0.4f * unit(rng));
    k.block_lo = V3(0.0f, -pos(rng), -pos(rng));
    k.block_hi = V3(pos(rng), pos(rng), pos(rng));
    k.plate_lo = V3(k.block_hi.x, -0.6f, -0.6f);
    k.plate_hi = V3(k.block_hi.x + 0.02f, 0.6f, 0.6f);
    k.hole_y = 0.02f * unit(rng);
    k.hole_z = 0.02f * unit(rng);
    k.hole_r = 0.01f + 0.04f * (unit(rng) + 1.0f);
    const render::internal::M3 R_CM = k.R_MC.Transposed();
    render::internal::BoxLanes want{}, got{};
    for (int i = 0; i < 8; ++i) {
      V3 d_M;
      const int kind = static_cast<int>(rng() % 4);
      if (kind <= 1) {  // at a point of the block's face 0 (the hole) or in the boxes' span
        const V3 p = kind == 0 ? V3(0.0f, k.hole_y + 1.5f * k.hole_r * unit(rng), k.hole_z + 1.5f * k.hole_r * unit(rng))
                               : V3(0.3f * (unit(rng) + 1.0f), 0.6f * unit(rng), 0.6f * unit(rng));
        d_M = p - k.o_M;
      } else if (kind == 2) {
        d_M = V3(unit(rng), unit(rng), unit(rng));
      } else {  // along an axis or in a coordinate plane
        d_M = V3(rng() % 2 ? 1.0f : unit(rng), rng() % 2 ? 0.0f : unit(rng), rng() % 2 ? 0.0f : unit(rng));
      }
      const V3 d_C = kind == 3 ? d_M : R_CM * d_M;  // kind 3: zero components in C
      want.dx[i] = d_C.x, want.dy[i] = d_C.y, want.dz[i] = d_C.z;
      want.bits[i] = static_cast<std::int32_t>(rng() % 5) - 1;  // -1 (not in the batch) .. 3
    }
    got = want;
    render::internal::TraceBoxLanesScalar(k, &want);
    render::internal::TraceBoxLanes(k, &got);
    for (int i = 0; i < 8; ++i) {
      if (want.bits[i] >= 0) ++counts[want.hole[i] ? 2 : want.which[i] == 0 ? 3 : want.which[i] - 1];
      SCOPED_TRACE("lane " + std::to_string(i) + ", bits " + std::to_string(want.bits[i]));
      EXPECT_EQ(std::bit_cast<std::uint32_t>(got.t[i]), std::bit_cast<std::uint32_t>(want.t[i]))
          << got.t[i] << " vs " << want.t[i];
      EXPECT_EQ(got.which[i], want.which[i]);
      EXPECT_EQ(got.face[i], want.face[i]);
      EXPECT_EQ(got.hole[i], want.hole[i]);
    }
  });
  for (const int n : counts) EXPECT_GT(n, 100);  // the cases reach every outcome
}

}  // namespace
}  // namespace stereodock
