#pragma once
// The face beyond the mouth (paper, section 4): emotions from the tags, blinks at random but
// reproducible moments, the brow raise of a question and the mouth widening of an exclamation.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "rovis/coarticulation/timing.hpp"

namespace rovis {

struct ExpressionSettings {
  double emotion_scale = 1.0;  // multiplies every tag's intensity (0 turns emotions off)
  bool blinks = true;
  std::uint64_t blink_seed = 1;  // the same seed gives the same blinks, on every machine
};

struct ExpressionTrack {
  std::string channel;   // emotion.trist, eyes.blink, brows.raise, mouth.widen
  std::string group;     // emotion, eyes, brows, mouth
  std::string articulation;
  std::vector<Occurrence> occurrences;
};

// The channels of expressions.tsv with their occurrences. `phoneme_times` holds each phoneme's
// [start, end] in seconds (pauses included), `duration` the length of the animation.
std::vector<ExpressionTrack> expression_tracks(const Utterance& u, const std::vector<std::pair<Seconds, Seconds>>& phoneme_times,
                                               Seconds duration, const ExpressionSettings& settings,
                                               const TimingTable& table = TimingTable::romanian());

// Blink start times one after another: gaps uniform in [gap_min, gap_max], from a portable
// generator (std::mt19937_64 and our own scaling, not the library's distributions).
class BlinkTimes {
 public:
  // Throws rovis::Error unless 0 < gap_min <= gap_max.
  BlinkTimes(std::uint64_t seed, double gap_min, double gap_max);
  Seconds next() const { return Seconds{next_}; }  // the next blink's start
  void advance() { next_ += gap(); }

 private:
  double gap();
  std::mt19937_64 generator_;
  double gap_min_, gap_max_, next_;
};
// Blink start times in [0, duration).
std::vector<Seconds> blink_starts(Seconds duration, std::uint64_t seed, double gap_min, double gap_max);
// One blink from `start`: it closes fast and reopens more slowly (timing.tsv).
Occurrence blink_occurrence(Seconds start, const TimingTable& table = TimingTable::romanian());
// The blink times the settings and timing.tsv ask for.
BlinkTimes blink_times(const ExpressionSettings& settings, const TimingTable& table = TimingTable::romanian());

}  // namespace rovis
