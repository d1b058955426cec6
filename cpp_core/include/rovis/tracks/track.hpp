#pragma once
// Stage "tracks": a channel (a viseme, tongue shape, emotion, blink...) with its occurrences,
// and the sampling of many channels at a frame rate.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "rovis/coarticulation/dominance.hpp"
#include "rovis/core/time.hpp"

namespace rovis {

struct Track {
  std::string channel;
  std::vector<Occurrence> occurrences;
};

// The weight of `track` at `t`: where two occurrences of one channel overlap, the stronger one
// wins, so a repeated viseme never exceeds its own alpha.
double weight_at(const Track& track, Seconds t) noexcept;

// Weights of every channel at every frame: frame f is time f / fps. Row-major, one row a frame.
struct SampledTracks {
  double fps = 0.0;
  std::vector<std::string> channels;
  std::size_t frame_count = 0;
  std::vector<float> weights;  // frame_count * channels.size()

  float at(std::size_t frame, std::size_t channel) const { return weights[frame * channels.size() + channel]; }
};

// Samples from frame 0 to the last frame at or before `duration`. Throws rovis::Error for
// fps <= 0 or a negative duration.
SampledTracks sample_tracks(std::span<const Track> tracks, double fps, Seconds duration);

}  // namespace rovis
