#pragma once
// Stage "deform": masks that keep an emotion's shape key off the mouth, after the automatic
// masked morphing of the paper's reference [19]. Start from a selection of the upper face, grow
// it across the mesh where the emotion moves the surface most, then fade it out smoothly over
// a few rings of neighbours. Set as the key's vertex group, the mask lets speech and emotion
// blend without the emotion pulling the lips.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace rovis {

struct EmotionMaskSettings {
  float grow_threshold = 0.25f;  // grow into neighbours that move at least this share of the selection's largest move
  int falloff_rings = 3;         // rings of neighbours over which the mask fades from 1 to 0
};

// `positions` the basis, `target` the emotion's shape (same length), faces as (sizes, corners),
// `seed` a weight per vertex (> 0.5: selected). Returns a weight in [0, 1] per vertex. Throws
// rovis::Error for mismatched sizes or a corner out of range.
std::vector<float> emotion_mask(std::span<const glm::vec3> positions, std::span<const glm::vec3> target,
                                std::span<const std::uint32_t> face_sizes, std::span<const std::uint32_t> face_vertices,
                                std::span<const float> seed, const EmotionMaskSettings& settings = {});

}  // namespace rovis
