#include "rovis/deform/mesh.hpp"

#include <algorithm>

namespace rovis {

std::uint32_t MeshPart::add_vertex(const glm::vec3& p) {
  positions.push_back(p);
  return static_cast<std::uint32_t>(positions.size() - 1);
}

std::uint32_t MeshPart::material(std::string_view wanted) {
  const auto it = std::find(materials.begin(), materials.end(), wanted);
  if (it != materials.end()) return static_cast<std::uint32_t>(it - materials.begin());
  materials.emplace_back(wanted);
  return static_cast<std::uint32_t>(materials.size() - 1);
}

void MeshPart::add_face(std::initializer_list<std::uint32_t> corners, std::uint32_t material_index) {
  face_sizes.push_back(static_cast<std::uint32_t>(corners.size()));
  face_vertices.insert(face_vertices.end(), corners.begin(), corners.end());
  face_materials.push_back(material_index);
}

VertexGroup& MeshPart::group(std::string_view wanted) {
  for (auto& g : groups)
    if (g.name == wanted) return g;
  groups.push_back({std::string(wanted), {}});
  return groups.back();
}

const VertexGroup* MeshPart::find_group(std::string_view wanted) const {
  for (const auto& g : groups)
    if (g.name == wanted) return &g;
  return nullptr;
}

const ShapeKey* MeshPart::find_key(std::string_view wanted) const {
  for (const auto& k : keys)
    if (k.name == wanted) return &k;
  return nullptr;
}

}  // namespace rovis
