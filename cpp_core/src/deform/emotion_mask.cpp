#include "rovis/deform/emotion_mask.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "rovis/core/error.hpp"

namespace rovis {
namespace {

// Each vertex's neighbours along face edges, as compressed rows.
struct Adjacency {
  std::vector<std::uint32_t> offsets, neighbours;
  std::span<const std::uint32_t> of(std::uint32_t v) const {
    return {neighbours.data() + offsets[v], neighbours.data() + offsets[v + 1]};
  }
};

Adjacency adjacency(std::size_t vertex_count, std::span<const std::uint32_t> sizes, std::span<const std::uint32_t> corners) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::size_t at = 0;
  for (std::uint32_t n : sizes) {
    if (at + n > corners.size()) throw Error("emotion_mask: the faces use more corners than given");
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t a = corners[at + k], b = corners[at + (k + 1) % n];
      if (a >= vertex_count || b >= vertex_count) throw Error("emotion_mask: a face corner is not a vertex");
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
    at += n;
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Adjacency adj;
  adj.offsets.assign(vertex_count + 1, 0);
  for (const auto& e : edges) ++adj.offsets[e.first + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) adj.offsets[v + 1] += adj.offsets[v];
  adj.neighbours.reserve(edges.size());
  for (const auto& e : edges) adj.neighbours.push_back(e.second);
  return adj;
}

}  // namespace

std::vector<float> emotion_mask(std::span<const glm::vec3> positions, std::span<const glm::vec3> target,
                                std::span<const std::uint32_t> face_sizes, std::span<const std::uint32_t> face_vertices,
                                std::span<const float> seed, const EmotionMaskSettings& settings) {
  const std::size_t n = positions.size();
  if (target.size() != n || seed.size() != n)
    throw Error("emotion_mask: " + std::to_string(n) + " vertices but " + std::to_string(target.size()) + " target positions and " +
                std::to_string(seed.size()) + " seed weights");
  if (settings.falloff_rings < 0) throw Error("emotion_mask: falloff_rings must not be negative");
  const Adjacency adj = adjacency(n, face_sizes, face_vertices);
  std::vector<float> moved(n);
  float largest = 0.0f;
  for (std::size_t v = 0; v < n; ++v) {
    moved[v] = glm::length(target[v] - positions[v]);
    if (seed[v] > 0.5f) largest = std::max(largest, moved[v]);
  }
  // Grow: a flood from the selection through the vertices the emotion moves a lot.
  const float threshold = settings.grow_threshold * largest;
  std::vector<bool> inside(n, false);
  std::vector<std::uint32_t> frontier;
  for (std::uint32_t v = 0; v < n; ++v)
    if (seed[v] > 0.5f) inside[v] = true, frontier.push_back(v);
  while (!frontier.empty()) {
    const std::uint32_t v = frontier.back();
    frontier.pop_back();
    for (std::uint32_t w : adj.of(v))
      if (!inside[w] && moved[w] >= threshold && threshold > 0.0f) inside[w] = true, frontier.push_back(w);
  }
  // Fade: rings of neighbours outside the region, by breadth-first distance.
  constexpr int kFar = std::numeric_limits<int>::max();
  std::vector<int> ring(n, kFar);
  std::vector<std::uint32_t> level;
  for (std::uint32_t v = 0; v < n; ++v)
    if (inside[v]) ring[v] = 0, level.push_back(v);
  for (int r = 1; r <= settings.falloff_rings && !level.empty(); ++r) {
    std::vector<std::uint32_t> next;
    for (std::uint32_t v : level)
      for (std::uint32_t w : adj.of(v))
        if (ring[w] == kFar) ring[w] = r, next.push_back(w);
    level = std::move(next);
  }
  std::vector<float> weights(n, 0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    if (ring[v] == kFar) continue;
    const float t = 1.0f - static_cast<float>(ring[v]) / static_cast<float>(settings.falloff_rings + 1);
    weights[v] = t * t * (3.0f - 2.0f * t);  // smooth: 1 inside, easing to 0 past the last ring
  }
  return weights;
}

}  // namespace rovis
