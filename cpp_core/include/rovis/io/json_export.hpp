#pragma once
// Exporters: sampled tracks and letters as JSON for tools outside Blender.
#include <span>
#include <string>
#include <string_view>

#include "rovis/phonology/letter_classes.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/tracks/animation.hpp"
#include "rovis/tracks/keys.hpp"
#include "rovis/tracks/track.hpp"

namespace rovis {

// {"fps": 30, "frames": N, "channels": {"name": [w0, w1, ...], ...}}
std::string tracks_to_json(const SampledTracks& tracks);

// [{"letter": "ă", "class": "vowel", "begin": 0, "end": 1}, ...], spans in characters.
std::string letters_to_json(std::span<const Letter> letters);

// The whole front end's result: words with syllables and phonemes (class, span, IPA), events
// (pauses with cues, emotion tags) and diagnostics.
std::string utterance_to_json(const Utterance& u);

// What `rovis tracks` writes says what it is: "format" and "version" in JSON, the first line
// "# rovis.tracks <version>, fps <fps>" in CSV. The version changes only when a reader of the
// old one would misread the new output (docs/tracks.md, "Versions").
inline constexpr std::string_view kTracksFormat = "rovis.tracks";
inline constexpr int kTracksVersion = 1;

// "# rovis.tracks 1, fps 24\n": the first line of the CSV forms; readers skip lines that start with '#'.
std::string tracks_csv_version_line(double fps);

// `rovis tracks --format json` (schema in docs/tracks.md): format, version, fps, duration,
// channels with their group and samples, and the timeline of words and phonemes, in seconds.
std::string animation_to_json(const Tracks& t, const Utterance& u, const SampledTracks& s);
// The same with `keys` in place of `samples` (`rovis tracks --keys`; KeysDocument writes it, and
// a long text a passage at a time).
std::string animation_keys_to_json(const Tracks& t, const Utterance& u, const KeySet& keys, double fps);
// `--format csv`: the version line, a header "time,<channel>..." and one row per frame.
std::string animation_to_csv(const SampledTracks& s);
// `--keys --format csv`: the version line, then one row per key in long form,
// "channel,time,value,left_time,left_value,right_time,right_value", channels in order.
std::string animation_keys_to_csv(const Tracks& t, const KeySet& keys, double fps);

}  // namespace rovis
