#include "rovis/deform/blendshape.hpp"

#include <string>

#include "rovis/core/error.hpp"

namespace rovis {

std::vector<glm::vec3> blend_shapes(std::span<const glm::vec3> basis,
                                    std::span<const std::vector<glm::vec3>> targets,
                                    std::span<const float> weights) {
  if (targets.size() != weights.size())
    throw Error("blend_shapes: " + std::to_string(targets.size()) + " targets but " +
                std::to_string(weights.size()) + " weights");
  std::vector<glm::vec3> result(basis.begin(), basis.end());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (targets[i].size() != basis.size())
      throw Error("blend_shapes: target " + std::to_string(i) + " has " + std::to_string(targets[i].size()) +
                  " vertices, the basis has " + std::to_string(basis.size()));
    if (weights[i] == 0.0f) continue;
    for (std::size_t v = 0; v < basis.size(); ++v) result[v] += weights[i] * (targets[i][v] - basis[v]);
  }
  return result;
}

}  // namespace rovis
