#include <pybind11/stl.h>

#include <memory>

#include "declare.hpp"
#include "rovis/io/json_export.hpp"
#include "rovis/phonology/phonemize.hpp"

namespace py = pybind11;

namespace rovis::bindings {
namespace {

using UtterancePtr = std::shared_ptr<const Utterance>;

// A word of an utterance; it keeps the utterance alive.
struct WordView {
  UtterancePtr u;
  std::uint32_t index = 0;
  const Word& word() const { return u->words[index]; }
};

struct EventView {
  UtterancePtr u;
  std::uint32_t token = 0;
  const Token& t() const { return u->script.tokens[token]; }
};

std::vector<std::string> syllable_strings(const Utterance& u, const Word& w) {
  std::vector<std::string> out;
  for (std::uint32_t s = w.syllables_begin; s < w.syllables_end; ++s) out.push_back(to_utf8(u.syllable_letters(u.syllables[s])));
  return out;
}

}  // namespace

void declare_phonology(py::module_& m) {
  py::class_<Phoneme>(m, "Phoneme", "One phoneme (or pause) with its class, word, syllable and source span.")
      .def_property_readonly("ipa", [](const Phoneme& p) { return std::string(p.ipa); })
      .def_property_readonly("phoneme_class", [](const Phoneme& p) { return std::string(to_string(p.phoneme_class)); },
                             "'vowel', 'semivowel', 'consonant' or 'pause'")
      .def_readonly("word", &Phoneme::word)
      .def_readonly("syllable", &Phoneme::syllable)
      .def_property_readonly("begin", [](const Phoneme& p) { return p.source.begin; })
      .def_property_readonly("end", [](const Phoneme& p) { return p.source.end; })
      .def_readonly("stressed", &Phoneme::stressed)
      .def_readonly("pause_seconds", &Phoneme::pause_seconds)
      .def_property_readonly("cue", [](const Phoneme& p) { return std::string(to_string(p.cue)); })
      .def("__repr__", [](const Phoneme& p) {
        return "Phoneme(" + std::string(p.ipa) + ", " + std::string(to_string(p.phoneme_class)) + ")";
      });

  py::class_<WordView>(m, "Word", "A word with its syllables (original spelling) and phonemes.")
      .def_property_readonly("text", [](const WordView& w) { return to_utf8(w.u->script.word(w.u->script.tokens[w.word().token])); })
      .def_property_readonly("begin", [](const WordView& w) { return w.word().source.begin; })
      .def_property_readonly("end", [](const WordView& w) { return w.word().source.end; })
      .def_property_readonly("syllables", [](const WordView& w) { return syllable_strings(*w.u, w.word()); })
      .def_property_readonly("phonemes", [](const WordView& w) {
        const Word& word = w.word();
        return std::vector<Phoneme>(w.u->phonemes.begin() + word.phonemes_begin, w.u->phonemes.begin() + word.phonemes_end);
      })
      .def_property_readonly("ipa", [](const WordView& w) { return ipa_text(*w.u, w.word()); })
      .def("__repr__", [](const WordView& w) { return "Word(" + syllables_text(*w.u, w.word()) + ")"; });

  py::class_<EventView>(m, "Event", "A pause, or the start or end of an emotion, from the markup.")
      .def_property_readonly("kind", [](const EventView& e) { return std::string(to_string(e.t().kind)); },
                             "'pause', 'emotion_start' or 'emotion_end'")
      .def_property_readonly("begin", [](const EventView& e) { return e.t().source.begin; })
      .def_property_readonly("end", [](const EventView& e) { return e.t().source.end; })
      .def_property_readonly("emotion", [](const EventView& e) -> py::object {
        if (e.t().kind == TokenKind::Pause) return py::none();
        return py::str(std::string(to_string(e.t().emotion)));
      })
      .def_property_readonly("intensity", [](const EventView& e) { return e.t().kind == TokenKind::EmotionStart ? e.t().value : 0.0; })
      .def_property_readonly("seconds", [](const EventView& e) { return e.t().kind == TokenKind::Pause ? e.t().value : 0.0; })
      .def_property_readonly("cue", [](const EventView& e) { return std::string(to_string(e.t().cue)); });

  py::class_<Diagnostic>(m, "Diagnostic", "A non-fatal finding, such as a skipped symbol.")
      .def_readonly("message", &Diagnostic::message)
      .def_property_readonly("line", [](const Diagnostic& d) { return d.where.line; })
      .def_property_readonly("column", [](const Diagnostic& d) { return d.where.column; })
      .def("__repr__", [](const Diagnostic& d) { return "Diagnostic(" + std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + " " + d.message + ")"; });

  py::class_<Utterance, std::shared_ptr<Utterance>>(m, "Utterance", "The front end's result for a text.")
      .def_property_readonly("words", [](const std::shared_ptr<Utterance>& u) {
        std::vector<WordView> out;
        for (std::uint32_t i = 0; i < u->words.size(); ++i) out.push_back({u, i});
        return out;
      })
      .def_property_readonly("phonemes", [](const Utterance& u) { return u.phonemes; }, "every phoneme, pauses included")
      .def_property_readonly("events", [](const std::shared_ptr<Utterance>& u) {
        std::vector<EventView> out;
        for (std::uint32_t i = 0; i < u->script.tokens.size(); ++i)
          if (u->script.tokens[i].kind != TokenKind::Word) out.push_back({u, i});
        return out;
      })
      .def_property_readonly("diagnostics", [](const Utterance& u) { return u.script.diagnostics; })
      .def("to_json", &utterance_to_json, "The same structure as `rovis phonemize --json`.");

  m.def(
      "phonemize",
      [](const std::string& text) {
        std::shared_ptr<Utterance> u;
        {
          py::gil_scoped_release release;  // long texts take a while; let other threads run
          u = std::make_shared<Utterance>(phonemize(text));
        }
        return u;
      },
      py::arg("text"),
      "Romanian text (with emotion and pause tags) to words, syllables and phonemes. "
      "Raises InputError with the line and column of the problem.");
}

}  // namespace rovis::bindings
