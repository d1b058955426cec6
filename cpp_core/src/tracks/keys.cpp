#include "rovis/tracks/keys.hpp"

#include <algorithm>
#include <cmath>

#include "rovis/core/error.hpp"

namespace rovis {
namespace {

constexpr double kCheckRate = 480.0;  // Hz: ten samples per 20 ms, finer than any frame rate used

// Hermite segment between two keys with slopes m0 and m1, as Bezier handles at a third.
void set_handles(Key& a, Key& b, double m0, double m1) {
  const double third = (b.time - a.time) / 3.0;
  a.right_time = a.time + third;
  a.right_value = a.value + m0 * third;
  b.left_time = b.time - third;
  b.left_value = b.value - m1 * third;
}

// Least squares for the two inner control values of one segment (the handles' heights; their
// times stay at the thirds): the Bezier is linear in them, so two normal equations solve it.
// The handles are free, as Blender's "free" handle type allows.
template <typename Truth>
void fit_handles(Key& a, Key& b, Truth truth, std::size_t first, std::size_t last) {
  if (last <= first + 1) return;
  double s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0;
  for (std::size_t f = first + 1; f < last; ++f) {
    const double s = static_cast<double>(f - first) / static_cast<double>(last - first), u = 1.0 - s;
    const double b1 = 3 * u * u * s, b2 = 3 * u * s * s;
    const double rest = truth(f) - u * u * u * a.value - s * s * s * b.value;
    s11 += b1 * b1, s12 += b1 * b2, s22 += b2 * b2, r1 += b1 * rest, r2 += b2 * rest;
  }
  const double det = s11 * s22 - s12 * s12;
  if (std::abs(det) < 1e-12) return;  // too few samples: keep the slope handles
  a.right_value = (r1 * s22 - r2 * s12) / det;
  b.left_value = (r2 * s11 - r1 * s12) / det;
}

double hermite(const Key& a, const Key& b, double time) {
  const double span = b.time - a.time;
  if (span <= 0.0) return b.value;
  const double s = (time - a.time) / span;
  // Bezier with control values a, a + m0*span/3, b - m1*span/3, b (handles at thirds).
  const double p1 = a.right_value, p2 = b.left_value;
  const double u = 1.0 - s;
  return u * u * u * a.value + 3 * u * u * s * p1 + 3 * u * s * s * p2 + s * s * s * b.value;
}

}  // namespace

double evaluate_keys(const std::vector<Key>& keys, double time) {
  if (keys.empty()) return 0.0;
  if (time <= keys.front().time) return keys.front().value;
  if (time >= keys.back().time) return keys.back().value;
  const auto it = std::upper_bound(keys.begin(), keys.end(), time, [](double t, const Key& k) { return t < k.time; });
  return hermite(*(it - 1), *it, time);
}

KeySet fit_keys(const Tracks& tracks, double tolerance) {
  if (!(tolerance > 0.0)) throw Error("the key tolerance must be positive");
  KeySet out;
  out.check_rate = kCheckRate;
  const SampledTracks dense = tracks.sample(kCheckRate);
  const std::size_t frames = dense.frame_count;
  auto at = [&](std::size_t c, std::size_t f) { return static_cast<double>(dense.at(std::min(f, frames - 1), c)); };
  auto slope = [&](std::size_t c, std::size_t f) {  // per second, centred where possible
    const std::size_t lo = f == 0 ? 0 : f - 1, hi = std::min(f + 1, frames - 1);
    return hi == lo ? 0.0 : (at(c, hi) - at(c, lo)) * kCheckRate / static_cast<double>(hi - lo);
  };

  for (std::size_t c = 0; c < tracks.channels.size(); ++c) {
    const auto& occurrences = tracks.tracks[c].occurrences;
    out.occurrence_count += occurrences.size();
    ChannelKeys channel_keys;
    channel_keys.channel = c;
    if (occurrences.empty()) {
      out.channels.push_back(std::move(channel_keys));
      continue;
    }
    // Start from the curve's turning points: where it leaves or reaches zero and its local peaks
    // and valleys. The adaptive pass below adds keys only where these are not enough.
    std::vector<std::size_t> at_frames{0, frames - 1};
    constexpr double kFlat = 1e-6;
    for (std::size_t f = 1; f + 1 < frames; ++f) {
      const double before = at(c, f) - at(c, f - 1), after = at(c, f + 1) - at(c, f);
      const bool leaves_zero = at(c, f) <= kFlat && at(c, f + 1) > kFlat;
      const bool reaches_zero = at(c, f) <= kFlat && at(c, f - 1) > kFlat;
      const bool turns = (before > kFlat && after <= kFlat) || (before < -kFlat && after >= -kFlat) ||
                         (before <= kFlat && before >= -kFlat && (after > kFlat || after < -kFlat));
      if (leaves_zero || reaches_zero || turns) at_frames.push_back(f);
    }
    std::sort(at_frames.begin(), at_frames.end());
    at_frames.erase(std::unique(at_frames.begin(), at_frames.end()), at_frames.end());

    // Insert a key where the keyed curve is furthest from the engine's, until it is close enough.
    std::vector<Key> keys;
    for (int round = 0; round < 64; ++round) {
      keys.clear();
      for (std::size_t f : at_frames) keys.push_back({static_cast<double>(f) / kCheckRate, at(c, f)});
      for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
        set_handles(keys[k], keys[k + 1], slope(c, at_frames[k]), slope(c, at_frames[k + 1]));
        fit_handles(keys[k], keys[k + 1], [&](std::size_t f) { return at(c, f); }, at_frames[k], at_frames[k + 1]);
      }
      std::vector<std::size_t> inserts;
      for (std::size_t k = 0; k + 1 < at_frames.size(); ++k) {
        double worst = 0.0;
        std::size_t worst_frame = 0;
        for (std::size_t f = at_frames[k] + 1; f < at_frames[k + 1]; ++f) {
          const double error = std::abs(hermite(keys[k], keys[k + 1], static_cast<double>(f) / kCheckRate) - at(c, f));
          if (error > worst) { worst = error; worst_frame = f; }
        }
        if (worst > tolerance) inserts.push_back(worst_frame);
      }
      if (inserts.empty()) break;
      at_frames.insert(at_frames.end(), inserts.begin(), inserts.end());
      std::sort(at_frames.begin(), at_frames.end());
    }
    // Then drop every key the curve can do without: merge its two segments and refit.
    auto segment_error = [&](const Key& a, const Key& b, std::size_t fa, std::size_t fb) {
      double worst = 0.0;
      for (std::size_t f = fa + 1; f < fb; ++f)
        worst = std::max(worst, std::abs(hermite(a, b, static_cast<double>(f) / kCheckRate) - at(c, f)));
      return worst;
    };
    for (std::size_t k = 1; k + 1 < keys.size();) {
      Key a = keys[k - 1], b = keys[k + 1];
      set_handles(a, b, slope(c, at_frames[k - 1]), slope(c, at_frames[k + 1]));
      fit_handles(a, b, [&](std::size_t f) { return at(c, f); }, at_frames[k - 1], at_frames[k + 1]);
      if (segment_error(a, b, at_frames[k - 1], at_frames[k + 1]) <= tolerance) {
        // Keep the neighbours' other handles; take the refitted inner ones.
        keys[k - 1].right_time = a.right_time, keys[k - 1].right_value = a.right_value;
        keys[k + 1].left_time = b.left_time, keys[k + 1].left_value = b.left_value;
        keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(k));
        at_frames.erase(at_frames.begin() + static_cast<std::ptrdiff_t>(k));
      } else {
        ++k;
      }
    }
    for (std::size_t k = 0; k + 1 < keys.size(); ++k)
      out.max_error = std::max(out.max_error, segment_error(keys[k], keys[k + 1], at_frames[k], at_frames[k + 1]));

    // Keys inside a run of zeros add nothing an animator wants to see, nor do the zeros before
    // the channel first moves and after it last rests.
    std::vector<Key> kept;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const bool zero = keys[k].value == 0.0;
      const bool next_zero = k + 1 < keys.size() && keys[k + 1].value == 0.0;
      const bool previous_zero = k > 0 && keys[k - 1].value == 0.0;
      const bool flat_zero = zero && previous_zero && next_zero;
      const bool leading = zero && next_zero && k == 0;
      const bool trailing = zero && previous_zero && k + 1 == keys.size();
      if (!flat_zero && !leading && !trailing) kept.push_back(keys[k]);
    }
    for (std::size_t k = 0; k + 1 < kept.size(); ++k)
      if (kept[k].value == 0.0 && kept[k + 1].value == 0.0) {  // a flat stretch: flat handles
        set_handles(kept[k], kept[k + 1], 0.0, 0.0);
      }
    out.key_count += kept.size();
    channel_keys.keys = std::move(kept);
    out.channels.push_back(std::move(channel_keys));
  }
  return out;
}

}  // namespace rovis
