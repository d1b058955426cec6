#include "rovis/io/json_export.hpp"

#include <nlohmann/json.hpp>

namespace rovis {
std::string tracks_to_json(const SampledTracks& tracks) {
  nlohmann::ordered_json channels = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < tracks.channels.size(); ++c) {
    auto values = nlohmann::json::array();
    for (std::size_t f = 0; f < tracks.frame_count; ++f) values.push_back(tracks.at(f, c));
    channels[tracks.channels[c]] = std::move(values);
  }
  nlohmann::ordered_json doc;
  doc["fps"] = tracks.fps;
  doc["frames"] = tracks.frame_count;
  doc["channels"] = std::move(channels);
  return doc.dump();
}

std::string letters_to_json(std::span<const Letter> letters) {
  auto doc = nlohmann::ordered_json::array();
  for (const auto& letter : letters)
    doc.push_back({{"letter", to_utf8(std::u32string(1, letter.code))},
                   {"class", std::string(to_string(letter.letter_class))},
                   {"begin", letter.source.begin},
                   {"end", letter.source.end}});
  return doc.dump();
}

}  // namespace rovis
