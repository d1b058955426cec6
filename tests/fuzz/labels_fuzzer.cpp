// libFuzzer target for the label readers (Audacity labels, Praat TextGrid, SRT/WebVTT, RoVis's
// alignment JSON) and what follows them: the labels matched to a text's words and the engine
// timed to them. Bad content may only raise rovis::Error (DataError names the file and line);
// a crash, a hang or anything else is a bug. Built and run by scripts/fuzz.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "rovis/core/error.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/speech/labels.hpp"
#include "rovis/tracks/animation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const rovis::Utterance text = rovis::phonemize("Bună ziua, copii! Azi învățăm 3 cuvinte noi.");
  const std::string_view content(reinterpret_cast<const char*>(data), size);
  using Reader = rovis::LabelTiers (*)(std::string_view);
  const Reader readers[] = {
      [](std::string_view c) { return rovis::LabelTiers{rovis::read_audacity_labels(c, "fuzz.txt"), {}}; },
      [](std::string_view c) { return rovis::read_textgrid(c, "fuzz.TextGrid"); },
      [](std::string_view c) { return rovis::LabelTiers{rovis::read_subtitles(c, "fuzz.srt"), {}}; },
      [](std::string_view c) { return rovis::LabelTiers{rovis::read_alignment_json(c, "fuzz.json"), {}}; },
  };
  for (const Reader read : readers) {
    try {
      const rovis::LabelTiers labels = read(content);
      const rovis::Alignment a = rovis::timing_from_labels(text, labels.words, labels.phones);
      // The times a reader lets through are the engine's to follow: finite, in order, within a day.
      for (std::size_t w = 0; w < text.words.size(); ++w)
        if (!std::isfinite(a.times.word_start[w].count()) || !(a.times.word_start[w] <= a.times.word_end[w])) std::abort();
      const rovis::Tracks t = rovis::animate(text, a.times.phonemes);
      if (!(t.duration.count() >= 0.0)) std::abort();
    } catch (const rovis::Error&) {
      // a clear error: what bad content may give
    }
  }
  return 0;
}
