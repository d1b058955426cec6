// The Romanian front end, word by word. Every row names the rule it checks and why the answer is
// right; the rows are written from DOOM's rules and the paper, not taken from a reference list.
#include <gtest/gtest.h>

#include "rovis/core/error.hpp"
#include "rovis/phonology/phonemize.hpp"

namespace rovis {
namespace {

struct WordCase {
  const char* text;
  const char* syllables;  // words separated by spaces, syllables by "-"
  const char* ipa;        // segments separated by spaces
  const char* rule;
};

std::ostream& operator<<(std::ostream& os, const WordCase& c) { return os << c.text << " [" << c.rule << "]"; }

std::string all_syllables(const Utterance& u) {
  std::string out;
  for (const auto& w : u.words) {
    if (!out.empty()) out += ' ';
    out += syllables_text(u, w);
  }
  return out;
}

std::string all_ipa(const Utterance& u) {
  std::string out;
  for (const auto& w : u.words) {
    if (!out.empty()) out += ' ';
    out += ipa_text(u, w);
  }
  return out;
}

class Phonemize : public testing::TestWithParam<WordCase> {};

TEST_P(Phonemize, SyllablesAndPhonemes) {
  const WordCase& c = GetParam();
  const Utterance u = phonemize(c.text);
  EXPECT_EQ(all_syllables(u), c.syllables);
  EXPECT_EQ(all_ipa(u), c.ipa);
}

// The paper's own words (sections 3 and 6).
const WordCase kPaperWords[] = {
    {"croitor", "cro-i-tor", "k r o i t o r", "paper: [ˈkro.i.tor], o and i in hiatus"},
    {"ciob", "ciob", "tʃ o b", "paper: [tʃob], the i of ci before o is silent"},
    {"astm", "astm", "a s t m", "initial and final clusters stay with their vowel: one syllable"},
    {"haină", "hai-nă", "h a j n ə", "paper: the noun [haj.nə], ai is a diphthong"},
    {"haínă", "ha-i-nă", "h a i n ə", "paper: a written accent makes i a vowel, the adjective [ha.i.nə]"},
    {"plopi", "plopi", "p l o pʲ", "paper: plural final i after a consonant is [ʲ]"},
    {"stupi", "stupi", "s t u pʲ", "paper: plural final -i"},
    {"mori", "mori", "m o rʲ", "paper: plural final -i"},
    {"cașalot", "ca-șa-lot", "k a ʃ a l o t", "paper: o is a full vowel here, unlike leoaică"},
    {"chiar", "chiar", "c j a r", "paper: the i of chi before a vowel is [j], not silent (WikiPron [kjar]; ch before i is c)"},
    {"leoaică", "le-oai-că", "l e o̯ a j k ə", "paper: the triphthong oai with semivowel o̯ before a"},
    {"ghem", "ghem", "ɟ e m", "paper: gh before e is the palatal [ɟ]"},
    {"cerc", "cerc", "tʃ e r k", "paper: c before e is [tʃ], before a consonant [k]"},
    {"casă", "ca-să", "k a s ə", "DOOM: VCV splits V-CV"},
    {"mama", "ma-ma", "m a m a", "paper test word"},
    {"pom pat masă dulap", "pom pat ma-să du-lap", "p o m p a t m a s ə d u l a p", "paper test words"},
    {"lopată", "lo-pa-tă", "l o p a t ə", "paper test word"},
    {"floare", "floa-re", "f l o̯ a r e", "rising diphthong oa"},
    {"familie", "fa-mi-li-e", "f a m i l i e", "final -ie after a consonant is hiatus"},
    {"săpun", "să-pun", "s ə p u n", "paper test word"},
    {"zăpadă", "ză-pa-dă", "z ə p a d ə", "paper test word"},
    {"ghete", "ghe-te", "ɟ e t e", "gh before e"},
    {"televizor", "te-le-vi-zor", "t e l e v i z o r", "paper test word"},
    {"scaun", "sca-un", "s k a u n", "paper: [ˈsca.un], au splits before a consonant"},
    {"pește", "peș-te", "p e ʃ t e", "DOOM: VCCV splits VC-CV"},
    {"țap", "țap", "ts a p", "ț is the affricate [ts]"},
    {"cireșe", "ci-re-șe", "tʃ i r e ʃ e", "ci before a consonant: the i is a vowel"},
    {"român ortodox", "ro-mân or-to-dox", "r o m ɨ n o r t o d o k s", "paper: â is [ɨ], x after a vowel is [ks]"},
};
INSTANTIATE_TEST_SUITE_P(PaperWords, Phonemize, testing::ValuesIn(kPaperWords));

// Letters and phonetic groups (docs/romanian.md; the paper's Fig. 5).
const WordCase kGroups[] = {
    {"ceas", "ceas", "tʃ e̯ a s", "ce before a: the e is the semivowel of ea"},
    {"ciudat", "ciu-dat", "tʃ u d a t", "ci before u: the i is silent"},
    {"ghiocel", "ghio-cel", "ɟ j o tʃ e l", "ghi before o: the i is [j]; only ci gi have a silent i"},
    {"ochean", "o-chean", "o c e̯ a n", "che before a"},
    {"faci", "faci", "f a tʃʲ", "final ci after a vowel: [tʃʲ]"},
    {"mergi", "mergi", "m e r dʒʲ", "final gi: [dʒʲ]"},
    {"unghi", "unghi", "u n ɟʲ", "final ghi: [ɟʲ]"},
    {"abagiu", "a-ba-giu", "a b a dʒ i w", "final -giu keeps its i: [dʒiw]"},
    {"examen", "e-xa-men", "e ɡ z a m e n", "initial ex + vowel: x is [ɡz]"},
    {"expert", "ex-pert", "e k s p e r t", "ex + consonant: x is [ks]"},
    {"fix", "fix", "f i k s", "x elsewhere is [ks]"},
    {"kilogram", "ki-lo-gram", "k i l o ɡ r a m", "loan letter k"},
    {"quasar", "qua-sar", "k w a s a r", "qu + vowel is [kw]"},
    {"watt", "watt", "v a t", "w is [v]; a doubled letter is one sound"},
    {"yoga", "yo-ga", "j o ɡ a", "y before a vowel is [j]"},
    {"hobby", "hob-by", "h o b i", "final y is a vowel"},
    {"şi ţară", "și ța-ră", "ʃ i ts a r ə", "cedilla letters read as comma-below ș ț"},
};
INSTANTIATE_TEST_SUITE_P(Groups, Phonemize, testing::ValuesIn(kGroups));

// Vowels, semivowels, diphthongs, triphthongs and hiatus.
const WordCase kVowels[] = {
    {"iarnă", "iar-nă", "j a r n ə", "initial i before a vowel is [j]"},
    {"mai", "mai", "m a j", "falling diphthong ai"},
    {"seară", "sea-ră", "s e̯ a r ə", "rising diphthong ea"},
    {"dau", "dau", "d a w", "final au stays one syllable"},
    {"aur", "a-ur", "a u r", "au splits before a consonant (DOOM a-ur)"},
    {"ziua", "zi-ua", "z i w a", "a semivowel joins the vowel after it"},
    {"oaie", "oa-ie", "o̯ a j e", "i between vowels starts the next syllable"},
    {"beai", "beai", "b e̯ a j", "triphthong eai"},
    {"iau", "iau", "j a w", "triphthong iau"},
    {"creioane", "cre-ioa-ne", "k r e j o̯ a n e", "triphthong ioa after a vowel"},
    {"pleoape", "pleoa-pe", "p l e̯ o̯ a p e", "triphthong eoa"},
    {"aer", "a-er", "a e r", "hiatus a-e"},
    {"poezie", "po-e-zi-e", "p o e z i e", "hiatus o-e and final -ie"},
    {"cacao", "ca-ca-o", "k a k a o", "hiatus a-o"},
    {"idee", "i-de-e", "i d e e", "hiatus e-e"},
    {"duel", "du-el", "d u e l", "ue is no diphthong"},
    {"ființă", "fi-in-ță", "f i i n ts ə", "DOOM fi-in-ță"},
    {"biologie", "bi-o-lo-gi-e", "b i o l o dʒ i e", "learned prefix bio- is hiatus"},
    {"diafan", "di-a-fan", "d i a f a n", "learned prefix dia- is hiatus"},
    {"națiune", "na-ți-u-ne", "n a ts i u n e", "learned suffix -iune is hiatus"},
    {"piatră", "pia-tră", "p j a t r ə", "i + a after a consonant in the first syllable: diphthong"},
    {"fier", "fier", "f j e r", "ie in the first syllable: one syllable"},
    {"abreviat", "a-bre-vi-at", "a b r e v i a t", "i + vowel after a consonant later in a word: hiatus"},
    {"actual", "ac-tu-al", "a k t u a l", "u + a after a consonant: hiatus"},
    {"neutru", "ne-u-tru", "n e u t r u", "eu splits before a consonant"},
    {"leu", "leu", "l e w", "final eu is one syllable"},
    {"omului", "o-mu-lui", "o m u l u j", "the genitive -ului ends in a diphthong"},
    {"bănui", "bă-nu-i", "b ə n u i", "verbs in -ui keep the i as a vowel"},
    {"studiu", "stu-diu", "s t u d j u", "-diu is [dju]"},
    {"aici", "a-ici", "a i tʃʲ", "aici is a-ici (DOOM), not a diphthong"},
    {"scoică", "scoi-că", "s k o j k ə", "diminutive -ică after a vowel: falling diphthong"},
    {"treizeci", "trei-zeci", "t r e j z e tʃʲ", "trei keeps its diphthong before a consonant"},
};
INSTANTIATE_TEST_SUITE_P(Vowels, Phonemize, testing::ValuesIn(kVowels));

// Final i: [ʲ] or a vowel.
const WordCase kFinalI[] = {
    {"lupi", "lupi", "l u pʲ", "plural after a consonant: [ʲ]"},
    {"zi", "zi", "z i", "the word's only vowel stays a vowel"},
    {"și", "și", "ʃ i", "one-vowel word"},
    {"copii", "co-pii", "k o p i j", "final -ii is [ij]"},
    {"copiii", "co-pi-ii", "k o p i i j", "final -iii is [i.ij]"},
    {"a citi", "a ci-ti", "a tʃ i t i", "after the infinitive particle a, final i is a vowel"},
    {"voi vorbi", "voi vor-bi", "v o j v o r b i", "after the future auxiliary: a short infinitive"},
    {"am lupi", "am lupi", "a m l u pʲ", "after another word the plural keeps [ʲ]"},
    {"acri", "a-cri", "a k r i", "after consonant + r, final i is a vowel"},
    {"găsi", "gă-si", "ɡ ə s i", "-si verbs (a plural would be -și)"},
    {"taxi", "ta-xi", "t a k s i", "loan with a stressed final i"},
    {"ochi", "ochi", "o cʲ", "chi at the end: the palatal consonant is palatalized"},
};
INSTANTIATE_TEST_SUITE_P(FinalI, Phonemize, testing::ValuesIn(kFinalI));

// Consonant clusters between vowels (DOOM rules 2-4).
const WordCase kClusters[] = {
    {"artă", "ar-tă", "a r t ə", "VCCV splits VC-CV"},
    {"acces", "ac-ces", "a k tʃ e s", "doubled cc: the second is [tʃ] before e"},
    {"acru", "a-cru", "a k r u", "obstruent + r stays together"},
    {"afla", "a-fla", "a f l a", "obstruent + l stays together"},
    {"aspru", "as-pru", "a s p r u", "three consonants: the first stays"},
    {"abstract", "ab-stract", "a b s t r a k t", "four consonants: the first stays"},
    {"instrument", "in-stru-ment", "i n s t r u m e n t", "VC-CCV"},
    {"sculptor", "sculp-tor", "s k u l p t o r", "the group lpt splits lp-t"},
    {"punctaj", "punc-taj", "p u n k t a ʒ", "nct splits nc-t"},
    {"arctic", "arc-tic", "a r k t i k", "rct splits rc-t"},
    {"jertfă", "jert-fă", "ʒ e r t f ə", "rtf splits rt-f"},
    {"astmă", "ast-mă", "a s t m ə", "stm splits st-m"},
    {"handbalist", "hand-ba-list", "h a n d b a l i s t", "ndb splits nd-b"},
};
INSTANTIATE_TEST_SUITE_P(Clusters, Phonemize, testing::ValuesIn(kClusters));

// chi and ghi before a vowel: the i is spoken, [j] in a diphthong and a vowel in hiatus; ci and gi
// before a o u keep their silent i.
const WordCase kChiGhi[] = {
    {"ghiont", "ghiont", "ɟ j o n t", "ghi + o: the diphthong io, [j]"},
    {"maghiar", "ma-ghiar", "m a ɟ j a r", "ghi + a after a vowel: [j], the syllable starts at gh"},
    {"neghiob", "ne-ghiob", "n e ɟ j o b", "ghi + o inside a word: [j] (the learned i-o hiatus does not apply after gh)"},
    {"ochiul", "o-chiul", "o c j u l", "chi + u inside a word: rising iu, [ju]"},
    {"chiuvetă", "chiu-ve-tă", "c j u v e t ə", "chi + u before a consonant: rising iu"},
    {"chiu", "chiu", "c i w", "a final chiu keeps the falling iu [iw], like abagiu"},
    {"chiot", "chi-ot", "c i o t", "syllable_rules ^chí-ot: hiatus, the i a full vowel"},
    {"schior", "schi-or", "s c i o r", "syllable_rules ^schí-V: the stem schi keeps its vowel"},
    {"chiui", "chi-u-i", "c i u i", "syllable_rules ^chí-ui and the verb list: both i are vowels"},
    {"unghie", "un-ghi-e", "u n ɟ i e", "DOOM un-ghi-e: final -ie after a consonant is hiatus (WikiPron's [j] loses to DOOM)"},
    {"ciob cioc", "ciob cioc", "tʃ o b tʃ o k", "ci before o: the i stays silent"},
    {"așchiere", "aș-chi-e-re", "a ʃ c i e r e", "syllable_rules [cg]hí-e: chi + e is hiatus inside a word too"},
};
INSTANTIATE_TEST_SUITE_P(ChiGhi, Phonemize, testing::ValuesIn(kChiGhi));

// Final -i in a word that stands alone: a verb of the lexicon (verbs.tsv, and hunspell_verbs.tsv
// that the build derives from hunspell-ro) is its infinitive, with a full final i; other words,
// and verbs whose spelling is also a plural, end in [ʲ].
const WordCase kLoneInfinitives[] = {
    {"găti", "gă-ti", "ɡ ə t i", "hunspell-ro flag I (gătesc): a lone verb is its infinitive"},
    {"îndrăgosti", "în-dră-gos-ti", "ɨ n d r ə ɡ o s t i", "flag I (îndrăgostesc) after a cluster st"},
    {"sprijini", "spri-ji-ni", "s p r i ʒ i n i", "verbs.tsv: no -esc present (sprijin), so not in hunspell-ro's flag I"},
    {"urmări", "ur-mă-ri", "u r m ə r i", "verbs.tsv: also the plural of urmare, but a lone word is a citation form"},
    {"zgâlțâi", "zgâl-țâ-i", "z ɡ ɨ l ts ɨ i", "flag I, stem in a vowel: âi splits, the i a stressed vowel"},
    {"lupi", "lupi", "l u pʲ", "the paper's plural: hunspell-ro's rare verb a lupi is left out, lupi is also the plural of lup"},
    {"pomi", "pomi", "p o mʲ", "not a verb: the plural's [ʲ]"},
    {"sclavi", "sclavi", "s k l a vʲ", "not a verb: [ʲ] after v; the old -vi rule made it a vowel"},
    {"corbi", "corbi", "k o r bʲ", "plural after the cluster rb: [ʲ] (only obstruent + l r make a vowel)"},
    {"nădejdi", "nă-dejdi", "n ə d e ʒ dʲ", "plural after the cluster jd: [ʲ]"},
    {"voi", "voi", "v o j", "the pronoun: hunspell-ro's verb a voi is left out, the dictionary also lists voi itself"},
};
INSTANTIATE_TEST_SUITE_P(LoneInfinitives, Phonemize, testing::ValuesIn(kLoneInfinitives));

// In running text the words before decide (infinitive_markers.tsv); a verb's -Vi ending is
// hiatus everywhere, since no plural is spelled so.
const WordCase kInfinitivesInText[] = {
    {"voi găti", "voi gă-ti", "v o j ɡ ə t i", "after the future auxiliary voi: an infinitive; voi itself stays one syllable"},
    {"a sprijini", "a spri-ji-ni", "a s p r i ʒ i n i", "after the particle a"},
    {"nu pot dormi", "nu pot dor-mi", "n u p o t d o r m i", "after a form of a putea (infinitive_markers.tsv): a short infinitive"},
    {"doi lupi", "doi lupi", "d o j l u pʲ", "a plural after a numeral keeps [ʲ]"},
    {"pomi și sclavi", "pomi și sclavi", "p o mʲ ʃ i s k l a vʲ", "plurals in text keep [ʲ]"},
    {"ei bănuiau că bănui", "ei bă-nu-iau că bă-nu-i", "j e j b ə n u j a w k ə b ə n u i", "a verb in -ui: hiatus u-i in any text"},
};
INSTANTIATE_TEST_SUITE_P(InfinitivesInText, Phonemize, testing::ValuesIn(kInfinitivesInText));

// Diphthongs that DOOM keeps whole where the general rules would split them.
const WordCase kKeptDiphthongs[] = {
    {"scuipat", "scui-pat", "s k u j p a t", "syllable_rules ^scui̯p: unstressed ui stays before a consonant"},
    {"măicuță", "măi-cu-ță", "m ə j k u ts ə", "syllable_rules măi̯c: from maică, ăi stays"},
    {"amărui", "a-mă-rui", "a m ə r u j", "an adjective in -ui, not in the verb lists: final ui is one syllable"},
    {"gălbui", "găl-bui", "ɡ ə l b u j", "adjective in -ui: the falling diphthong"},
    {"bănui", "bă-nu-i", "b ə n u i", "a verb of the lexicon in -ui: hiatus"},
    {"preaplin", "prea-plin", "p r e̯ a p l i n", "syllable_rules ^pre̯apl: prea in a compound keeps e̯a over the prefix rule pre-a"},
    {"preaînalt", "prea-î-nalt", "p r e̯ a ɨ n a l t", "prea + înalt: e̯a, then hiatus a-î"},
    {"preambul", "pre-am-bul", "p r e a m b u l", "the prefix pre- before a stays hiatus"},
    {"reavăn", "rea-văn", "r e̯ a v ə n", "the ^re-aC rule leaves v out: rea-văn"},
    {"real", "re-al", "r e a l", "the prefix rule re-aC still splits real"},
    {"leopăi", "leo-pă-i", "l e̯ o p ə i", "syllable_rules ^le̯opă: the native leopăi keeps e̯o; a verb in -ăi"},
    {"leopard", "le-o-pard", "l e o p a r d", "the loan leopard is hiatus"},
    {"înainte", "î-na-in-te", "ɨ n a i n t e", "syllable_rules ^îna-ín: DOOM î-na-in-te, ai in hiatus"},
    {"îndoitură", "în-do-i-tu-ră", "ɨ n d o i t u r ə", "syllable_rules o-ítu: -tură of a verb in -oi keeps the verb's hiatus"},
    {"neuitat", "ne-ui-tat", "n e u j t a t", "syllable_rules ^ne-ui̯t: the prefix ne- before ui-ta"},
    {"radioactiv", "ra-di-o-ac-tiv", "r a d i o a k t i v", "syllable_rules ^radio-a: a prefix before a vowel-initial stem"},
    {"exploatare", "ex-plo-a-ta-re", "e k s p l o a t a r e", "syllable_rules plo-at: DOOM ex-plo-a-ta"},
    {"teritoriu", "te-ri-to-riu", "t e r i t o r j u", "syllable_rules ori̯u$: the learned -oriu is [rju]"},
    {"auriu", "a-u-riu", "a u r i w", "the colour adjective in -iu keeps [iw]"},
    {"geologie", "ge-o-lo-gi-e", "dʒ e o l o dʒ i e", "the learned geo- is hiatus: e̯o is a group only where a rule marks it"},
};
INSTANTIATE_TEST_SUITE_P(KeptDiphthongs, Phonemize, testing::ValuesIn(kKeptDiphthongs));

// Whole words from words.tsv.
const WordCase kWords[] = {
    {"eu", "eu", "j e w", "pronouns starting with e are said with [j] (DOOM orthoepy)"},
    {"el este", "el es-te", "j e l j e s t e", "el and the forms of a fi: [jel], [ˈjes.te]"},
    {"Era", "e-ra", "j e r a", "matched after lower-casing"},
    {"weekend", "wee-kend", "w i k e n d", "an English loan keeps its English vowels"},
};
INSTANTIATE_TEST_SUITE_P(Words, Phonemize, testing::ValuesIn(kWords));

// Clitics, numbers and abbreviations become ordinary words.
const WordCase kPhrases[] = {
    {"s-a dus", "sa dus", "s a d u s", "s-a is one phonological word"},
    {"mi-a", "mia", "m j a", "a hyphen joins a clitic: [mja], one syllable"},
    {"dă-mi", "dămi", "d ə mʲ", "a clitic mi after a vowel: final [ʲ]"},
    {"într-o", "în-tro", "ɨ n t r o", "într-o syllabifies as one word"},
};
INSTANTIATE_TEST_SUITE_P(Phrases, Phonemize, testing::ValuesIn(kPhrases));

TEST(PhonemizeDetail, PhonemesCarryClassSyllableWordAndSpan) {
  const Utterance u = phonemize("Bună ziua");
  ASSERT_EQ(u.words.size(), 2u);
  const Word& ziua = u.words[1];
  ASSERT_EQ(ziua.phonemes_end - ziua.phonemes_begin, 4u);
  const Phoneme& w = u.phonemes[ziua.phonemes_begin + 2];
  EXPECT_EQ(w.ipa, "w");
  EXPECT_EQ(w.phoneme_class, PhonemeClass::Semivowel);
  EXPECT_EQ(w.word, 1u);
  EXPECT_EQ(w.syllable, ziua.syllables_begin + 1);  // zi-ua: the second syllable
  EXPECT_EQ(w.source, (Span{7, 8}));
  EXPECT_EQ(u.phonemes[ziua.phonemes_begin].phoneme_class, PhonemeClass::Consonant);
  EXPECT_EQ(u.phonemes[ziua.phonemes_begin + 1].phoneme_class, PhonemeClass::Vowel);
}

TEST(PhonemizeDetail, WrittenAccentMarksTheStressedSyllable) {
  const Utterance u = phonemize("haínă");
  ASSERT_EQ(u.syllables.size(), 3u);
  EXPECT_FALSE(u.syllables[0].stressed);
  EXPECT_TRUE(u.syllables[1].stressed);
  const auto stressed = std::count_if(u.phonemes.begin(), u.phonemes.end(), [](const Phoneme& p) { return p.stressed; });
  EXPECT_EQ(stressed, 1);
}

TEST(PhonemizeDetail, PunctuationBecomesPausePhonemesWithCues) {
  const Utterance u = phonemize("Vii? Da!");
  std::vector<const Phoneme*> pauses;
  for (const auto& p : u.phonemes)
    if (p.phoneme_class == PhonemeClass::Pause) pauses.push_back(&p);
  ASSERT_EQ(pauses.size(), 2u);
  EXPECT_EQ(pauses[0]->cue, Cue::Question);
  EXPECT_EQ(pauses[1]->cue, Cue::Exclamation);
  EXPECT_GT(pauses[0]->pause_seconds, 0.0);
  EXPECT_EQ(pauses[0]->word, 1u) << "a pause points at the word after it";
}

TEST(PhonemizeDetail, NumberWordsKeepTheNumbersSpan) {
  const Utterance u = phonemize("Am 21 de ani.");
  ASSERT_GE(u.words.size(), 6u);
  EXPECT_EQ(syllables_text(u, u.words[1]), "do-uă-zeci");
  EXPECT_EQ(u.words[1].source, (Span{3, 5}));
  EXPECT_EQ(u.phonemes[u.words[2].phonemes_begin].source, (Span{3, 5}));
}

TEST(PhonemizeDetail, EmptyTextIsAnInputError) {
  EXPECT_THROW(phonemize(""), InputError);
  EXPECT_THROW(phonemize("  ... !"), InputError);
}

}  // namespace
}  // namespace rovis
