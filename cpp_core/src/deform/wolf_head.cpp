// The wolf head, the non-human example of docs/head.md. The skin is a grid of rings along the
// muzzle's axis (a line at the height of the mouth): poles at the front of the lips and at the
// back of the head, each ring cast from the axis onto a smooth union of ellipsoids. The mouth is
// a slit along the two side columns of that grid, from the front pole back to the corners: the
// upper half of every ring in front of the corners is the upper jaw, the lower half the lower
// jaw, so the lower jaw can turn away without a seam. From the slit the lips roll inwards and go
// on as the mouth cavity to a pole in the throat, so the skin is one closed surface.
// Keys: the jaw column of articulation.tsv is an exact rigid turn about the hinge axis, blended
// only where the jaw's weight falls off (corners, cheeks, throat); the lip columns move the lips
// in the jaw's frame before it turns.
#include "rovis/deform/wolf_head.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "head_anatomy.hpp"
#include "rovis/core/error.hpp"
#include "rovis/deform/head.hpp"

namespace rovis {
namespace {

using glm::vec3;
using head::smoothstep;
constexpr float kPi = std::numbers::pi_v<float>;

constexpr float kMouthZ = -0.035f;      // the mouth plane: where the lips meet; the hinge's height too
constexpr float kCornerY = -0.07f;      // the mouth corners, under the eyes
constexpr float kHingeY = -0.01f;       // the jaw hinge, below the ears
constexpr float kBorderGap = 0.0015f;   // each lip's outer edge off the mouth plane at the front, at rest
constexpr float kContactGap = 0.001f;   // the lips' contact lines apart at rest; press closes it
constexpr vec3 kAxisFront{0.0f, -0.215f, kMouthZ}, kAxisBack{0.0f, 0.03f, kMouthZ};
constexpr vec3 kThroat{0.0f, -0.035f, kMouthZ - 0.012f};
constexpr vec3 kNose{0.0f, -0.252f, -0.006f};
constexpr vec3 kEye{0.042f, -0.062f, 0.045f};  // the left eye; the right mirrors it

// Zero on the ellipsoid, negative inside, about the distance near the surface. Below the centre
// it uses `below` as its vertical radius, so a muzzle can be deeper above the mouth than under it.
float ellipsoid(const vec3& p, const vec3& centre, const vec3& radii, float below = 0.0f) {
  vec3 r = radii;
  if (below > 0.0f && p.z < centre.z) r.z = below;
  return (glm::length((p - centre) / r) - 1.0f) * std::min({r.x, r.y, r.z});
}
// A smooth union (log-sum-exp): the join is rounded over about `k`.
float blend(float a, float b, float k) { return std::min(a, b) - k * std::log1p(std::exp(-std::abs(a - b) / k)); }

float wolf_solid(const vec3& p) {
  const vec3 m{std::abs(p.x), p.y, p.z};
  float d = ellipsoid(p, {0.0f, 0.025f, 0.03f}, {0.062f, 0.075f, 0.06f});                               // cranium
  d = blend(d, ellipsoid(p, {0.0f, -0.045f, 0.05f}, {0.045f, 0.045f, 0.03f}), 0.01f);                  // forehead, stop
  d = blend(d, ellipsoid(m, {0.034f, -0.035f, 0.008f}, {0.036f, 0.05f, 0.034f}), 0.01f);               // cheekbones
  d = blend(d, ellipsoid(p, {0.0f, -0.012f, -0.035f}, {0.058f, 0.06f, 0.042f}), 0.012f);               // jaw muscles
  d = blend(d, ellipsoid(p, {0.0f, 0.05f, -0.05f}, {0.046f, 0.055f, 0.05f}), 0.015f);                   // neck
  d = blend(d, ellipsoid(p, {0.0f, -0.1f, -0.03f}, {0.042f, 0.062f, 0.058f}, 0.04f), 0.012f);          // muzzle
  d = blend(d, ellipsoid(p, {0.0f, -0.165f, -0.03f}, {0.032f, 0.062f, 0.042f}, 0.031f), 0.01f);
  d = blend(d, ellipsoid(p, {0.0f, -0.218f, -0.03f}, {0.025f, 0.038f, 0.031f}, 0.025f), 0.008f);
  d = blend(d, ellipsoid(p, {0.0f, -0.223f, -0.05f}, {0.02f, 0.024f, 0.014f}), 0.006f);                // chin
  return blend(d, ellipsoid(p, kNose, {0.016f, 0.015f, 0.013f}), 0.005f);                              // nose pad
}

// Where a ray from inside the head first leaves it.
vec3 skin_along(const vec3& origin, const vec3& direction) {
  if (wolf_solid(origin) >= 0.0f) throw Error("wolf: a ray starts outside the head");
  constexpr float kStep = 0.002f;
  for (int s = 1; s <= 200; ++s) {
    float outside = static_cast<float>(s) * kStep;
    if (wolf_solid(origin + outside * direction) < 0.0f) continue;
    float inside = outside - kStep;
    for (int i = 0; i < 28; ++i) {
      const float mid = 0.5f * (inside + outside);
      (wolf_solid(origin + mid * direction) < 0.0f ? inside : outside) = mid;
    }
    return origin + outside * direction;
  }
  throw Error("wolf: a ray found no skin");
}

vec3 turn_about_hinge(const vec3& p, float angle) {
  const WolfHinge h = wolf_hinge();
  const vec3 q = p - h.origin;
  const float c = std::cos(angle), s = std::sin(angle);
  return h.origin + vec3{q.x, c * q.y - s * q.z, s * q.y + c * q.z};
}

enum class Kind : std::uint8_t { Skin, Lip, Cavity, Ear, UpperTooth, LowerTooth, Tongue };

// What a vertex is, for its jaw weight and the lip fields.
struct Role {
  Kind kind = Kind::Skin;
  int side = 0;         // +1 the upper jaw's half, -1 the lower's, 0 on the line between (corners, behind them)
  int ring = 0;         // Lip: 0 the outer edge (on the skin), 1 the contact line, 2 inside, 3 the gum
  float depth = 0.0f;   // Cavity: 0 at the gum, 1 at the throat
  int loop = -1;        // Skin near the mouth, Lip, Cavity: the nearest point of the mouth's edge
  float share = 0.0f;   // how much the lip fields move it: 1 on the lips, 0 away from the mouth
};

struct Part {
  MeshPart mesh;
  std::vector<Role> roles;
  std::uint32_t add(const vec3& p, const Role& role) {
    roles.push_back(role);
    return mesh.add_vertex(p);
  }
  void landmark(const char* name, std::uint32_t v) { mesh.group(name).vertices.push_back(v); }
};

// A point of the mouth's edge: the slit's vertex on one jaw, with where it sits along the mouth.
struct EdgePoint {
  std::uint32_t vertex;
  int side;
  vec3 inward;   // horizontal, into the mouth
  float gap;     // its lip's outer edge off the mouth plane
  float front;   // 0 at the corner, 1 at the front midline
};

// Faces from `first` on face outwards: a closed surface's signed volume is positive.
void orient_outwards(MeshPart& m, std::size_t first) {
  std::size_t start = 0;
  for (std::size_t f = 0; f < first; ++f) start += m.face_sizes[f];
  double volume = 0.0;
  for (std::size_t f = first, c = start; f < m.face_count(); c += m.face_sizes[f++])
    for (std::uint32_t k = 1; k + 1 < m.face_sizes[f]; ++k)
      volume += static_cast<double>(glm::dot(m.positions[m.face_vertices[c]],
                                             glm::cross(m.positions[m.face_vertices[c + k]], m.positions[m.face_vertices[c + k + 1]])));
  if (volume > 0.0) return;
  for (std::size_t f = first, c = start; f < m.face_count(); c += m.face_sizes[f++])
    std::reverse(m.face_vertices.begin() + static_cast<std::ptrdiff_t>(c),
                 m.face_vertices.begin() + static_cast<std::ptrdiff_t>(c + m.face_sizes[f]));
}

struct Resolution {
  std::uint32_t columns, cap, front, middle, back, back_cap, cavity, ear_rings, ear_columns, tongue_rings, tongue_columns;
};
Resolution resolution(int level) {
  switch (level) {
    case 0: return {40, 6, 12, 5, 3, 6, 4, 5, 8, 10, 8};
    case 1: return {80, 12, 24, 10, 6, 12, 8, 8, 16, 18, 12};
    case 2: return {128, 20, 40, 16, 10, 20, 12, 12, 24, 28, 16};
    default: throw Error("wolf: level must be 0, 1 or 2, not " + std::to_string(level));
  }
}

// ---- the skin: skull, muzzle and jaws, lips and cavity in one surface ------------------------

enum class RingShape : std::uint8_t { FrontCap, Cylinder, BackCap };
struct Ring {
  RingShape shape;
  vec3 origin;    // on the axis
  float angle;    // caps: from the axis's end direction (0 the pole)
  float gap;      // the lips' outer edges off the mouth plane (0 at and behind the corners)
  vec3 direction(float c, float s) const {
    const float sa = std::sin(angle), ca = std::cos(angle);
    switch (shape) {
      case RingShape::FrontCap: return {sa * c, -ca, sa * s};
      case RingShape::BackCap: return {sa * c, ca, sa * s};
      default: return {c, 0.0f, s};
    }
  }
};

std::vector<Ring> skin_rings(const Resolution& r) {
  std::vector<Ring> rings;
  for (std::uint32_t i = 0; i <= r.cap; ++i)
    rings.push_back({RingShape::FrontCap, kAxisFront, 0.5f * kPi * static_cast<float>(i) / static_cast<float>(r.cap), kBorderGap});
  auto segment = [&](float y0, float y1, std::uint32_t count) {
    for (std::uint32_t k = 1; k <= count; ++k) {
      const float t = static_cast<float>(k) / static_cast<float>(count), y = (1.0f - t) * y0 + t * y1;  // exact at y1
      rings.push_back({RingShape::Cylinder, {0.0f, y, kMouthZ}, 0.0f, kBorderGap * (1.0f - smoothstep(kCornerY - 0.03f, kCornerY, y))});
    }
  };
  segment(kAxisFront.y, kCornerY, r.front);
  segment(kCornerY, kHingeY, r.middle);
  segment(kHingeY, kAxisBack.y, r.back);
  for (std::uint32_t i = r.back_cap; i-- > 0;)
    rings.push_back({RingShape::BackCap, kAxisBack, 0.5f * kPi * static_cast<float>(i) / static_cast<float>(r.back_cap), 0.0f});
  return rings;
}

// Column angles about the axis: 0 the left side of the mouth, pi/2 the top, pi the right side.
// Denser near the mouth, where the lips need it; exact on the four axes.
std::pair<float, float> column_cos_sin(std::uint32_t j, std::uint32_t n) {
  if (j == 0) return {1.0f, 0.0f};
  if (j == n / 4) return {0.0f, 1.0f};
  if (j == n / 2) return {-1.0f, 0.0f};
  if (j == 3 * n / 4) return {0.0f, -1.0f};
  const float t = static_cast<float>(j % (n / 2)) / static_cast<float>(n / 2);
  const float psi = kPi * (t - 0.3f / kPi * std::sin(2.0f * kPi * t)) + (j >= n / 2 ? kPi : 0.0f);
  return {std::cos(psi), std::sin(psi)};
}

struct Skin {
  std::vector<EdgePoint> edge;  // the mouth's edge, once around: left corner, upper jaw, right corner, lower jaw
  std::uint32_t jaw_tip = 0, nose = 0, hinge[2]{};
};

Skin build_skin(Part& part, const Resolution& res) {
  MeshPart& m = part.mesh;
  const std::uint32_t fur = m.material("fur"), lips = m.material("lips"), gums = m.material("gums"), cavity = m.material("cavity");
  const std::vector<Ring> rings = skin_rings(res);
  const std::uint32_t n = res.columns, last = static_cast<std::uint32_t>(rings.size() - 1);
  const std::uint32_t corner = res.cap + res.front, hinge = corner + res.middle;

  // ids[ring * n + column][half]: half 0 the upper jaw's copy, 1 the lower's (the same vertex
  // except on the slit, the columns 0 and n/2 in front of the corners).
  std::vector<std::array<std::uint32_t, 2>> ids(rings.size() * n);
  auto id = [&](std::uint32_t ring, std::uint32_t column, int half) { return ids[ring * n + column % n][static_cast<std::size_t>(half)]; };
  for (std::uint32_t i = 0; i <= last; ++i) {
    const Ring& ring = rings[i];
    auto cast_half = [&](int half, const vec3& direction) {
      const int side = half == 0 ? 1 : -1;
      return part.add(skin_along(ring.origin + vec3{0.0f, 0.0f, static_cast<float>(side) * ring.gap}, direction), {Kind::Skin, side});
    };
    if (i == 0 || i == last) {  // a pole: the front splits into the two lips' midpoints
      const std::uint32_t up = cast_half(0, ring.direction(0.0f, 0.0f));
      const std::uint32_t down = i == 0 ? cast_half(1, ring.direction(0.0f, 0.0f)) : up;
      if (i == last) part.roles[up].side = 0;
      for (std::uint32_t j = 0; j < n; ++j) ids[i * n + j] = {up, down};
      continue;
    }
    for (std::uint32_t j = 0; j < n; ++j) {
      const auto [c, s] = column_cos_sin(j, n);
      const vec3 direction = ring.direction(c, s);
      const bool on_line = j == 0 || j == n / 2;
      if (on_line && i < corner) {
        ids[i * n + j] = {cast_half(0, direction), cast_half(1, direction)};
      } else {
        const std::uint32_t v = cast_half(j < n / 2 ? 0 : 1, direction);
        if (on_line) part.roles[v].side = 0;
        ids[i * n + j] = {v, v};
      }
    }
  }
  const vec3 eye_spot = skin_along({0.0f, kEye.y, kMouthZ}, glm::normalize(vec3{kEye.x, 0.0f, kEye.z - kMouthZ}));
  auto skin_material = [&](std::initializer_list<std::uint32_t> corners) {
    vec3 centre{0.0f};
    for (std::uint32_t v : corners) centre += m.positions[v];
    centre /= static_cast<float>(corners.size());
    if (glm::length((centre - kNose) / vec3{0.017f, 0.016f, 0.014f}) < 1.08f && centre.z > kMouthZ + 0.012f) return m.material("nose");
    if (glm::length(vec3{std::abs(centre.x), centre.y, centre.z} - eye_spot) < 0.011f) return m.material("eyes");
    return fur;
  };
  for (std::uint32_t i = 0; i < last; ++i)
    for (std::uint32_t j = 0; j < n; ++j) {
      const int half = j < n / 2 ? 0 : 1;
      const std::uint32_t a = id(i, j, half), b = id(i, j + 1, half), c = id(i + 1, j + 1, half), d = id(i + 1, j, half);
      if (i == 0) m.add_face({a, c, d}, skin_material({a, c, d}));
      else if (i + 1 == last) m.add_face({a, b, c}, skin_material({a, b, c}));
      else m.add_face({a, b, c, d}, skin_material({a, b, c, d}));
    }

  // The mouth's edge, once around.
  Skin skin;
  const float front_y = m.positions[id(0, 0, 0)].y;
  auto edge_point = [&](std::uint32_t ring, std::uint32_t column, int half, int side) {
    const auto [c, s] = column_cos_sin(column, n);
    vec3 in = -rings[ring].direction(c, s);
    in.z = 0.0f;
    const std::uint32_t v = id(ring, column, half);
    const float front = std::clamp((kCornerY - m.positions[v].y) / (kCornerY - front_y), 0.0f, 1.0f);
    skin.edge.push_back({v, side, glm::normalize(in), rings[ring].gap, front});
  };
  edge_point(corner, 0, 0, 0);
  for (std::uint32_t i = corner; i-- > 1;) edge_point(i, 0, 0, 1);
  edge_point(0, n / 4, 0, 1);
  for (std::uint32_t i = 1; i < corner; ++i) edge_point(i, n / 2, 0, 1);
  edge_point(corner, n / 2, 0, 0);
  for (std::uint32_t i = corner; i-- > 1;) edge_point(i, n / 2, 1, -1);
  edge_point(0, 3 * n / 4, 1, -1);
  for (std::uint32_t i = 1; i < corner; ++i) edge_point(i, 0, 1, -1);

  // Lips and cavity: rings of the edge's size, from the skin's edge inwards to the throat.
  const std::size_t k_count = skin.edge.size();
  std::vector<std::vector<std::uint32_t>> inner(1);
  for (const EdgePoint& e : skin.edge) inner[0].push_back(e.vertex);
  for (std::size_t k = 0; k < k_count; ++k) {
    const EdgePoint& e = skin.edge[k];
    part.roles[e.vertex] = {Kind::Skin, e.side, 0, 0.0f, static_cast<int>(k), 1.0f};
  }
  auto lift = [&](std::size_t k) {  // the lips' and cavity's vertical offset, closing smoothly at the corners
    const float s = std::sin(2.0f * kPi * static_cast<float>(k) / static_cast<float>(k_count));
    return std::copysign(std::pow(std::abs(s), 0.4f), s);
  };
  auto add_ring = [&](auto&& place, auto&& role) {
    std::vector<std::uint32_t> ring;
    for (std::size_t k = 0; k < k_count; ++k) ring.push_back(part.add(place(k), role(k)));
    inner.push_back(std::move(ring));
  };
  auto base = [&](std::size_t k) { return vec3{m.positions[skin.edge[k].vertex].x, m.positions[skin.edge[k].vertex].y, kMouthZ}; };
  // Contact line, inner lip, gum: how far in, how far off the mouth plane, how much the lips' fields move them.
  constexpr float kInward[] = {0.0025f, 0.0055f, 0.008f}, kLift[] = {0.0f, 0.004f, 0.008f}, kLipShare[] = {1.0f, 0.8f, 0.3f};
  for (int l = 1; l <= 3; ++l)
    add_ring(
        [&](std::size_t k) {
          const EdgePoint& e = skin.edge[k];
          const float up = l == 1 ? static_cast<float>(e.side) * 0.5f * kContactGap * e.gap / kBorderGap : kLift[l - 1] * lift(k);
          return base(k) + kInward[l - 1] * e.inward + vec3{0.0f, 0.0f, up};
        },
        [&](std::size_t k) { return Role{Kind::Lip, skin.edge[k].side, l, 0.0f, static_cast<int>(k), kLipShare[l - 1]}; });
  const std::vector<std::uint32_t> gum_ring = inner.back();
  for (std::uint32_t c = 1; c <= res.cavity; ++c) {
    const float s = static_cast<float>(c) / static_cast<float>(res.cavity + 1);
    add_ring(
        [&](std::size_t k) {
          return kThroat + (1.0f - s) * (m.positions[gum_ring[k]] - kThroat) + vec3{0.0f, 0.0f, 0.014f * std::sin(kPi * s) * lift(k)};
        },
        [&](std::size_t k) { return Role{Kind::Cavity, skin.edge[k].side, 0, s, static_cast<int>(k), 0.3f * (1.0f - smoothstep(0.0f, 0.35f, s))}; });
  }
  const std::uint32_t throat = part.add(kThroat, {Kind::Cavity, 0, 0, 1.0f});

  // Each strip runs against the skin's own direction along the edge, so the surface stays consistent.
  bool skin_runs_forward = false;
  for (std::size_t f = 0, c = 0; f < m.face_count(); c += m.face_sizes[f++])
    for (std::uint32_t q = 0; q < m.face_sizes[f]; ++q)
      if (m.face_vertices[c + q] == inner[0][0] && m.face_vertices[c + (q + 1) % m.face_sizes[f]] == inner[0][1]) skin_runs_forward = true;
  for (std::size_t r = 0; r < inner.size(); ++r) {
    const std::uint32_t material = r < 2 ? lips : r == 2 ? gums : cavity;
    for (std::size_t k = 0; k < k_count; ++k) {
      const std::uint32_t a0 = inner[r][k], a1 = inner[r][(k + 1) % k_count];
      if (r + 1 == inner.size()) {
        if (skin_runs_forward) m.add_face({a1, a0, throat}, cavity);
        else m.add_face({a0, a1, throat}, cavity);
        continue;
      }
      const std::uint32_t b0 = inner[r + 1][k], b1 = inner[r + 1][(k + 1) % k_count];
      if (skin_runs_forward) m.add_face({a1, a0, b0, b1}, material);
      else m.add_face({a0, a1, b1, b0}, material);
    }
  }
  orient_outwards(m, 0);

  // Skin near the mouth takes the lip fields from its nearest edge point on its own jaw.
  for (std::uint32_t v = 0; v < m.positions.size(); ++v) {
    Role& role = part.roles[v];
    if (role.kind != Kind::Skin || role.loop >= 0) continue;
    float nearest = 1e9f;
    for (std::size_t k = 0; k < k_count; ++k) {
      if (role.side != 0 && skin.edge[k].side == -role.side) continue;
      const float d = glm::length(m.positions[v] - m.positions[skin.edge[k].vertex]);
      if (d < nearest) nearest = d, role.loop = static_cast<int>(k);
    }
    role.share = 1.0f - smoothstep(0.002f, 0.016f, nearest);
    if (role.share <= 0.0f) role.loop = -1;
  }
  // Landmarks: the front of the lower jaw beyond the lips' reach, the nose's tip, the hinges.
  skin.jaw_tip = id(1, 3 * n / 4, 1);
  for (std::uint32_t i = 1; i < corner; ++i) {
    const std::uint32_t v = id(i, 3 * n / 4, 1);
    if (part.roles[v].share == 0.0f && (part.roles[skin.jaw_tip].share > 0.0f || m.positions[v].y < m.positions[skin.jaw_tip].y)) skin.jaw_tip = v;
  }
  skin.nose = id(1, n / 4, 0);
  for (std::uint32_t i = 1; i < corner; ++i)
    if (m.positions[id(i, n / 4, 0)].y < m.positions[skin.nose].y) skin.nose = id(i, n / 4, 0);
  skin.hinge[0] = id(hinge, 0, 0);
  skin.hinge[1] = id(hinge, n / 2, 0);
  return skin;
}

// An ear: a flattened cone from inside the skull up and out, cupped at the front; one closed island.
void add_ear(Part& part, float side, const Resolution& res) {
  MeshPart& m = part.mesh;
  const std::uint32_t fur = m.material("fur"), inside = m.material("ear_inner");
  const vec3 root{side * 0.036f, 0.02f, 0.045f}, tip{side * 0.066f, 0.04f, 0.155f};
  const vec3 up = glm::normalize(tip - root);
  const vec3 front = glm::normalize(vec3{0.0f, -1.0f, 0.0f} - glm::dot(vec3{0.0f, -1.0f, 0.0f}, up) * up);
  const vec3 across = glm::cross(up, front);
  const std::size_t first_face = m.face_count();
  const std::uint32_t cols = res.ear_columns;
  const std::uint32_t bottom = part.add(root, {Kind::Ear});
  const std::uint32_t first = static_cast<std::uint32_t>(m.positions.size());
  for (std::uint32_t r = 0; r < res.ear_rings; ++r) {
    const float u = static_cast<float>(r) / static_cast<float>(res.ear_rings), taper = std::pow(1.0f - u, 0.8f);
    for (std::uint32_t c = 0; c < cols; ++c) {
      const float a = 2.0f * kPi * static_cast<float>(c) / static_cast<float>(cols), ca = std::cos(a), sa = std::sin(a);
      const float depth = sa > 0.0f ? 0.3f * sa : sa;  // the front face is cupped in
      part.add(root + u * (tip - root) + taper * (0.027f * ca * across + 0.014f * depth * front), {Kind::Ear});
    }
  }
  const std::uint32_t apex = part.add(tip, {Kind::Ear});
  auto at = [&](std::uint32_t r, std::uint32_t c) { return first + r * cols + c % cols; };
  for (std::uint32_t c = 0; c < cols; ++c) {
    const bool front_face = std::sin(2.0f * kPi * (static_cast<float>(c) + 0.5f) / static_cast<float>(cols)) > 0.0f;
    m.add_face({bottom, at(0, c + 1), at(0, c)}, fur);
    for (std::uint32_t r = 0; r + 1 < res.ear_rings; ++r) m.add_face({at(r, c), at(r, c + 1), at(r + 1, c + 1), at(r + 1, c)}, front_face ? inside : fur);
    m.add_face({at(res.ear_rings - 1, c), at(res.ear_rings - 1, c + 1), apex}, front_face ? inside : fur);
  }
  orient_outwards(m, first_face);
}

// ---- teeth and tongue -----------------------------------------------------------------------

// A point on the gum line `along` metres from the front midline, on the wolf's left.
struct GumPoint {
  vec3 base;    // on the mouth plane, inside the lips
  vec3 inward;
};
GumPoint gum_point(const Part& wolf, const Skin& skin, float along) {
  // The upper jaw's edge from the front midline (edge index k_count / 4) back to the left corner (0).
  const std::size_t front = skin.edge.size() / 4;
  float walked = 0.0f;
  for (std::size_t k = front; k > 0; --k) {
    const vec3 a = wolf.mesh.positions[skin.edge[k].vertex], b = wolf.mesh.positions[skin.edge[k - 1].vertex];
    const float step = glm::length(b - a);
    if (walked + step >= along || k == 1) {
      const float t = std::clamp((along - walked) / step, 0.0f, 1.0f);
      const vec3 in = glm::normalize((1.0f - t) * skin.edge[k].inward + t * skin.edge[k - 1].inward);
      vec3 p = a + t * (b - a) + 0.0065f * in;
      p.z = kMouthZ;
      return {p, in};
    }
    walked += step;
  }
  return {wolf.mesh.positions[skin.edge[front].vertex], skin.edge[front].inward};
}

struct ToothSpec {
  float along, radius, reach;  // reach: how far the tip passes the mouth plane (negative: short of it)
};

void add_tooth(Part& teeth, const GumPoint& g, float side, float jaw, const ToothSpec& t) {
  MeshPart& m = teeth.mesh;
  const std::uint32_t material = m.material("teeth");
  const Role role{jaw > 0 ? Kind::UpperTooth : Kind::LowerTooth, jaw > 0 ? 1 : -1};
  const vec3 base{side * g.base.x, g.base.y, g.base.z}, in{side * g.inward.x, g.inward.y, 0.0f};
  const std::size_t first_face = m.face_count();
  constexpr std::uint32_t kSides = 6;
  const std::uint32_t root = teeth.add(base + vec3{0.0f, 0.0f, jaw * 0.012f}, role);
  const std::uint32_t first = static_cast<std::uint32_t>(m.positions.size());
  const vec3 across = glm::normalize(glm::cross(in, vec3{0.0f, 0.0f, 1.0f}));
  for (float z : {0.012f, 0.005f})
    for (std::uint32_t c = 0; c < kSides; ++c) {
      const float a = 2.0f * kPi * static_cast<float>(c) / static_cast<float>(kSides);
      teeth.add(base + t.radius * (std::cos(a) * across + 0.8f * std::sin(a) * in) + vec3{0.0f, 0.0f, jaw * z}, role);
    }
  const std::uint32_t tip = teeth.add(base + 0.0008f * in - vec3{0.0f, 0.0f, jaw * t.reach}, role);
  for (std::uint32_t c = 0; c < kSides; ++c) {
    const std::uint32_t c1 = (c + 1) % kSides;
    m.add_face({root, first + c1, first + c}, material);
    m.add_face({first + c, first + c1, first + kSides + c1, first + kSides + c}, material);
    m.add_face({first + kSides + c, first + kSides + c1, tip}, material);
  }
  orient_outwards(m, first_face);
}

// Incisors, canine, premolars and the carnassial, per side; the lower canine sits in front of the
// upper one, as in a closed wolf's mouth.
constexpr ToothSpec kUpperTeeth[] = {{0.004f, 0.0022f, 0.0005f}, {0.01f, 0.0022f, 0.0005f}, {0.016f, 0.0024f, 0.0f},
                                     {0.03f, 0.004f, 0.006f},   {0.05f, 0.003f, -0.002f},  {0.068f, 0.003f, -0.002f},
                                     {0.088f, 0.0032f, -0.0015f}, {0.11f, 0.0045f, -0.001f}};
constexpr ToothSpec kLowerTeeth[] = {{0.004f, 0.002f, 0.0f},     {0.01f, 0.002f, 0.0f},     {0.016f, 0.0022f, 0.0f},
                                     {0.022f, 0.0036f, 0.005f},  {0.045f, 0.0028f, -0.002f}, {0.063f, 0.0028f, -0.002f},
                                     {0.083f, 0.003f, -0.0015f}, {0.105f, 0.0042f, -0.001f}};

// The tongue lies on the cavity's floor from behind the lower incisors towards the throat.
void build_tongue(Part& tongue, const Part& wolf, const Skin& skin, const Resolution& res) {
  MeshPart& m = tongue.mesh;
  const std::uint32_t material = m.material("tongue");
  // The floor's and the roof's midline, as (y, z): the lower and upper midline of every lip and cavity ring.
  std::vector<std::pair<float, float>> floor, roof;
  const std::size_t k_count = skin.edge.size();
  for (std::uint32_t v = 0; v < wolf.mesh.positions.size(); ++v) {
    const Role& r = wolf.roles[v];
    if (r.kind != Kind::Cavity || r.loop < 0) continue;
    const vec3& p = wolf.mesh.positions[v];
    if (static_cast<std::size_t>(r.loop) == 3 * k_count / 4) floor.emplace_back(p.y, p.z);
    if (static_cast<std::size_t>(r.loop) == k_count / 4) roof.emplace_back(p.y, p.z);
  }
  std::sort(floor.begin(), floor.end());
  std::sort(roof.begin(), roof.end());
  const float tip_y = -0.205f, root_y = -0.085f;
  const Role role{Kind::Tongue, -1};
  const std::uint32_t cols = res.tongue_columns, rings = res.tongue_rings;
  const std::uint32_t tip = tongue.add({0.0f, tip_y - 0.003f, head::piecewise(floor, tip_y) + 0.0035f}, role);
  const std::uint32_t first = static_cast<std::uint32_t>(m.positions.size());
  for (std::uint32_t r = 0; r < rings; ++r) {
    const float u = static_cast<float>(r + 1) / static_cast<float>(rings + 1);  // 0 the tip, 1 the root
    const float y = head::lerp(tip_y, root_y, u);
    const float bottom = head::piecewise(floor, y) + 0.0008f;
    const float height = std::min(0.009f, 0.8f * (head::piecewise(roof, y) - bottom)) * (0.55f + 0.45f * std::sin(kPi * std::sqrt(u)));
    const float width = 0.012f * std::sqrt(std::sin(kPi * std::min(u * 1.6f, 0.5f + 0.5f * u)));
    for (std::uint32_t c = 0; c < cols; ++c) {
      const float a = 2.0f * kPi * static_cast<float>(c) / static_cast<float>(cols);
      tongue.add({width * std::cos(a), y, bottom + 0.5f * height * (1.0f + std::sin(a))}, role);
    }
  }
  const std::uint32_t root = tongue.add({0.0f, root_y + 0.004f, head::piecewise(floor, root_y) + 0.003f}, role);
  auto at = [&](std::uint32_t r, std::uint32_t c) { return first + r * cols + c % cols; };
  for (std::uint32_t c = 0; c < cols; ++c) {
    m.add_face({tip, at(0, c + 1), at(0, c)}, material);
    for (std::uint32_t r = 0; r + 1 < rings; ++r) m.add_face({at(r, c), at(r, c + 1), at(r + 1, c + 1), at(r + 1, c)}, material);
    m.add_face({at(rings - 1, c), at(rings - 1, c + 1), root}, material);
  }
  orient_outwards(m, 0);
  tongue.landmark("landmark.tongue_tip", tip);
}

// ---- jaw weights and keys --------------------------------------------------------------------

// In front of the corners each jaw is its own half; behind them the weight fades across the
// mouth's line over a band that widens towards the hinge, and to nothing behind the hinge.
float skin_jaw_weight(const vec3& p, int side) {
  const float behind = smoothstep(kCornerY - 0.02f, kCornerY + 0.03f, p.y);
  const float own = side < 0 ? 1.0f : side > 0 ? 0.0f : 0.5f;
  const float band = 0.004f + 0.4f * std::max(0.0f, p.y - kCornerY);
  const float across = smoothstep(band, -band, p.z - kMouthZ);
  return head::lerp(own, across, behind) * smoothstep(kHingeY + 0.015f, kHingeY - 0.03f, p.y);
}

std::vector<float> jaw_weights(const Part& part, const Skin& skin) {
  std::vector<float> w(part.roles.size(), 0.0f);
  for (std::size_t v = 0; v < w.size(); ++v) {
    const Role& r = part.roles[v];
    switch (r.kind) {
      case Kind::LowerTooth:
      case Kind::Tongue: w[v] = 1.0f; break;
      case Kind::Skin: w[v] = skin_jaw_weight(part.mesh.positions[v], r.side); break;
      case Kind::Lip:
      case Kind::Cavity: {
        // The lips and cavity follow their edge point, the cavity less towards the throat.
        const std::uint32_t edge = r.loop >= 0 ? skin.edge[static_cast<std::size_t>(r.loop)].vertex : 0;
        const float at_edge = r.loop >= 0 ? skin_jaw_weight(part.mesh.positions[edge], skin.edge[static_cast<std::size_t>(r.loop)].side) : 0.0f;
        w[v] = at_edge * (1.0f - smoothstep(0.8f, 1.0f, r.depth));
        break;
      }
      default: break;
    }
  }
  return w;
}

// The lip fields of one viseme, in the jaw's frame (before it turns). Zero away from the mouth.
vec3 lip_move(const ArticulationRow& row, const Role& r, const vec3& p, const EdgePoint& e, const vec3& reach_teeth) {
  if (r.share <= 0.0f) return vec3{0.0f};
  vec3 d{0.0f};
  const float side = static_cast<float>(r.side), share = r.share, sx = p.x >= 0.0f ? 1.0f : -1.0f;
  const float corner = 1.0f - smoothstep(0.0f, 0.4f, e.front);
  if (const auto v = static_cast<float>(row["aperture"]); v != 0.0f) d.z += side * v * 0.005f * share * smoothstep(0.0f, 0.5f, e.front);
  if (const auto v = static_cast<float>(row["spread"]); v != 0.0f) {
    d.y += v * 0.008f * corner * share;  // spreading draws the corners back, rounding pushes them forward
    d.x += sx * v * 0.003f * share * smoothstep(0.2f, 0.8f, e.front);
  }
  if (const auto v = static_cast<float>(row["protrude"]); v != 0.0f)
    d.y -= v * 0.006f * share * smoothstep(0.5f, 0.95f, e.front) * (side < 0.0f ? 1.3f : 1.0f);
  if (const auto v = static_cast<float>(row["upper_lip"]); v != 0.0f && side > 0.0f)
    d.z += v * 0.006f * share * smoothstep(0.3f, 0.8f, e.front);  // bares the canines
  if (const auto v = static_cast<float>(row["lip_teeth"]); v != 0.0f && side < 0.0f)
    d += v * share * smoothstep(0.6f, 0.95f, e.front) * (r.kind == Kind::Lip ? 1.0f : 0.4f) * reach_teeth;
  if (const auto v = static_cast<float>(row["press"]); v != 0.0f && (r.kind == Kind::Lip || r.kind == Kind::Skin)) {
    const int ring = r.kind == Kind::Lip ? r.ring : 0;
    // The contact lines meet on the mouth plane; the lips' edges come halfway and roll in a little.
    if (ring == 1) d.z -= side * v * 0.5f * kContactGap * e.gap / kBorderGap;
    if (ring == 0) d.z -= side * v * 0.5f * e.gap * share;
    if (ring <= 1) d += v * 0.001f * share * e.inward;
  }
  return d;
}

void add_keys(std::vector<Part>& parts, const std::vector<std::vector<float>>& weights, const Skin& skin, const vec3& incisor_front) {
  const vec3 lower_contact_rest = parts[0].mesh.positions[parts[0].mesh.find_group("landmark.lower_lip_contact")->vertices.front()];
  for (const ArticulationRow& row : articulation_table()) {
    if (!row.channel.starts_with("viseme.")) continue;
    const float angle = static_cast<float>(row["jaw"]) * kWolfJawDegrees * kPi / 180.0f;
    // lip_teeth aims the lower lip's contact at the upper incisors, seen from the turned jaw.
    const vec3 reach_teeth = turn_about_hinge(incisor_front, -angle) - lower_contact_rest;
    for (std::size_t part = 0; part < parts.size(); ++part) {
      Part& bp = parts[part];
      ShapeKey key{row.channel, bp.mesh.positions};
      bool moves = false;
      for (std::size_t v = 0; v < key.positions.size(); ++v) {
        const Role& r = bp.roles[v];
        const vec3 p = bp.mesh.positions[v];
        vec3 q = p;
        if (part == 0 && r.loop >= 0) q += lip_move(row, r, p, skin.edge[static_cast<std::size_t>(r.loop)], reach_teeth);
        const float w = weights[part][v];
        if (w == 1.0f) q = turn_about_hinge(q, angle);  // exactly rigid: the arc circular interpolation keeps
        else if (w > 0.0f) q += w * (turn_about_hinge(q, angle) - q);
        if (glm::length(q - p) > 1e-7f) moves = true;
        key.positions[v] = q;
      }
      if (moves || part == 0) bp.mesh.keys.push_back(std::move(key));
    }
  }
}

}  // namespace

WolfHinge wolf_hinge() { return {{0.0f, kHingeY, kMouthZ}, {1.0f, 0.0f, 0.0f}}; }

WolfHead build_wolf(const WolfSettings& settings) {
  const Resolution res = resolution(settings.level);
  std::vector<Part> parts(3);
  parts[0].mesh.name = "wolf";
  parts[1].mesh.name = "teeth";
  parts[2].mesh.name = "tongue";
  Part& wolf = parts[0];
  const Skin skin = build_skin(wolf, res);
  for (float side : {1.0f, -1.0f}) add_ear(wolf, side, res);
  const std::size_t k_count = skin.edge.size();
  wolf.landmark("landmark.jaw_tip", skin.jaw_tip);
  wolf.landmark("landmark.nose", skin.nose);
  for (std::uint32_t v : skin.hinge) wolf.landmark("landmark.hinge", v);
  wolf.landmark("landmark.upper_lip", skin.edge[k_count / 4].vertex);
  wolf.landmark("landmark.lower_lip", skin.edge[3 * k_count / 4].vertex);
  wolf.landmark("landmark.mouth_corner.L", skin.edge[0].vertex);
  wolf.landmark("landmark.mouth_corner.R", skin.edge[k_count / 2].vertex);
  for (std::uint32_t v = 0; v < wolf.roles.size(); ++v)
    if (wolf.roles[v].kind == Kind::Lip && wolf.roles[v].ring == 1) {
      if (static_cast<std::size_t>(wolf.roles[v].loop) == k_count / 4) wolf.landmark("landmark.upper_lip_contact", v);
      if (static_cast<std::size_t>(wolf.roles[v].loop) == 3 * k_count / 4) wolf.landmark("landmark.lower_lip_contact", v);
    }

  for (float side : {1.0f, -1.0f}) {
    for (const ToothSpec& t : kUpperTeeth) add_tooth(parts[1], gum_point(wolf, skin, t.along), side, 1.0f, t);
    for (const ToothSpec& t : kLowerTeeth) add_tooth(parts[1], gum_point(wolf, skin, t.along), side, -1.0f, t);
  }
  const GumPoint incisor = gum_point(wolf, skin, kUpperTeeth[0].along);
  const vec3 incisor_front = incisor.base - (kUpperTeeth[0].radius * 0.8f + 0.0008f) * incisor.inward;
  build_tongue(parts[2], wolf, skin, res);

  WolfHead out;
  for (const Part& p : parts) out.jaw_weights.push_back(jaw_weights(p, skin));
  add_keys(parts, out.jaw_weights, skin, incisor_front);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    VertexGroup& jaw = parts[i].mesh.group("jaw");
    for (std::uint32_t v = 0; v < out.jaw_weights[i].size(); ++v)
      if (out.jaw_weights[i][v] > 0.0f) jaw.vertices.push_back(v);
    out.parts.push_back(std::move(parts[i].mesh));
  }
  return out;
}

std::vector<MeshPart> build_wolf_head(const WolfSettings& settings) { return build_wolf(settings).parts; }

}  // namespace rovis
