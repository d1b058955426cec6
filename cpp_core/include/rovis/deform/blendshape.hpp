#pragma once
// Deform: the additive blend-shape sum of eq. 4, S(t) = S0 + sum_i w_i(t) (S_i - S0).
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace rovis {

// `targets[i]` holds shape S_i, with as many vertices as `basis`; `weights` has one weight per
// target. Throws rovis::Error when the sizes disagree.
std::vector<glm::vec3> blend_shapes(std::span<const glm::vec3> basis,
                                    std::span<const std::vector<glm::vec3>> targets,
                                    std::span<const float> weights);

}  // namespace rovis
