#pragma once
// Stage "classify": every letter of the normalized text with its class from the embedded
// table letters.tsv. Syllabification refines vowels into vowels and semivowels later.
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

class LetterClassTable {
 public:
  // Parses the first two columns of the letters.tsv format; `file_name` is used in DataError messages.
  static LetterClassTable parse(std::string_view contents, std::string_view file_name);
  // The table embedded in the build.
  static const LetterClassTable& romanian();

  LetterClass classify(char32_t lower_case_letter) const;
  std::size_t size() const noexcept { return classes_.size(); }

 private:
  std::unordered_map<char32_t, LetterClass> classes_;
};

// Lower-cases (Unicode, so Ă Â Î Ș Ț too) and classifies every unit of `text`.
std::vector<Letter> classify_letters(const NormalizedText& text,
                                     const LetterClassTable& table = LetterClassTable::romanian());

}  // namespace rovis
