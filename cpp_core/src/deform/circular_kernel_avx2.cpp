// The circular-interpolation loop compiled for AVX2 with FMA (eight lanes and fused multiply-adds
// against SSE2's four), chosen at run time by circular.cpp when the CPU has both. A bake writes
// far more than any cache holds (50k vertices x 1,440 frames: 867 MB), so its frames are
// written with streaming stores, which skip reading each cache line before overwriting it.
#include <cstdint>

#include <immintrin.h>

#include "circular_kernel.hpp"

namespace rovis::circular_kernel {
namespace {

// x, y, z of four vertices as their three xyz triples: [x0 y0 z0 x1] [y1 z1 x2 y2] [z2 x3 y3 z3].
void interleave(const float* x, const float* y, const float* z, float* row) {
  const __m128 vx = _mm_load_ps(x), vy = _mm_load_ps(y), vz = _mm_load_ps(z);
  const __m128 low = _mm_unpacklo_ps(vx, vy), high = _mm_unpackhi_ps(vx, vy);  // x0 y0 x1 y1, x2 y2 x3 y3
  const __m128 z0_x1 = _mm_shuffle_ps(vz, low, _MM_SHUFFLE(3, 2, 0, 0));        // z0 z0 x1 y1
  _mm_store_ps(row, _mm_shuffle_ps(low, z0_x1, _MM_SHUFFLE(2, 0, 1, 0)));
  const __m128 y1_z1 = _mm_shuffle_ps(low, vz, _MM_SHUFFLE(1, 1, 3, 3));        // y1 y1 z1 z1
  _mm_store_ps(row + 4, _mm_shuffle_ps(y1_z1, high, _MM_SHUFFLE(1, 0, 2, 0)));
  const __m128 x3_z3 = _mm_shuffle_ps(high, vz, _MM_SHUFFLE(3, 3, 3, 2));       // x3 y3 z3 z3
  const __m128 z2_x3 = _mm_shuffle_ps(vz, x3_z3, _MM_SHUFFLE(0, 0, 2, 2));      // z2 z2 x3 x3
  _mm_store_ps(row + 8, _mm_shuffle_ps(z2_x3, x3_z3, _MM_SHUFFLE(2, 1, 2, 0)));
}

// The frame's triples built in L1, then streamed out 16 bytes at a time from the first aligned
// address; the few floats before and after it are stored normally.
void stream_row(float* out, const float* x, const float* y, const float* z, std::size_t count) {
  alignas(64) float row[3 * kBlock];
  std::size_t v = 0;
  for (; v + 4 <= count; v += 4) interleave(x + v, y + v, z + v, row + 3 * v);
  for (; v < count; ++v) row[3 * v] = x[v], row[3 * v + 1] = y[v], row[3 * v + 2] = z[v];
  const std::size_t n = 3 * count;
  std::size_t i = 0;
  for (; i < n && (reinterpret_cast<std::uintptr_t>(out + i) & 15u) != 0; ++i) out[i] = row[i];
  for (; i + 4 <= n; i += 4) _mm_stream_ps(out + i, _mm_loadu_ps(row + i));
  for (; i < n; ++i) out[i] = row[i];
}

}  // namespace

void evaluate_block_avx2(const BlockJob& job) {
  evaluate_block(job, stream_row);
  _mm_sfence();  // streaming stores are weakly ordered: finish them before the caller reads
}
}  // namespace rovis::circular_kernel
