#include "rovis/tracks/keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <utility>

#include "rovis/core/error.hpp"
#include "rovis/core/limits.hpp"

namespace rovis {
namespace {

// Check points per second of curve (at least kMinChecks per segment): ten per 20 ms, the
// shortest ramp the timing allows.
constexpr double kCheckRate = 480.0;
constexpr int kMinChecks = 6;
constexpr int kMaxSplits = 64;  // splits at the worst point can be lopsided: room for a chain
// The fit aims inside the tolerance, so that the curve between check points keeps within it.
constexpr double kFitMargin = 0.8;

// Two doubles at a time: GCC's and Clang's vectors, which every x86-64 and ARM64 has. The fit's
// sums and distances (most of its work) run on them, with each lane's arithmetic the scalar one.
using Pair = double __attribute__((vector_size(16)));

// The segment from `a` to `b` at `s` of the way (handles at the thirds: time is linear in s), at
// one s or a Pair.
template <typename T>
T bezier_at(const Key& a, const Key& b, T s) {
  const T u = 1.0 - s;
  return u * u * (u * a.value + 3 * s * a.right_value) + s * s * (3 * u * b.left_value + s * b.value);
}

double bezier(const Key& a, const Key& b, double time) {
  const double span = b.time - a.time;
  if (span <= 0.0) return b.value;
  return bezier_at(a, b, (time - a.time) / span);
}

// Handles at the thirds, so that time stays linear along the segment and only the two inner
// heights are free (Blender's "free" handles).
void set_flat_handles(Key& a, Key& b, double m0 = 0.0, double m1 = 0.0) {
  const double third = (b.time - a.time) / 3.0;
  a.right_time = a.time + third, a.right_value = a.value + m0 * third;
  b.left_time = b.time - third, b.left_value = b.value - m1 * third;
}

// The curve at one time, and which formula made it: the occurrence that wins a max and the
// branch of eq. 5's normalization (or, for Cohen-Massaro, the peaks passed). Where the regime
// changes the curve has a corner.
struct CurvePoint {
  double value = 0.0;
  int regime = 0;
  // Where a curve's regime is eq. 5's branch (regime % 3: 0 at a group total of at most 1, 1
  // above it), that total; NaN elsewhere.
  double total = std::numeric_limits<double>::quiet_NaN();
};

// The true curve of one stretch (a channel's window), evaluated once where the fits check it: at
// the knots, evenly inside each span between them and at every corner. Every fit, split and
// drop try of the stretch reads these points; none evaluates the curve again.
class CurveSamples {
 public:
  void clear() { times_.clear(), values_.clear(), failed_fits_.clear(); }
  void add(double time, double value) { times_.push_back(time), values_.push_back(value); }

  // The span (a, b) of a curve: its check points and corners, then b itself (the point at a is
  // the previous span's last). `curve(t)` evaluates one time; `many(times, n, points)` the check
  // points at once, for curves that go faster so. Where `corners`, a change of regime between
  // two points is followed to the corner and checked there.
  template <typename Curve, typename Many>
  void add_span(double a, double b, const Curve& curve, const Many& many, bool corners) {
    const auto n = static_cast<std::size_t>(check_count(b - a));
    span_times_.resize(n + 2), span_points_.resize(n + 2);
    span_times_[0] = a;
    for (std::size_t i = 0; i < n; ++i) span_times_[i + 1] = a + static_cast<double>(i + 1) / static_cast<double>(n + 1) * (b - a);
    span_times_[n + 1] = b;
    const std::size_t skip = corners ? 0 : 1;  // the point at a only to tell its regime
    many(span_times_.data() + skip, n + 2 - skip, span_points_.data() + skip);
    for (std::size_t i = 1; i <= n + 1; ++i) {
      const double t = span_times_[i];
      if (corners && span_points_[i].regime != span_points_[i - 1].regime) {
        // The error is largest at a corner, which the check points straddle: find the change to
        // 10 microseconds, and check there.
        const CurvePoint &p0 = span_points_[i - 1], &p1 = span_points_[i];
        const int before = p0.regime;
        double lo = span_times_[i - 1], hi = t, hi_value = p1.value;
        auto probe = [&](double time) {
          const CurvePoint q = curve(time);
          if (q.regime == before) lo = time;
          else hi = time, hi_value = q.value;
        };
        if (p0.regime / 3 == p1.regime / 3 && p0.regime % 3 + p1.regime % 3 == 1 && std::isfinite(p0.total) && std::isfinite(p1.total) &&
            p0.total != p1.total) {
          // Only eq. 5's branch changes, where the group's total, smooth there, crosses 1: look
          // 10 microseconds around where the straight line between the two crosses first.
          const double guess = lo + (hi - lo) * (1.0 - p0.total) / (p1.total - p0.total);
          for (const double near : {guess - 5e-6, guess + 5e-6})
            if (near > lo && near < hi) probe(near);
        }
        while (hi - lo > 1e-5) probe(0.5 * (lo + hi));
        if (hi < t) add(hi, hi_value);
      }
      add(t, span_points_[i].value);
    }
  }
  template <typename Curve>
  void add_span(double a, double b, const Curve& curve, bool corners) {
    add_span(a, b, curve, [&](const double* times, std::size_t n, CurvePoint* points) {
      for (std::size_t i = 0; i < n; ++i) points[i] = curve(times[i]);
    }, corners);
  }

  // The points strictly inside (a, b): [first, last).
  std::pair<std::size_t, std::size_t> inside(double a, double b) const {
    const auto first = std::upper_bound(times_.begin(), times_.end(), a);
    const auto last = std::lower_bound(first, times_.end(), b);
    return {static_cast<std::size_t>(first - times_.begin()), static_cast<std::size_t>(last - times_.begin())};
  }
  std::size_t size() const { return times_.size(); }
  double time(std::size_t i) const { return times_[i]; }
  double value(std::size_t i) const { return values_[i]; }
  const double* times() const { return times_.data(); }
  const double* values() const { return values_.data(); }

  // Where the curve is checked on a segment: evenly inside it, ends excluded.
  static int check_count(double span) { return std::max(static_cast<int>(std::ceil(span * kCheckRate)), kMinChecks); }

  // The segments from key time `a` to `b` that a fit found too far from these points and split:
  // the same fit, tried again to drop the key between them, would fail again.
  void note_failed_fit(double a, double b) { failed_fits_.emplace_back(a, b), failed_sorted_ = false; }
  bool fit_failed(double a, double b) {
    if (!failed_sorted_) std::sort(failed_fits_.begin(), failed_fits_.end()), failed_sorted_ = true;
    return std::binary_search(failed_fits_.begin(), failed_fits_.end(), std::pair{a, b});
  }

 private:
  std::vector<double> times_, values_;
  std::vector<std::pair<double, double>> failed_fits_;
  bool failed_sorted_ = true;
  std::vector<double> span_times_;  // scratch for add_span
  std::vector<CurvePoint> span_points_;
};

struct SegmentFit {
  double worst = 0.0;  // the largest distance from the curve at the check points
  double worst_time = 0.0, worst_value = 0.0;
};

// A point's terms (or a Pair's) of the normal equations for the two inner handle heights, added to
// `sums`: s11, s12, s22, r1, r2.
template <typename T>
void add_normal_terms(const Key& a, const Key& b, double per_span, T time, T value, T (&sums)[5]) {
  const T s = (time - a.time) * per_span, u = 1.0 - s;
  const T b1 = 3 * u * u * s, b2 = 3 * u * s * s;
  const T rest = value - u * u * u * a.value - s * s * s * b.value;
  sums[0] += b1 * b1, sums[1] += b1 * b2, sums[2] += b2 * b2, sums[3] += b1 * rest, sums[4] += b2 * rest;
}

// Fits the Bezier from `a` to `b` to the curve's points between them: least squares on the two
// inner handle heights. With fewer than two points (two neighbouring check points, after a
// split) the segment is the straight line, as the curve is between such close points.
SegmentFit fit_segment(Key& a, Key& b, const CurveSamples& curve, double give_up_above = std::numeric_limits<double>::infinity()) {
  const auto [first, last] = curve.inside(a.time, b.time);
  const double span = b.time - a.time, per_span = span > 0.0 ? 1.0 / span : 0.0;
  auto pair_at = [](const double* from) {
    Pair p;
    std::memcpy(&p, from, sizeof p);
    return p;
  };
  Pair pair_sums[5]{};  // two points at a time, then the lanes added
  std::size_t next = first;
  for (; next + 2 <= last; next += 2) add_normal_terms(a, b, per_span, pair_at(curve.times() + next), pair_at(curve.values() + next), pair_sums);
  double sums[5];
  for (int k = 0; k < 5; ++k) sums[k] = pair_sums[k][0] + pair_sums[k][1];
  if (next < last) add_normal_terms(a, b, per_span, curve.time(next), curve.value(next), sums);  // an odd point left
  const auto [s11, s12, s22, r1, r2] = sums;
  const double det = s11 * s22 - s12 * s12;
  if (last - first >= 2 && det > 0.0) {
    set_flat_handles(a, b);
    a.right_value = (r1 * s22 - r2 * s12) / det;
    b.left_value = (r2 * s11 - r1 * s12) / det;
  } else {
    set_flat_handles(a, b, (b.value - a.value) * per_span, (b.value - a.value) * per_span);
  }
  SegmentFit fit;
  // The distances, also two points at a time, compared in order.
  auto failed = [&](std::size_t i, double keyed) {
    if (const double error = std::abs(keyed - curve.value(i)); error > fit.worst) {
      fit.worst = error, fit.worst_time = curve.time(i), fit.worst_value = curve.value(i);
      return error > give_up_above;  // a try that has failed: where it fails worst is not needed
    }
    return false;
  };
  for (next = first; next + 2 <= last; next += 2) {
    const Pair keyed = bezier_at(a, b, (pair_at(curve.times() + next) - a.time) * per_span);
    if (failed(next, keyed[0]) || failed(next + 1, keyed[1])) return fit;
  }
  if (next < last) failed(next, bezier_at(a, b, (curve.time(next) - a.time) * per_span));
  return fit;
}

// Fits the curve from the last key to a key at `b_time`, splitting at the worst point (often a
// corner) while it strays more than `tolerance`. Appends the keys; returns the worst error.
double fit_span(std::vector<Key>& keys, double b_time, double b_value, CurveSamples& curve, double tolerance, int depth = 0) {
  Key a = keys.back(), b{b_time, b_value};
  const SegmentFit fit = fit_segment(a, b, curve);
  if (fit.worst > tolerance && depth < kMaxSplits) {
    curve.note_failed_fit(a.time, b.time);
    const double left = fit_span(keys, fit.worst_time, fit.worst_value, curve, tolerance, depth + 1);
    return std::max(left, fit_span(keys, b_time, b_value, curve, tolerance, depth + 1));
  }
  keys.back().right_time = a.right_time, keys.back().right_value = a.right_value;
  keys.push_back(b);
  return fit.worst;
}

// Drops every key from `first` + 1 on that the curve can do without: one segment over both of
// its own, refitted, that stays within the tolerance at the curve's points. No segment is
// refitted over the `unsampled` spans (in time order), where the curve has no points, nor
// where the same segment's fit has failed already.
double drop_needless_keys(std::vector<Key>& keys, std::size_t first, CurveSamples& curve, double tolerance,
                          const std::vector<std::pair<double, double>>& unsampled = {}) {
  double worst = 0.0;
  std::size_t anchor = first, next_unsampled = 0;
  for (std::size_t k = first + 1; k < keys.size(); ++k) {
    while (next_unsampled < unsampled.size() && unsampled[next_unsampled].second <= keys[anchor].time) ++next_unsampled;
    const bool sampled = next_unsampled == unsampled.size() || (k + 1 < keys.size() && unsampled[next_unsampled].first >= keys[k + 1].time);
    if (k + 1 < keys.size() && sampled && !curve.fit_failed(keys[anchor].time, keys[k + 1].time)) {
      Key a = keys[anchor], b = keys[k + 1];
      if (const SegmentFit merged = fit_segment(a, b, curve, tolerance * kFitMargin); merged.worst <= tolerance * kFitMargin) {
        worst = std::max(worst, merged.worst);
        keys[anchor].right_value = a.right_value, keys[anchor].right_time = a.right_time;
        keys[k + 1].left_value = b.left_value, keys[k + 1].left_time = b.left_time;
        continue;
      }
    }
    keys[++anchor] = keys[k];
  }
  keys.resize(anchor + 1);
  return worst;
}

// The outer handles of the first and last keys, flat and as long as their inner ones.
void set_outer_handles(std::vector<Key>& keys) {
  if (keys.empty()) return;
  Key &first = keys.front(), &last = keys.back();
  first.left_time = first.time - (first.right_time - first.time), first.left_value = first.value;
  last.right_time = last.time + (last.time - last.left_time), last.right_value = last.value;
}

// The keys of eq. 6's rise for one omega on tau in [0, 1] with alpha 1, fitted once and reused
// for every occurrence with that omega: time maps linearly and values scale by alpha <= 1, so
// the error stays within the tolerance. The fall mirrors the rise (dominance.cpp).
class RampCache {
 public:
  explicit RampCache(double tolerance) : tolerance_(tolerance) {}
  const std::vector<Key>& rise(double omega) {
    auto [it, inserted] = rises_.try_emplace(omega);
    if (inserted) {
      const Occurrence unit{Seconds{0.0}, Seconds{1.0}, Seconds{1.0}, Seconds{1.0}, 1.0, omega, 1.0};
      CurveSamples curve;
      curve.add(0.0, 0.0);
      curve.add_span(0.0, 1.0, [&](double tau) { return CurvePoint{dominance(unit, Seconds{tau})}; }, false);
      it->second.push_back({0.0, 0.0});
      fit_span(it->second, 1.0, 1.0, curve, tolerance_ * kFitMargin);
    }
    return it->second;
  }

 private:
  double tolerance_;
  std::map<double, std::vector<Key>> rises_;
};

// Appends the unit ramp mapped onto [from, to] and scaled by alpha: rising, or read backwards
// as the fall, whose shape is the rise mirrored in time.
void append_ramp(std::vector<Key>& keys, const std::vector<Key>& unit, double from, double to, double alpha, bool falling) {
  const double span = to - from;
  const std::size_t n = unit.size();
  for (std::size_t k = 1; k < n; ++k) {
    // Forwards in time: unit keys k-1 -> k when rising, n-k -> n-k-1 when falling (their
    // handles swap sides).
    const Key& u0 = falling ? unit[n - k] : unit[k - 1];
    const Key& u1 = falling ? unit[n - k - 1] : unit[k];
    Key& a = keys.back();
    Key b{from + (falling ? 1.0 - u1.time : u1.time) * span, alpha * u1.value};
    set_flat_handles(a, b);
    a.right_value = alpha * (falling ? u0.left_value : u0.right_value);
    b.left_value = alpha * (falling ? u1.right_value : u1.left_value);
    keys.push_back(b);
  }
}

// Eq. 6's rise for one omega, tabulated for the fitter's many evaluations: with 1024 steps and
// linear interpolation it stays within 3e-6 of the exact curve, far below any key tolerance,
// and costs no pow, sin or cos.
class RiseTables {
 public:
  const double* rise(double omega) {
    auto [it, inserted] = tables_.try_emplace(omega);
    if (inserted) {
      const Occurrence unit{Seconds{0.0}, Seconds{1.0}, Seconds{1.0}, Seconds{1.0}, 1.0, omega, 1.0};
      it->second.resize(kSteps + 2);
      for (std::size_t i = 0; i <= kSteps; ++i) it->second[i] = dominance(unit, Seconds{static_cast<double>(i) / kSteps});
      it->second[kSteps + 1] = 1.0;  // so that tau = 1 interpolates without a bound check
    }
    return it->second.data();
  }
  static double at(const double* table, double tau) {
    const double x = std::clamp(tau, 0.0, 1.0) * kSteps;
    const auto i = static_cast<std::size_t>(x);
    return table[i] + (x - static_cast<double>(i)) * (table[i + 1] - table[i]);
  }

 private:
  static constexpr std::size_t kSteps = 1024;
  std::map<double, std::vector<double>> tables_;
};

// One occurrence of a group's channel, laid out for the fitter's many evaluations.
struct GroupOccurrence {
  GroupOccurrence(std::size_t c, const Occurrence& o, const double* rise_table, const double* fall_table, bool keeps)
      : channel(c), occurrence(&o), t1(o.t1.count()), t2(o.t2.count()), t3(o.t3.count()), t4(o.t4.count()),
        alpha(o.alpha), rise_rate(o.t2 > o.t1 ? 1.0 / (t2 - t1) : 0.0), fall_rate(o.t4 > o.t3 ? 1.0 / (t4 - t3) : 0.0),
        rise(rise_table), fall(fall_table), priority(keeps) {}

  std::size_t channel;
  const Occurrence* occurrence;
  double t1, t2, t3, t4, alpha, rise_rate, fall_rate;
  const double* rise;  // tabulated ramps for omega1 and omega2
  const double* fall;
  bool priority;

  double weight(double t) const {
    if (t <= t1 || t >= t4) return 0.0;
    if (t < t2) return alpha * RiseTables::at(rise, (t - t1) * rise_rate);
    if (t <= t3) return alpha;
    return alpha * RiseTables::at(fall, (t4 - t) * fall_rate);  // the mirrored rise
  }

  // `use(j, weight)` for each of the ascending `times` where the weight is not 0, as weight()
  // gives it: the rise, hold and fall found by search, so that each runs without a test per time.
  template <typename Use>
  void weights(const double* times, std::size_t n, const Use& use) const {
    const double* end = times + n;
    const double* rise_from = std::upper_bound(times, end, t1);
    const double* fall_to = std::max(rise_from, std::lower_bound(rise_from, end, t4));
    const double* hold_from = std::clamp(std::lower_bound(rise_from, fall_to, t2), rise_from, fall_to);
    const double* fall_from = std::clamp(std::upper_bound(hold_from, fall_to, t3), hold_from, fall_to);
    for (const double* t = rise_from; t < hold_from; ++t) use(static_cast<std::size_t>(t - times), alpha * RiseTables::at(rise, (*t - t1) * rise_rate));
    for (const double* t = hold_from; t < fall_from; ++t) use(static_cast<std::size_t>(t - times), alpha);
    for (const double* t = fall_from; t < fall_to; ++t) use(static_cast<std::size_t>(t - times), alpha * RiseTables::at(fall, (t4 - *t) * fall_rate));
  }
};

// A group's occurrences in buckets of similar length, each in time order: what overlaps a span
// is found by scanning each bucket from its longest occurrence's reach, so a long pause or
// emotion does not make every short span scan all the phonemes it covers.
class GroupIndex {
 public:
  using Cursor = std::vector<std::size_t>;  // per bucket, the first occurrence that may overlap

  GroupIndex(const Tracks& tracks, std::size_t begin, std::size_t end, const std::vector<bool>& priority, RiseTables& tables) {
    for (std::size_t c = begin; c < end; ++c)
      for (const auto& o : tracks.tracks[c].occurrences) {
        const double length = (o.t4 - o.t1).count();
        std::size_t b = 0;
        while (b + 1 < kBuckets && length > kShortest * static_cast<double>(1u << b)) ++b;
        buckets_[b].members.emplace_back(c, o, tables.rise(o.omega1), tables.rise(o.omega2), priority[c]);
        buckets_[b].longest = std::max(buckets_[b].longest, length);
      }
    for (auto& bucket : buckets_)
      std::stable_sort(bucket.members.begin(), bucket.members.end(),
                       [](const auto& x, const auto& y) { return x.t1 < y.t1; });
  }

  Cursor cursor(double from) const {
    Cursor cursor(kBuckets);
    for (std::size_t b = 0; b < kBuckets; ++b) {
      const auto& m = buckets_[b].members;
      cursor[b] = static_cast<std::size_t>(
          std::lower_bound(m.begin(), m.end(), from - buckets_[b].longest,
                           [](const GroupOccurrence& g, double t) { return g.t1 < t; }) -
          m.begin());
    }
    return cursor;
  }

  // The occurrences that overlap (a, b), for spans visited in time order, by channel.
  void overlapping(Cursor& cursor, double a, double b, std::vector<GroupOccurrence>& out) const {
    out.clear();
    for (std::size_t k = 0; k < kBuckets; ++k) {
      const auto& m = buckets_[k].members;
      std::size_t& i = cursor[k];
      while (i < m.size() && m[i].t1 < a - buckets_[k].longest) ++i;
      for (std::size_t j = i; j < m.size() && m[j].t1 < b; ++j)
        if (m[j].t4 > a) out.push_back(m[j]);
    }
    std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.channel < y.channel; });
  }

 private:
  static constexpr std::size_t kBuckets = 8;
  static constexpr double kShortest = 0.125;  // s: the first bucket; each next one twice as long
  struct Bucket {
    std::vector<GroupOccurrence> members;
    double longest = 0.0;
  };
  Bucket buckets_[kBuckets];
};

double peak_within(const Occurrence& o, double from, double to) {
  const Seconds a{from}, b{to};
  if (b <= o.t1 || a >= o.t4) return 0.0;
  if (a <= o.t3 && b >= o.t2) return o.alpha;
  return dominance(o, b < o.t2 ? b : a);  // on the rise the latest point is highest, on the fall the earliest
}

}  // namespace

double evaluate_segment(const Key& a, const Key& b, double time) { return bezier(a, b, time); }

double evaluate_keys(const std::vector<Key>& keys, double time) {
  if (keys.empty()) return 0.0;
  if (time <= keys.front().time) return keys.front().value;
  if (time >= keys.back().time) return keys.back().value;
  const auto it = std::upper_bound(keys.begin(), keys.end(), time, [](double t, const Key& k) { return t < k.time; });
  return bezier(*(it - 1), *it, time);
}

std::vector<Key> fit_samples(double rate, std::span<const float> values, double tolerance) {
  // Below a float's resolution of a weight more keys change nothing, and the fit would subdivide
  // without end (limits.hpp).
  checked(tolerance, limits::kTolerance, "the key tolerance");
  if (!(rate > 0.0)) throw Error("the sample rate must be positive");
  std::vector<Key> keys;
  if (values.empty()) return keys;
  const std::size_t n = values.size();
  // The truth between samples is the straight line through them, checked at the samples (its
  // corners) and at least as densely as any other curve.
  CurveSamples curve;
  curve.add(0.0, values[0]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double from = static_cast<double>(i) / rate, to = static_cast<double>(i + 1) / rate;
    curve.add_span(from, to, [&](double t) { return CurvePoint{values[i] + (t - from) * rate * (values[i + 1] - values[i])}; }, false);
  }
  // Knots where the curve turns, leaves or reaches zero; the fit adds keys where it must.
  std::vector<std::size_t> knots{0};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double before = values[i] - values[i - 1], after = values[i + 1] - values[i];
    if ((before > 0) != (after > 0) || (before < 0) != (after < 0)) knots.push_back(i);
  }
  if (n > 1) knots.push_back(n - 1);
  keys.push_back({0.0, values[0]});
  for (std::size_t k = 1; k < knots.size(); ++k)
    fit_span(keys, static_cast<double>(knots[k]) / rate, values[knots[k]], curve, tolerance * kFitMargin);
  drop_needless_keys(keys, 0, curve, tolerance);
  set_outer_handles(keys);
  return keys;
}

KeySet fit_keys(const Tracks& tracks, double tolerance, KeyRange range) {
  // Below a float's resolution of a weight more keys change nothing, and the fit would subdivide
  // without end (limits.hpp).
  checked(tolerance, limits::kTolerance, "the key tolerance");
  if (!(range.from < range.to)) throw Error("the keys' time range is empty");
  KeySet out;
  out.check_rate = kCheckRate;
  RampCache ramps(tolerance);
  RiseTables tables;
  const bool paper = tracks.model_ == Model::Paper;

  for (const auto& group : tracks.groups_) {
    const GroupIndex members(tracks, group.begin, group.end, tracks.priority_, tables);
    const bool cohen_massaro = !paper && tracks.channels[group.begin].group == "viseme";

    for (std::size_t c = group.begin; c < group.end; ++c) {
      const auto& occurrences = tracks.tracks[c].occurrences;
      out.occurrence_count += occurrences.size();
      ChannelKeys channel_keys;
      channel_keys.channel = c;
      std::vector<Key>& keys = channel_keys.keys;
      const bool priority = tracks.priority_[c];

      // The channel's windows: overlapping occurrences merged. Outside them it rests at 0 (the
      // normalization only scales down); Cohen-Massaro never rests, so it has one window.
      std::vector<std::pair<std::size_t, std::size_t>> windows;  // [first, last) occurrences
      for (std::size_t i = 0; i < occurrences.size();) {
        std::size_t j = i + 1;
        Seconds end = occurrences[i].t4;
        while (j < occurrences.size() && (cohen_massaro || occurrences[j].t1 < end)) end = std::max(end, occurrences[j++].t4);
        windows.emplace_back(i, j);
        i = j;
      }
      std::vector<GroupOccurrence> nearby;  // the group's occurrences overlapping the span in hand
      CurveSamples samples;                 // the window's curve
      std::vector<std::pair<double, double>> unsampled;  // its ramps and holds: no keys dropped there
      // The channel's raw weight normalized with its group (eq. 5), from the strongest occurrence
      // of each channel: the branch taken and the own occurrence that wins make the regime.
      auto normalized = [&](double raw, double total, double kept, int winner) -> CurvePoint {
        if (!group.normalized) return {raw, winner * 3};
        if (total <= 1.0) return {raw, winner * 3, total};
        if (kept >= 1.0) return {priority ? raw / kept : 0.0, winner * 3 + 2, total};
        return {priority ? raw : raw * (1.0 - kept) / (total - kept), winner * 3 + 1, total};
      };
      // At the times of one span, from `nearby` (sorted by channel): each occurrence's weights in
      // turn, then eq. 5 per time (a few times faster than a time at a time).
      std::vector<double> strongest, total, kept, raw;
      std::vector<int> winner;
      auto curve_at_many = [&](const double* times, std::size_t n, CurvePoint* points) {
        total.assign(n, 0.0), kept.assign(n, 0.0), raw.assign(n, 0.0), winner.assign(n, 0);
        for (std::size_t i = 0; i < nearby.size();) {
          const std::size_t channel = nearby[i].channel, first = i;
          strongest.assign(n, 0.0);
          for (; i < nearby.size() && nearby[i].channel == channel; ++i) {
            const GroupOccurrence& m = nearby[i];
            const int rank = static_cast<int>(i - first);
            if (channel == c) {
              m.weights(times, n, [&](std::size_t j, double w) {
                if (w > strongest[j]) strongest[j] = w, winner[j] = rank;
              });
            } else {
              m.weights(times, n, [&](std::size_t j, double w) { strongest[j] = std::max(strongest[j], w); });
            }
          }
          for (std::size_t j = 0; j < n; ++j) total[j] += strongest[j];
          if (nearby[first].priority)
            for (std::size_t j = 0; j < n; ++j) kept[j] += strongest[j];
          if (channel == c) raw.swap(strongest);
        }
        for (std::size_t j = 0; j < n; ++j) points[j] = normalized(raw[j], total[j], kept[j], winner[j]);
      };

      // The same at one time, for the corner search's many calls: written apart, since
      // curve_at_many's loop over scratch, called with one time, costs 8 % more in all.
      auto curve = [&](double t) -> CurvePoint {
        if (cohen_massaro) return {tracks.cohen_massaro_share(c, Seconds{t}), tracks.dominance_centres_before(Seconds{t})};
        double sum = 0.0, sum_kept = 0.0, own = 0.0;
        int own_winner = 0;
        for (std::size_t i = 0; i < nearby.size();) {
          const std::size_t channel = nearby[i].channel, first = i;
          double best = 0.0;
          for (; i < nearby.size() && nearby[i].channel == channel; ++i)
            if (const double w = nearby[i].weight(t); w > best) {
              best = w;
              if (channel == c) own_winner = static_cast<int>(i - first);
            }
          sum += best;
          if (nearby[first].priority) sum_kept += best;
          if (channel == c) own = best;
        }
        return normalized(own, sum, sum_kept, own_winner);
      };

      std::vector<double> knots;
      for (const auto& [first, last] : windows) {
        knots.clear();
        for (std::size_t i = first; i < last; ++i) {
          const auto& o = occurrences[i];
          knots.insert(knots.end(), {o.t1.count(), o.t2.count(), o.t3.count(), o.t4.count()});
        }
        if (cohen_massaro) knots.insert(knots.end(), {0.0, tracks.duration.count()});
        std::sort(knots.begin(), knots.end());
        knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
        // Only the range's part of the window: cut where it crosses either end.
        if (knots.back() <= range.from || knots.front() >= range.to) continue;
        const bool cut_before = knots.front() < range.from, cut_after = knots.back() > range.to;
        std::erase_if(knots, [&](double t) { return t < range.from || t > range.to; });
        if (cut_before && (knots.empty() || knots.front() > range.from)) knots.insert(knots.begin(), range.from);
        if (cut_after && knots.back() < range.to) knots.push_back(range.to);

        GroupIndex::Cursor cursor = members.cursor(knots.front());
        double start_value = 0.0;
        if (cohen_massaro) {
          start_value = curve(knots.front()).value;
        } else if (cut_before) {  // the curve where an earlier passage's keys end
          members.overlapping(cursor, knots[0], knots[1], nearby);
          start_value = curve(knots.front()).value;
        }
        if (keys.empty() || keys.back().time < knots.front()) {
          Key rest{knots.front(), start_value};
          if (!keys.empty()) set_flat_handles(keys.back(), rest);  // resting at 0 since the last window
          keys.push_back(rest);
        }
        const std::size_t window_keys = keys.size() - 1;
        samples.clear();
        unsampled.clear();
        samples.add(knots.front(), start_value);

        // Between the knots of its own occurrences a span is either a plain piece of one of them,
        // whose keys come from the ramp cache, or bent by an overlap or by eq. 5 and fitted.
        for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
          const double a = knots[k], b = knots[k + 1];
          const GroupOccurrence* own = nullptr;
          bool plain = false;
          if (!cohen_massaro) {
            members.overlapping(cursor, a, b, nearby);
            int own_count = 0;
            for (const auto& m : nearby)
              if (m.channel == c) own = &m, ++own_count;
            plain = own_count == 1;
            if (plain && group.normalized) {
              double bound = 0.0;  // what the group can reach on [a, b], at most
              for (const auto& m : nearby)
                if (!priority || m.priority) bound += peak_within(*m.occurrence, a, b);
              plain = bound <= 1.0;
            }
          }
          if (!plain) {
            if (cohen_massaro) samples.add_span(a, b, curve, true);
            else samples.add_span(a, b, curve, curve_at_many, true);
            out.max_error = std::max(out.max_error, fit_span(keys, b, samples.value(samples.size() - 1), samples, tolerance * kFitMargin));
            continue;
          }
          // A plain span is its own occurrence's weight alone: a ramp's keys or a hold, which no
          // key is dropped from (so the curve need not be sampled there); or, cut by the range,
          // a piece of one, fitted.
          const Occurrence& o = *own->occurrence;
          const bool rise = o.t1.count() == a && o.t2.count() == b, fall = o.t3.count() == a && o.t4.count() == b;
          const bool hold = o.t2.count() <= a && b <= o.t3.count();
          if (!rise && !fall && !hold) {
            samples.add_span(a, b, [own](double t) { return CurvePoint{own->weight(t)}; }, false);
            out.max_error = std::max(out.max_error, fit_span(keys, b, samples.value(samples.size() - 1), samples, tolerance * kFitMargin));
            continue;
          }
          unsampled.emplace_back(a, b);
          samples.add(b, own->weight(b));
          if (hold) {
            Key held{b, o.alpha};
            set_flat_handles(keys.back(), held);
            keys.push_back(held);
          } else {
            append_ramp(keys, ramps.rise(rise ? o.omega1 : o.omega2), a, b, o.alpha, fall);
          }
        }
        out.max_error = std::max(out.max_error, drop_needless_keys(keys, window_keys, samples, tolerance, unsampled));
      }
      set_outer_handles(keys);
      out.key_count += keys.size();
      out.channels.push_back(std::move(channel_keys));
    }
  }
  return out;
}

}  // namespace rovis
