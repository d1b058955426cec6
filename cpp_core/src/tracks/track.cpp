#include "rovis/tracks/track.hpp"

#include <algorithm>
#include <cmath>

#include "rovis/core/error.hpp"

namespace rovis {

double weight_at(const Track& track, Seconds t) noexcept {
  double weight = 0.0;
  for (const auto& occurrence : track.occurrences) weight = std::max(weight, dominance(occurrence, t));
  return weight;
}

SampledTracks sample_tracks(std::span<const Track> tracks, double fps, Seconds duration) {
  if (!(fps > 0.0)) throw Error("fps must be positive");
  if (duration.count() < 0.0) throw Error("duration must not be negative");
  SampledTracks out;
  out.fps = fps;
  for (const auto& track : tracks) out.channels.push_back(track.channel);
  // The small epsilon keeps a duration that is a whole number of frames from losing its last
  // frame to rounding (0.1 s at 30 fps is frame 3, not 2.9999).
  out.frame_count = static_cast<std::size_t>(std::floor(duration.count() * fps + 1e-9)) + 1;
  out.weights.resize(out.frame_count * tracks.size());
  for (std::size_t f = 0; f < out.frame_count; ++f) {
    const Seconds t{static_cast<double>(f) / fps};
    for (std::size_t c = 0; c < tracks.size(); ++c)
      out.weights[f * tracks.size() + c] = static_cast<float>(weight_at(tracks[c], t));
  }
  return out;
}

}  // namespace rovis
