#include <gtest/gtest.h>

#include <glm/vector_relational.hpp>
#include <glm/ext/vector_relational.hpp>

#include "rovis/core/error.hpp"
#include "rovis/deform/blendshape.hpp"

namespace rovis {
namespace {

bool near(const glm::vec3& a, const glm::vec3& b) { return glm::all(glm::equal(a, b, 1e-6f)); }

TEST(BlendShapes, AddsWeightedDeltasToTheBasis) {
  const std::vector<glm::vec3> basis{{0, 0, 0}, {1, 0, 0}};
  const std::vector<std::vector<glm::vec3>> targets{{{0, 1, 0}, {1, 1, 0}},   // moves both up
                                                    {{0, 0, 2}, {1, 0, 0}}};  // moves the first forward
  const std::vector<float> weights{0.5f, 0.25f};
  const auto result = blend_shapes(basis, targets, weights);
  ASSERT_EQ(result.size(), 2u);
  EXPECT_TRUE(near(result[0], {0, 0.5f, 0.5f}));
  EXPECT_TRUE(near(result[1], {1, 0.5f, 0}));
}

TEST(BlendShapes, ZeroWeightsGiveTheBasis) {
  const std::vector<glm::vec3> basis{{1, 2, 3}};
  const std::vector<std::vector<glm::vec3>> targets{{{9, 9, 9}}};
  const std::vector<float> weights{0.0f};
  EXPECT_TRUE(near(blend_shapes(basis, targets, weights)[0], {1, 2, 3}));
}

TEST(BlendShapes, MismatchedSizesAreErrors) {
  const std::vector<glm::vec3> basis{{0, 0, 0}, {1, 0, 0}};
  const std::vector<std::vector<glm::vec3>> short_target{{{0, 1, 0}}};
  const std::vector<float> one{1.0f}, two{1.0f, 1.0f};
  EXPECT_THROW(blend_shapes(basis, short_target, one), Error);
  EXPECT_THROW(blend_shapes(basis, short_target, two), Error);
}

}  // namespace
}  // namespace rovis
