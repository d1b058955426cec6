// Markup: emotion and pause tags, punctuation events, numbers and abbreviations, and the errors a
// user sees for bad input.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rovis/core/error.hpp"
#include "rovis/text/markup.hpp"

namespace rovis {
namespace {

Script parse(std::string_view text) { return parse_script(normalize_text(text)); }

std::string words_of(const Script& s) {
  std::string out;
  for (const auto& t : s.tokens) {
    if (t.kind != TokenKind::Word) continue;
    if (!out.empty()) out += ' ';
    out += to_utf8(s.word(t));
  }
  return out;
}

std::vector<const Token*> of_kind(const Script& s, TokenKind kind) {
  std::vector<const Token*> out;
  for (const auto& t : s.tokens)
    if (t.kind == kind) out.push_back(&t);
  return out;
}

std::string error_of(std::string_view text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Markup, PaperSyntaxSameTagOpensAndCloses) {
  const Script s = parse("<trist> Azi a plouat <trist> <vesel> și apoi a fost soare <vesel>");
  const auto starts = of_kind(s, TokenKind::EmotionStart);
  const auto ends = of_kind(s, TokenKind::EmotionEnd);
  ASSERT_EQ(starts.size(), 2u);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_EQ(starts[0]->emotion, Emotion::Sad);
  EXPECT_EQ(ends[0]->emotion, Emotion::Sad);
  EXPECT_EQ(starts[1]->emotion, Emotion::Happy);
  EXPECT_EQ(words_of(s), "azi a plouat și apoi a fost soare");
  EXPECT_EQ(starts[0]->source, (Span{0, 7}));
}

TEST(Markup, ClosingSlashAliasesEnglishAndIntensity) {
  const Script s = parse("<Fericit 0,6>Bine</happy> <fear 0.3>Ce?</speriat>");
  const auto starts = of_kind(s, TokenKind::EmotionStart);
  ASSERT_EQ(starts.size(), 2u);
  EXPECT_EQ(starts[0]->emotion, Emotion::Happy);
  EXPECT_DOUBLE_EQ(starts[0]->value, 0.6);
  EXPECT_EQ(starts[1]->emotion, Emotion::Scared);
  EXPECT_DOUBLE_EQ(starts[1]->value, 0.3);
  EXPECT_EQ(of_kind(s, TokenKind::EmotionEnd).size(), 2u);
}

TEST(Markup, EveryRomanianEmotionNameIsATag) {
  const std::pair<const char*, Emotion> names[] = {{"vesel", Emotion::Happy},       {"trist", Emotion::Sad},
                                                   {"furios", Emotion::Angry},      {"dezgustat", Emotion::Disgusted},
                                                   {"speriat", Emotion::Scared},    {"surprins", Emotion::Surprised},
                                                   {"supărat", Emotion::Sad},       {"frică", Emotion::Scared}};
  for (const auto& [name, emotion] : names) {
    SCOPED_TRACE(name);
    const Script s = parse(std::string("<") + name + "> da <" + name + ">");
    ASSERT_EQ(of_kind(s, TokenKind::EmotionStart).size(), 1u);
    EXPECT_EQ(of_kind(s, TokenKind::EmotionStart)[0]->emotion, emotion);
  }
  EXPECT_EQ(romanian_name(Emotion::Surprised), "surprins");
}

TEST(Markup, PauseTagAndPunctuationPauses) {
  const Script s = parse("Bună ziua! <pauză 0.5> Ce mai faci? Bine, mulțumesc.");
  const auto pauses = of_kind(s, TokenKind::Pause);
  ASSERT_EQ(pauses.size(), 5u);
  EXPECT_EQ(pauses[0]->cue, Cue::Exclamation);
  EXPECT_DOUBLE_EQ(pauses[1]->value, 0.5);
  EXPECT_EQ(pauses[2]->cue, Cue::Question);
  EXPECT_EQ(pauses[3]->cue, Cue::None);  // the comma
  EXPECT_LT(pauses[3]->value, pauses[4]->value);
  EXPECT_EQ(pauses[4]->cue, Cue::Sentence);
}

// A tag's number is read whole and finite: "nan" passed the range check (NaN compares false) and
// dropped every later word, with null times in the JSON. And a "word" of over 200 letters is not
// one (limits.hpp): the stages after it were quadratic in its length.
TEST(Markup, ATagsNumberMustBeFiniteAndAWordNotEndless) {
  for (const std::string& text : std::vector<std::string>{"<pauză nan> Bună", "<pauză inf> Bună", "<pauză -0.5> Bună", "<vesel nan>Bună</vesel>", "<vesel inf>Bună</vesel>",
                           "<pauză 0.5x> Bună", "Bună " + std::string(201, 'a')}) {
    try {
      parse(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, 1u) << text;
      EXPECT_GT(e.where().column, 1u) << text;
    }
  }
}

TEST(Markup, RunsOfMarksAndEllipsisMakeOnePause) {
  const Script s = parse("Ce?! Nu... poate");
  const auto pauses = of_kind(s, TokenKind::Pause);
  ASSERT_EQ(pauses.size(), 2u);
  EXPECT_EQ(pauses[0]->cue, Cue::Exclamation);
  EXPECT_EQ(pauses[1]->cue, Cue::Sentence);
}

TEST(Markup, ParagraphBreakIsALongPause) {
  const Script s = parse("Unu\n\nDoi");
  const auto pauses = of_kind(s, TokenKind::Pause);
  ASSERT_EQ(pauses.size(), 1u);
  EXPECT_GT(pauses[0]->value, 0.5);
}

TEST(Markup, QuotesDashesAndNonBreakingSpaces) {
  const Script s = parse("„Vino” – a spus\u00A0el");
  EXPECT_EQ(words_of(s), "vino a spus el");
  EXPECT_EQ(of_kind(s, TokenKind::Pause).size(), 1u);  // the dash
}

TEST(Markup, NonSpeechSymbolsAreSkippedWithWarnings) {
  const Script s = parse("Salut 😀 vezi www.exemplu.ro și @ana #azi.");
  EXPECT_EQ(words_of(s), "salut vezi și");
  ASSERT_EQ(s.diagnostics.size(), 4u);
  EXPECT_NE(s.diagnostics[1].message.find("link"), std::string::npos);
  EXPECT_EQ(s.diagnostics[0].where.column, 7u);
}

TEST(Markup, AbbreviationsAreReadOut) {
  EXPECT_EQ(words_of(parse("Dl. Popescu, nr. 5 etc.")), "domnul popescu numărul cinci etcetera");
  EXPECT_EQ(words_of(parse("mere, pere ș.a.m.d.")), "mere pere și așa mai departe");
  // The dot of an abbreviation does not end the sentence.
  const Script s = parse("Dna. Ionescu vine");
  EXPECT_TRUE(of_kind(s, TokenKind::Pause).empty());
}

struct NumberCase {
  const char* text;
  const char* words;
  const char* rule;
};
std::ostream& operator<<(std::ostream& os, const NumberCase& c) { return os << c.text << " [" << c.rule << "]"; }

class Numbers : public testing::TestWithParam<NumberCase> {};
TEST_P(Numbers, SpokenInRomanian) { EXPECT_EQ(words_of(parse(GetParam().text)), GetParam().words); }

const NumberCase kNumbers[] = {
    {"0", "zero", "zero"},
    {"1", "unu", "counting form of one"},
    {"2", "doi", "counting form of two"},
    {"12", "doisprezece", "teens"},
    {"14", "paisprezece", "patru + sprezece contracts"},
    {"16", "șaisprezece", "șase + sprezece contracts"},
    {"21", "douăzeci și unu", "tens take și before the unit"},
    {"100", "o sută", "one hundred: o sută"},
    {"200", "două sute", "feminine două before sute"},
    {"1000", "o mie", "one thousand"},
    {"2000", "două mii", "feminine before mii"},
    {"12000", "douăsprezece mii", "feminine teens before mii"},
    {"20000", "douăzeci de mii", "de once the count is 20 or more"},
    {"101000", "o sută una mii", "count 101 ends in 01: no de, feminine una"},
    {"1.000.000", "un milion", "dots group thousands; one million is un milion"},
    {"2500000", "două milioane cinci sute de mii", "millions and thousands"},
    {"999999999", "nouă sute nouăzeci și nouă de milioane nouă sute nouăzeci și nouă de mii nouă sute nouăzeci și nouă",
     "the largest number the issue names"},
    {"1989", "o mie nouă sute optzeci și nouă", "a year"},
    {"2024", "două mii douăzeci și patru", "a year"},
    {"3,5", "trei virgulă cinci", "decimal comma"},
    {"3,05", "trei virgulă zero cinci", "leading zeros of decimals are read"},
    {"50%", "cincizeci la sută", "percent"},
    {"-4", "minus patru", "a minus sign before digits"},
    {"al 2-lea", "al doilea", "masculine ordinal"},
    {"a 3-a", "a treia", "feminine ordinal"},
    {"al 11-lea", "al unsprezecelea", "ordinal of a teen"},
    {"a 20-a", "a douăzecea", "feminine ordinal of a ten"},
    {"al 1-lea", "al întâilea", "first"},
};
INSTANTIATE_TEST_SUITE_P(Table, Numbers, testing::ValuesIn(kNumbers));

TEST(MarkupErrors, UnknownTagListsValidNamesAndSuggestsTheNearest) {
  const std::string e = error_of("Bună\n<vesle> ziua <vesle>");
  EXPECT_EQ(e.rfind("2:1: unknown tag <vesle>", 0), 0u) << e;
  EXPECT_NE(e.find("<trist>"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean <vesel>?"), std::string::npos) << e;
  EXPECT_NE(e.find("  <vesle> ziua <vesle>\n  ^"), std::string::npos) << e;
}

TEST(MarkupErrors, UnclosedStrayAndMalformedTags) {
  EXPECT_EQ(error_of("<trist> Azi a plouat").rfind("1:1: tag <trist> is never closed", 0), 0u);
  EXPECT_EQ(error_of("Azi </vesel>").rfind("1:5: closing tag </vesel> has no opening", 0), 0u);
  EXPECT_EQ(error_of("Azi <vesel").rfind("1:5: '<' starts a tag", 0), 0u);
  EXPECT_EQ(error_of("<vesel 2> da <vesel>").rfind("1:8: an emotion's intensity", 0), 0u);
  EXPECT_EQ(error_of("da <pauză> nu").rfind("1:4: a pause needs its length", 0), 0u);
  EXPECT_EQ(error_of("<>").rfind("1:1: empty tag", 0), 0u);
}

TEST(MarkupErrors, EmptyTextOrOnlyTags) {
  EXPECT_EQ(error_of("").rfind("1:1: the text is empty", 0), 0u);
  EXPECT_EQ(error_of("<vesel> <vesel> !").rfind("1:1: the text has no words", 0), 0u);
}

}  // namespace
}  // namespace rovis
