#pragma once
// Stage "speech": dynamic time warping of two feature sequences, multi-resolution (FastDTW:
// Salvador and Chan 2007): the full problem only at a coarse level, then at each finer level a
// band of `radius` frames round the coarser path. Memory and time grow with length x radius, so
// a 10-minute recording aligns in a few tens of megabytes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rovis/speech/features.hpp"

namespace rovis {

struct WarpPath {
  std::vector<std::uint32_t> a, b;  // matched frames, both increasing, from (0, 0) to (last, last)
  std::vector<float> cost;          // the distance between the two frames of each pair
};

// Frames [a_first, a_end) of `a` against [b_first, b_end) of `b` (paths in those frames'
// numbers). Throws rovis::Error for an empty range.
WarpPath warp_features(const Features& a, std::size_t a_first, std::size_t a_end, const Features& b, std::size_t b_first,
                       std::size_t b_end, std::size_t radius = 12);

}  // namespace rovis
