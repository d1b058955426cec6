// rovis.CircularKeys: circular interpolation for NumPy and the add-on's bakes.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>
#include <vector>

#include "declare.hpp"
#include "rovis/deform/circular.hpp"

namespace py = pybind11;

namespace rovis::bindings {
namespace {
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using IndexArray = py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>;

std::span<const glm::vec3> vec3s(const FloatArray& a, const char* name) {
  if (a.ndim() < 2 || a.shape(a.ndim() - 1) != 3) throw py::value_error(std::string(name) + " must have shape (..., 3)");
  return {reinterpret_cast<const glm::vec3*>(a.data()), static_cast<std::size_t>(a.size() / 3)};
}

// A basis and its shape keys' arcs, kept together so that evaluation cannot mix them up.
struct CircularKeys {
  std::vector<glm::vec3> basis;
  std::vector<ArcKey> keys;
};

py::array_t<float> positions_array(std::vector<glm::vec3>&& p, py::ssize_t frames, py::ssize_t n) {
  auto* owned = new std::vector<glm::vec3>(std::move(p));
  py::capsule owner(owned, [](void* q) { delete static_cast<std::vector<glm::vec3>*>(q); });
  std::vector<py::ssize_t> shape = {n, 3};
  if (frames >= 0) shape.insert(shape.begin(), frames);
  return py::array_t<float>(shape, reinterpret_cast<float*>(owned->data()), owner);
}

std::span<const float> weight_rows(const FloatArray& w, std::size_t keys, py::ssize_t& frames) {
  if (w.ndim() != 2 || static_cast<std::size_t>(w.shape(1)) != keys)
    throw py::value_error("weights must have shape (frames, " + std::to_string(keys) + ")");
  frames = w.shape(0);
  return {w.data(), static_cast<std::size_t>(w.size())};
}
}  // namespace

void declare_circular(py::module_& m) {
  py::class_<CircularKeys>(m, "CircularKeys",
                           "Shape keys as circular arcs from the basis (docs/circular.md): evaluate or bake frames.")
      .def(py::init([](FloatArray basis, FloatArray targets, IndexArray face_sizes, IndexArray face_vertices) {
             const auto b = vec3s(basis, "basis");
             if (targets.ndim() != 3 || static_cast<std::size_t>(targets.shape(1)) != b.size() || targets.shape(2) != 3)
               throw py::value_error("targets must have shape (keys, " + std::to_string(b.size()) + ", 3)");
             const std::span<const std::uint32_t> sizes(face_sizes.data(), static_cast<std::size_t>(face_sizes.size()));
             const std::span<const std::uint32_t> corners(face_vertices.data(), static_cast<std::size_t>(face_vertices.size()));
             CircularKeys c{{b.begin(), b.end()}, {}};
             const auto all = vec3s(targets, "targets");
             py::gil_scoped_release release;
             for (py::ssize_t k = 0; k < targets.shape(0); ++k)
               c.keys.push_back(arc_key(b, all.subspan(static_cast<std::size_t>(k) * b.size(), b.size()), sizes, corners));
             return c;
           }),
           py::arg("basis"), py::arg("targets"), py::arg("face_sizes"), py::arg("face_vertices"),
           "basis (n, 3), targets (keys, n, 3), the faces as sizes and their vertex indices.")
      .def_property_readonly("key_count", [](const CircularKeys& c) { return c.keys.size(); })
      .def("linear_share", [](const CircularKeys& c, std::size_t key) {
             if (key >= c.keys.size()) throw py::index_error("no key " + std::to_string(key));
             const auto& s = c.keys[key].linear_share;
             py::array_t<float> out(static_cast<py::ssize_t>(s.size()));
             std::copy(s.begin(), s.end(), out.mutable_data());
             return out;
           }, py::arg("key"), "Per vertex: 0 where the key moves on an arc, 1 where on a straight line.")
      .def("arcs", [](const CircularKeys& c, std::size_t key) {
             if (key >= c.keys.size()) throw py::index_error("no key " + std::to_string(key));
             const ArcKey& a = c.keys[key];
             auto column = [](const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z) {
               py::array_t<float> out({static_cast<py::ssize_t>(x.size()), py::ssize_t{3}});
               auto m = out.mutable_unchecked<2>();
               for (py::ssize_t i = 0; i < m.shape(0); ++i) {
                 const auto u = static_cast<std::size_t>(i);
                 m(i, 0) = x[u], m(i, 1) = y[u], m(i, 2) = z[u];
               }
               return out;
             };
             py::dict d;
             d["angle"] = py::array_t<float>(static_cast<py::ssize_t>(a.size()), a.angle.data());
             d["arm"] = column(a.arm_x, a.arm_y, a.arm_z);
             d["tangent"] = column(a.tangent_x, a.tangent_y, a.tangent_z);
             d["line"] = column(a.line_x, a.line_y, a.line_z);
             return d;
           }, py::arg("key"),
           "One key's arcs: angle (n,), arm, tangent, line (n, 3). A vertex moves by\n"
           "arm * (cos(w * angle) - 1) + tangent * sin(w * angle) + w * line at weight w.")
      .def("evaluate", [](const CircularKeys& c, FloatArray weights) {
             if (weights.ndim() != 1 || static_cast<std::size_t>(weights.shape(0)) != c.keys.size())
               throw py::value_error("weights must have shape (" + std::to_string(c.keys.size()) + ",)");
             std::vector<glm::vec3> out(c.basis.size());
             evaluate_circular(c.basis, c.keys, {weights.data(), c.keys.size()}, out);
             return positions_array(std::move(out), -1, static_cast<py::ssize_t>(c.basis.size()));
           }, py::arg("weights"), "The positions (n, 3) at one weight per key.")
      .def("bake", [](const CircularKeys& c, FloatArray weights, unsigned threads, py::object out) -> py::object {
             py::ssize_t frames = 0;
             const auto w = weight_rows(weights, c.keys.size(), frames);
             const auto n = static_cast<py::ssize_t>(c.basis.size());
             if (!out.is_none()) {  // the caller's array: no fresh memory to fault in
               auto target = out.cast<py::array_t<float, py::array::c_style>>();
               if (target.ndim() != 3 || target.shape(0) != frames || target.shape(1) != n || target.shape(2) != 3 || !target.writeable())
                 throw py::value_error("out must be a writeable float32 array of shape (" + std::to_string(frames) + ", " + std::to_string(n) + ", 3)");
               std::span<glm::vec3> into(reinterpret_cast<glm::vec3*>(target.mutable_data()), static_cast<std::size_t>(frames * n));
               py::gil_scoped_release release;
               bake_circular(c.basis, c.keys, w, into, threads);
               return out;
             }
             std::vector<glm::vec3> positions(static_cast<std::size_t>(frames) * c.basis.size());
             {
               py::gil_scoped_release release;
               bake_circular(c.basis, c.keys, w, positions, threads);
             }
             return positions_array(std::move(positions), frames, n);
           }, py::arg("weights"), py::arg("threads") = 0, py::arg("out") = py::none(),
           "Positions (frames, n, 3) for weights (frames, keys), into `out` when given.")
      .def("write_pc2", [](const CircularKeys& c, const std::filesystem::path& path, FloatArray weights,
                           float start_frame, float sample_rate, unsigned threads) {
             py::ssize_t frames = 0;
             const auto w = weight_rows(weights, c.keys.size(), frames);
             py::gil_scoped_release release;
             write_circular_pc2(path, c.basis, c.keys, w, start_frame, sample_rate, threads);
           }, py::arg("path"), py::arg("weights"), py::arg("start_frame") = 1.0f, py::arg("sample_rate") = 1.0f,
           py::arg("threads") = 0, "Streams the frames into a PC2 point cache (Blender's Mesh Cache modifier).");
}

}  // namespace rovis::bindings
