#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "declare.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/tracks/animation.hpp"
#include "rovis/tracks/keys.hpp"
#include "rovis/tracks/track.hpp"

namespace py = pybind11;

namespace rovis::bindings {

void declare_tracks(py::module_& m) {
  py::class_<Occurrence>(m, "Occurrence", "One occurrence of a channel: knots t1..t4 (s), magnitude, shape exponents.")
      .def(py::init([](double t1, double t2, double t3, double t4, double alpha, double omega1, double omega2) {
             Occurrence o{Seconds{t1}, Seconds{t2}, Seconds{t3}, Seconds{t4}, alpha, omega1, omega2};
             validate(o);
             return o;
           }),
           py::arg("t1"), py::arg("t2"), py::arg("t3"), py::arg("t4"), py::arg("alpha") = 1.0,
           py::arg("omega1") = 1.0, py::arg("omega2") = 1.0)
      .def_property_readonly("t1", [](const Occurrence& o) { return o.t1.count(); })
      .def_property_readonly("t2", [](const Occurrence& o) { return o.t2.count(); })
      .def_property_readonly("t3", [](const Occurrence& o) { return o.t3.count(); })
      .def_property_readonly("t4", [](const Occurrence& o) { return o.t4.count(); })
      .def_readonly("alpha", &Occurrence::alpha)
      .def_readonly("omega1", &Occurrence::omega1)
      .def_readonly("omega2", &Occurrence::omega2);

  m.def("dominance", [](const Occurrence& o, double t) { return dominance(o, Seconds{t}); },
        py::arg("occurrence"), py::arg("t"), "The paper's dominance function V(t), eq. 6-7.");

  py::class_<Track>(m, "Track", "A channel name and its occurrences.")
      .def(py::init<std::string, std::vector<Occurrence>>(), py::arg("channel"), py::arg("occurrences"))
      .def_readonly("channel", &Track::channel)
      .def_readonly("occurrences", &Track::occurrences);

  py::class_<Tracks, std::shared_ptr<Tracks>>(m, "Tracks", "The engine's result: channels, their occurrences and the timeline.")
      .def_property_readonly("channels", [](const Tracks& t) {
        std::vector<std::string> names;
        for (const auto& c : t.channels) names.push_back(c.name);
        return names;
      })
      .def_property_readonly("groups", [](const Tracks& t) {
        std::vector<std::string> groups;
        for (const auto& c : t.channels) groups.push_back(c.group);
        return groups;
      })
      .def_property_readonly("duration", [](const Tracks& t) { return t.duration.count(); }, "seconds")
      .def("occurrences", [](const Tracks& t, const std::string& channel) {
             for (std::size_t c = 0; c < t.channels.size(); ++c)
               if (t.channels[c].name == channel) return t.tracks[c].occurrences;
             throw py::key_error("no channel " + channel);
           }, py::arg("channel"), "The occurrences (knots, alpha, omegas) of one channel.")
      .def("weights_at", [](const Tracks& t, double time) {
             const auto w = t.weights_at(Seconds{time});
             py::array_t<float> out(static_cast<py::ssize_t>(w.size()));
             std::copy(w.begin(), w.end(), out.mutable_data());
             return out;
           }, py::arg("t"), "Every channel's normalized weight at time t (s).")
      .def("sample", [](const Tracks& t, double fps, py::object start, py::object end) {
             const Seconds s{start.is_none() ? 0.0 : start.cast<double>()};
             const Seconds e{end.is_none() ? t.duration.count() : end.cast<double>()};
             // The samples are moved into a capsule, so NumPy reads them without a copy.
             auto* sampled = new SampledTracks;
             {
               py::gil_scoped_release release;
               *sampled = t.sample(fps, s, e);
             }
             py::capsule owner(sampled, [](void* p) { delete static_cast<SampledTracks*>(p); });
             return py::array_t<float>({sampled->frame_count, sampled->channels.size()}, sampled->weights.data(), owner);
           }, py::arg("fps"), py::arg("start") = py::none(), py::arg("end") = py::none(),
           "A frames x channels float32 matrix from start to end (default: the whole animation).")
      .def("keys", [](const Tracks& t, double tolerance) {
             KeySet keys;
             {
               py::gil_scoped_release release;
               keys = fit_keys(t, tolerance);
             }
             // Per moving channel: rows of (time, value, left handle time, value, right handle time, value).
             py::dict out;
             for (const ChannelKeys& ck : keys.channels) {
               if (ck.keys.empty()) continue;
               py::array_t<double> rows({static_cast<py::ssize_t>(ck.keys.size()), py::ssize_t{6}});
               double* row = rows.mutable_data();
               for (const Key& k : ck.keys) {
                 *row++ = k.time, *row++ = k.value, *row++ = k.left_time, *row++ = k.left_value, *row++ = k.right_time,
                 *row++ = k.right_value;
               }
               out[py::str(t.channels[ck.channel].name)] = rows;
             }
             return out;
           }, py::arg("tolerance") = 0.01,
           "Editable Bezier keys per moving channel, within `tolerance` of the curve: {channel: (n, 6) array of "
           "time, value, left handle (time, value), right handle (time, value)}, times in seconds.")
      .def_property_readonly("words", [](const Tracks& t) {
        std::vector<std::tuple<std::uint32_t, double, double>> out;
        for (const auto& w : t.words) out.emplace_back(w.word, w.start.count(), w.end.count());
        return out;
      }, "(word index, start, end) for each spoken word")
      .def_property_readonly("timeline", [](const Tracks& t) {
        auto span = [](const Span& s) { return py::make_tuple(s.begin, s.end); };
        py::list words, syllables;
        for (const auto& w : t.words) {
          py::dict d;
          d["text"] = w.text, d["start"] = w.start.count(), d["end"] = w.end.count(), d["span"] = span(w.span);
          words.append(d);
        }
        for (const auto& s : t.syllables) {
          py::dict d;
          d["text"] = s.text, d["word"] = s.word, d["start"] = s.start.count(), d["end"] = s.end.count(), d["span"] = span(s.span);
          syllables.append(d);
        }
        py::dict out;
        out["words"] = words, out["syllables"] = syllables;
        return out;
      }, "{'words': [...], 'syllables': [...]}: each with text, start, end (s) and span (characters of "
         "the text), syllables also with their word's index; for captions and subtitles")
      .def_property_readonly("diagnostics", [](const Tracks& t) { return t.diagnostics; })
      .def_property_readonly("phonemes", [](const Tracks& t) {
        std::vector<std::tuple<std::uint32_t, double, double>> out;
        for (const auto& p : t.phonemes) out.emplace_back(p.phoneme, p.start.count(), p.end.count());
        return out;
      }, "(phoneme index in the utterance, start, end of its hold) for every phoneme, pauses included");

  m.def(
      "fit_samples",
      [](py::array_t<float, py::array::c_style | py::array::forcecast> values, double rate, double tolerance) {
        if (values.ndim() != 1) throw py::value_error("values must be one-dimensional");
        std::vector<Key> keys;
        {
          py::gil_scoped_release release;
          keys = fit_samples(rate, {values.data(), static_cast<std::size_t>(values.size())}, tolerance);
        }
        py::array_t<double> rows({static_cast<py::ssize_t>(keys.size()), py::ssize_t{6}});
        double* row = rows.mutable_data();
        for (const Key& k : keys)
          *row++ = k.time, *row++ = k.value, *row++ = k.left_time, *row++ = k.left_value, *row++ = k.right_time, *row++ = k.right_value;
        return rows;
      },
      py::arg("values"), py::arg("rate"), py::arg("tolerance") = 0.01,
      "Bezier keys for a curve sampled at `rate` Hz (straight lines between samples), within `tolerance`: "
      "an (n, 6) array as Tracks.keys gives.");

  m.def(
      "animate",
      [](const std::string& text, double rate, double syllables_per_second, const std::string& model,
         double emotion_intensity, bool blinks, std::uint64_t seed, const py::object& timing) {
        AnimationSettings settings;
        settings.rate = rate;
        settings.syllables_per_second = syllables_per_second;
        settings.model = parse_model(model);
        settings.expressions.emotion_scale = emotion_intensity;
        settings.expressions.blinks = blinks;
        settings.expressions.blink_seed = seed;
        const Timing* timed = timing_for(timing, text);
        std::shared_ptr<Tracks> tracks;
        {
          py::gil_scoped_release release;
          tracks = std::make_shared<Tracks>(timed != nullptr ? animate(timed->utterance, timed->alignment.times.phonemes, settings)
                                                             : animate(phonemize(text), settings));
        }
        return tracks;
      },
      py::arg("text"), py::kw_only(), py::arg("rate") = 1.0, py::arg("syllables_per_second") = 0.0, py::arg("model") = "paper", py::arg("emotion_intensity") = 1.0,
      py::arg("blinks") = true, py::arg("seed") = 1, py::arg("timing") = py::none(),
      "Romanian text to viseme, tongue, emotion, blink and cue tracks. With `timing` (rovis.align, rovis.speak, "
      "rovis.read_timing) the phonemes follow its times, and rate is ignored. Raises InputError for "
      "unreadable text and Error for bad settings (a rate <= 0).");

  m.def(
      "sample_tracks",
      [](const std::vector<Track>& tracks, double fps, double duration) {
        const SampledTracks sampled = sample_tracks(tracks, fps, Seconds{duration});
        py::array_t<float> weights({sampled.frame_count, sampled.channels.size()});
        std::copy(sampled.weights.begin(), sampled.weights.end(), weights.mutable_data());
        return py::make_tuple(sampled.channels, weights);
      },
      py::arg("tracks"), py::arg("fps"), py::arg("duration"),
      "Samples every track at frames 0..duration*fps: returns (channel names, float32 array [frames, channels]).");
}

}  // namespace rovis::bindings
