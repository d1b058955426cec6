// The native module _rovis. Users import the pure-Python package `rovis`, which re-exports it.
// The module body only calls one declare_* function per area of the core.
#include <pybind11/pybind11.h>

#include "declare.hpp"
#include "rovis/core/limits.hpp"
#include "rovis/core/version.hpp"

PYBIND11_MODULE(_rovis, m) {
  m.doc() = "RoVis native core: Romanian text to visual-speech tracks";
  m.attr("__version__") = std::string(rovis::version());
  // The core's limits (rovis/core/limits.hpp), for callers that check before they call.
  namespace limits = rovis::limits;
  pybind11::dict ranges;
  ranges["fps"] = pybind11::make_tuple(limits::kFps.lowest, limits::kFps.highest);
  ranges["tolerance"] = pybind11::make_tuple(limits::kTolerance.lowest, limits::kTolerance.highest);
  ranges["rate"] = pybind11::make_tuple(limits::kRate.lowest, limits::kRate.highest);
  ranges["syllables_per_second"] = pybind11::make_tuple(limits::kSyllablesPerSecond.lowest, limits::kSyllablesPerSecond.highest);
  ranges["words_per_minute"] = pybind11::make_tuple(limits::kWordsPerMinute.lowest, limits::kWordsPerMinute.highest);
  ranges["longest_animation"] = limits::kLongestAnimation;
  ranges["most_frames"] = limits::kMostFrames;
  ranges["longest_word"] = limits::kLongestWord;
  ranges["longest_text"] = limits::kLongestText;
  m.attr("limits") = ranges;
  rovis::bindings::declare_errors(m);
  rovis::bindings::declare_text(m);
  rovis::bindings::declare_phonology(m);
  rovis::bindings::declare_speech(m);
  rovis::bindings::declare_tracks(m);
  rovis::bindings::declare_deform(m);
  rovis::bindings::declare_circular(m);
  rovis::bindings::declare_wolf(m);
}
