#include "rovis/tracks/keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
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

double bezier(const Key& a, const Key& b, double time) {
  const double span = b.time - a.time;
  if (span <= 0.0) return b.value;
  const double s = (time - a.time) / span, u = 1.0 - s;
  return u * u * u * a.value + 3 * u * u * s * a.right_value + 3 * u * s * s * b.left_value + s * s * s * b.value;
}

// Handles at the thirds, so that time stays linear along the segment and only the two inner
// heights are free (Blender's "free" handles).
void set_flat_handles(Key& a, Key& b, double m0 = 0.0, double m1 = 0.0) {
  const double third = (b.time - a.time) / 3.0;
  a.right_time = a.time + third, a.right_value = a.value + m0 * third;
  b.left_time = b.time - third, b.left_value = b.value - m1 * third;
}

// Where the curve is checked on a segment: evenly inside it, ends excluded.
int check_count(double span) {
  return std::max(static_cast<int>(std::ceil(span * kCheckRate)), kMinChecks);
}

// The curve at one time, and which formula made it: the occurrence that wins a max and the
// branch of eq. 5's normalization (or, for Cohen-Massaro, the peaks passed). Where the regime
// changes the curve has a corner.
struct CurvePoint {
  double value = 0.0;
  int regime = 0;
};

struct SegmentFit {
  double worst = 0.0;  // the largest distance from the curve at the check points
  double worst_time = 0.0, worst_value = 0.0;
};

// Fits the Bezier from `a` to `b` to the curve: least squares on the two inner handle heights.
template <typename Curve>
SegmentFit fit_segment(Key& a, Key& b, const Curve& curve) {
  set_flat_handles(a, b);
  const auto n = static_cast<std::size_t>(check_count(b.time - a.time));
  thread_local std::vector<double> times, values;
  thread_local std::vector<int> regimes;
  times.resize(n), values.resize(times.size()), regimes.resize(times.size());
  double s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i + 1) / static_cast<double>(n + 1), u = 1.0 - s;
    times[i] = a.time + s * (b.time - a.time);
    const CurvePoint p = curve(times[i]);
    values[i] = p.value, regimes[i] = p.regime;
    const double b1 = 3 * u * u * s, b2 = 3 * u * s * s;
    const double rest = values[i] - u * u * u * a.value - s * s * s * b.value;
    s11 += b1 * b1, s12 += b1 * b2, s22 += b2 * b2, r1 += b1 * rest, r2 += b2 * rest;
  }
  const double det = s11 * s22 - s12 * s12;
  a.right_value = (r1 * s22 - r2 * s12) / det;  // det > 0: n >= 2 distinct check points
  b.left_value = (r2 * s11 - r1 * s12) / det;
  SegmentFit fit;
  for (std::size_t i = 0; i < n; ++i) {
    const double error = std::abs(bezier(a, b, times[i]) - values[i]);
    if (error > fit.worst) fit.worst = error, fit.worst_time = times[i], fit.worst_value = values[i];
  }
  // The error is largest at a corner, which the check points straddle: find and check each.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (regimes[i] == regimes[i + 1]) continue;
    double lo = times[i], hi = times[i + 1];  // bisect to the change, to 10 microseconds
    while (hi - lo > 1e-5) {
      const double mid = 0.5 * (lo + hi);
      (curve(mid).regime == regimes[i] ? lo : hi) = mid;
    }
    const double value = curve(hi).value, error = std::abs(bezier(a, b, hi) - value);
    if (error > fit.worst) fit.worst = error, fit.worst_time = hi, fit.worst_value = value;
  }
  return fit;
}

// Fits the curve from the last key to a key at `b_time`, splitting at the worst point (often a
// corner) while it strays more than `tolerance`. Appends the keys; returns the worst error.
template <typename Curve>
double fit_span(std::vector<Key>& keys, double b_time, double b_value, const Curve& curve, double tolerance, int depth = 0) {
  Key a = keys.back(), b{b_time, b_value};
  const SegmentFit fit = fit_segment(a, b, curve);
  if (fit.worst > tolerance && depth < kMaxSplits) {
    const double left = fit_span(keys, fit.worst_time, fit.worst_value, curve, tolerance, depth + 1);
    return std::max(left, fit_span(keys, b_time, b_value, curve, tolerance, depth + 1));
  }
  keys.back().right_time = a.right_time, keys.back().right_value = a.right_value;
  keys.push_back(b);
  return fit.worst;
}

// Drops every key from `first` + 1 on that the curve can do without: one segment over both of
// its own, refitted, that stays within the tolerance. Most tries fail; a try is first made
// against the keyed curve (cheap, within 0.8 T of the true one) and only one that passes there
// is checked against the true curve, after `prepare(a, b)` readies it for that span.
template <typename Prepare, typename Curve>
double drop_needless_keys(std::vector<Key>& keys, std::size_t first, Prepare prepare, const Curve& curve, double tolerance) {
  double worst = 0.0;
  std::size_t anchor = first;
  for (std::size_t k = first + 1; k < keys.size(); ++k) {
    if (k + 1 < keys.size()) {
      const Key &before = keys[anchor], &dropped = keys[k], &after = keys[k + 1];
      auto keyed = [&](double t) { return CurvePoint{t < dropped.time ? bezier(before, dropped, t) : bezier(dropped, after, t)}; };
      Key a = before, b = after;
      if (fit_segment(a, b, keyed).worst <= tolerance * kFitMargin) {
        prepare(a.time, b.time);
        if (const SegmentFit merged = fit_segment(a, b, curve); merged.worst <= tolerance * kFitMargin) {
          worst = std::max(worst, merged.worst);
          keys[anchor].right_value = a.right_value, keys[anchor].right_time = a.right_time;
          keys[k + 1].left_value = b.left_value, keys[k + 1].left_time = b.left_time;
          continue;
        }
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
      it->second.push_back({0.0, 0.0});
      fit_span(it->second, 1.0, 1.0, [&](double tau) { return CurvePoint{dominance(unit, Seconds{tau})}; }, tolerance_ * kFitMargin);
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
  // The truth between samples is the straight line through them.
  auto curve = [&](double t) {
    const double x = std::clamp(t * rate, 0.0, static_cast<double>(n - 1));
    const auto i = std::min(static_cast<std::size_t>(x), n - 1);
    const double next = values[std::min(i + 1, n - 1)];
    return CurvePoint{values[i] + (x - static_cast<double>(i)) * (next - values[i])};
  };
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
  drop_needless_keys(keys, 0, [](double, double) {}, curve, tolerance);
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
      // The channel's raw weight, normalized with its group (eq. 5), from `nearby`.
      auto curve = [&](double t) -> CurvePoint {
        if (cohen_massaro) return {tracks.cohen_massaro_share(c, Seconds{t}), tracks.dominance_centres_before(Seconds{t})};
        double raw = 0.0, total = 0.0, kept = 0.0;
        int winner = 0;
        for (std::size_t i = 0; i < nearby.size();) {  // by channel: the strongest of each
          double strongest = 0.0;
          const std::size_t channel = nearby[i].channel, first = i;
          const bool keeps = nearby[i].priority;
          for (; i < nearby.size() && nearby[i].channel == channel; ++i) {
            const double w = nearby[i].weight(t);
            if (w > strongest) {
              strongest = w;
              if (channel == c) winner = static_cast<int>(i - first);
            }
          }
          total += strongest;
          if (keeps) kept += strongest;
          if (channel == c) raw = strongest;
        }
        if (!group.normalized || total <= 1.0) return {raw, winner * 3};
        if (kept >= 1.0) return {priority ? raw / kept : 0.0, winner * 3 + 2};
        return {priority ? raw : raw * (1.0 - kept) / (total - kept), winner * 3 + 1};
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

        // Between the knots of its own occurrences a span is either a plain piece of one of them,
        // whose keys come from the ramp cache, or bent by an overlap or by eq. 5 and fitted.
        for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
          const double a = knots[k], b = knots[k + 1];
          const Occurrence* own = nullptr;
          bool plain = false;
          if (!cohen_massaro) {
            members.overlapping(cursor, a, b, nearby);
            int own_count = 0;
            for (const auto& m : nearby)
              if (m.channel == c) own = m.occurrence, ++own_count;
            plain = own_count == 1;
            if (plain && group.normalized) {
              double bound = 0.0;  // what the group can reach on [a, b], at most
              for (const auto& m : nearby)
                if (!priority || m.priority) bound += peak_within(*m.occurrence, a, b);
              plain = bound <= 1.0;
            }
          }
          if (plain && own->t1.count() == a && own->t2.count() == b) {
            append_ramp(keys, ramps.rise(own->omega1), a, b, own->alpha, false);
          } else if (plain && own->t3.count() == a && own->t4.count() == b) {
            append_ramp(keys, ramps.rise(own->omega2), a, b, own->alpha, true);
          } else if (plain && own->t2.count() <= a && b <= own->t3.count()) {
            Key hold{b, own->alpha};
            set_flat_handles(keys.back(), hold);
            keys.push_back(hold);
          } else {
            out.max_error = std::max(out.max_error, fit_span(keys, b, curve(b).value, curve, tolerance * kFitMargin));
          }
        }

        cursor = members.cursor(knots.front());
        auto gather = [&](double a, double b) {
          if (!cohen_massaro) members.overlapping(cursor, a, b, nearby);
        };
        out.max_error = std::max(out.max_error, drop_needless_keys(keys, window_keys, gather, curve, tolerance));
      }
      set_outer_handles(keys);
      out.key_count += keys.size();
      out.channels.push_back(std::move(channel_keys));
    }
  }
  return out;
}

}  // namespace rovis
