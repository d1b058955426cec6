#pragma once
#include <pybind11/pybind11.h>

#include <string>

#include "rovis/speech/align.hpp"

namespace rovis::bindings {
// rovis.Timing: times for one text, with the utterance they index.
struct Timing {
  std::string text;
  Utterance utterance;
  Alignment alignment;
};
// The Timing behind a Python argument (None: no timing). Raises ValueError when it was made for
// another text.
const Timing* timing_for(const pybind11::object& timing, const std::string& text);

void declare_errors(pybind11::module_& m);  // rovis.Error, rovis.InputError, rovis.DataError
void declare_text(pybind11::module_& m);    // normalize_text, classify_letters
void declare_phonology(pybind11::module_& m);  // phonemize, Utterance, Word, Phoneme, Event
void declare_tracks(pybind11::module_& m);  // Occurrence, dominance, Track, sample_tracks
void declare_deform(pybind11::module_& m);  // blend_shapes
void declare_circular(pybind11::module_& m);  // circular (volume-preserving) interpolation
void declare_wolf(pybind11::module_& m);      // the wolf head, a non-human character
void declare_speech(pybind11::module_& m);    // speak, align, read_timing, Timing: timing to a sound
}  // namespace rovis::bindings
