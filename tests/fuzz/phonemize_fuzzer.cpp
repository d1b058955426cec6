// libFuzzer target for the whole text pipeline: bytes -> normalize -> markup -> syllables ->
// phonemes -> JSON, and on to the engine's tracks (timing, context rules, expressions, a short
// sample, keys). Bad input may only raise InputError; anything else is a bug. Build and run
// with scripts/fuzz (clang's -fsanitize=fuzzer,address,undefined).
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "rovis/core/error.hpp"
#include "rovis/io/json_export.hpp"
#include "rovis/tracks/keys.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/tracks/animation.hpp"

namespace {
// The invariants a user relies on: spans inside the text, indices inside their tables.
void check(const rovis::Utterance& u) {
  for (const auto& p : u.phonemes) {
    if (p.source.begin > p.source.end) std::abort();
    if (p.phoneme_class != rovis::PhonemeClass::Pause && (p.word >= u.words.size() || p.syllable >= u.syllables.size())) std::abort();
    if (p.ipa.empty()) std::abort();
  }
  for (const auto& w : u.words) {
    if (w.syllables_begin >= w.syllables_end || w.syllables_end > u.syllables.size()) std::abort();
    if (w.phonemes_end > u.phonemes.size() || w.phonemes_begin > w.phonemes_end) std::abort();
  }
  for (const auto& s : u.syllables)
    if (s.letters_begin >= s.letters_end || s.letters_end > u.script.letters.size()) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const rovis::Utterance u = rovis::phonemize(text);
    check(u);
    (void)rovis::utterance_to_json(u);
    const rovis::Tracks t = rovis::animate(u);
    if (!(t.duration.count() >= 0.0) || t.channels.size() != t.tracks.size()) std::abort();
    // Sampled weights stay in [0, 1] (a few frames are enough to exercise the evaluation).
    const auto sampled = t.sample(10.0, rovis::Seconds{0.0}, std::min(t.duration, rovis::Seconds{5.0}));
    for (float w : sampled.weights)
      if (!(w >= 0.0f && w <= 1.0f + 1e-5f)) std::abort();
    // Keys come in time order with finite values, within the tolerance where they were checked
    // (for short texts: fitting is slow under the sanitizers and long inputs add nothing new).
    if (t.duration > rovis::Seconds{5.0}) return 0;
    const rovis::KeySet keys = rovis::fit_keys(t);
    if (!(keys.max_error <= 0.01)) std::abort();
    for (const auto& channel : keys.channels)
      for (std::size_t k = 0; k < channel.keys.size(); ++k)
        if (!std::isfinite(channel.keys[k].value) || (k > 0 && channel.keys[k].time < channel.keys[k - 1].time)) std::abort();
  } catch (const rovis::InputError&) {
    // Bad input is expected; the message must still be printable.
  }
  return 0;
}
