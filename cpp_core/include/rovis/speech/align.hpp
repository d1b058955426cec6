#pragma once
// Stage "speech": timing an utterance to a recorded voice. The text is synthesized (espeak-ng),
// both sounds become features, a multi-resolution time warp matches them, and the synthesizer's
// phoneme boundaries are carried across it onto the recording; silences in the recording become
// pauses, and each word gets a confidence.
#include <cstdint>
#include <utility>
#include <vector>

#include "rovis/core/error.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/speech/sound.hpp"
#include "rovis/speech/synthesis.hpp"

namespace rovis {

struct AlignSettings {
  VoiceSettings voice;            // the synthesized reference
  std::size_t radius = 12;        // the time warp's band at each level, in frames
  Seconds shortest_pause{0.15};   // shorter silences are closures, not pauses
};

struct Alignment {
  SpeechTimes times;                     // on the recording
  std::vector<double> word_confidence;   // per utterance word, 0 (a guess) to 1
  std::vector<std::pair<Seconds, Seconds>> silences;  // in the recording, at least shortest_pause long
  Seconds duration{0.0};                 // of the recording
  std::vector<Diagnostic> diagnostics;   // a text that seems too long or short for the sound...
};

// Throws rovis::Error for a sound with no speech in it or an utterance with no words.
Alignment align_recording(const Utterance& u, const Sound& recording, const AlignSettings& settings = {});

// The synthesizer's own timing as an alignment (every word's confidence 1): for tracks timed
// to the WAV that synthesize() made.
Alignment synthesis_alignment(const Synthesis& synthesis);

}  // namespace rovis
