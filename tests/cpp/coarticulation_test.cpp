#include <gtest/gtest.h>

#include "rovis/coarticulation/dominance.hpp"
#include "rovis/core/error.hpp"

namespace rovis {
namespace {

Occurrence knots(double t1, double t2, double t3, double t4, double alpha = 0.8, double w1 = 1.0, double w2 = 1.0) {
  return {Seconds{t1}, Seconds{t2}, Seconds{t3}, Seconds{t4}, alpha, w1, w2};
}

TEST(Dominance, IsZeroOutsideTheOccurrence) {
  const auto o = knots(0.1, 0.2, 0.25, 0.4);
  EXPECT_EQ(dominance(o, Seconds{0.0}), 0.0);
  EXPECT_EQ(dominance(o, Seconds{0.1}), 0.0);
  EXPECT_NEAR(dominance(o, Seconds{0.4}), 0.0, 1e-12);
  EXPECT_EQ(dominance(o, Seconds{0.5}), 0.0);
}

TEST(Dominance, HoldsAlphaBetweenT2AndT3) {
  const auto o = knots(0.1, 0.2, 0.25, 0.4, 0.7);
  EXPECT_DOUBLE_EQ(dominance(o, Seconds{0.2}), 0.7);
  EXPECT_DOUBLE_EQ(dominance(o, Seconds{0.22}), 0.7);
  EXPECT_DOUBLE_EQ(dominance(o, Seconds{0.25}), 0.7);
}

TEST(Dominance, RisesAndFallsMonotonicallyWithoutJumps) {
  // A jump in a weight is a visible pop of the mouth; the curve must be continuous.
  const auto o = knots(0.0, 0.1, 0.13, 0.3, 1.0, 0.6, 1.7);
  double previous = 0.0;
  for (int i = 1; i <= 130; ++i) {
    const double v = dominance(o, Seconds{i * 0.001});
    EXPECT_GE(v, previous - 1e-12) << "at " << i << " ms";
    EXPECT_LT(v - previous, 0.05) << "jump at " << i << " ms";
    previous = v;
  }
  for (int i = 131; i <= 300; ++i) {
    const double v = dominance(o, Seconds{i * 0.001});
    EXPECT_LE(v, previous + 1e-12) << "at " << i << " ms";
    EXPECT_LT(previous - v, 0.05) << "jump at " << i << " ms";
    previous = v;
  }
}

TEST(Dominance, OmegaBelowOneSpreadsTheVowelWider) {
  // Paper, after eq. 7: omega in (0, 1) for a vowel that strongly affects its neighbours, so
  // early in the rise it already has more weight than with the neutral omega = 1.
  const auto neutral = knots(0.0, 0.2, 0.22, 0.4, 1.0, 1.0, 1.0);
  const auto wide = knots(0.0, 0.2, 0.22, 0.4, 1.0, 0.3, 0.3);
  const auto narrow = knots(0.0, 0.2, 0.22, 0.4, 1.0, 3.0, 3.0);
  for (double t : {0.05, 0.1, 0.15, 0.27, 0.32, 0.37}) {
    SCOPED_TRACE(t);
    EXPECT_GT(dominance(wide, Seconds{t}), dominance(neutral, Seconds{t}));
    EXPECT_LT(dominance(narrow, Seconds{t}), dominance(neutral, Seconds{t}));
  }
}

TEST(Dominance, ZeroLengthRampIsAStep) {
  const auto o = knots(0.2, 0.2, 0.3, 0.3, 0.9);
  EXPECT_DOUBLE_EQ(dominance(o, Seconds{0.2}), 0.9);
  EXPECT_DOUBLE_EQ(dominance(o, Seconds{0.3}), 0.9);
  EXPECT_EQ(dominance(o, Seconds{0.30001}), 0.0);
}

TEST(Validate, RejectsKnotsOutOfOrderAndBadMagnitudes) {
  EXPECT_NO_THROW(validate(knots(0, 0.1, 0.12, 0.3)));
  EXPECT_THROW(validate(knots(0.2, 0.1, 0.12, 0.3)), Error);
  EXPECT_THROW(validate(knots(0, 0.1, 0.12, 0.3, 1.5)), Error);
  EXPECT_THROW(validate(knots(0, 0.1, 0.12, 0.3, 1.0, 0.0)), Error);
}

}  // namespace
}  // namespace rovis

#include "rovis/coarticulation/inventory.hpp"

namespace rovis {
namespace {

TEST(Inventory, HasThePapersTwentyFiveVisemesAndATongueTrack) {
  const Inventory& inventory = Inventory::romanian();
  EXPECT_EQ(inventory.count("viseme"), 25u);
  EXPECT_GE(inventory.count("tongue"), 10u);
  for (const auto& channel : inventory.channels()) {
    SCOPED_TRACE(channel.name);
    EXPECT_FALSE(channel.articulation.empty()) << "every channel documents its articulation";
  }
}

TEST(Inventory, MapsLabialsToTheClosingViseme) {
  const Inventory& inventory = Inventory::romanian();
  for (const char* ipa : {"p", "b", "m", "pʲ"}) {
    SCOPED_TRACE(ipa);
    const PhonemeTargets* t = inventory.targets(ipa);
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(inventory.channels()[t->viseme].name, "viseme.p_b_m");
    EXPECT_EQ(t->timing_class, "labial");
  }
  EXPECT_EQ(inventory.channels()[inventory.targets("t")->tongue].name, "tongue.dental");
  EXPECT_EQ(inventory.targets("θ"), nullptr);
}

}  // namespace
}  // namespace rovis

#include "rovis/phonology/phonemize.hpp"

namespace rovis {
namespace {

TEST(Inventory, CoversEveryPhonemeTheFrontEndEmits) {
  // Every letter, group and final-i palatalization the front end knows, in one text.
  const Utterance u = phonemize(
      "Ceasul chior ghicește geamul; ochi, unghi, lupi, faci, mergi. Examen, fix, quasar, watt, yoga. "
      "Șapte țapi jucau hora în zăpadă; ea, ei, eu, oaie, iarnă, două, leoaică, pleoape, câine, râu.");
  const Inventory& inventory = Inventory::romanian();
  for (const auto& p : u.phonemes) {
    if (p.phoneme_class == PhonemeClass::Pause) continue;
    EXPECT_NE(inventory.targets(p.ipa), nullptr) << "no viseme for " << p.ipa;
  }
}

}  // namespace
}  // namespace rovis
