#include <gtest/gtest.h>

#include "rovis/core/error.hpp"
#include "rovis/text/normalize.hpp"

namespace rovis {
namespace {

TEST(NormalizeText, ComposesDecomposedRomanianLetters) {
  // Text pasted from macOS or PDFs often carries a + combining breve; it must read as ă.
  const NormalizedText t = normalize_text("ma\u0306r");
  EXPECT_EQ(t.utf8(), "măr");
  ASSERT_EQ(t.units.size(), 3u);
  EXPECT_EQ(t.units[1].code, U'ă');
  EXPECT_EQ(t.units[1].source, (Span{1, 3})) << "ă came from two source characters";
  EXPECT_EQ(t.units[2].source, (Span{3, 4}));
}

TEST(NormalizeText, TurnsCedillaLettersIntoCommaBelow) {
  // ş ţ (cedilla) are the legacy spellings of ș ț; the phoneme tables only know comma-below.
  EXPECT_EQ(normalize_text("şi ţară Şi Ţara").utf8(), "și țară Și Țara");
  // Decomposed s + combining cedilla composes to ş first, then maps to ș.
  EXPECT_EQ(normalize_text("s\u0327i").utf8(), "și");
}

TEST(NormalizeText, KeepsAlreadyNormalTextUnchanged) {
  const std::string text = "Bună ziua! Ce mai faci?";
  const NormalizedText t = normalize_text(text);
  EXPECT_EQ(t.utf8(), text);
  EXPECT_EQ(t.source, text);
  ASSERT_EQ(t.units.size(), 23u);
  EXPECT_EQ(t.units[22].source, (Span{22, 23}));
}

TEST(NormalizeText, EmptyTextGivesNoUnits) { EXPECT_TRUE(normalize_text("").units.empty()); }

TEST(NormalizeText, InvalidUtf8NamesTheByteOffset) {
  const std::string text = "ab\nc\xff" "d";
  try {
    normalize_text(text);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().byte, 4u);
    EXPECT_EQ(e.where().line, 2u);
    EXPECT_EQ(e.where().column, 2u);
    EXPECT_NE(std::string(e.what()).find("byte 4"), std::string::npos) << e.what();
    // The snippet itself stays printable: the bad byte shows as U+FFFD under the caret.
    EXPECT_EQ(e.snippet(), "  c\xEF\xBF\xBD" "d\n   ^");
  }
}

TEST(NormalizeText, TruncatedMultibyteSequenceIsInvalid) {
  EXPECT_THROW(normalize_text("mam\xc4"), InputError);  // first byte of ă, then the text ends
}

}  // namespace
}  // namespace rovis
