#pragma once
// Stage "speech": forced alignment of a recording with a trained acoustic model. Each word's
// pronunciation (acoustic_phones.tsv) becomes one word of a grammar that says the text in
// order, with optional silence or noise (breaths) between words; an HMM decoder (PocketSphinx,
// with CMU Sphinx's US English model) places the words in the recording. The decoder scores each
// frame against its best-scoring model state, so the forced path's score is already a
// likelihood ratio: how far the text's phones fall short of the best any phones could do there.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rovis/core/time.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/speech/landmarks.hpp"
#include "rovis/speech/sound.hpp"

namespace rovis {

struct AcousticWord {
  Seconds start{0.0}, end{0.0};
  // Mean per frame of log p(frame | the word's state) - log p(frame | the best state of any phone),
  // in nats: 0 where the word's phones are the best explanation, below 0 where others fit better.
  double fit = 0.0;
  EdgeKind start_kind = EdgeKind::Junction, end_kind = EdgeKind::Junction;  // what placed each edge
};

struct AcousticAlignment {
  std::vector<AcousticWord> words;                     // per utterance word
  std::vector<std::pair<Seconds, Seconds>> silences;   // every silence or noise the decoder placed
  double fit = 0.0;                                    // the words' frames together, as AcousticWord::fit
  bool strained = false;  // the default search lost the text's path and a wide one was needed
  // Speech the text does not say: the noise model's time, or the loud time the decoder put on
  // silence or noise, whichever is more.
  Seconds noise{0.0};
  Seconds duration{0.0};  // of the recording
};

// The acoustic model to use: the ROVIS_ACOUSTIC_MODEL environment variable if set, else the one
// the build found (Debian's pocketsphinx-en-us); empty when neither exists.
std::filesystem::path default_acoustic_model();

// The phones (ARPAbet, space-separated) of each word of `u`; an empty string for a word with none.
std::vector<std::string> acoustic_pronunciations(const Utterance& u);

// Aligns the utterance's words to `recording` (any rate: resampled to 16 kHz), then moves their
// boundaries onto the recording's landmarks. When the default
// search loses the text's path it tries again with wide beams (`strained`). Returns nothing when
// even that cannot place every word in order: the text does not fit the recording.
// Throws rovis::Error when the model cannot be loaded or the utterance has no words.
std::optional<AcousticAlignment> align_acoustic(const Utterance& u, const Sound& recording,
                                                const std::filesystem::path& model);
// The same for a sound file, streamed: its samples are read three times, a stretch at a time
// (energy, the decoder's windows, the landmarks), so that memory stays that of a minute's window
// however long the recording. Throws rovis::Error for an unreadable file as read_sound does.
std::optional<AcousticAlignment> align_acoustic(const Utterance& u, const std::filesystem::path& recording,
                                                const std::filesystem::path& model);

}  // namespace rovis
