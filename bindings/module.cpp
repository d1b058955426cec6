// The native module _rovis. Users import the pure-Python package `rovis`, which re-exports it.
// The module body only calls one declare_* function per area of the core.
#include <pybind11/pybind11.h>

#include "declare.hpp"
#include "rovis/core/version.hpp"

PYBIND11_MODULE(_rovis, m) {
  m.doc() = "RoVis native core: Romanian text to visual-speech tracks";
  m.attr("__version__") = std::string(rovis::version());
  rovis::bindings::declare_errors(m);
  rovis::bindings::declare_text(m);
  rovis::bindings::declare_phonology(m);
  rovis::bindings::declare_speech(m);
  rovis::bindings::declare_tracks(m);
  rovis::bindings::declare_deform(m);
  rovis::bindings::declare_circular(m);
  rovis::bindings::declare_wolf(m);
}
