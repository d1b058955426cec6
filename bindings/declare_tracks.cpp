#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "declare.hpp"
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
