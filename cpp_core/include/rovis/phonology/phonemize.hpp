#pragma once
// Stages "syllabify/classify" and "phonemes": the words of a script become syllables (DOOM's
// phonetic rules) and phonemes, each vowel, semivowel (e̯ j o̯ w) or consonant, with its word,
// syllable and source span. Pauses from punctuation and tags are phonemes of class Pause.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rovis/text/markup.hpp"

namespace rovis {

enum class PhonemeClass : std::uint8_t { Vowel, Semivowel, Consonant, Pause };
std::string_view to_string(PhonemeClass c) noexcept;

struct Phoneme {
  std::string_view ipa;          // WikiPron-broad IPA: "a", "e̯", "tʃ", "pʲ"; "_" for a pause
  PhonemeClass phoneme_class = PhonemeClass::Consonant;
  std::uint32_t word = 0;        // index into Utterance::words (pauses: the next word)
  std::uint32_t syllable = 0;    // index into Utterance::syllables (pauses: the next syllable)
  Span source;                   // source characters
  bool stressed = false;         // starts a stressed syllable (known only from a written accent)
  double pause_seconds = 0.0;    // Pause
  Cue cue = Cue::None;           // Pause from punctuation
};

struct Syllable {
  std::uint32_t word = 0;
  std::uint32_t letters_begin = 0;  // into Script::letters
  std::uint32_t letters_end = 0;
  bool stressed = false;
};

struct Word {
  std::uint32_t token = 0;  // index into Script::tokens
  std::uint32_t syllables_begin = 0, syllables_end = 0;
  std::uint32_t phonemes_begin = 0, phonemes_end = 0;
  Span source;
};

struct Utterance {
  Script script;
  std::vector<Word> words;
  std::vector<Syllable> syllables;
  std::vector<Phoneme> phonemes;

  std::u32string_view syllable_letters(const Syllable& s) const {
    return std::u32string_view(script.letters).substr(s.letters_begin, s.letters_end - s.letters_begin);
  }
};

// The whole front end: normalize, markup, syllabify, phonemes. Throws InputError.
Utterance phonemize(std::string_view utf8);
Utterance phonemize(const NormalizedText& text);

// One word's syllables joined by "-" and its IPA segments joined by spaces, for the CLI and tests.
std::string syllables_text(const Utterance& u, const Word& w);
std::string ipa_text(const Utterance& u, const Word& w);
// The same, appended to `out` without temporary strings (the CLI's hot loop).
void append_syllables_text(std::string& out, const Utterance& u, const Word& w);
void append_ipa_text(std::string& out, const Utterance& u, const Word& w);

}  // namespace rovis
