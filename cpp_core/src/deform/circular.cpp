// Circular interpolation (rovis/deform/circular.hpp, docs/circular.md).
#include "rovis/deform/circular.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <thread>

#define GLM_ENABLE_EXPERIMENTAL  // glm::rotation (gtx): the shortest turn between two vectors
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>

#include "circular_kernel.hpp"
#include "head_anatomy.hpp"
#include "rovis/core/error.hpp"
#include "rovis/core/files.hpp"

namespace rovis {
namespace {
using glm::vec3;
constexpr float kPi = std::numbers::pi_v<float>;

// Below this turn an arc is a straight line to within 1e-5 of its chord: no arc is worth it.
constexpr float kStraight = 1e-4f;
// Normals that nearly oppose name no axis: from here to kOpposed the arc fades into a line.
constexpr float kOpposing = 0.75f * kPi;
constexpr float kOpposed = 0.95f * kPi;
// A vertex normal whose faces' normals mostly cancel (|sum| / weights) says little about the turn.
constexpr float kDoubtful = 0.15f;
constexpr float kTrusted = 0.35f;

void require_faces(std::size_t vertices, std::span<const std::uint32_t> face_sizes, std::span<const std::uint32_t> face_vertices) {
  std::size_t corners = 0;
  for (std::uint32_t size : face_sizes) corners += size;
  if (corners != face_vertices.size()) throw Error("face sizes add up to " + std::to_string(corners) + " corners, not " + std::to_string(face_vertices.size()));
  for (std::uint32_t v : face_vertices)
    if (v >= vertices) throw Error("a face names vertex " + std::to_string(v) + " of " + std::to_string(vertices));
}

float angle_between(vec3 a, vec3 b) {
  const float len = glm::length(a) * glm::length(b);
  return len > 0.0f ? std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) : 0.0f;
}

namespace kernel = circular_kernel;

// AVX2 with FMA where the CPU has it (about twice the baseline's speed), else the baseline loop.
kernel::BlockKernel pick_block_kernel() {
#if defined(ROVIS_HAVE_AVX2_KERNEL)
  if (kernel::cpu_runs_avx2_with_fma()) return kernel::evaluate_block_avx2;
#endif
  return kernel::evaluate_block_baseline;
}
const kernel::BlockKernel evaluate_block = pick_block_kernel();

// The keys as the loop reads them, with each block's motion found once per bake.
struct KernelKeys {
  std::vector<kernel::ArcColumns> columns;
  std::vector<kernel::BlockMotion> motion;  // keys x blocks
};

KernelKeys kernel_keys(std::span<const ArcKey> keys, std::size_t vertices) {
  const std::size_t blocks = (vertices + kernel::kBlock - 1) / kernel::kBlock;
  KernelKeys prepared;
  prepared.motion.resize(keys.size() * blocks, kernel::BlockMotion::still);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const ArcKey& key = keys[k];
    kernel::BlockMotion* motion = prepared.motion.data() + k * blocks;
    for (std::size_t v = 0; v < vertices; ++v) {
      kernel::BlockMotion& m = motion[v / kernel::kBlock];
      if (key.angle[v] != 0.0f) m = kernel::BlockMotion::arcs;
      else if (m == kernel::BlockMotion::still && (key.line_x[v] != 0.0f || key.line_y[v] != 0.0f || key.line_z[v] != 0.0f))
        m = kernel::BlockMotion::straight;
    }
    prepared.columns.push_back({key.angle.data(), key.arm_x.data(), key.arm_y.data(), key.arm_z.data(),
                                key.tangent_x.data(), key.tangent_y.data(), key.tangent_z.data(), key.line_x.data(),
                                key.line_y.data(), key.line_z.data(), key.max_angle, motion});
  }
  return prepared;
}

// Frames [first, last) of every vertex, block by block: each block goes through all its frames
// while its arc data is in cache.
void evaluate_frames(std::span<const glm::vec3> basis, std::span<const kernel::ArcColumns> keys,
                     std::span<const float> weights, std::size_t first, std::size_t last, glm::vec3* out) {
  static_assert(sizeof(vec3) == 3 * sizeof(float), "positions are packed xyz triples");
  kernel::BlockJob job{&basis.data()->x, keys.data(), keys.size(), weights.data(), basis.size(), first, last, 0, 0, &out->x};
  for (std::size_t begin = 0; begin < basis.size(); begin += kernel::kBlock) {
    job.begin = begin;
    job.end = std::min(basis.size(), begin + kernel::kBlock);
    evaluate_block(job);
  }
}

void require_keys(std::span<const glm::vec3> basis, std::span<const ArcKey> keys, std::size_t weights, std::size_t frames) {
  for (const ArcKey& key : keys)
    if (key.size() != basis.size()) throw Error("an arc key has " + std::to_string(key.size()) + " vertices, the basis " + std::to_string(basis.size()));
  if (weights != frames * keys.size()) throw Error("expected " + std::to_string(frames * keys.size()) + " weights (frames x keys), got " + std::to_string(weights));
}

unsigned thread_count(unsigned wanted, std::size_t frames) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::clamp<std::size_t>(wanted == 0 ? cores : wanted, 1, std::max<std::size_t>(frames, 1)));
}

void bake_frames(std::span<const glm::vec3> basis, std::span<const ArcKey> keys, std::span<const float> weights,
                 std::size_t frames, glm::vec3* out, unsigned threads) {
  const KernelKeys prepared = kernel_keys(keys, basis.size());
  const unsigned count = thread_count(threads, frames);
  auto work = [&](unsigned t) {  // a contiguous run of frames per thread
    evaluate_frames(basis, prepared.columns, weights, frames * t / count, frames * (t + 1) / count, out);
  };
  std::vector<std::jthread> pool;
  for (unsigned t = 1; t < count; ++t) pool.emplace_back(work, t);
  work(0);
}

std::vector<std::vector<std::uint32_t>> neighbours(std::size_t n, std::span<const std::uint32_t> face_sizes,
                                                  std::span<const std::uint32_t> face_vertices) {
  std::vector<std::vector<std::uint32_t>> ring(n);
  std::size_t corner = 0;
  for (std::uint32_t size : face_sizes) {
    for (std::uint32_t i = 0; i < size; ++i) {
      const std::uint32_t a = face_vertices[corner + i], b = face_vertices[corner + (i + 1) % size];
      if (std::find(ring[a].begin(), ring[a].end(), b) == ring[a].end()) ring[a].push_back(b);
      if (std::find(ring[b].begin(), ring[b].end(), a) == ring[b].end()) ring[b].push_back(a);
    }
    corner += size;
  }
  return ring;
}

// The turn about the target normal that best carries the one-ring's edges, once turned with
// the normal, onto the target's: the mean of the edges' signed angles in the tangent plane,
// weighted by their lengths there.
float twist(std::span<const vec3> basis, std::span<const vec3> target, const std::vector<std::uint32_t>& ring,
            std::size_t v, const glm::quat& turn, vec3 normal) {
  float sine = 0.0f, cosine = 0.0f;
  for (std::uint32_t u : ring) {
    vec3 from = turn * (basis[u] - basis[v]), to = target[u] - target[v];
    from -= glm::dot(from, normal) * normal;
    to -= glm::dot(to, normal) * normal;
    sine += glm::dot(glm::cross(from, to), normal);
    cosine += glm::dot(from, to);
  }
  return sine == 0.0f && cosine == 0.0f ? 0.0f : std::atan2(sine, cosine);
}
}  // namespace

VertexNormals vertex_normals(std::span<const glm::vec3> positions, std::span<const std::uint32_t> face_sizes,
                             std::span<const std::uint32_t> face_vertices) {
  require_faces(positions.size(), face_sizes, face_vertices);
  std::vector<vec3> sum(positions.size(), vec3(0.0f));
  std::vector<float> weight(positions.size(), 0.0f);
  std::size_t corner = 0;
  for (std::uint32_t size : face_sizes) {
    const std::uint32_t* f = face_vertices.data() + corner;
    corner += size;
    if (size < 3) continue;
    vec3 area_normal(0.0f);  // Newell's normal: twice the area, for any planar-ish polygon
    for (std::uint32_t i = 0; i < size; ++i) area_normal += glm::cross(positions[f[i]], positions[f[(i + 1) % size]]);
    const float area = 0.5f * glm::length(area_normal);
    if (!(area > 0.0f)) continue;
    const vec3 normal = area_normal / (2.0f * area);
    for (std::uint32_t i = 0; i < size; ++i) {
      const vec3& p = positions[f[i]];
      const float corner_angle = angle_between(positions[f[(i + size - 1) % size]] - p, positions[f[(i + 1) % size]] - p);
      sum[f[i]] += area * corner_angle * normal;
      weight[f[i]] += area * corner_angle;
    }
  }
  VertexNormals result;
  result.normals.resize(positions.size(), vec3(0.0f));
  result.confidence.resize(positions.size(), 0.0f);
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const float length = glm::length(sum[v]);
    if (weight[v] > 0.0f && length > 0.0f) {
      result.normals[v] = sum[v] / length;
      result.confidence[v] = std::min(1.0f, length / weight[v]);
    }
  }
  return result;
}

ArcKey arc_key(std::span<const glm::vec3> basis, std::span<const glm::vec3> target,
               std::span<const std::uint32_t> face_sizes, std::span<const std::uint32_t> face_vertices) {
  if (basis.size() != target.size()) throw Error("the target has " + std::to_string(target.size()) + " vertices, the basis " + std::to_string(basis.size()));
  const VertexNormals from = vertex_normals(basis, face_sizes, face_vertices);
  const VertexNormals to = vertex_normals(target, face_sizes, face_vertices);
  const std::size_t n = basis.size();
  ArcKey key;
  for (auto* column : {&key.angle, &key.arm_x, &key.arm_y, &key.arm_z, &key.tangent_x, &key.tangent_y, &key.tangent_z,
                       &key.line_x, &key.line_y, &key.line_z, &key.linear_share})
    column->assign(n, 0.0f);
  const std::vector<std::vector<std::uint32_t>> ring = neighbours(n, face_sizes, face_vertices);
  for (std::size_t v = 0; v < n; ++v) {
    const vec3 d = target[v] - basis[v];
    const vec3 n0 = from.normals[v], n1 = to.normals[v];
    // The normal's turn misses any turn about the normal itself (a jaw's flat side faces along
    // its hinge): the one-ring's edges supply that twist.
    glm::quat turn(1.0f, 0.0f, 0.0f, 0.0f);
    if (glm::dot(n0, n0) > 0.0f && glm::dot(n1, n1) > 0.0f) {
      turn = glm::rotation(n0, n1);
      turn = glm::angleAxis(twist(basis, target, ring[v], v, turn, n1), n1) * turn;
    }
    const float angle = 2.0f * std::atan2(glm::length(glm::vec3(turn.x, turn.y, turn.z)), std::abs(turn.w));
    const vec3 cross = (turn.w < 0.0f ? -1.0f : 1.0f) * glm::vec3(turn.x, turn.y, turn.z);
    // Share of the straight line: all of it for a tiny turn; fading in as the normals oppose
    // (no axis), and where the faces round the vertex disagree so much that its normal means
    // little (a spike, a fold: confidence under kDoubtful). A box's corner (0.58) keeps its arc.
    const float doubt = 1.0f - head::smoothstep(kDoubtful, kTrusted, std::min(from.confidence[v], to.confidence[v]));
    const float linear = angle < kStraight ? 1.0f : std::max(head::smoothstep(kOpposing, kOpposed, angle), doubt);
    vec3 arm(0.0f), tangent(0.0f), line = d;
    if (linear < 1.0f && glm::dot(d, d) > 0.0f) {
      const vec3 axis = glm::normalize(cross);
      const vec3 along = glm::dot(d, axis) * axis;  // the arc turns in the plane across the axis
      const vec3 chord = d - along;
      const float length = glm::length(chord);
      if (length > 0.0f) {
        // The circle through both ends whose arc between them turns by `angle` about `axis`:
        // its centre is on the chord's bisector, on the axis-cross-chord side.
        const vec3 across = glm::cross(axis, chord / length);
        const float rise = 0.5f * length / std::tan(0.5f * angle);
        const vec3 centre = basis[v] + 0.5f * chord + rise * across;
        arm = (1.0f - linear) * (basis[v] - centre);
        tangent = glm::cross(axis, arm);
        line = (1.0f - linear) * along + linear * d;
      }
    }
    // Without an arm the vertex goes straight: no turn, so the bake needs no trigonometry for it.
    const bool straight = arm == vec3(0.0f) && tangent == vec3(0.0f);
    key.angle[v] = straight ? 0.0f : angle;
    key.arm_x[v] = arm.x, key.arm_y[v] = arm.y, key.arm_z[v] = arm.z;
    key.tangent_x[v] = tangent.x, key.tangent_y[v] = tangent.y, key.tangent_z[v] = tangent.z;
    key.line_x[v] = line.x, key.line_y[v] = line.y, key.line_z[v] = line.z;
    key.linear_share[v] = linear;
    key.max_angle = std::max(key.max_angle, key.angle[v]);
  }
  return key;
}

void evaluate_circular(std::span<const glm::vec3> basis, std::span<const ArcKey> keys, std::span<const float> weights,
                       std::span<glm::vec3> out) {
  require_keys(basis, keys, weights.size(), 1);
  if (out.size() != basis.size()) throw Error("the output has room for " + std::to_string(out.size()) + " vertices, not " + std::to_string(basis.size()));
  bake_frames(basis, keys, weights, 1, out.data(), 1);
}

void bake_circular(std::span<const glm::vec3> basis, std::span<const ArcKey> keys, std::span<const float> weights,
                   std::span<glm::vec3> out, unsigned threads) {
  const std::size_t frames = keys.empty() ? (basis.empty() ? 0 : out.size() / basis.size()) : weights.size() / keys.size();
  require_keys(basis, keys, weights.size(), frames);
  if (out.size() != frames * basis.size()) throw Error("the output has room for " + std::to_string(out.size()) + " positions, not frames x vertices = " + std::to_string(frames * basis.size()));
  bake_frames(basis, keys, weights, frames, out.data(), threads);
}

void write_circular_pc2(const std::filesystem::path& path, std::span<const glm::vec3> basis,
                        std::span<const ArcKey> keys, std::span<const float> weights, float start_frame,
                        float sample_rate, unsigned threads) {
  static_assert(std::endian::native == std::endian::little, "PC2 is little-endian");
  const std::size_t frames = keys.empty() ? 0 : weights.size() / keys.size();
  require_keys(basis, keys, weights.size(), frames);
  // Written as rovis::write_file writes: an unpredictable temporary, never through a placed link.
  write_file(path, [&](int descriptor) {
    const auto put = [&](const void* data, std::size_t size) { write_all(descriptor, data, size, path); };
    char header[32] = "POINTCACHE2";
    const std::int32_t version = 1, points = static_cast<std::int32_t>(basis.size()), samples = static_cast<std::int32_t>(frames);
    std::memcpy(header + 12, &version, 4);
    std::memcpy(header + 16, &points, 4);
    std::memcpy(header + 20, &start_frame, 4);
    std::memcpy(header + 24, &sample_rate, 4);
    std::memcpy(header + 28, &samples, 4);
    put(header, sizeof header);
    // Blocks of frames: baked in parallel, written in order, memory bounded by the block.
    const std::size_t block = std::max<std::size_t>(1, (64u << 20) / std::max<std::size_t>(1, basis.size() * sizeof(vec3)));
    std::vector<vec3> buffer;
    for (std::size_t first = 0; first < frames; first += block) {
      const std::size_t count = std::min(block, frames - first);
      buffer.resize(count * basis.size());
      bake_frames(basis, keys, weights.subspan(first * keys.size(), count * keys.size()), count, buffer.data(), threads);
      put(buffer.data(), buffer.size() * sizeof(vec3));
    }
  });
}

}  // namespace rovis
