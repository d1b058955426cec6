#pragma once
// Stage "keys": a few editable Bezier keys per channel instead of a value on every frame. The
// keyed curve stays within a tolerance of the engine's normalized curve, so an animator can edit
// keys without fighting hundreds of them.
#include <cstddef>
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

// Fits keys to every channel. Throws rovis::Error for a tolerance <= 0.
KeySet fit_keys(const Tracks& tracks, double tolerance = 0.01);

// Keys for any sampled curve (`values` at `rate` Hz from time 0; between samples the straight
// line), within `tolerance` of it: for a rig's shape key that mixes several channels.
std::vector<Key> fit_samples(double rate, std::span<const float> values, double tolerance = 0.01);

// The keyed curve at `time`: cubic Bezier segments between keys (their handles a third of the
// way, so time stays linear), constant before the first key and after the last.
double evaluate_keys(const std::vector<Key>& keys, double time);

}  // namespace rovis
