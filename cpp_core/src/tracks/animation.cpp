#include "rovis/tracks/animation.hpp"

#include <algorithm>
#include <cmath>

#include "rovis/coarticulation/context_rules.hpp"
#include "rovis/core/error.hpp"

namespace rovis {

void normalize_viseme_weights(std::vector<float>& weights, const std::vector<bool>& priority) {
  double total = 0.0, kept = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    total += weights[i];
    if (priority[i]) kept += weights[i];
  }
  if (total <= 1.0) return;
  if (kept >= 1.0) {  // two closures at once: share the whole budget between them
    for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = priority[i] ? static_cast<float>(weights[i] / kept) : 0.0f;
    return;
  }
  const double others = total - kept;
  const double scale = (1.0 - kept) / others;
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!priority[i]) weights[i] = static_cast<float>(weights[i] * scale);
}

Tracks animate(const Utterance& u, const AnimationSettings& settings) {
  const Inventory& inventory = Inventory::romanian();
  std::vector<Segment> segments = time_segments(u, TimingSettings{settings.rate}, inventory);
  apply_context_rules(segments, u);

  Tracks t;
  t.channels = inventory.channels();
  t.tracks.resize(t.channels.size());
  for (std::size_t c = 0; c < t.channels.size(); ++c) t.tracks[c].channel = t.channels[c].name;
  for (const Segment& s : segments) {
    t.tracks[s.viseme].occurrences.push_back(s.lips);
    if (s.has_tongue) t.tracks[s.tongue].occurrences.push_back(s.tongue_knots);
    t.duration = std::max(t.duration, std::max(s.lips.t4, s.tongue_knots.t4));
    t.phonemes.push_back({s.phoneme, s.lips.t1, s.lips.t3});
  }
  std::vector<std::pair<Seconds, Seconds>> phoneme_times;
  for (const auto& p : t.phonemes) phoneme_times.emplace_back(p.start, p.end);
  for (auto& e : expression_tracks(u, phoneme_times, t.duration, settings.expressions)) {
    for (const auto& o : e.occurrences) t.duration = std::max(t.duration, o.t4);
    t.channels.push_back({e.channel, e.group, e.articulation});
    t.tracks.push_back({e.channel, std::move(e.occurrences)});
  }
  for (std::uint32_t w = 0; w < u.words.size(); ++w) {
    const Word& word = u.words[w];
    if (word.phonemes_begin == word.phonemes_end) continue;
    t.words.push_back({w, t.phonemes[word.phonemes_begin].start, t.phonemes[word.phonemes_end - 1].end});
  }
  return t;
}

std::vector<float> Tracks::weights_at(Seconds time) const {
  std::vector<float> all(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) all[c] = static_cast<float>(weight_at(tracks[c], time));
  // Normalize each group on its own; channels of a group are listed together.
  std::vector<float> group;
  std::vector<bool> priority;
  for (std::size_t begin = 0; begin < channels.size();) {
    std::size_t end = begin;
    while (end < channels.size() && channels[end].group == channels[begin].group) ++end;
    group.assign(all.begin() + static_cast<std::ptrdiff_t>(begin), all.begin() + static_cast<std::ptrdiff_t>(end));
    priority.assign(end - begin, false);
    for (std::size_t c = begin; c < end; ++c)
      priority[c - begin] = channels[c].name == "viseme.p_b_m" || channels[c].name == "viseme.f_v";
    normalize_viseme_weights(group, priority);
    std::copy(group.begin(), group.end(), all.begin() + static_cast<std::ptrdiff_t>(begin));
    begin = end;
  }
  return all;
}

SampledTracks Tracks::sample(double fps, Seconds start, Seconds end) const {
  if (!(fps > 0.0)) throw Error("fps must be positive");
  if (end < start) throw Error("the sampled range ends before it starts");
  SampledTracks out;
  out.fps = fps;
  for (const auto& c : channels) out.channels.push_back(c.name);
  out.frame_count = static_cast<std::size_t>(std::floor((end - start).count() * fps + 1e-9)) + 1;
  out.weights.reserve(out.frame_count * channels.size());
  for (std::size_t f = 0; f < out.frame_count; ++f) {
    const auto row = weights_at(start + Seconds{static_cast<double>(f) / fps});
    out.weights.insert(out.weights.end(), row.begin(), row.end());
  }
  return out;
}

}  // namespace rovis
