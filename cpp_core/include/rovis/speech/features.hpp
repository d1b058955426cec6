#pragma once
// Stage "speech": what the aligner compares. Mel-frequency cepstra every 10 ms (FFTW), their
// deltas, normalized per sound so that a microphone's colour and level cancel; frame energy for
// finding silences.
#include <cstddef>
#include <mutex>
#include <utility>
#include <vector>

#include "rovis/core/time.hpp"
#include "rovis/speech/samples.hpp"
#include "rovis/speech/sound.hpp"

namespace rovis {

struct Features {
  static constexpr std::size_t kDimensions = 24;  // 12 cepstra (c1..c12) and their deltas
  static constexpr double kHop = 0.01;            // seconds between frames
  std::vector<float> values;                       // frames x kDimensions
  std::vector<float> energy_db;                    // per frame, dB of full scale
  std::size_t frames() const { return energy_db.size(); }
  const float* frame(std::size_t f) const { return values.data() + f * kDimensions; }
};

// `sound` must be at kAnalysisRate. Throws rovis::Error otherwise.
Features speech_features(const Sound& sound);

// Only the frames' energy (as speech_features computes it), read through `source` (16 kHz) a
// stretch at a time; `samples` receives the sound's length. Enough for silences() and
// speech_span().
Features speech_energy(SampleSource& source, std::size_t& samples);

// Where the sound is silent: runs of frames quieter than the speech by far (a threshold between
// the noise floor and the speech level), at least `shortest` long. Sorted, in seconds.
std::vector<std::pair<Seconds, Seconds>> silences(const Features& features, Seconds shortest = Seconds{0.15});

// The first and last frame of speech (the first frame louder than the silence threshold), or
// an empty range (first > last) for a sound with no speech in it.
std::pair<std::size_t, std::size_t> speech_span(const Features& features);

// FFTW's planner is not thread-safe (its plans, once made, are): every plan is made and destroyed
// under this lock.
std::mutex& fftw_planner_lock();

}  // namespace rovis
