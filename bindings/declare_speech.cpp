// rovis.speak, rovis.align, rovis.read_timing, rovis.timing_from_labels, rovis.Timing and
// rovis.write_wav: timing the engine to a sound (docs/audio.md).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>

#include "declare.hpp"
#include "rovis/io/timing_export.hpp"
#include "rovis/speech/align.hpp"
#include "rovis/speech/labels.hpp"
#include "rovis/text/normalize.hpp"

namespace py = pybind11;

namespace rovis::bindings {
namespace {

Sound sound_of(py::array_t<float, py::array::c_style | py::array::forcecast> samples, int rate) {
  if (samples.ndim() != 1) throw py::value_error("samples must be one-dimensional (mono)");
  return Sound{rate, std::vector<float>(samples.data(), samples.data() + samples.size())};
}

py::array_t<float> array_of(const Sound& s) {
  py::array_t<float> out(static_cast<py::ssize_t>(s.samples.size()));
  std::copy(s.samples.begin(), s.samples.end(), out.mutable_data());
  return out;
}

std::shared_ptr<Timing> timing_of(const std::string& text, Utterance u, Alignment a) {
  return std::make_shared<Timing>(Timing{text, std::move(u), std::move(a)});
}

}  // namespace

const Timing* timing_for(const py::object& timing, const std::string& text) {
  if (timing.is_none()) return nullptr;
  const Timing* t = timing.cast<const Timing*>();
  if (t->text != text) throw py::value_error("the timing was made for another text: \"" + t->text.substr(0, 40) + "\"");
  return t;
}

void declare_speech(py::module_& m) {
  py::class_<Timing, std::shared_ptr<Timing>>(m, "Timing", "Word and phoneme times of a text in a sound: from a recording, the synthesizer or labels.")
      .def_readonly("text", &Timing::text)
      .def_property_readonly("duration", [](const Timing& t) { return t.alignment.duration.count(); }, "seconds")
      .def_property_readonly("words", [](const Timing& t) {
        py::list out;
        const bool edged = t.alignment.word_edges.size() == t.utterance.words.size();
        for (std::size_t w = 0; w < t.utterance.words.size(); ++w) {
          py::dict word(py::arg("text") = to_utf8(t.utterance.script.word(t.utterance.script.tokens[t.utterance.words[w].token])),
                        py::arg("start") = t.alignment.times.word_start[w].count(), py::arg("end") = t.alignment.times.word_end[w].count(),
                        py::arg("confidence") = t.alignment.word_confidence[w]);
          if (edged)
            word["edges"] = py::make_tuple(std::string(edge_name(t.alignment.word_edges[w].first)), std::string(edge_name(t.alignment.word_edges[w].second)));
          out.append(std::move(word));
        }
        return out;
      }, "one dict per word: text (as spoken), start, end (s), confidence (0 guessed ... 1: from a recording, the chance that both "
         "edges are within 20 ms of a hand annotation); from a recording also edges: what placed the start and the end "
         "(\"landmark\", \"junction\" or \"pause\")")
      .def_property_readonly("phonemes", [](const Timing& t) {
        std::vector<std::tuple<std::string, double, double>> out;
        for (std::size_t p = 0; p < t.utterance.phonemes.size(); ++p)
          out.emplace_back(std::string(t.utterance.phonemes[p].ipa), t.alignment.times.phonemes.start[p].count(), t.alignment.times.phonemes.end[p].count());
        return out;
      }, "(IPA, start, end) per phoneme of the text, pauses (\"_\") included")
      .def_property_readonly("silences", [](const Timing& t) {
        std::vector<std::pair<double, double>> out;
        for (const auto& [a, b] : t.alignment.silences) out.emplace_back(a.count(), b.count());
        return out;
      })
      .def_property_readonly("diagnostics", [](const Timing& t) {
        std::vector<std::string> out;
        for (const Diagnostic& d : t.alignment.diagnostics) out.push_back(d.message);
        return out;
      })
      .def("to_json", [](const Timing& t) { return alignment_to_json(t.utterance, t.alignment); })
      .def("to_textgrid", [](const Timing& t) { return alignment_to_textgrid(t.utterance, t.alignment); })
      .def("to_audacity", [](const Timing& t) { return alignment_to_audacity(t.utterance, t.alignment); });

  m.def(
      "speak",
      [](const std::string& text, const std::string& voice, int words_per_minute) {
        Utterance u = phonemize(text);
        Synthesis s;
        {
          py::gil_scoped_release release;
          s = synthesize(u, VoiceSettings{voice, words_per_minute});
        }
        const int rate = s.sound.rate;
        auto samples = array_of(s.sound);
        Alignment a = synthesis_alignment(s);
        return py::make_tuple(samples, rate, timing_of(text, std::move(u), std::move(a)));
      },
      py::arg("text"), py::kw_only(), py::arg("voice") = "ro", py::arg("words_per_minute") = 175,
      "Says `text` with espeak-ng: (samples float32 mono, sample rate, Timing from the synthesizer's events).");

  m.def(
      "align",
      [](py::object audio, const std::string& text, int rate, const std::string& voice, const std::string& method, const std::string& model) {
        if (method != "acoustic" && method != "warp") throw py::value_error("method must be 'acoustic' or 'warp', not '" + method + "'");
        Utterance u = phonemize(text);
        AlignSettings settings;
        settings.voice.voice = voice;
        settings.method = method == "acoustic" ? AlignMethod::Acoustic : AlignMethod::Warp;
        settings.acoustic_model = model;
        Alignment a;
        if (py::isinstance<py::str>(audio) || py::hasattr(audio, "__fspath__")) {
          const std::filesystem::path path = py::str(audio).cast<std::string>();
          py::gil_scoped_release release;
          a = align_recording(u, path, settings);  // streamed
        } else {
          const Sound sound = sound_of(audio.cast<py::array_t<float, py::array::c_style | py::array::forcecast>>(), rate);
          py::gil_scoped_release release;
          a = align_recording(u, sound, settings);
        }
        return timing_of(text, std::move(u), std::move(a));
      },
      py::arg("audio"), py::arg("text"), py::kw_only(), py::arg("rate") = 0, py::arg("voice") = "ro", py::arg("method") = "acoustic",
      py::arg("model") = "",
      "Times `text` to a recording of it: `audio` is a file path (any format libsndfile reads) or mono samples "
      "with `rate`. method 'acoustic' (default; `model` is the acoustic model's folder, default the installed one) or "
      "'warp' (against a synthesized voice with `voice`). Raises Error for an unreadable file, a rate outside 8-192 kHz, "
      "or a sound with no speech.");

  m.def(
      "read_timing",
      [](const std::string& path, const std::string& text) {
        Utterance u = phonemize(text);
        const LabelTiers labels = read_label_file(path);
        Alignment a = timing_from_labels(u, labels.words, labels.phones);
        return timing_of(text, std::move(u), std::move(a));
      },
      py::arg("path"), py::arg("text"),
      "Word or phrase times of `text` from Audacity labels (.txt), a Praat TextGrid (its phones tier too, as the "
      "Montreal Forced Aligner writes it), subtitles (.srt, .vtt) or rovis align's JSON. Raises DataError naming "
      "the file and line for bad content.");

  m.def(
      "timing_from_labels",
      [](const std::vector<std::tuple<double, double, std::string>>& labels, const std::string& text) {
        Utterance u = phonemize(text);
        std::vector<Label> given;
        for (const auto& [start, end, label] : labels) given.push_back({Seconds{start}, Seconds{end}, label});
        Alignment a = timing_from_labels(u, given);
        return timing_of(text, std::move(u), std::move(a));
      },
      py::arg("labels"), py::arg("text"),
      "Times of `text` from (start, end, words) labels, such as Blender's timeline markers: an end below the "
      "start runs to the next label.");

  m.def(
      "timing_from_json",
      [](const std::string& json, const std::string& text) {
        Utterance u = phonemize(text);
        Alignment a = alignment_from_json(u, json);
        return timing_of(text, std::move(u), std::move(a));
      },
      py::arg("json"), py::arg("text"), "Timing.to_json() read back for the same text. Raises DataError otherwise.");

  m.def(
      "write_wav",
      [](const std::string& path, py::array_t<float, py::array::c_style | py::array::forcecast> samples, int rate) {
        write_wav(path, sound_of(samples, rate));
      },
      py::arg("path"), py::arg("samples"), py::arg("rate"), "16-bit mono WAV, written under a temporary name and renamed.");
}

}  // namespace rovis::bindings
