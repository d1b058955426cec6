#pragma once
// Deform: circular (volume-preserving) interpolation between shapes, the paper's section 5
// after its reference [20]. Eq. 4 moves each vertex along the straight line to its target,
// which shrinks anything that turns (an animal's jaw opening 40 degrees passes 6% closer to its
// hinge halfway); here each vertex moves along the circular arc that turns its normal from the
// basis's to the target's. Design and reasons: docs/circular.md.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace rovis {

// Vertex normals weighted by local geometry: each face adds its unit normal times its area and
// the angle at the vertex. `confidence` is |sum| / (sum of the weights): 1 where the adjacent
// faces agree, less where their normals vary (0.58 at a cube's corner, near 0 at a spike or a
// fold, where a normal says little about how the surface turns: arcs fade to straight lines
// there). A vertex without faces has a zero normal and confidence 0.
struct VertexNormals {
  std::vector<glm::vec3> normals;
  std::vector<float> confidence;
};
VertexNormals vertex_normals(std::span<const glm::vec3> positions, std::span<const std::uint32_t> face_sizes,
                             std::span<const std::uint32_t> face_vertices);

// One shape key's arcs, per vertex, in structure-of-arrays form for vectorised evaluation. At
// weight w a vertex moves by  arm * (cos(w*angle) - 1) + tangent * sin(w*angle) + w * line,
// where arm = basis - centre and tangent = axis x arm (both already scaled by the circular
// share), and `line` holds what moves in a straight line (along the axis, and the linear share
// where the arc is degenerate). Exactly 0 at w = 0 and exactly target - basis at w = 1.
struct ArcKey {
  std::vector<float> angle;
  std::vector<float> arm_x, arm_y, arm_z;
  std::vector<float> tangent_x, tangent_y, tangent_z;
  std::vector<float> line_x, line_y, line_z;
  std::vector<float> linear_share;  // 0 a full arc ... 1 a straight line (degenerate cases)
  float max_angle = 0.0f;           // the largest angle: below pi at |w| <= 1 no turn needs reducing
  std::size_t size() const { return angle.size(); }
};

// The arcs from `basis` to `target` (same vertex count and faces). Throws rovis::Error when
// the sizes disagree or a face names a vertex that does not exist.
ArcKey arc_key(std::span<const glm::vec3> basis, std::span<const glm::vec3> target,
               std::span<const std::uint32_t> face_sizes, std::span<const std::uint32_t> face_vertices);

// basis + the sum over keys of each key's arc displacement at its weight (keys compose by adding
// their displacements, as eq. 4 adds straight ones). `out` has basis.size() elements.
void evaluate_circular(std::span<const glm::vec3> basis, std::span<const ArcKey> keys, std::span<const float> weights,
                       std::span<glm::vec3> out);

// Every frame of an animation: weights is frames x keys (row-major), out frames x vertices.
// Frames are shared among `threads` threads (0: one per core).
void bake_circular(std::span<const glm::vec3> basis, std::span<const ArcKey> keys, std::span<const float> weights,
                   std::span<glm::vec3> out, unsigned threads = 0);

// The same animation streamed into a PC2 point cache (Blender's Mesh Cache modifier, 3ds Max,
// Maya): header "POINTCACHE2", then frames x vertices x 3 little-endian floats. Written under a
// temporary name and renamed when complete.
void write_circular_pc2(const std::filesystem::path& path, std::span<const glm::vec3> basis,
                        std::span<const ArcKey> keys, std::span<const float> weights, float start_frame,
                        float sample_rate, unsigned threads = 0);

}  // namespace rovis
