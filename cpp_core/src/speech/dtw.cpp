// Multi-resolution dynamic time warping (rovis/speech/dtw.hpp).
#include "rovis/speech/dtw.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rovis/core/error.hpp"

namespace rovis {
namespace {

constexpr std::size_t kDims = Features::kDimensions;
// Below this many frames on the longer side, the whole cost matrix is cheap (1 M cells at most).
constexpr std::size_t kCoarsest = 1000;

// Frames of one side at one resolution: means of 2^level frames.
struct Level {
  std::vector<float> values;  // frames x kDims
  std::size_t frames = 0;
};

Level first_level(const Features& f, std::size_t first, std::size_t end) {
  Level l;
  l.frames = end - first;
  l.values.assign(f.values.begin() + static_cast<std::ptrdiff_t>(first * kDims), f.values.begin() + static_cast<std::ptrdiff_t>(end * kDims));
  return l;
}

Level halved(const Level& l) {
  Level h;
  h.frames = (l.frames + 1) / 2;
  h.values.assign(h.frames * kDims, 0.0f);
  for (std::size_t f = 0; f < h.frames; ++f) {
    const std::size_t a = 2 * f, b = std::min(2 * f + 1, l.frames - 1);
    for (std::size_t d = 0; d < kDims; ++d) h.values[f * kDims + d] = 0.5f * (l.values[a * kDims + d] + l.values[b * kDims + d]);
  }
  return h;
}

float distance(const Level& a, std::size_t i, const Level& b, std::size_t j) {
  const float* x = a.values.data() + i * kDims;
  const float* y = b.values.data() + j * kDims;
  float sum = 0.0f;
  for (std::size_t d = 0; d < kDims; ++d) sum += (x[d] - y[d]) * (x[d] - y[d]);
  return std::sqrt(sum);
}

// Per row i of a, the columns [low[i], high[i]] of b the path may use.
struct Window {
  std::vector<std::size_t> low, high;
};

// The symmetric step pattern (a diagonal step counts its distance twice, so that no path shape
// is cheaper for its own sake), inside the window. Returns the path from (0, 0) to the end.
WarpPath warp_in(const Level& a, const Level& b, const Window& w) {
  const std::size_t n = a.frames;
  std::vector<std::size_t> offset(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + (w.high[i] - w.low[i] + 1);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<float> total(offset[n], kInf);
  std::vector<std::uint8_t> from(offset[n], 0);  // 0 diagonal, 1 from the row above, 2 from the left
  auto cell = [&](std::size_t i, std::size_t j) -> float {
    if (j < w.low[i] || j > w.high[i]) return kInf;
    return total[offset[i] + j - w.low[i]];
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = w.low[i]; j <= w.high[i]; ++j) {
      const float d = distance(a, i, b, j);
      float best = kInf;
      std::uint8_t how = 0;
      if (i == 0 && j == 0) best = d;
      if (i > 0 && j > 0 && cell(i - 1, j - 1) + 2 * d < best) best = cell(i - 1, j - 1) + 2 * d, how = 0;
      if (i > 0 && cell(i - 1, j) + d < best) best = cell(i - 1, j) + d, how = 1;
      if (j > 0 && cell(i, j - 1) + d < best) best = cell(i, j - 1) + d, how = 2;
      total[offset[i] + j - w.low[i]] = best;
      from[offset[i] + j - w.low[i]] = how;
    }
  WarpPath path;
  std::size_t i = n - 1, j = b.frames - 1;
  if (!std::isfinite(cell(i, j))) throw Error("the time warp found no path (a window without the end)");
  for (;;) {
    path.a.push_back(static_cast<std::uint32_t>(i));
    path.b.push_back(static_cast<std::uint32_t>(j));
    path.cost.push_back(distance(a, i, b, j));
    if (i == 0 && j == 0) break;
    const std::uint8_t how = from[offset[i] + j - w.low[i]];
    if (how == 0) --i, --j;
    else if (how == 1) --i;
    else --j;
  }
  std::reverse(path.a.begin(), path.a.end());
  std::reverse(path.b.begin(), path.b.end());
  std::reverse(path.cost.begin(), path.cost.end());
  return path;
}

// The coarse path doubled onto the finer level and widened by `radius` cells each way.
Window projected(const WarpPath& coarse, std::size_t n, std::size_t m, std::size_t radius) {
  Window w;
  w.low.assign(n, m);
  w.high.assign(n, 0);
  for (std::size_t k = 0; k < coarse.a.size(); ++k) {
    const std::size_t i = 2 * coarse.a[k], j = 2 * coarse.b[k];
    const std::size_t i0 = i >= radius ? i - radius : 0, i1 = std::min(n - 1, i + 1 + radius);
    const std::size_t j0 = j >= radius ? j - radius : 0, j1 = std::min(m - 1, j + 1 + radius);
    for (std::size_t r = i0; r <= i1; ++r) w.low[r] = std::min(w.low[r], j0), w.high[r] = std::max(w.high[r], j1);
  }
  // Rows the path skipped, and monotone bounds so that every row connects to the next.
  for (std::size_t r = 0; r < n; ++r)
    if (w.low[r] > w.high[r]) w.low[r] = r > 0 ? w.low[r - 1] : 0, w.high[r] = r > 0 ? w.high[r - 1] : 0;
  for (std::size_t r = 1; r < n; ++r) w.low[r] = std::max(w.low[r], w.low[r - 1]);
  for (std::size_t r = n - 1; r-- > 0;) w.high[r] = std::min(w.high[r], w.high[r + 1]);
  for (std::size_t r = 1; r < n; ++r) w.low[r] = std::min(w.low[r], w.high[r - 1]);
  w.low[0] = 0, w.high[n - 1] = m - 1;
  return w;
}

WarpPath warp_levels(const Level& a, const Level& b, std::size_t radius) {
  if (std::max(a.frames, b.frames) <= kCoarsest || std::min(a.frames, b.frames) < 4) {
    Window full{std::vector<std::size_t>(a.frames, 0), std::vector<std::size_t>(a.frames, b.frames - 1)};
    return warp_in(a, b, full);
  }
  const WarpPath coarse = warp_levels(halved(a), halved(b), radius);
  return warp_in(a, b, projected(coarse, a.frames, b.frames, radius));
}

}  // namespace

WarpPath warp_features(const Features& a, std::size_t a_first, std::size_t a_end, const Features& b, std::size_t b_first,
                       std::size_t b_end, std::size_t radius) {
  if (a_first >= a_end || b_first >= b_end || a_end > a.frames() || b_end > b.frames()) throw Error("the time warp needs frames on both sides");
  WarpPath path = warp_levels(first_level(a, a_first, a_end), first_level(b, b_first, b_end), radius);
  for (auto& i : path.a) i += static_cast<std::uint32_t>(a_first);
  for (auto& j : path.b) j += static_cast<std::uint32_t>(b_first);
  return path;
}

}  // namespace rovis
