#pragma once
#include <pybind11/pybind11.h>

namespace rovis::bindings {
void declare_errors(pybind11::module_& m);  // rovis.Error, rovis.InputError, rovis.DataError
void declare_text(pybind11::module_& m);    // normalize_text, classify_letters
void declare_phonology(pybind11::module_& m);  // phonemize, Utterance, Word, Phoneme, Event
void declare_tracks(pybind11::module_& m);  // Occurrence, dominance, Track, sample_tracks
void declare_deform(pybind11::module_& m);  // blend_shapes
void declare_circular(pybind11::module_& m);  // circular (volume-preserving) interpolation
void declare_wolf(pybind11::module_& m);      // the wolf head, a non-human character
}  // namespace rovis::bindings
