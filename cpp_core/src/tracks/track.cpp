#include "rovis/tracks/track.hpp"

#include <algorithm>
#include <cmath>

#include "rovis/core/error.hpp"
#include "rovis/core/limits.hpp"

namespace rovis {

double weight_at(const Track& track, Seconds t) noexcept {
  double weight = 0.0;
  for (const auto& occurrence : track.occurrences) weight = std::max(weight, dominance(occurrence, t));
  return weight;
}

SampledTracks sample_tracks(std::span<const Track> tracks, double fps, Seconds duration) {
  const std::size_t frames = sampled_frame_count(fps, duration.count());
  SampledTracks out;
  out.fps = fps;
  for (const auto& track : tracks) out.channels.push_back(track.channel);
  out.frame_count = frames;
  out.weights.resize(out.frame_count * tracks.size());
  for (std::size_t f = 0; f < out.frame_count; ++f) {
    const Seconds t{static_cast<double>(f) / fps};
    for (std::size_t c = 0; c < tracks.size(); ++c)
      out.weights[f * tracks.size() + c] = static_cast<float>(weight_at(tracks[c], t));
  }
  return out;
}

}  // namespace rovis
