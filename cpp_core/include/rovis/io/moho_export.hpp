#pragma once
// Moho / Papagayo switch data: one Preston Blair mouth drawing per stretch of frames, for 2D
// pipelines that swap drawings instead of blending shapes (docs/tracks.md, "Moho").
#include <array>
#include <span>
#include <string>
#include <string_view>

#include "rovis/coarticulation/inventory.hpp"
#include "rovis/tracks/track.hpp"

namespace rovis {

// Papagayo's ten mouths, the drawings of Preston Blair's set.
inline constexpr std::array<std::string_view, 10> kMohoMouths{"AI", "E", "O", "U", "etc", "FV", "L", "MBP", "WQ", "rest"};

// Below this weight the strongest viseme is too faint to draw: the mouth is at rest.
inline constexpr float kMohoRestBelow = 0.1f;

// The mouth drawn for a viseme channel (cpp_core/data/moho_mouths.tsv). Throws rovis::Error for
// a channel the table does not list, DataError when the table is malformed or incomplete.
std::string_view moho_mouth(std::string_view viseme_channel);

// A "MohoSwitch1" file: the header line, then "<frame> <mouth>" with frames counted from 1, a
// line at frame 1 and wherever the mouth changes. The mouth at a frame is that of the strongest
// channel of group "viseme" (the first in `channels` on a tie), rest below kMohoRestBelow. A
// closing "<frames + 1> rest" follows when the last frame is not at rest, as Moho holds the last
// mouth. `channels` describes the columns of `s` (Tracks::channels). Throws rovis::Error when
// they differ in number.
std::string animation_to_moho_switch(std::span<const Channel> channels, const SampledTracks& s);

}  // namespace rovis
