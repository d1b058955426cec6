#include <gtest/gtest.h>

#include "rovis/core/error.hpp"
#include "rovis/tracks/track.hpp"

namespace rovis {
namespace {

Occurrence knots(double t1, double t2, double t3, double t4, double alpha) {
  return {Seconds{t1}, Seconds{t2}, Seconds{t3}, Seconds{t4}, alpha, 1.0, 1.0};
}

TEST(WeightAt, OverlappingOccurrencesOfOneChannelTakeTheStronger) {
  // Two close "a"s must not add up to more than either of them (no over-open jaw).
  const Track a{"viseme.a", {knots(0.0, 0.1, 0.15, 0.3, 0.8), knots(0.2, 0.3, 0.35, 0.5, 0.6)}};
  EXPECT_DOUBLE_EQ(weight_at(a, Seconds{0.12}), 0.8);
  EXPECT_DOUBLE_EQ(weight_at(a, Seconds{0.32}), 0.6);
  EXPECT_LE(weight_at(a, Seconds{0.25}), 0.8);
}

TEST(SampleTracks, OneRowPerFrameIncludingTheLast) {
  const std::vector<Track> tracks{{"viseme.m", {knots(0.0, 0.05, 0.1, 0.2, 1.0)}},
                                  {"tongue.tip_up", {knots(0.1, 0.15, 0.2, 0.3, 1.0)}}};
  const SampledTracks s = sample_tracks(tracks, 30.0, Seconds{0.1});
  EXPECT_EQ(s.frame_count, 4u);  // frames 0, 1, 2, 3 = 0, 1/30, 2/30, 0.1 s
  ASSERT_EQ(s.channels.size(), 2u);
  EXPECT_EQ(s.channels[1], "tongue.tip_up");
  EXPECT_FLOAT_EQ(s.at(2, 0), 1.0f);   // 0.0667 s: m holds
  EXPECT_FLOAT_EQ(s.at(0, 1), 0.0f);   // the tongue has not started
  EXPECT_FLOAT_EQ(s.at(3, 0), 1.0f);   // t3 = 0.1 s exactly
}

TEST(SampleTracks, RejectsBadFrameRatesAndDurations) {
  const std::vector<Track> none;
  EXPECT_THROW(sample_tracks(none, 0.0, Seconds{1.0}), Error);
  EXPECT_THROW(sample_tracks(none, 24.0, Seconds{-1.0}), Error);
}

}  // namespace
}  // namespace rovis
