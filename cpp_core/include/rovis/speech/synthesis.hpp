#pragma once
// Stage "speech": Romanian speech from libespeak-ng, with the synthesizer's own word and phoneme
// events, each matched to RoVis's words and phonemes (the two transcribe differently: espeak's
// "iɪ" for the long i of copii, "zʲ ʲ" for a final -i, "w" for the u of ziua...).
#include <cstdint>
#include <string>
#include <vector>

#include "rovis/core/time.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/speech/sound.hpp"
#include "rovis/tracks/animation.hpp"

namespace rovis {

struct VoiceSettings {
  std::string voice = "ro";     // espeak-ng voice: "ro", or a variant such as "ro+m3", "ro+f2"
  int words_per_minute = 175;   // espeak-ng's rate, 80 to 450
};

// One phoneme as espeak-ng said it. `word` indexes the utterance's words; pauses have none.
struct SpokenPhoneme {
  static constexpr std::uint32_t kNoWord = 0xffffffffu;
  std::string ipa;              // espeak-ng's IPA; empty for a pause
  Seconds start{0.0}, end{0.0};
  std::uint32_t word = kNoWord;
};

// Times in the synthesized sound for the utterance's words and phonemes (pauses included, at
// the utterance's phoneme indices; a pause the synthesizer did not make has start == end).
struct SpeechTimes {
  std::vector<Seconds> word_start, word_end;  // per utterance word
  PhonemeTimes phonemes;                      // per utterance phoneme
};

struct Synthesis {
  Sound sound;                           // at espeak-ng's rate (22,050 Hz)
  std::vector<SpokenPhoneme> phonemes;   // espeak-ng's, in time order
  SpeechTimes times;                     // the same timing on RoVis's words and phonemes
};

// Says the utterance's words (as spoken: numbers spelled out) with its pauses. The same utterance
// and voice give the same samples and events on every call, equal to the CLI's (issue 17): on
// POSIX each synthesis runs in a child process forked from espeak-ng's freshly started state
// (docs/audio.md, "The synthesizer's timing"). Thread-safe: calls from several threads run at
// once, each in its own child. Throws rovis::Error for an unknown voice, a rate out of range, a
// missing espeak-ng, or a synthesis process that ended without its reply.
Synthesis synthesize(const Utterance& u, const VoiceSettings& voice = {});

// RoVis's phonemes of each word timed from espeak-ng's: a weighted edit-distance alignment per
// word (same phoneme, same class, or different), so that a phoneme one side lacks takes a share
// of its neighbours' time. Words espeak-ng skipped get a share of the gap they fall in.
SpeechTimes match_phonemes(const Utterance& u, const std::vector<SpokenPhoneme>& spoken, Seconds total);

// Times every pause of the utterance from the end of the word before it to the start of the
// word after it (`total` after the last word), from `times`' word times.
void time_pauses(const Utterance& u, SpeechTimes& times, Seconds total);

}  // namespace rovis
