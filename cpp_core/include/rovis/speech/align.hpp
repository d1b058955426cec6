#pragma once
// Stage "speech": timing an utterance to a recorded voice. By default a trained acoustic model
// places the words (rovis/speech/acoustic.hpp) and the engine's durations share each word's time
// among its phonemes. Without a model, or when the text does not fit the recording, the text is
// synthesized (espeak-ng), both sounds become features, a multi-resolution time warp matches
// them, and the synthesizer's phoneme boundaries are carried across it onto the recording.
// Silences in the recording become pauses, and each word gets a confidence.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rovis/core/error.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/speech/landmarks.hpp"
#include "rovis/speech/sound.hpp"
#include "rovis/speech/synthesis.hpp"

namespace rovis {

enum class AlignMethod { Acoustic, Warp };

struct AlignSettings {
  AlignMethod method = AlignMethod::Acoustic;
  std::filesystem::path acoustic_model;  // empty: default_acoustic_model()
  VoiceSettings voice;            // the synthesized reference (the warp)
  std::size_t radius = 12;        // the time warp's band at each level, in frames
  Seconds shortest_pause{0.15};   // shorter silences are closures, not pauses
};

struct Alignment {
  SpeechTimes times;                     // on the recording
  std::vector<double> word_confidence;   // per utterance word, 0 (a guess) to 1
  std::vector<std::pair<Seconds, Seconds>> silences;  // in the recording, at least shortest_pause long
  Seconds duration{0.0};                 // of the recording
  std::vector<Diagnostic> diagnostics;   // a text that seems too long or short for the sound...
  std::string method;                    // "acoustic" or "warp": what placed the words
  double fit = std::nan("");             // acoustic: the words' mean fit per frame (AcousticWord::fit)
  std::vector<double> word_fit;          // acoustic: each word's
  std::vector<std::pair<EdgeKind, EdgeKind>> word_edges;  // acoustic: what placed each word's start and end
};

// Throws rovis::Error for a sound with no speech in it or an utterance with no words.
Alignment align_recording(const Utterance& u, const Sound& recording, const AlignSettings& settings = {});
// The same for a sound file. The acoustic aligner streams it (an hour's recording takes the
// memory of a minute's); only the warp, as the fallback, reads it whole. Also throws
// rovis::Error for an unreadable file, as read_sound does.
Alignment align_recording(const Utterance& u, const std::filesystem::path& recording, const AlignSettings& settings = {});

// The synthesizer's own timing as an alignment (every word's confidence 1): for tracks timed
// to the WAV that synthesize() made.
Alignment synthesis_alignment(const Synthesis& synthesis);

}  // namespace rovis
