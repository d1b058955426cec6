#include <pybind11/stl.h>

#include "declare.hpp"
#include "rovis/io/json_export.hpp"
#include "rovis/phonology/letter_classes.hpp"
#include "rovis/text/normalize.hpp"

namespace py = pybind11;

namespace rovis::bindings {

void declare_text(py::module_& m) {
  py::class_<TextUnit>(m, "TextUnit", "One normalized character and the source characters it came from.")
      .def_property_readonly("char", [](const TextUnit& u) { return to_utf8(std::u32string(1, u.code)); })
      .def_property_readonly("begin", [](const TextUnit& u) { return u.source.begin; })
      .def_property_readonly("end", [](const TextUnit& u) { return u.source.end; })
      .def("__repr__", [](const TextUnit& u) {
        return "TextUnit(" + to_utf8(std::u32string(1, u.code)) + ", " + std::to_string(u.source.begin) + ":" +
               std::to_string(u.source.end) + ")";
      });

  py::class_<NormalizedText>(m, "NormalizedText")
      .def_readonly("source", &NormalizedText::source)
      .def_readonly("units", &NormalizedText::units)
      .def_property_readonly("text", &NormalizedText::utf8)
      .def("__repr__", [](const NormalizedText& t) { return "NormalizedText(" + py::repr(py::str(t.utf8())).cast<std::string>() + ")"; });

  m.def("normalize_text", &normalize_text, py::arg("text"),
        "NFC-normalizes Romanian text and maps cedilla ş ţ to comma-below ș ț. "
        "Raises InputError on invalid UTF-8.");

  py::class_<Letter>(m, "Letter", "A lower-cased letter with its class and source span.")
      .def_property_readonly("letter", [](const Letter& l) { return to_utf8(std::u32string(1, l.code)); })
      .def_property_readonly("letter_class", [](const Letter& l) { return std::string(to_string(l.letter_class)); })
      .def_property_readonly("begin", [](const Letter& l) { return l.source.begin; })
      .def_property_readonly("end", [](const Letter& l) { return l.source.end; })
      .def("__repr__", [](const Letter& l) {
        return "Letter(" + to_utf8(std::u32string(1, l.code)) + ", " + std::string(to_string(l.letter_class)) + ")";
      });

  m.def("classify_letters", [](const std::string& text) { return classify_letters(normalize_text(text)); },
        py::arg("text"), "Normalizes `text` and classes every character as vowel, consonant or other.");
  m.def("letters_to_json", [](const std::string& text) { return letters_to_json(classify_letters(normalize_text(text))); },
        py::arg("text"), "classify_letters as a JSON array.");
}

}  // namespace rovis::bindings
