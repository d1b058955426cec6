// A recording's samples a stretch at a time (rovis/speech/samples.hpp).
#include "rovis/speech/samples.hpp"

#include <algorithm>
#include <cmath>

namespace rovis {

std::int16_t to_pcm16(float sample) { return static_cast<std::int16_t>(std::lround(std::clamp(sample, -1.0f, 1.0f) * 32767.0f)); }

MemorySamples::MemorySamples(const Sound& sound) : rate_(sound.rate) {
  samples_.reserve(sound.samples.size());
  std::transform(sound.samples.begin(), sound.samples.end(), std::back_inserter(samples_), to_pcm16);
}

std::vector<std::int16_t> MemorySamples::fetch(std::size_t first, std::size_t last) {
  first = std::min(first, samples_.size()), last = std::clamp(last, first, samples_.size());
  return {samples_.begin() + static_cast<std::ptrdiff_t>(first), samples_.begin() + static_cast<std::ptrdiff_t>(last)};
}

StreamedSamples::StreamedSamples(std::filesystem::path path, int rate)
    : path_(std::move(path)), rate_(rate), stream_(std::make_unique<SoundStream>(path_, rate)) {}

std::vector<std::int16_t> StreamedSamples::fetch(std::size_t first, std::size_t last) {
  if (first < held_first_) {  // behind what is held: from the start again
    stream_ = std::make_unique<SoundStream>(path_, rate_);
    held_.clear(), held_first_ = 0, ended_ = false;
  }
  // Forget what lies before `first`, then read on until `last` is held or the sound ends.
  const std::size_t drop = std::min(first - held_first_, held_.size());
  held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(drop));
  held_first_ += drop;
  std::vector<float> block;
  while (!ended_ && held_first_ + held_.size() < last) {
    block.clear();
    if (!stream_->read(block)) {
      ended_ = true;
      break;
    }
    for (const float x : block) {
      if (held_first_ < first) {  // still before the stretch asked for
        ++held_first_;
        continue;
      }
      held_.push_back(to_pcm16(x));
    }
  }
  const std::size_t from = std::min(first - std::min(first, held_first_), held_.size());
  const std::size_t to = std::clamp(last - std::min(last, held_first_), from, held_.size());
  return {held_.begin() + static_cast<std::ptrdiff_t>(from), held_.begin() + static_cast<std::ptrdiff_t>(to)};
}

}  // namespace rovis
