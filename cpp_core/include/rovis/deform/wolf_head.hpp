#pragma once
// Stage "deform": a non-human example built by code, a wolf-like head with a long jaw, driven by
// the same articulation table as the bundled human head (articulation_table()). Its jaw opens by
// a large rigid turn, so linear blending of its keys visibly shortens the arc that circular
// interpolation keeps (the paper's section 5). See docs/head.md, "The wolf head".
#include <vector>

#include <glm/vec3.hpp>

#include "rovis/deform/mesh.hpp"

namespace rovis {

struct WolfSettings {
  int level = 1;  // resolution: 0 coarse, 1 the default, 2 fine
};

// articulation.tsv's jaw = 1 turns the wolf's lower jaw by this much about the hinge axis.
inline constexpr float kWolfJawDegrees = 40.0f;

// The jaw's hinge axis: the line through both hinges, `origin` on the midline, `axis` the unit
// direction (+X). Opening turns the jaw right-handed about +X, so the tip (at -Y) goes down.
struct WolfHinge {
  glm::vec3 origin;
  glm::vec3 axis;
};
WolfHinge wolf_hinge();

struct WolfHead {
  // "wolf" (one closed skin surface: skull, muzzle, lips rolling into the mouth cavity, nose pad,
  // plus one closed island per ear), "teeth" (both jaws) and "tongue". Keys are the viseme
  // channels of articulation_table(); teeth and tongue have only the keys that move them.
  std::vector<MeshPart> parts;
  // Per part, one weight per vertex: how much of the jaw's turn it follows (1 the rigid lower jaw,
  // lower teeth and tongue; 0 the skull). The "jaw" vertex group lists the vertices above 0.
  std::vector<std::vector<float>> jaw_weights;
};

// Deterministic; metres, Z up, the muzzle along -Y, the wolf's left at +X. Throws rovis::Error
// for a bad level.
WolfHead build_wolf(const WolfSettings& settings = {});
std::vector<MeshPart> build_wolf_head(const WolfSettings& settings = {});  // build_wolf(...).parts

}  // namespace rovis
