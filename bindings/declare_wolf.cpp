// rovis.build_wolf_head: the wolf head's parts as dicts, in rovis.build_head's format.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "declare.hpp"
#include "rovis/deform/wolf_head.hpp"

namespace py = pybind11;

namespace rovis::bindings {
namespace {
// A numpy copy of a flat run of values, in the given shape.
template <typename Out, typename In>
py::array_t<Out> numpy_copy(const In* values, std::vector<py::ssize_t> shape) {
  py::array_t<Out> out(std::move(shape));
  std::transform(values, values + out.size(), out.mutable_data(), [](In v) { return static_cast<Out>(v); });
  return out;
}
py::array_t<float> as_points(const std::vector<glm::vec3>& p) {
  return numpy_copy<float>(reinterpret_cast<const float*>(p.data()), {static_cast<py::ssize_t>(p.size()), 3});
}
py::array_t<std::int32_t> as_indices(const std::vector<std::uint32_t>& v) {
  return numpy_copy<std::int32_t>(v.data(), {static_cast<py::ssize_t>(v.size())});
}
// The same dict as build_head's parts (declare_deform.cpp), so one importer takes both.
py::dict part_dict(const MeshPart& part) {
  using namespace pybind11::literals;
  py::dict groups, keys;
  for (const VertexGroup& g : part.groups) groups[py::str(g.name)] = as_indices(g.vertices);
  for (const ShapeKey& k : part.keys) keys[py::str(k.name)] = as_points(k.positions);
  return py::dict("name"_a = part.name, "positions"_a = as_points(part.positions), "face_sizes"_a = as_indices(part.face_sizes),
                  "face_vertices"_a = as_indices(part.face_vertices), "face_materials"_a = as_indices(part.face_materials),
                  "materials"_a = part.materials, "groups"_a = groups, "keys"_a = keys);
}
}  // namespace

void declare_wolf(py::module_& m) {
  m.def(
      "build_wolf_head",
      [](int level) {
        const std::vector<MeshPart> parts = [level] {
          py::gil_scoped_release release;
          return build_wolf_head(WolfSettings{level});
        }();
        py::list out;
        for (const MeshPart& part : parts) out.append(part_dict(part));
        return out;
      },
      py::arg("level") = 1,
      "A wolf-like head with a long jaw (parts wolf, teeth, tongue), in build_head's format: the viseme "
      "channels as keys, the jaw a rigid turn of up to 40 degrees about the hinge axis. level 0, 1 or 2.");
}

}  // namespace rovis::bindings
