// The coarticulation engine through what an animator sees: weights over time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rovis/coarticulation/context_rules.hpp"
#include "rovis/core/error.hpp"
#include "rovis/tracks/animation.hpp"

namespace rovis {
namespace {

std::size_t channel(const Tracks& t, std::string_view name) {
  for (std::size_t c = 0; c < t.channels.size(); ++c)
    if (t.channels[c].name == name) return c;
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

// The engine's settings and the animation's length have limits (docs/limits.md): a rate of 1e-9
// or ten thousand long pause tags asked for years of frames.
TEST(EngineLimits, RatesAndLengthsOutOfRangeAreClearErrors) {
  const Utterance u = phonemize("Bună ziua");
  for (const double rate : {1e-9, 0.0, -1.0, 1e9, std::nan("")}) {
    AnimationSettings settings;
    settings.rate = rate;
    EXPECT_THROW(animate(u, settings), Error) << rate;
  }
  AnimationSettings fast;
  fast.syllables_per_second = std::nan("");
  EXPECT_THROW(animate(u, fast), Error);
  std::string long_text;
  for (int i = 0; i < 9000; ++i) long_text += "da <pauză 10> ";
  try {
    animate(phonemize(long_text));
    ADD_FAILURE() << "25 hours of pauses accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hours; at most 24"), std::string::npos) << e.what();
  }
  const Tracks t = animate(u);
  EXPECT_THROW(t.sample(1.0248191152060858e19), Error);
  EXPECT_THROW(t.sample(24.0, Seconds{std::nan("")}, Seconds{1.0}), Error);
  EXPECT_THROW(t.sample(24.0, Seconds{0.0}, Seconds{9.2e18 / 24.0}), Error);
}

// The segment of the k-th phoneme (pauses included) with the given IPA.
const Segment& segment_of(const std::vector<Segment>& segments, const Utterance& u, std::string_view ipa, int nth = 0) {
  for (const Segment& s : segments)
    if (u.phonemes[s.phoneme].ipa == ipa && nth-- == 0) return s;
  throw Error("no such phoneme");
}

TEST(LabialResistance, LipsCloseInMamaApaPomEvenBetweenOpenVowels) {
  for (const char* text : {"mama", "apa", "pom"}) {
    SCOPED_TRACE(text);
    const Utterance u = phonemize(text);
    const Tracks t = animate(u);
    const std::size_t closure = channel(t, "viseme.p_b_m");
    ASSERT_FALSE(t.tracks[closure].occurrences.empty());
    for (const Occurrence& o : t.tracks[closure].occurrences) {
      // During the hold the closing viseme keeps at least 0.9 after equation 5's normalization.
      for (double f = 0.0; f <= 1.0; f += 0.25) {
        const Seconds time = o.t2 + (o.t3 - o.t2) * f;
        EXPECT_GE(t.weights_at(time)[closure], 0.9f) << "at " << time.count() << " s";
      }
    }
  }
}

TEST(LabialResistance, LabiodentalsReachTheTeeth) {
  const Tracks t = animate(phonemize("ave"));
  const std::size_t fv = channel(t, "viseme.f_v");
  const Occurrence& o = t.tracks[fv].occurrences.at(0);
  EXPECT_GE(t.weights_at((o.t2 + o.t3) / 2)[fv], 0.9f);
}

TEST(EquationFive, VisemeWeightsNeverSumAboveOne) {
  // A property over random Romanian texts: every frame of every text.
  const char* words[] = {"mama", "croitor", "leoaică", "astm", "ziua", "piatră", "cașalot", "floare", "băiat", "ghem", "scaun", "oaie"};
  std::mt19937 random(7);
  for (int text = 0; text < 30; ++text) {
    std::string s;
    for (int w = 0; w < 6; ++w) s += std::string(words[random() % std::size(words)]) + (random() % 4 == 0 ? ", " : " ");
    SCOPED_TRACE(s);
    const Tracks t = animate(phonemize(s));
    const SampledTracks sampled = t.sample(60.0);
    for (std::size_t f = 0; f < sampled.frame_count; ++f) {
      double sum = 0.0;
      for (std::size_t c = 0; c < t.channels.size(); ++c)
        if (t.channels[c].group == "viseme") sum += sampled.at(f, c);
      ASSERT_LE(sum, 1.0 + 1e-5) << "frame " << f;
    }
  }
}

TEST(Timing, PapersStartKnotsAndHoldLengths) {
  const Utterance u = phonemize("casă");
  const auto segments = time_segments(u, {});
  EXPECT_DOUBLE_EQ(segments[0].lips.t1.count(), 0.0);
  EXPECT_DOUBLE_EQ(segments[0].lips.t2.count(), 0.25);
  for (const Segment& s : segments) {
    const double hold = (s.lips.t3 - s.lips.t2).count();
    EXPECT_GE(hold, 0.02 - 1e-12);
    EXPECT_LE(hold, 0.05 + 1e-12);
  }
}

TEST(Timing, HiatusHasNoCoarticulation) {
  // a-er: f = t3, g = t4, so e starts when a's hold ends and peaks when a is gone.
  const Utterance u = phonemize("aer");
  const auto segments = time_segments(u, {});
  EXPECT_DOUBLE_EQ(segments[1].lips.t1.count(), segments[0].lips.t3.count());
  EXPECT_DOUBLE_EQ(segments[1].lips.t2.count(), segments[0].lips.t4.count());
}

TEST(Timing, SemivowelBeforeAFollowsThePapersRule) {
  // seară: e̯ then a: f = 0.5 t1 + 0.5 t2, g = t4 + 0.1 s.
  const Utterance u = phonemize("seară");
  const auto segments = time_segments(u, {});
  const Segment& semivowel = segment_of(segments, u, "e̯");
  const Segment& a = segments[semivowel.phoneme + 1];
  EXPECT_DOUBLE_EQ(a.lips.t1.count(), 0.5 * semivowel.lips.t1.count() + 0.5 * semivowel.lips.t2.count());
  EXPECT_DOUBLE_EQ(a.lips.t2.count(), semivowel.lips.t4.count() + 0.1);
}

TEST(Timing, RateScalesEveryDuration) {
  const Utterance u = phonemize("Bună ziua");
  const auto normal = time_segments(u, {1.0, std::nullopt});
  const auto fast = time_segments(u, {2.0, std::nullopt});
  EXPECT_NEAR(fast.back().lips.t4.count(), normal.back().lips.t4.count() / 2, 1e-9);
  EXPECT_THROW(time_segments(u, {0.0, std::nullopt}), Error);
  EXPECT_THROW(time_segments(u, {-1.0, std::nullopt}), Error);
}

TEST(ContextRules, TongueIsNeverReduced) {
  const Utterance u = phonemize("astm, croitor");
  auto segments = time_segments(u, {});
  apply_context_rules(segments, u);
  for (const Segment& s : segments) {
    if (!s.has_tongue) continue;
    EXPECT_DOUBLE_EQ(s.tongue_knots.alpha, 1.0) << u.phonemes[s.phoneme].ipa;
  }
}

TEST(ContextRules, DentalBeforeLabialIsCutHard) {
  // astm: the t before m loses most of its lip shape; its tongue still touches the teeth.
  const Utterance u = phonemize("astm");
  auto segments = time_segments(u, {});
  const double before = segment_of(segments, u, "t").lips.alpha;
  reduce_dentals_before_labials(segments, u);
  const Segment& t = segment_of(segments, u, "t");
  EXPECT_LE(t.lips.alpha, before * 0.3);
  EXPECT_DOUBLE_EQ(t.tongue_knots.alpha, 1.0);
}

TEST(ContextRules, CroitorRoundsRMoreThanC) {
  const Utterance u = phonemize("croitor");
  const Tracks t = animate(u);
  const std::size_t o = channel(t, "viseme.o");
  auto segments = time_segments(u, {});
  apply_context_rules(segments, u);
  const Segment& c = segment_of(segments, u, "k");
  const Segment& r = segment_of(segments, u, "r");
  const double at_c = weight_at(t.tracks[o], (c.lips.t2 + c.lips.t3) / 2);
  const double at_r = weight_at(t.tracks[o], (r.lips.t2 + r.lips.t3) / 2);
  EXPECT_GT(at_c, 0.0) << "the o already rounds the c";
  EXPECT_GT(at_r, at_c) << "and the r more";
}

TEST(Tracks, TimelineFollowsTheWords) {
  const Utterance u = phonemize("Bună ziua!");
  const Tracks t = animate(u);
  ASSERT_EQ(t.words.size(), 2u);
  EXPECT_LT(t.words[0].start, t.words[0].end);
  EXPECT_LE(t.words[0].end, t.words[1].start + Seconds{1e-9});
  EXPECT_GT(t.duration, t.words[1].end);
  EXPECT_THROW(t.sample(0.0), Error);
  // Captions: the words as spoken, with the characters they came from.
  EXPECT_EQ(t.words[0].text, "bună");
  EXPECT_EQ(t.words[1].span, (Span{5, 9}));
}

TEST(Tracks, TimelineSyllablesTileTheirWords) {
  const Tracks t = animate(phonemize("Bună ziua, mamă!"));
  std::vector<std::string> texts;
  for (const auto& s : t.syllables) texts.push_back(s.text);
  // zi-ua: a hiatus splits it (DOOM).
  EXPECT_EQ(texts, (std::vector<std::string>{"bu", "nă", "zi", "ua", "ma", "mă"}));
  for (const auto& w : t.words) {
    Seconds covered{0.0};
    for (const auto& s : t.syllables)
      if (s.word == w.word) {
        EXPECT_GE(s.start, w.start);
        EXPECT_LE(s.end, w.end);
        covered += s.end - s.start;
      }
    EXPECT_GT(covered.count(), 0.0) << w.text;
  }
  for (std::size_t i = 1; i < t.syllables.size(); ++i) EXPECT_LE(t.syllables[i - 1].start, t.syllables[i].start);
}

}  // namespace
}  // namespace rovis

namespace rovis {
namespace {

TEST(Expressions, EmotionFollowsItsTagsWithThePapersRiseAndFall) {
  const Utterance u = phonemize("Bine. <trist 0.8> Azi a plouat <trist> mult.");
  const Tracks t = animate(u);
  const auto& sad = t.tracks[channel(t, "emotion.trist")].occurrences;
  ASSERT_EQ(sad.size(), 1u);
  const Occurrence& o = sad[0];
  EXPECT_DOUBLE_EQ(o.alpha, 0.8);
  const double rise = (o.t2 - o.t1).count(), fall = (o.t4 - o.t3).count();
  EXPECT_GE(rise, 0.5);
  EXPECT_LE(rise, 0.75);
  EXPECT_GE(fall, 0.5);
  EXPECT_LE(fall, 0.75);
  // It starts with "azi" and holds until "plouat" ends.
  EXPECT_DOUBLE_EQ(o.t1.count(), t.words[1].start.count());
  EXPECT_DOUBLE_EQ(o.t3.count(), t.words[3].end.count());
}

TEST(Expressions, OverlappingEmotionsBlendWithinTheBudget) {
  const Tracks t = animate(phonemize("<vesel> Bună <surprins> ziua și bine ai venit <vesel> acasă <surprins>"));
  const SampledTracks s = t.sample(50.0);
  const std::size_t happy = channel(t, "emotion.vesel"), surprised = channel(t, "emotion.surprins");
  bool overlapped = false;
  for (std::size_t f = 0; f < s.frame_count; ++f) {
    double sum = 0.0;
    for (std::size_t c = 0; c < t.channels.size(); ++c)
      if (t.channels[c].group == "emotion") sum += s.at(f, c);
    EXPECT_LE(sum, 1.0 + 1e-5);
    overlapped = overlapped || (s.at(f, happy) > 0.3f && s.at(f, surprised) > 0.3f);
  }
  EXPECT_TRUE(overlapped) << "both emotions show while their tags overlap";
}

TEST(Expressions, BlinksLastThePapersTimeWithGapsOfOneToFiveSeconds) {
  const auto starts = blink_starts(Seconds{60.0}, 42, 1.0, 5.0);
  ASSERT_GE(starts.size(), 12u);  // 60 s / 5 s at least
  EXPECT_GE(starts[0].count(), 1.0);
  for (std::size_t i = 1; i < starts.size(); ++i) {
    const double gap = (starts[i] - starts[i - 1]).count();
    EXPECT_GE(gap, 1.0);
    EXPECT_LE(gap, 5.0);
  }
  EXPECT_EQ(starts, blink_starts(Seconds{60.0}, 42, 1.0, 5.0)) << "the same seed, the same blinks";
  EXPECT_NE(starts, blink_starts(Seconds{60.0}, 43, 1.0, 5.0));
  const Tracks t = animate(phonemize("Bună ziua, ce mai faci astăzi, dragul meu prieten?"));
  for (const Occurrence& o : t.tracks[channel(t, "eyes.blink")].occurrences) EXPECT_NEAR((o.t4 - o.t1).count(), 0.75, 1e-9);
}

TEST(Expressions, QuestionRaisesTheBrowsTowardsItsEnd) {
  const Tracks t = animate(phonemize("Vii mâine la noi acasă?"));
  const std::size_t brows = channel(t, "brows.raise");
  ASSERT_EQ(t.tracks[brows].occurrences.size(), 1u);
  const Seconds end = t.words.back().end;
  double previous = 0.0;
  for (double time = 0.0; time <= end.count(); time += 0.01) {
    const double w = t.weights_at(Seconds{time})[brows];
    EXPECT_GE(w, previous - 1e-9) << "at " << time;
    previous = w;
  }
  EXPECT_GT(previous, 0.5) << "fully raised at the end of the question";
  const Tracks statement = animate(phonemize("Vin mâine la voi acasă."));
  EXPECT_TRUE(statement.tracks[channel(statement, "brows.raise")].occurrences.empty());
}

TEST(Expressions, ExclamationWidensTheMouthDuringItsSentence) {
  const Tracks t = animate(phonemize("Ce frumos este afară!"));
  const std::size_t widen = channel(t, "mouth.widen");
  ASSERT_EQ(t.tracks[widen].occurrences.size(), 1u);
  const Seconds middle = (t.words[1].start + t.words[2].end) / 2;
  EXPECT_GT(t.weights_at(middle)[widen], 0.2f);
}

}  // namespace
}  // namespace rovis

#include "rovis/tracks/keys.hpp"

namespace rovis {
namespace {

TEST(Keys, StayWithinToleranceOfTheSampledCurveWithFewKeysPerOccurrence) {
  // Both models: the paper's curves have corners where eq. 5 starts scaling and where two
  // occurrences of one channel cross; Cohen-Massaro's at every peak.
  for (const Model model : {Model::Paper, Model::CohenMassaro}) {
    AnimationSettings settings;
    settings.model = model;
    const Tracks t = animate(phonemize("<vesel> Bună ziua! Ce mai faci? <vesel> Croitorul coase o haină."), settings);
    const KeySet keys = fit_keys(t, 0.01);
    // Check at 1 kHz, finer than the fit's own check points.
    const SampledTracks fine = t.sample(1000.0);
    double worst = 0.0;
    for (const ChannelKeys& ck : keys.channels) {
      for (std::size_t f = 0; f < fine.frame_count; ++f) {
        const double truth = fine.at(f, ck.channel);
        const double keyed = ck.keys.empty() ? 0.0 : evaluate_keys(ck.keys, static_cast<double>(f) / 1000.0);
        worst = std::max(worst, std::abs(truth - keyed));
      }
    }
    EXPECT_LE(worst, 0.01) << "the keyed curves follow the engine's within the tolerance";
    const double per_occurrence = static_cast<double>(keys.key_count) / static_cast<double>(keys.occurrence_count);
    // Cohen-Massaro never rests at 0, so a channel keeps some keys between its occurrences.
    EXPECT_LE(per_occurrence, model == Model::Paper ? 5.0 : 6.0);
    EXPECT_THROW(fit_keys(t, 0.0), Error);
    // Below a float's resolution the fit would subdivide without end (it ran Blender out of memory).
    EXPECT_THROW(fit_keys(t, 1e-16), Error);
    EXPECT_THROW(fit_keys(t, std::nan("")), Error);
  }
}

}  // namespace
}  // namespace rovis

namespace rovis {
namespace {

TEST(Models, ThePapersModelReachesFullWeightWhereCohenMassaroStaysBelow) {
  // The paper's section 2: Cohen-Massaro's dominance blending cannot let a viseme reach 1.
  const Utterance u = phonemize("mama are mere");
  AnimationSettings paper, cohen;
  cohen.model = Model::CohenMassaro;
  const SampledTracks a = animate(u, paper).sample(100.0), b = animate(u, cohen).sample(100.0);
  const Tracks t = animate(u, paper);
  const std::size_t closure = channel(t, "viseme.a");
  float peak_paper = 0, peak_cohen = 0;
  for (std::size_t f = 0; f < a.frame_count; ++f) peak_paper = std::max(peak_paper, a.at(f, closure));
  for (std::size_t f = 0; f < b.frame_count; ++f) peak_cohen = std::max(peak_cohen, b.at(f, closure));
  EXPECT_GE(peak_paper, 0.99f);
  EXPECT_LT(peak_cohen, 0.9f);
  EXPECT_GT(peak_cohen, 0.2f) << "Cohen-Massaro still moves the lips";
}

TEST(Models, UnknownModelNamesAreErrors) {
  EXPECT_EQ(parse_model("cohen-massaro"), Model::CohenMassaro);
  EXPECT_THROW(parse_model("jali"), Error);
}

}  // namespace
}  // namespace rovis

namespace rovis {
namespace {

// The weight of `name` in the middle of the hold of the first phoneme `ipa`.
float during(const Tracks& t, const Utterance& u, std::string_view ipa, std::string_view name) {
  auto segments = time_segments(u, {});
  apply_context_rules(segments, u);
  const Segment& s = segment_of(segments, u, ipa);
  return t.weights_at((s.lips.t2 + s.lips.t3) / 2)[channel(t, name)];
}

TEST(ContextRules, VowelsSpreadOntoTheirConsonants) {
  // casă: the a already shapes the lips during c, and still during s.
  const Utterance u = phonemize("casă");
  const Tracks t = animate(u);
  EXPECT_GT(during(t, u, "k", "viseme.a"), 0.05f);
  EXPECT_GT(during(t, u, "s", "viseme.a"), 0.0f);
}

TEST(ContextRules, LipsRoundBeforeOAndUEvenOnALabial) {
  // pom: the p closes the lips and they are already rounding for the o.
  const Utterance u = phonemize("pom");
  const Tracks t = animate(u);
  EXPECT_GE(during(t, u, "p", "viseme.p_b_m"), 0.9f);
  EXPECT_GT(during(t, u, "p", "viseme.o"), 0.0f);
}

TEST(ContextRules, SemivowelOBeforeALooksLikeASlightU) {
  // leoaică: the semivowel o̯ is only a slight rounding, with the a already opening the jaw;
  // in cașalot the o is a full vowel.
  const Utterance leo = phonemize("leoaică");
  const Tracks t = animate(leo);
  EXPECT_LT(during(t, leo, "o̯", "viseme.semi_o"), 0.7f);
  EXPECT_GT(during(t, leo, "o̯", "viseme.a"), 0.1f);
  EXPECT_EQ(during(t, leo, "o̯", "viseme.o"), 0.0f);
  const Utterance cas = phonemize("cașalot");
  EXPECT_GE(during(animate(cas), cas, "o", "viseme.o"), 0.9f);
}

TEST(ContextRules, FinalNonSyllabicISpreadsTheLipsBriefly) {
  const Utterance u = phonemize("lupi");
  const Tracks t = animate(u);
  const auto& semi_i = t.tracks[channel(t, "viseme.semi_i")].occurrences;
  ASSERT_EQ(semi_i.size(), 1u);
  EXPECT_LT(semi_i[0].alpha, 0.5);
}

}  // namespace
}  // namespace rovis

namespace rovis {
namespace {

TEST(Timing, SyllablesPerSecondSetsThePaceWithinWords) {
  const Utterance u = phonemize("Dimineața bunicul ieșea în grădină și privea cerul");
  AnimationSettings settings;
  settings.syllables_per_second = 4.0;
  const Tracks t = animate(u, settings);
  double speaking = 0.0;
  for (const TimedWord& w : t.words) speaking += (w.end - w.start).count();
  EXPECT_NEAR(static_cast<double>(u.syllables.size()) / speaking, 4.0, 0.2);
  settings.syllables_per_second = -1.0;
  EXPECT_THROW(animate(u, settings), Error);
}

}  // namespace
}  // namespace rovis

namespace rovis {
namespace {

TEST(Keys, FitAnySampledCurveWithFewKeys) {
  std::vector<float> values;
  for (int i = 0; i < 2400; ++i) values.push_back(0.5f + 0.5f * static_cast<float>(std::sin(i / 240.0 * 6.0)));
  const std::vector<Key> keys = fit_samples(240.0, values, 0.01);
  EXPECT_LT(keys.size(), 40u) << "a few keys for ten seconds of a smooth curve";
  for (std::size_t i = 0; i < values.size(); ++i)
    ASSERT_NEAR(evaluate_keys(keys, static_cast<double>(i) / 240.0), values[i], 0.01) << "sample " << i;
  EXPECT_TRUE(fit_samples(240.0, {}, 0.01).empty());
  EXPECT_THROW(fit_samples(0.0, values, 0.01), Error);
}

}  // namespace
}  // namespace rovis
