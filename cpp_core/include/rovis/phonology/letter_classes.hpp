#pragma once
// Stage "classify": every letter of the normalized text with its class from the embedded
// table letters.tsv. Syllabification refines vowels into vowels and semivowels later. The same
// table, parsed once, gives the phonemizer each letter's sounds (phonemize.cpp).
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "rovis/text/normalize.hpp"

namespace rovis {

enum class LetterClass {
  Vowel,      // a ă â e i î o u y: may become a semivowel after syllabification
  Consonant,  // every other Romanian letter
  Other,      // not a letter RoVis speaks: digits, punctuation, spaces, symbols
};

std::string_view to_string(LetterClass c) noexcept;

struct Letter {
  char32_t code = 0;  // lower case
  LetterClass letter_class = LetterClass::Other;
  Span source;
};

// One row of letters.tsv: a letter's class and sounds (WikiPron-broad IPA; empty for "-").
struct LetterEntry {
  LetterClass letter_class = LetterClass::Other;
  std::string ipa;           // the sound
  std::string semivowel;     // vowels: the sound as a semivowel (e̯ j o̯ w), empty if never one
  std::string before_e_i;    // c g: the sound before e or i (tʃ dʒ)
};

class LetterClassTable {
 public:
  // Parses the letters.tsv format (letter, class, ipa, semivowel_ipa, ipa_before_e_i);
  // `file_name` is used in DataError messages, which name the line.
  static LetterClassTable parse(std::string_view contents, std::string_view file_name);
  // The table embedded in the build.
  static const LetterClassTable& romanian();

  LetterClass classify(char32_t lower_case_letter) const;
  std::size_t size() const noexcept { return letters_.size(); }
  // Every single letter with its sounds, and the digraphs ch gh (keyed by their first letter)
  // with their sound before e/i (c ɟ).
  const std::unordered_map<char32_t, LetterEntry>& letters() const noexcept { return letters_; }
  const std::unordered_map<char32_t, std::string>& digraphs() const noexcept { return digraphs_; }

 private:
  std::unordered_map<char32_t, LetterEntry> letters_;
  std::unordered_map<char32_t, std::string> digraphs_;
};

// Lower-cases (Unicode, so Ă Â Î Ș Ț too) and classifies every unit of `text`.
std::vector<Letter> classify_letters(const NormalizedText& text,
                                     const LetterClassTable& table = LetterClassTable::romanian());

}  // namespace rovis
