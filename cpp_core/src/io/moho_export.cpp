#include "rovis/io/moho_export.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "rovis/core/error.hpp"
#include "rovis/core/tsv.hpp"

namespace rovis {
namespace {
constexpr std::string_view kFile = "moho_mouths.tsv";
constexpr std::string_view kRest = kMohoMouths.back();

using MouthTable = std::map<std::string, std::string_view, std::less<>>;  // views into kMohoMouths

MouthTable load_mouths() {
  const auto& channels = Inventory::romanian().channels();
  auto is_viseme = [&](std::string_view name) {
    return std::any_of(channels.begin(), channels.end(), [&](const Channel& c) { return c.group == "viseme" && c.name == name; });
  };
  MouthTable table;
  for (const auto& row : parse_tsv(require_embedded_file(kFile))) {
    if (row.fields.size() != 3) throw DataError(kFile, row.line, "expected: channel, mouth, why");
    const auto mouth = std::find(kMohoMouths.begin(), kMohoMouths.end(), row.fields[1]);
    if (mouth == kMohoMouths.end())
      throw DataError(kFile, row.line, "unknown mouth '" + std::string(row.fields[1]) + "' (Papagayo's: AI E O U etc FV L MBP WQ rest)");
    if (!is_viseme(row.fields[0])) throw DataError(kFile, row.line, "'" + std::string(row.fields[0]) + "' is not a viseme of visemes.tsv");
    if (!table.emplace(std::string(row.fields[0]), *mouth).second) throw DataError(kFile, row.line, "viseme listed twice");
  }
  // A viseme added to visemes.tsv must get a drawing, not fall back to rest unnoticed.
  for (const Channel& c : channels)
    if (c.group == "viseme" && !table.contains(c.name))
      throw DataError(kFile, 0, "no mouth for " + c.name + " (every viseme of visemes.tsv needs a row)");
  return table;
}

void append_switch(std::string& out, std::size_t frame, std::string_view mouth) {
  out.append(std::to_string(frame)).append(1, ' ').append(mouth).append(1, '\n');
}

}  // namespace

std::string_view moho_mouth(std::string_view viseme_channel) {
  static const MouthTable table = load_mouths();
  const auto found = table.find(viseme_channel);
  if (found == table.end()) throw Error("no Moho mouth for channel '" + std::string(viseme_channel) + "'");
  return found->second;
}

std::string animation_to_moho_switch(std::span<const Channel> channels, const SampledTracks& s) {
  if (channels.size() != s.channels.size()) throw Error("the channels do not describe the sampled tracks");
  std::vector<std::pair<std::size_t, std::string_view>> visemes;  // column, its mouth
  for (std::size_t c = 0; c < channels.size(); ++c)
    if (channels[c].group == "viseme") visemes.emplace_back(c, moho_mouth(channels[c].name));
  std::string out = "MohoSwitch1\n";
  std::string_view previous;
  for (std::size_t f = 0; f < s.frame_count; ++f) {
    float strongest = 0.0f;
    std::string_view mouth = kRest;
    for (const auto& [column, its_mouth] : visemes)
      if (s.at(f, column) > strongest) {
        strongest = s.at(f, column);
        mouth = its_mouth;
      }
    if (strongest < kMohoRestBelow) mouth = kRest;
    if (f > 0 && mouth == previous) continue;
    append_switch(out, f + 1, mouth);
    previous = mouth;
  }
  // Moho holds the last mouth for ever; the frame after the last sample is past the duration,
  // where every occurrence has ended.
  if (previous != kRest) append_switch(out, s.frame_count + 1, kRest);
  return out;
}

}  // namespace rovis
