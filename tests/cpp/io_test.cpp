#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "rovis/io/json_export.hpp"

namespace rovis {
namespace {

TEST(TracksToJson, WritesOneArrayPerChannel) {
  const std::vector<Track> tracks{{"viseme.a", {{Seconds{0}, Seconds{0.1}, Seconds{0.2}, Seconds{0.3}, 1.0, 1.0, 1.0}}}};
  const auto doc = nlohmann::json::parse(tracks_to_json(sample_tracks(tracks, 10.0, Seconds{0.3})));
  EXPECT_EQ(doc["fps"], 10.0);
  EXPECT_EQ(doc["frames"], 4);
  ASSERT_EQ(doc["channels"]["viseme.a"].size(), 4u);
  EXPECT_FLOAT_EQ(doc["channels"]["viseme.a"][1].get<float>(), 1.0f);
}

TEST(LettersToJson, KeepsRomanianLettersAndSpans) {
  const auto doc = nlohmann::json::parse(letters_to_json(classify_letters(normalize_text("Ță"))));
  ASSERT_EQ(doc.size(), 2u);
  EXPECT_EQ(doc[0]["letter"], "ț");
  EXPECT_EQ(doc[0]["class"], "consonant");
  EXPECT_EQ(doc[1]["letter"], "ă");
  EXPECT_EQ(doc[1]["begin"], 1);
  EXPECT_EQ(doc[1]["end"], 2);
}

}  // namespace
}  // namespace rovis
