#include <gtest/gtest.h>

#include "rovis/core/error.hpp"
#include "rovis/phonology/letter_classes.hpp"

namespace rovis {
namespace {

struct LetterCase {
  const char* text;
  const char* classes;  // V vowel, C consonant, . other
  const char* rule;
};

std::ostream& operator<<(std::ostream& os, const LetterCase& c) { return os << c.text << " (" << c.rule << ")"; }

class ClassifyLetters : public testing::TestWithParam<LetterCase> {};

TEST_P(ClassifyLetters, MatchesTheLetterTable) {
  const auto& c = GetParam();
  std::string classes;
  for (const auto& letter : classify_letters(normalize_text(c.text)))
    classes += letter.letter_class == LetterClass::Vowel ? 'V' : letter.letter_class == LetterClass::Consonant ? 'C' : '.';
  EXPECT_EQ(classes, c.classes);
}

const LetterCase kLetterCases[] = {
    {"mama", "CVCV", "plain letters"},
    {"ĂÂÎ", "VVV", "upper-case Romanian vowels fold to ă â î"},
    {"ȘȚ", "CC", "upper-case comma-below consonants"},
    {"ŞŢ", "CC", "cedilla letters are normalized before the lookup"},
    {"a1, b", "V...C", "digits, punctuation and spaces are other"},
    {"țară", "CVCV", "ț and ă are single letters"},
};

INSTANTIATE_TEST_SUITE_P(Table, ClassifyLetters, testing::ValuesIn(kLetterCases));

TEST(ClassifyLetters, KeepsSourceSpans) {
  const auto letters = classify_letters(normalize_text("Ma\u0306r"));
  ASSERT_EQ(letters.size(), 3u);
  EXPECT_EQ(letters[0].code, U'm');
  EXPECT_EQ(letters[1].source, (Span{1, 3}));
}

TEST(LetterClassTable, RomanianTableHasAllRomanianLetters) {
  const auto& table = LetterClassTable::romanian();
  for (char32_t c : std::u32string(U"aăâeiîou")) EXPECT_EQ(table.classify(c), LetterClass::Vowel);
  for (char32_t c : std::u32string(U"bcdfghjklmnpqrsștțvwxz")) EXPECT_EQ(table.classify(c), LetterClass::Consonant);
}

TEST(LetterClassTable, BadRowsNameFileAndLine) {
  try {
    LetterClassTable::parse("a\tvowel\n# comment\nb\tconsonnant\n", "letters.tsv");
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "letters.tsv");
    EXPECT_EQ(e.line(), 3u);
  }
  EXPECT_THROW(LetterClassTable::parse("A\tvowel\n", "x"), DataError);        // must be lower case
  EXPECT_THROW(LetterClassTable::parse("ab\tvowel\n", "x"), DataError);       // one letter only
  EXPECT_THROW(LetterClassTable::parse("a\tvowel\na\tvowel\n", "x"), DataError);  // duplicate
}

}  // namespace
}  // namespace rovis
