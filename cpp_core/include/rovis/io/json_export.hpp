#pragma once
// Exporters: sampled tracks and letters as JSON for tools outside Blender.
#include <span>
#include <string>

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

// `rovis tracks --format json` (schema in docs/tracks.md): fps, duration, channels with their
// group and samples, and the timeline of words and phonemes, times in seconds.
std::string animation_to_json(const Tracks& t, const Utterance& u, const SampledTracks& s);
// The same with `keys` in place of `samples` (`rovis tracks --keys`).
std::string animation_keys_to_json(const Tracks& t, const Utterance& u, const KeySet& keys, double fps);
// `--format csv`: a header "time,<channel>..." and one row per frame.
std::string animation_to_csv(const SampledTracks& s);

}  // namespace rovis
