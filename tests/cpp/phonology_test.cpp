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
    LetterClassTable::parse("a\tvowel\ta\t-\t-\n# comment\nb\tconsonnant\tb\t-\t-\n", "letters.tsv");
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "letters.tsv");
    EXPECT_EQ(e.line(), 3u);
  }
  EXPECT_THROW(LetterClassTable::parse("A\tvowel\ta\t-\t-\n", "x"), DataError);                     // must be lower case
  EXPECT_THROW(LetterClassTable::parse("ab\tvowel\ta\t-\t-\n", "x"), DataError);                    // one letter only
  EXPECT_THROW(LetterClassTable::parse("a\tvowel\ta\t-\t-\na\tvowel\ta\t-\t-\n", "x"), DataError);  // duplicate
  EXPECT_THROW(LetterClassTable::parse("a\tvowel\n", "x"), DataError);                                // the sounds are required
  EXPECT_THROW(LetterClassTable::parse("a\tvowel\t-\t-\t-\n", "x"), DataError);                    // every letter has an ipa
  EXPECT_THROW(LetterClassTable::parse("b\tconsonant\tb\tj\t-\n", "x"), DataError);                // no consonant semivowel
  EXPECT_THROW(LetterClassTable::parse("cx\tdigraph\t-\t-\tc\n", "x"), DataError);                 // a digraph ends in h
  try {  // a digraph needs its first letter's own row; the error names the digraph's line
    LetterClassTable::parse("# ch without c\nch\tdigraph\t-\t-\tc\n", "letters.tsv");
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.line(), 2u);
  }
}

// letters.tsv is parsed once: the phonemizer reads its sounds from this table.
TEST(LetterClassTable, CarriesEachLettersSounds) {
  const auto& table = LetterClassTable::romanian();
  EXPECT_EQ(table.letters().at(U'c').ipa, "k");
  EXPECT_EQ(table.letters().at(U'c').before_e_i, "tʃ");
  EXPECT_EQ(table.letters().at(U'e').semivowel, "e̯");
  EXPECT_TRUE(table.letters().at(U'a').semivowel.empty()) << "a is never a semivowel";
  ASSERT_EQ(table.digraphs().count(U'g'), 1u);
  EXPECT_EQ(table.digraphs().at(U'g'), "ɟ") << "gh before e/i";
  EXPECT_EQ(table.classify(U'h'), LetterClass::Consonant) << "the digraph row does not reclass h";
}

}  // namespace
}  // namespace rovis
