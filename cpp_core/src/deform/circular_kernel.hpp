#pragma once
// The inner loop of circular interpolation: frames of a block of vertices. It is compiled twice,
// for the baseline (circular_kernel.cpp) and for AVX2 with FMA (circular_kernel_avx2.cpp), and
// circular.cpp picks one at run time. Everything here has internal linkage and calls no inline
// function of another header: the linker would otherwise be free to keep the AVX2 copy of a
// shared inline function for both, and the baseline path would stop running on older CPUs.
#include <cstddef>
#include <cstdint>

namespace rovis::circular_kernel {

// How the vertices of one block move under one key: not at all, along straight lines only (every
// turn is 0, as for a translation), or on arcs. The first two need no trigonometry.
enum class BlockMotion : std::uint8_t { still, straight, arcs };

// One key's arc columns (rovis::ArcKey, structure of arrays) and each block's motion.
struct ArcColumns {
  const float* angle;
  const float *arm_x, *arm_y, *arm_z;
  const float *tangent_x, *tangent_y, *tangent_z;
  const float *line_x, *line_y, *line_z;
  float max_angle;
  const BlockMotion* motion;  // one per kBlock vertices
};

// Frames [first_frame, last_frame) of the vertices [begin, end): out[f * vertices + v] =
// basis[v] + the keys' arc displacements at that frame's weights (frames x keys, row-major).
// basis and out are xyz triples.
struct BlockJob {
  const float* basis;
  const ArcColumns* keys;
  std::size_t key_count;
  const float* weights;
  std::size_t vertices, first_frame, last_frame, begin, end;
  float* out;
};

using BlockKernel = void (*)(const BlockJob&);
void evaluate_block_baseline(const BlockJob& job);
void evaluate_block_avx2(const BlockJob& job);  // only where circular_kernel_avx2.cpp is built
// Whether this CPU, and the system on it, run AVX2 with FMA.
bool cpu_runs_avx2_with_fma();

// 512 vertices: a block's arc data for two keys (40 KB) and its accumulators stay in L1 and L2
// across all of the block's frames, so the loop is bound by arithmetic, not by memory.
constexpr std::size_t kBlock = 512;

namespace {

constexpr float kPi = 3.14159265358979f;

// sqrt(2) sin x and sqrt(2) cos x for x in [-pi/2, pi/2]: least-squares fits on Chebyshev nodes
// (errors 3.4e-9 and 5.5e-8 before scaling, below float's resolution), scaled so that their
// square and product are the 2 sin^2 x and 2 sin x cos x the arc needs. Branch-free, so that the
// loop vectorises; the library's sinf does not.
inline void scaled_sincos(float x, float& s, float& c) {
  const float y = x * x;
  s = x * (1.414213529f + y * (-2.357019906e-01f + y * (1.178449901e-02f + y * (-2.800264718e-04f + y * 3.663410970e-06f))));
  c = 1.414213562f + y * (-7.071057957e-01f + y * (5.892171910e-02f + y * (-1.959485597e-03f + y * 3.279416214e-05f)));
}

// One key at weight w into the accumulators x, y, z of the vertices [begin, begin + count).
// Reduce: bring half the turn into [-pi/2, pi/2] first, needed only when w * angle can pass pi
// (a weight past 1 keeps going round the circle); only sin^2 and sin*cos of the half turn are
// used, which whole half turns leave alone.
template <bool Reduce>
inline void add_arc(const ArcColumns& key, float w, std::size_t begin, std::size_t count, float* __restrict x,
                    float* __restrict y, float* __restrict z) {
  const float* __restrict angle = key.angle + begin;
  const float* __restrict ax = key.arm_x + begin;
  const float* __restrict ay = key.arm_y + begin;
  const float* __restrict az = key.arm_z + begin;
  const float* __restrict tx = key.tangent_x + begin;
  const float* __restrict ty = key.tangent_y + begin;
  const float* __restrict tz = key.tangent_z + begin;
  const float* __restrict lx = key.line_x + begin;
  const float* __restrict ly = key.line_y + begin;
  const float* __restrict lz = key.line_z + begin;
  const float half_w = 0.5f * w;
  for (std::size_t i = 0; i < count; ++i) {
    float half = half_w * angle[i];
    if constexpr (Reduce) {
      const float t = half * (1.0f / kPi);
      half -= static_cast<float>(static_cast<int>(t + (t >= 0.0f ? 0.5f : -0.5f))) * kPi;
    }
    float s, c;
    scaled_sincos(half, s, c);
    const float one_minus_cos = s * s;  // 1 - cos(2h) = 2 sin^2 h, exact near 0
    const float sin_full = s * c;       // sin(2h)
    // One fused multiply-add per term.
    float xi = x[i], yi = y[i], zi = z[i];
    xi -= ax[i] * one_minus_cos, yi -= ay[i] * one_minus_cos, zi -= az[i] * one_minus_cos;
    xi += tx[i] * sin_full, yi += ty[i] * sin_full, zi += tz[i] * sin_full;
    x[i] = xi + w * lx[i], y[i] = yi + w * ly[i], z[i] = zi + w * lz[i];
  }
}

// A key whose turns are all 0 in this block: the arc is the straight line.
inline void add_line(const ArcColumns& key, float w, std::size_t begin, std::size_t count, float* __restrict x,
                     float* __restrict y, float* __restrict z) {
  const float* __restrict lx = key.line_x + begin;
  const float* __restrict ly = key.line_y + begin;
  const float* __restrict lz = key.line_z + begin;
  for (std::size_t i = 0; i < count; ++i) x[i] += w * lx[i], y[i] += w * ly[i], z[i] += w * lz[i];
}

// Interleaves a block's x, y, z into out's xyz triples.
inline void store_row(float* __restrict out, const float* x, const float* y, const float* z, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) out[3 * i] = x[i], out[3 * i + 1] = y[i], out[3 * i + 2] = z[i];
}

// StoreRow(out, x, y, z, count) writes one frame of the block: store_row, or a streaming store.
template <class StoreRow>
inline void evaluate_block(const BlockJob& job, StoreRow store) {
  alignas(64) float bx[kBlock], by[kBlock], bz[kBlock], x[kBlock], y[kBlock], z[kBlock];
  const std::size_t count = job.end - job.begin, block = job.begin / kBlock;
  const float* __restrict basis = job.basis + 3 * job.begin;
  for (std::size_t i = 0; i < count; ++i) bx[i] = basis[3 * i], by[i] = basis[3 * i + 1], bz[i] = basis[3 * i + 2];
  for (std::size_t f = job.first_frame; f < job.last_frame; ++f) {
    for (std::size_t i = 0; i < count; ++i) x[i] = bx[i], y[i] = by[i], z[i] = bz[i];
    const float* weights = job.weights + f * job.key_count;
    for (std::size_t k = 0; k < job.key_count; ++k) {
      const ArcColumns& key = job.keys[k];
      const float w = weights[k];
      if (w == 0.0f) continue;
      switch (key.motion[block]) {
        case BlockMotion::still: break;
        case BlockMotion::straight: add_line(key, w, job.begin, count, x, y, z); break;
        case BlockMotion::arcs:
          if ((w < 0.0f ? -w : w) * key.max_angle <= kPi) add_arc<false>(key, w, job.begin, count, x, y, z);
          else add_arc<true>(key, w, job.begin, count, x, y, z);
          break;
      }
    }
    store(job.out + 3 * (f * job.vertices + job.begin), x, y, z, count);
  }
}

}  // namespace
}  // namespace rovis::circular_kernel
