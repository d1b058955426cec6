#pragma once
// Stage "deform": a polygon mesh as Blender and glTF take it, with its materials, vertex groups
// and shape keys (absolute positions, like Blender's key blocks).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace rovis {

struct VertexGroup {
  std::string name;
  std::vector<std::uint32_t> vertices;
};

struct ShapeKey {
  std::string name;
  std::vector<glm::vec3> positions;  // one per vertex of the part
};

struct MeshPart {
  std::string name;
  std::vector<glm::vec3> positions;          // metres; Z up, the face looks along -Y
  std::vector<std::uint32_t> face_sizes;     // 3 or 4 corners, counter-clockwise from outside
  std::vector<std::uint32_t> face_vertices;  // the corners of every face, one face after another
  std::vector<std::uint32_t> face_materials; // index into `materials`, one per face
  std::vector<std::string> materials;
  std::vector<VertexGroup> groups;
  std::vector<ShapeKey> keys;                // the basis is `positions`

  std::uint32_t add_vertex(const glm::vec3& p);
  std::uint32_t material(std::string_view wanted);  // its index, added the first time
  void add_face(std::initializer_list<std::uint32_t> corners, std::uint32_t material);
  VertexGroup& group(std::string_view wanted);       // found or added
  const VertexGroup* find_group(std::string_view wanted) const;
  const ShapeKey* find_key(std::string_view wanted) const;
  std::size_t face_count() const { return face_sizes.size(); }
};

}  // namespace rovis
