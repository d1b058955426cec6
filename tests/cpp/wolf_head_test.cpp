// The wolf head (docs/head.md, "The wolf head"): its parts, keys and weights, and that its jaw
// keys are exact turns about the hinge, which circular interpolation relies on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include <glm/geometric.hpp>

#include "rovis/coarticulation/inventory.hpp"
#include "rovis/core/error.hpp"
#include "rovis/deform/head.hpp"
#include "rovis/deform/wolf_head.hpp"

namespace rovis {
namespace {

const WolfHead& wolf() {
  static const WolfHead built = build_wolf();
  return built;
}
std::size_t part_index(const std::string& name) {
  for (std::size_t i = 0; i < wolf().parts.size(); ++i)
    if (wolf().parts[i].name == name) return i;
  throw std::runtime_error("no part " + name);
}
const MeshPart& part(const std::string& name) { return wolf().parts[part_index(name)]; }

std::uint32_t landmark(const MeshPart& p, const std::string& name) {
  const VertexGroup* g = p.find_group(name);
  if (!g || g->vertices.empty()) throw std::runtime_error("no landmark " + name);
  return g->vertices.front();
}
glm::vec3 at_key(const MeshPart& p, const std::string& key, std::uint32_t v) {
  const ShapeKey* k = p.find_key(key);
  if (!k) throw std::runtime_error("no key " + key);
  return k->positions[v];
}
float distance_to_hinge_axis(const glm::vec3& p) {
  const WolfHinge h = wolf_hinge();
  const glm::vec3 q = p - h.origin;
  return glm::length(q - glm::dot(q, h.axis) * h.axis);
}
// The turn about the hinge axis from a to b, in degrees (positive opens).
float turn_degrees(const glm::vec3& a, const glm::vec3& b) {
  const WolfHinge h = wolf_hinge();
  const glm::vec3 qa = a - h.origin, qb = b - h.origin;
  return std::atan2(glm::dot(h.axis, glm::cross(qa, qb)), glm::dot(qa, qb) - glm::dot(qa, h.axis) * glm::dot(qb, h.axis)) * 180.0f /
         std::numbers::pi_v<float>;
}
float jaw_of(const std::string& channel) {
  for (const auto& row : articulation_table())
    if (row.channel == channel) return static_cast<float>(row["jaw"]);
  throw std::runtime_error("no row " + channel);
}

TEST(Wolf, HasAKeyForEveryVisemeChannelAndIsDeterministic) {
  std::vector<std::string> names;
  for (const auto& p : wolf().parts) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"wolf", "teeth", "tongue"}));
  std::size_t visemes = 0;
  for (const Channel& c : Inventory::romanian().channels()) {
    if (c.group != "viseme") continue;
    ++visemes;
    const ShapeKey* k = part("wolf").find_key(c.name);
    ASSERT_NE(k, nullptr) << c.name;
    EXPECT_EQ(k->positions.size(), part("wolf").positions.size()) << c.name;
  }
  EXPECT_EQ(visemes, 25u);
  // The lower teeth and the tongue ride on the jaw: only keys that open it move them.
  EXPECT_NE(part("teeth").find_key("viseme.a"), nullptr);
  EXPECT_NE(part("tongue").find_key("viseme.a"), nullptr);
  EXPECT_EQ(part("teeth").find_key("viseme.p_b_m"), nullptr);

  const WolfHead again = build_wolf();
  for (std::size_t i = 0; i < again.parts.size(); ++i) {
    EXPECT_EQ(again.parts[i].positions, wolf().parts[i].positions) << again.parts[i].name;
    EXPECT_EQ(again.parts[i].face_vertices, wolf().parts[i].face_vertices) << again.parts[i].name;
    ASSERT_EQ(again.parts[i].keys.size(), wolf().parts[i].keys.size());
    for (std::size_t k = 0; k < again.parts[i].keys.size(); ++k)
      EXPECT_EQ(again.parts[i].keys[k].positions, wolf().parts[i].keys[k].positions) << again.parts[i].keys[k].name;
  }
  EXPECT_EQ(build_wolf_head().size(), 3u);
}

TEST(Wolf, LevelsGrowAndLevelOneIsModerate) {
  auto vertices = [](const std::vector<MeshPart>& parts) {
    std::size_t n = 0;
    for (const auto& p : parts) n += p.positions.size();
    return n;
  };
  const std::size_t coarse = vertices(build_wolf_head({0})), normal = vertices(wolf().parts), fine = vertices(build_wolf_head({2}));
  EXPECT_LT(coarse, normal);
  EXPECT_LT(normal, fine);
  EXPECT_GE(normal, 5000u);
  EXPECT_LE(normal, 15000u);
  EXPECT_THROW(build_wolf_head({3}), Error);
  EXPECT_THROW(build_wolf_head({-1}), Error);
}

TEST(Wolf, EveryPartIsClosedAndFacesOutwards) {
  for (const MeshPart& p : wolf().parts) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    double volume = 0.0;
    for (std::size_t f = 0, c = 0; f < p.face_count(); c += p.face_sizes[f++]) {
      const std::uint32_t n = p.face_sizes[f];
      ASSERT_TRUE(n == 3 || n == 4) << p.name;
      for (std::uint32_t k = 0; k < n; ++k) ++directed[{p.face_vertices[c + k], p.face_vertices[c + (k + 1) % n]}];
      for (std::uint32_t k = 1; k + 1 < n; ++k)
        volume += static_cast<double>(glm::dot(p.positions[p.face_vertices[c]],
                                               glm::cross(p.positions[p.face_vertices[c + k]], p.positions[p.face_vertices[c + k + 1]])));
    }
    // Closed and consistently wound: every edge is used once each way.
    for (const auto& [edge, count] : directed) {
      ASSERT_EQ(count, 1) << p.name << " edge " << edge.first << "-" << edge.second << " repeats its direction";
      ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << p.name << " edge " << edge.first << "-" << edge.second << " is open";
    }
    EXPECT_GT(volume, 0.0) << p.name << " faces inwards";
    std::set<std::uint32_t> used(p.face_vertices.begin(), p.face_vertices.end());
    EXPECT_EQ(used.size(), p.positions.size()) << p.name << " has loose vertices";
  }
  for (const char* slot : {"fur", "lips", "nose", "eyes", "cavity", "gums"})
    EXPECT_NE(std::find(part("wolf").materials.begin(), part("wolf").materials.end(), slot), part("wolf").materials.end()) << slot;
}

TEST(Wolf, HasTheDocumentedSize) {
  glm::vec3 lo{1e9f}, hi{-1e9f};
  for (const auto& p : part("wolf").positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const MeshPart& w = part("wolf");
  const float muzzle = w.positions[landmark(w, "landmark.mouth_corner.L")].y - w.positions[landmark(w, "landmark.nose")].y;
  EXPECT_GT(muzzle, 0.17f) << "a long snout";
  EXPECT_LT(muzzle, 0.23f);
  EXPECT_LT(lo.y, -0.25f) << "the muzzle points -Y";
  EXPECT_GT(hi.z, 0.14f) << "ears up";
  EXPECT_NEAR(lo.x, -hi.x, 1e-4f) << "symmetric";
}

TEST(Wolf, VisemeAOpensTheJawByAnExactTurnAboutTheHinge) {
  const MeshPart& w = part("wolf");
  const WolfHinge h = wolf_hinge();
  EXPECT_FLOAT_EQ(glm::length(h.axis), 1.0f);
  EXPECT_FLOAT_EQ(std::abs(h.axis.x), 1.0f) << "the line through both hinges runs along X";
  const VertexGroup* hinge = w.find_group("landmark.hinge");
  ASSERT_NE(hinge, nullptr);
  ASSERT_EQ(hinge->vertices.size(), 2u);
  for (std::uint32_t v : hinge->vertices) EXPECT_LT(distance_to_hinge_axis(w.positions[v]), 1e-6f) << "a hinge landmark is on the axis";

  const float degrees = jaw_of("viseme.a") * kWolfJawDegrees;
  ASSERT_GT(degrees, 20.0f);
  const std::uint32_t tip = landmark(w, "landmark.jaw_tip");
  const glm::vec3 rest = w.positions[tip], open = at_key(w, "viseme.a", tip);
  EXPECT_NEAR(turn_degrees(rest, open), degrees, 1e-3f);
  EXPECT_NEAR(distance_to_hinge_axis(open) / distance_to_hinge_axis(rest), 1.0f, 1e-5f);
  EXPECT_NEAR(open.x, rest.x, 1e-7f);
  EXPECT_LT(open.z, rest.z - 0.08f) << "the jaw tip drops";
  EXPECT_GT(distance_to_hinge_axis(rest), 0.2f) << "a long jaw";

  // Every key turns the tip by its own jaw value, and the lower teeth with it.
  const MeshPart& teeth = part("teeth");
  const std::vector<float>& tooth_weight = wolf().jaw_weights[part_index("teeth")];
  for (const auto& row : articulation_table()) {
    if (!row.channel.starts_with("viseme.")) continue;
    EXPECT_NEAR(turn_degrees(rest, at_key(w, row.channel, tip)), static_cast<float>(row["jaw"]) * kWolfJawDegrees, 1e-3f) << row.channel;
    const ShapeKey* k = teeth.find_key(row.channel);
    for (std::uint32_t v = 0; k && v < teeth.positions.size(); ++v) {
      if (tooth_weight[v] == 1.0f) {
        EXPECT_NEAR(turn_degrees(teeth.positions[v], k->positions[v]), static_cast<float>(row["jaw"]) * kWolfJawDegrees, 2e-3f);
      } else {
        ASSERT_EQ(k->positions[v], teeth.positions[v]) << row.channel << ": an upper tooth moved";
      }
    }
  }
  // The upper jaw stays: the nose, and the muzzle in front of the corners away from the lips.
  const std::uint32_t nose = landmark(w, "landmark.nose");
  EXPECT_EQ(at_key(w, "viseme.a", nose), w.positions[nose]);
  const ShapeKey* a = w.find_key("viseme.a");
  const glm::vec3 upper_lip = w.positions[landmark(w, "landmark.upper_lip")];
  const float corner_y = w.positions[landmark(w, "landmark.mouth_corner.L")].y;
  std::size_t still = 0;
  for (std::size_t v = 0; v < w.positions.size(); ++v)
    if (w.positions[v].z > upper_lip.z + 0.02f && w.positions[v].y < corner_y) {
      EXPECT_EQ(a->positions[v], w.positions[v]) << v;
      ++still;
    }
  EXPECT_GT(still, w.positions.size() / 20);
}

TEST(Wolf, LinearBlendingShortensTheJawArc) {
  // Why the example exists: half of viseme.a's key, blended linearly, pulls the jaw tip towards
  // the hinge (the chord's midpoint), where circular interpolation would keep its distance.
  const MeshPart& w = part("wolf");
  const std::uint32_t tip = landmark(w, "landmark.jaw_tip");
  const glm::vec3 rest = w.positions[tip], half = rest + 0.5f * (at_key(w, "viseme.a", tip) - rest);
  const float theta = jaw_of("viseme.a") * kWolfJawDegrees * std::numbers::pi_v<float> / 180.0f;
  EXPECT_NEAR(distance_to_hinge_axis(half) / distance_to_hinge_axis(rest), std::cos(0.5f * theta), 1e-4f);
  EXPECT_LT(distance_to_hinge_axis(half), 0.97f * distance_to_hinge_axis(rest));
}

TEST(Wolf, PBMKeepsTheMouthClosedAndTheLipsMeet) {
  const MeshPart& w = part("wolf");
  const std::uint32_t up = landmark(w, "landmark.upper_lip_contact"), down = landmark(w, "landmark.lower_lip_contact");
  const float rest_gap = w.positions[up].z - w.positions[down].z;
  const float pressed = at_key(w, "viseme.p_b_m", up).z - at_key(w, "viseme.p_b_m", down).z;
  EXPECT_GT(rest_gap, 0.0f);
  EXPECT_LT(std::abs(pressed), 0.0002f) << "the lips meet";
  const std::uint32_t tip = landmark(w, "landmark.jaw_tip");
  EXPECT_EQ(at_key(w, "viseme.p_b_m", tip), w.positions[tip]) << "the jaw stays closed";
  // Every viseme with the jaw open parts the lips more than at rest.
  for (const auto& row : articulation_table()) {
    if (!row.channel.starts_with("viseme.") || row["jaw"] <= 0.1) continue;
    EXPECT_GT(at_key(w, row.channel, up).z - at_key(w, row.channel, down).z, rest_gap + 0.005f) << row.channel;
  }
}

TEST(Wolf, LipsSpreadRoundAndProtrude) {
  const MeshPart& w = part("wolf");
  const std::uint32_t corner = landmark(w, "landmark.mouth_corner.L");
  const std::uint32_t upper = landmark(w, "landmark.upper_lip_contact");
  EXPECT_GT(at_key(w, "viseme.i", corner).y, w.positions[corner].y + 0.004f) << "i draws the corners back";
  EXPECT_LT(at_key(w, "viseme.u", corner).y, w.positions[corner].y - 0.004f) << "u pushes them forward";
  EXPECT_LT(at_key(w, "viseme.u", upper).y, w.positions[upper].y - 0.004f) << "u protrudes the lips";
  EXPECT_LT(at_key(w, "viseme.u", upper).y, at_key(w, "viseme.o", upper).y) << "u more than o";
  EXPECT_GT(at_key(w, "viseme.i", upper).z, at_key(w, "viseme.t_d", upper).z) << "i raises the upper lip";
}

TEST(Wolf, JawWeightsFollowTheLowerJaw) {
  ASSERT_EQ(wolf().jaw_weights.size(), wolf().parts.size());
  for (std::size_t i = 0; i < wolf().parts.size(); ++i) {
    const MeshPart& p = wolf().parts[i];
    const std::vector<float>& weight = wolf().jaw_weights[i];
    ASSERT_EQ(weight.size(), p.positions.size()) << p.name;
    for (float x : weight) ASSERT_TRUE(x >= 0.0f && x <= 1.0f) << p.name;
    const VertexGroup* jaw = p.find_group("jaw");
    ASSERT_NE(jaw, nullptr) << p.name;
    std::vector<std::uint32_t> moving;
    for (std::uint32_t v = 0; v < weight.size(); ++v)
      if (weight[v] > 0.0f) moving.push_back(v);
    EXPECT_EQ(jaw->vertices, moving) << p.name << ": the jaw group lists the vertices that follow the jaw";
  }
  const MeshPart& w = part("wolf");
  const std::vector<float>& weight = wolf().jaw_weights[0];
  EXPECT_EQ(weight[landmark(w, "landmark.jaw_tip")], 1.0f);
  EXPECT_EQ(weight[landmark(w, "landmark.lower_lip")], 1.0f);
  EXPECT_EQ(weight[landmark(w, "landmark.upper_lip")], 0.0f);
  EXPECT_EQ(weight[landmark(w, "landmark.nose")], 0.0f);
  const float corner = weight[landmark(w, "landmark.mouth_corner.L")];
  EXPECT_GT(corner, 0.2f);
  EXPECT_LT(corner, 0.8f) << "the corners blend";
  for (float x : wolf().jaw_weights[part_index("tongue")]) EXPECT_EQ(x, 1.0f) << "the tongue rides on the jaw";
  std::size_t rigid = 0;
  for (float x : weight) rigid += x == 1.0f;
  EXPECT_GT(rigid, w.positions.size() / 10) << "a rigid lower jaw";
}

TEST(Wolf, HasNoNaN) {
  for (int level : {0, 1, 2})
    for (const MeshPart& p : level == 1 ? wolf().parts : build_wolf_head({level})) {
      for (const auto& v : p.positions) ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) << p.name;
      for (const ShapeKey& k : p.keys)
        for (const auto& v : k.positions) ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) << p.name << " " << k.name;
    }
}

}  // namespace
}  // namespace rovis
