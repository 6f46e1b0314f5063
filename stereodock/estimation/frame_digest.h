// The frame guard's one pass over an image (internal; estimation/frame_guard.h uses it): a
// content hash for freeze detection and the byte sum for black detection, on raw rows so that
// the kernel builds without OpenCV (scripts/cross-aarch64.sh). Written once with Highway
// beside its scalar reference (common/simd.h, docs/simd.md); every target gives the same bytes.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stereodock::estimation::internal {

/// FNV-1a in eight interleaved 64-bit lanes (independent multiply chains, so the pass is not
/// latency-bound) over each row's 64-byte blocks, read as little-endian words; a row's tail
/// bytes go into lane 0; the lanes are folded at the end. `total` is the sum of all bytes.
struct FrameDigest {
  std::uint64_t hash = 0;
  std::uint64_t total = 0;
};

/// The digest of `rows` rows of `row_bytes` bytes, row y at data + y · stride_bytes, on the
/// active SIMD target (simd::ActiveTarget).
FrameDigest DigestRows(const unsigned char* data, std::size_t stride_bytes, int rows, std::size_t row_bytes);

/// The same in plain C++: the reference every target is compared with.
FrameDigest DigestRowsScalar(const unsigned char* data, std::size_t stride_bytes, int rows, std::size_t row_bytes);

}  // namespace stereodock::estimation::internal
