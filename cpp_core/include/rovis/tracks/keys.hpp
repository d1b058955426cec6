#pragma once
// Stage "keys": a few editable Bezier keys per channel instead of a value on every frame. The
// keyed curve stays within a tolerance of the engine's normalized curve, so an animator can edit
// keys without fighting hundreds of them.
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "rovis/tracks/animation.hpp"

namespace rovis {

// A Bezier key as Blender and glTF-style tools store it: the point and its two handles.
struct Key {
  double time = 0.0, value = 0.0;
  double left_time = 0.0, left_value = 0.0;
  double right_time = 0.0, right_value = 0.0;
};

struct ChannelKeys {
  std::size_t channel = 0;  // index into Tracks::channels
  std::vector<Key> keys;    // in time order; empty for a channel that never moves
};

struct KeySet {
  std::vector<ChannelKeys> channels;
  double check_rate = 0.0;  // Hz: where the tolerance was checked
  double max_error = 0.0;   // the largest distance from the curve found there
  std::size_t key_count = 0;
  std::size_t occurrence_count = 0;
};

// The stretch of time whose keys a fit makes: a long text's passage owns [from, to] (passages.hpp).
// A channel moving at `from` or `to` gets a key there with the curve's value, so the keys of
// neighbouring passages meet in one point.
struct KeyRange {
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
};

// Fits keys to every channel within `range`. Throws rovis::Error for a tolerance outside
// limits::kTolerance or an empty range.
KeySet fit_keys(const Tracks& tracks, double tolerance = 0.01, KeyRange range = {});

// Keys for any sampled curve (`values` at `rate` Hz from time 0; between samples the straight
// line), within `tolerance` of it: for a rig's shape key that mixes several channels.
std::vector<Key> fit_samples(double rate, std::span<const float> values, double tolerance = 0.01);

// The keyed curve at `time`: cubic Bezier segments between keys (their handles a third of the
// way, so time stays linear), constant before the first key and after the last.
double evaluate_keys(const std::vector<Key>& keys, double time);
// The segment between two neighbouring keys at `time` (a.time <= time <= b.time).
double evaluate_segment(const Key& a, const Key& b, double time);

}  // namespace rovis
