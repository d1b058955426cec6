#pragma once
// Stage "speech": a recording's 16-bit samples fetched a stretch at a time, front to back, from
// memory or streamed from its file, so that the acoustic aligner never holds an hour of sound:
// it reads it once for its energy, once for the decoder's windows, once for the landmarks.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "rovis/speech/sound.hpp"

namespace rovis {

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  virtual int rate() const = 0;
  // Samples [first, last), fewer at the end of the sound (none past it). A stream serves a
  // `first` below an earlier call's by reading its file again from the start.
  virtual std::vector<std::int16_t> fetch(std::size_t first, std::size_t last) = 0;
};

// A sound in memory (converted to 16 bits once).
class MemorySamples final : public SampleSource {
 public:
  explicit MemorySamples(const Sound& sound);
  explicit MemorySamples(std::vector<std::int16_t> samples, int rate) : samples_(std::move(samples)), rate_(rate) {}
  int rate() const override { return rate_; }
  std::vector<std::int16_t> fetch(std::size_t first, std::size_t last) override;

 private:
  std::vector<std::int16_t> samples_;
  int rate_;
};

// A file read through SoundStream at `rate`, holding only the stretch last fetched and what has
// been read past it.
class StreamedSamples final : public SampleSource {
 public:
  StreamedSamples(std::filesystem::path path, int rate);
  int rate() const override { return rate_; }
  std::vector<std::int16_t> fetch(std::size_t first, std::size_t last) override;

 private:
  std::filesystem::path path_;
  int rate_;
  std::unique_ptr<SoundStream> stream_;
  std::vector<std::int16_t> held_;  // samples [held_first_, held_first_ + held_.size())
  std::size_t held_first_ = 0;
  bool ended_ = false;
};

std::int16_t to_pcm16(float sample);

}  // namespace rovis
