#pragma once
// Stage "tracks" for long texts, a passage at a time, so that memory stays that of one passage
// (docs/limits.md). A passage ends at a sentence's pause; after a pause the timing recurrence
// depends only on when the pause's hold ends (timing.hpp), and the context rules stop at
// pauses, so each passage is timed exactly as in the whole text. What still crosses a cut (the
// pause's release, a cue's or an emotion's fall, a blink) is carried into the next passage.
#include <cstddef>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "rovis/core/error.hpp"
#include "rovis/tracks/animation.hpp"
#include "rovis/tracks/keys.hpp"

namespace rovis {

// A stretch of the source text that the engine can animate on its own: it ends after the pause
// of a sentence (. ? ! … or a paragraph break) and no emotion tag is open across its ends.
struct TextPassage {
  std::size_t byte_begin = 0, byte_end = 0;  // in the source UTF-8
  std::size_t char_begin = 0;                // code points before it: spans count code points
  TextPosition origin;                       // where its first byte is in the source
};

// Cuts `utf8` into passages of at least `target_characters` code points where it can (a text
// with no sentence end to cut at is one passage). The markup is read a window of whole lines at
// a time (tags never span lines), so that finding the cuts needs the memory of a window of about
// `window_bytes`, not of the text. Throws InputError as phonemize does, at the place in the
// whole text.
std::vector<TextPassage> split_into_passages(std::string_view utf8, std::size_t target_characters, std::size_t window_bytes = 256 * 1024);

// A passage's tracks, in the whole text's time, and the stretch of time whose keys it owns.
struct PassageTracks {
  Tracks tracks;   // its own occurrences, and those of earlier passages that reach into it
  KeyRange range;  // fit_keys(tracks, tolerance, range): the passages' keys meet at the cuts
};

// Animates the passages of one text in order, each phonemized on its own. The paper's model
// only: Cohen and Massaro's dominances reach across every pause.
class PassageAnimator {
 public:
  // Throws rovis::Error for settings outside their limits or the Cohen-Massaro model.
  explicit PassageAnimator(const AnimationSettings& settings);

  // With syllables_per_second: every passage once, in order, before the first animate().
  void measure_pace(const Utterance& passage);

  // The next passage; `last` for the text's final one. Throws rovis::Error when a passage
  // other than the last does not end with a pause.
  PassageTracks animate(const Utterance& passage, bool last);

 private:
  AnimationSettings settings_;
  Pace pace_;
  double rate_ = 0.0;  // set by the first animate()
  std::optional<TimingState> state_;
  double cut_ = -std::numeric_limits<double>::infinity();  // where the previous passage's keys end
  Seconds speech_end_{0.0};  // the latest end of any phoneme so far: blinks stop there at the end
  std::vector<std::pair<std::size_t, Occurrence>> carried_;  // by channel, reaching past the cut
  BlinkTimes blinks_;  // the whole text's blinks, drawn as time runs
};

}  // namespace rovis
