#pragma once
// The limits of what RoVis takes, part of its interface (docs/limits.md). Every number a user
// gives is parsed strictly and checked against its range here, so that a typo, a NaN or an
// extreme value is a clear error naming the setting and its limit: never a crash, a hang or an
// allocation that runs away.
#include <cstddef>
#include <string>
#include <string_view>

namespace rovis {

struct Range {
  double lowest, highest;
};

namespace limits {
inline constexpr Range kFps{1.0, 1000.0};            // frames a second, sampled or keyed
inline constexpr Range kTolerance{1e-6, 1.0};        // key fitting; a weight is a float: below 1e-6 nothing changes
inline constexpr Range kRate{0.1, 10.0};             // the speech rate factor (1 is the engine's own pace)
inline constexpr Range kSyllablesPerSecond{0.0, 30.0};  // 0: the rate factor decides
inline constexpr Range kWordsPerMinute{80.0, 450.0};    // espeak-ng's voice: what it speaks
inline constexpr double kLongestAnimation = 24.0 * 3600.0;  // seconds: a day of speech
inline constexpr Range kTime{0.0, kLongestAnimation};       // a label's or a cue's time, seconds
inline constexpr std::size_t kMostFrames = 2'000'000;       // sampled at once: 23 hours at 24 fps
inline constexpr std::size_t kLongestWord = 200;             // letters; Romanian's longest words have about 30
// Bytes of UTF-8 text read as one: 1 MB of prose is about 17 hours of speech, so more than
// this could not be spoken in kLongestAnimation even at the fastest rate. It bounds the
// reading's memory.
inline constexpr std::size_t kLongestText = 16u << 20;
}  // namespace limits

// `value` if it is finite and within `range`; else throws rovis::Error naming `what`:
// "fps must be between 1 and 1000, not 1e+19".
double checked(double value, Range range, std::string_view what);

// `text` as a number, all of it: no trailing characters ("24abc"), no NaN or infinity, no
// empty string. Throws std::invalid_argument naming `what` (an option, a tag, a field).
double parse_number(std::string_view text, std::string_view what);
// The same, within `range` (also std::invalid_argument): an option's value.
double parse_number(std::string_view text, std::string_view what, Range range);
// The same for a whole number within [lowest, highest].
long long parse_whole(std::string_view text, std::string_view what, long long lowest, long long highest);

// The frames 0..floor(seconds * fps) of a sampling, checked before anything is allocated: fps
// within kFps, seconds finite, from 0 to kLongestAnimation, and at most kMostFrames frames.
// Throws rovis::Error.
std::size_t sampled_frame_count(double fps, double seconds);

// Throws rovis::InputError, placed at the first byte past the limit, if `utf8` is longer than
// kLongestText.
void check_text_size(std::string_view utf8);

// A number for a message: "1e+19", "0.5", "24".
std::string show_number(double value);

}  // namespace rovis
