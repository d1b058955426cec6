#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rovis/io/json_export.hpp"
#include "rovis/io/keys_document.hpp"
#include "rovis/io/moho_export.hpp"
#include "rovis/io/timing_export.hpp"
#include "rovis/speech/labels.hpp"

namespace rovis {
namespace {

// A key's six numbers in the order the documents write them, as made and as read from JSON.
std::array<double, 6> key_numbers(const Key& k) { return {k.time, k.value, k.left_time, k.left_value, k.right_time, k.right_value}; }
std::array<nlohmann::json, 6> json_key_numbers(const nlohmann::json& w) {
  return {w["time"], w["value"], w["left"][0], w["left"][1], w["right"][0], w["right"][1]};
}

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

// What a user of each format reads: the first fields or line say which format and version.
TEST(AnimationExport, JsonStartsWithFormatAndVersion) {
  const Utterance u = phonemize("mama");
  const Tracks t = animate(u);
  for (const std::string& text : {animation_to_json(t, u, t.sample(24.0)), animation_keys_to_json(t, u, fit_keys(t), 24.0)}) {
    const auto doc = nlohmann::ordered_json::parse(text);
    auto field = doc.begin();
    EXPECT_EQ(field.key(), "format");
    EXPECT_EQ(*field, "rovis.tracks");
    ++field;
    EXPECT_EQ(field.key(), "version");
    EXPECT_EQ(*field, 1);
  }
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(AnimationExport, CsvStartsWithAVersionComment) {
  const Tracks t = animate(phonemize("apa"));
  const auto lines = lines_of(animation_to_csv(t.sample(29.97)));
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[0], "# rovis.tracks 1, fps 29.97");
  EXPECT_TRUE(lines[1].starts_with("time,viseme.sil,"));
  EXPECT_EQ(lines.size(), 2 + t.sample(29.97).frame_count);
}

TEST(AnimationExport, KeysCsvHasOneRowPerKeyInSeconds) {
  const Tracks t = animate(phonemize("apa"));
  const KeySet keys = fit_keys(t);
  const auto lines = lines_of(animation_keys_to_csv(t, keys, 24.0));
  ASSERT_EQ(lines.size(), 2 + keys.key_count);
  EXPECT_EQ(lines[0], "# rovis.tracks 1, fps 24");
  EXPECT_EQ(lines[1], "channel,time,value,left_time,left_value,right_time,right_value");
  std::size_t row = 2;
  for (const auto& ck : keys.channels)
    for (const Key& k : ck.keys) {
      std::istringstream fields(lines[row++]);
      std::string name;
      std::getline(fields, name, ',');
      EXPECT_EQ(name, t.channels[ck.channel].name);
      for (const double expected : key_numbers(k)) {
        std::string field;
        std::getline(fields, field, ',');
        EXPECT_NEAR(std::stod(field), expected, 5e-7 + 1e-12) << lines[row - 1];  // six decimals
      }
    }
}

// A MohoSwitch1 file as (frame, mouth) pairs; fails the test on a line of another shape.
std::vector<std::pair<int, std::string>> switches(const std::string& text) {
  const auto lines = lines_of(text);
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return {};
  EXPECT_EQ(lines[0], "MohoSwitch1");
  std::vector<std::pair<int, std::string>> out;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    char mouth[16] = {};
    int frame = 0, consumed = 0;
    const bool parsed = std::sscanf(lines[k].c_str(), "%d %15s%n", &frame, mouth, &consumed) == 2;
    EXPECT_TRUE(parsed && static_cast<std::size_t>(consumed) == lines[k].size()) << "line " << k << ": " << lines[k];
    out.emplace_back(frame, mouth);
  }
  return out;
}

std::string moho_of(std::string_view text, double fps = 24.0) {
  const Tracks t = animate(phonemize(text));
  return animation_to_moho_switch(t.channels, t.sample(fps));
}

TEST(MohoSwitch, MamaClosesTheLipsThenOpensThemTwice) {
  const auto s = switches(moho_of("mama"));
  std::vector<std::string> mouths;
  for (const auto& [frame, mouth] : s)
    if (mouth != "rest") mouths.push_back(mouth);
  EXPECT_EQ(mouths, (std::vector<std::string>{"MBP", "AI", "MBP", "AI"}));
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.front().first, 1);
  EXPECT_EQ(s.back().second, "rest");  // the mouth closes after the last a, not left open
}

TEST(MohoSwitch, FramesIncreaseAndEveryMouthIsPapagayos) {
  const std::set<std::string> papagayo{"AI", "E", "O", "U", "etc", "FV", "L", "MBP", "WQ", "rest"};
  const Tracks t = animate(phonemize("Bună ziua! Fă-mi o floare, te rog. Ce mai faci?"));
  const auto s = switches(animation_to_moho_switch(t.channels, t.sample(30.0)));
  ASSERT_GT(s.size(), 10u);
  EXPECT_EQ(s.front().first, 1);
  std::set<std::string> seen;
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_TRUE(papagayo.contains(s[k].second)) << s[k].second;
    seen.insert(s[k].second);
    if (k == 0) continue;
    EXPECT_GT(s[k].first, s[k - 1].first);
    EXPECT_NE(s[k].second, s[k - 1].second) << "a line where the mouth did not change, frame " << s[k].first;
  }
  EXPECT_LE(s.back().first, static_cast<int>(t.sample(30.0).frame_count) + 1);
  for (const char* mouth : {"MBP", "FV", "O", "L", "AI", "E", "rest"}) EXPECT_TRUE(seen.contains(mouth)) << mouth;
}

TEST(MohoSwitch, FollowsTheFrameRate) {
  const auto at24 = switches(moho_of("Bună ziua!", 24.0)), at48 = switches(moho_of("Bună ziua!", 48.0));
  ASSERT_FALSE(at24.empty());
  ASSERT_FALSE(at48.empty());
  EXPECT_NEAR(at48.back().first - 1, 2 * (at24.back().first - 1), 2);
}

// The rule itself on hand-made weights: strongest viseme, rest below 0.1, tongue ignored.
TEST(MohoSwitch, StrongestVisemeWinsAndFaintOnesRest) {
  const std::vector<Channel> channels{{"viseme.a", "viseme", ""}, {"viseme.p_b_m", "viseme", ""}, {"tongue.rest", "tongue", ""}};
  SampledTracks s{24.0, {"viseme.a", "viseme.p_b_m", "tongue.rest"}, 6, {}};
  s.weights = {0.09f, 0.0f, 1.0f,  // too faint: rest, whatever the tongue does
               0.11f, 0.0f, 0.0f,  // AI
               0.3f, 0.5f, 1.0f,   // MBP
               0.3f, 0.5f, 1.0f,   // unchanged: no line
               0.5f, 0.5f, 0.0f,   // a tie goes to the first channel: AI
               0.2f, 0.0f, 0.0f};  // still AI; then the closing rest
  EXPECT_EQ(animation_to_moho_switch(channels, s), "MohoSwitch1\n1 rest\n2 AI\n3 MBP\n5 AI\n7 rest\n");
  EXPECT_THROW(animation_to_moho_switch(std::span(channels).first(2), s), Error);
}

TEST(MohoMouths, EveryVisemeOfTheInventoryHasAPapagayoMouth) {
  const std::set<std::string_view> papagayo{"AI", "E", "O", "U", "etc", "FV", "L", "MBP", "WQ", "rest"};
  std::set<std::string_view> used;
  std::size_t visemes = 0;
  for (const Channel& c : Inventory::romanian().channels()) {
    if (c.group != "viseme") continue;
    ++visemes;
    std::string_view mouth;
    EXPECT_NO_THROW(mouth = moho_mouth(c.name)) << c.name;
    EXPECT_TRUE(papagayo.contains(mouth)) << c.name << " -> " << mouth;
    used.insert(mouth);
  }
  EXPECT_EQ(visemes, 25u);
  EXPECT_EQ(used, papagayo);  // every drawing of the set is reachable
  EXPECT_EQ(moho_mouth("viseme.p_b_m"), "MBP");
  EXPECT_EQ(moho_mouth("viseme.f_v"), "FV");
  EXPECT_EQ(moho_mouth("viseme.sil"), "rest");
  EXPECT_EQ(moho_mouth("viseme.a"), "AI");
  EXPECT_EQ(moho_mouth("viseme.l"), "L");
  EXPECT_THROW(moho_mouth("tongue.rest"), Error);
}

// A long text is animated a passage at a time (passages.hpp, keys_document): what a user gets
// must be the whole text's animation, so every cut is checked against the text animated whole.
// The text has what crosses sentence ends: an emotion over two sentences (no cut inside it),
// a question's brows and an exclamation's widening that relax after the pause, pause tags, a
// number and an abbreviation spelled out, paragraph breaks, and a skipped symbol on a later
// line whose position the diagnostics must keep.
constexpr std::string_view kPassagesText =
    "Bună ziua! Ce mai faci? <vesel> Azi e soare. Mergem la mare. <vesel> Am 23 de ani.\n"
    "Copiii se joacă, dar mama îi cheamă.\n\nChiar acum? <pauză 0.5> Da. Ne vedem la ora 5, "
    "etc. Croitorul coase o haină 😀 nouă! Fratele meu învață.\n<trist> Plouă. <trist> Gata.";

nlohmann::json keys_document_json(std::string_view text, const AnimationSettings& settings, std::size_t passage_characters) {
  return nlohmann::json::parse(keys_document(text, settings, 0.01, KeysFormat::Json, 24.0, passage_characters).str());
}

// Times as the document writes them: six decimals, with the passages' sums a billionth apart.
constexpr double kWrittenTimes = 5e-7 + 1e-9;

void expect_whole_text_animation(const AnimationSettings& settings) {
  const std::vector<TextPassage> passages = split_into_passages(kPassagesText, 1);
  ASSERT_GE(passages.size(), 8u) << "a cut at nearly every sentence end";
  for (std::size_t k = 0; k + 1 < passages.size(); ++k) EXPECT_EQ(passages[k].byte_end, passages[k + 1].byte_begin);
  EXPECT_EQ(passages.back().byte_end, kPassagesText.size());

  const Utterance u = phonemize(kPassagesText);
  const Tracks whole = animate(u, settings);
  const nlohmann::json doc = keys_document_json(kPassagesText, settings, 1);
  EXPECT_NEAR(doc["duration"].get<double>(), whole.duration.count(), kWrittenTimes);

  const auto& words = doc["timeline"]["words"];
  ASSERT_EQ(words.size(), whole.words.size());
  for (std::size_t w = 0; w < words.size(); ++w) {
    EXPECT_EQ(words[w]["text"], whole.words[w].text);
    EXPECT_NEAR(words[w]["start"].get<double>(), whole.words[w].start.count(), kWrittenTimes) << whole.words[w].text;
    EXPECT_NEAR(words[w]["end"].get<double>(), whole.words[w].end.count(), kWrittenTimes) << whole.words[w].text;
    EXPECT_EQ(words[w]["span"][0], whole.words[w].span.begin);
  }
  const auto& phonemes = doc["timeline"]["phonemes"];
  ASSERT_EQ(phonemes.size(), whole.phonemes.size());
  for (std::size_t p = 0; p < phonemes.size(); ++p) {
    const Phoneme& ph = u.phonemes[whole.phonemes[p].phoneme];
    EXPECT_NEAR(phonemes[p]["start"].get<double>(), whole.phonemes[p].start.count(), kWrittenTimes);
    EXPECT_EQ(phonemes[p]["span"][0], ph.source.begin);
    if (ph.phoneme_class != PhonemeClass::Pause) {
      EXPECT_EQ(phonemes[p]["word"], ph.word);
    }
  }
  const auto& syllables = doc["timeline"]["syllables"];
  ASSERT_EQ(syllables.size(), whole.syllables.size());
  for (std::size_t s = 0; s < syllables.size(); ++s) EXPECT_EQ(syllables[s]["word"], whole.syllables[s].word);
  ASSERT_EQ(doc["diagnostics"].size(), whole.diagnostics.size());
  ASSERT_FALSE(whole.diagnostics.empty());
  EXPECT_EQ(doc["diagnostics"][0]["line"], whole.diagnostics[0].where.line);
  EXPECT_EQ(doc["diagnostics"][0]["column"], whole.diagnostics[0].where.column);

  // Each channel's keys, read back, stay within the tolerance of the whole text's curve at 1 kHz,
  // and run forwards in time: no doubled key where two passages meet.
  const auto& channels = doc["channels"];
  ASSERT_EQ(channels.size(), whole.channels.size());
  std::vector<std::vector<Key>> keys(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    EXPECT_EQ(channels[c]["name"], whole.channels[c].name);
    for (const auto& k : channels[c]["keys"])
      keys[c].push_back({k["time"].get<double>(), k["value"].get<double>(), k["left"][0].get<double>(), k["left"][1].get<double>(),
                         k["right"][0].get<double>(), k["right"][1].get<double>()});
    for (std::size_t k = 1; k < keys[c].size(); ++k) EXPECT_LT(keys[c][k - 1].time, keys[c][k].time) << whole.channels[c].name;
  }
  double worst = 0.0;
  std::string worst_channel;
  for (double t = 0.0; t <= whole.duration.count(); t += 0.001) {
    const std::vector<float> truth = whole.weights_at(Seconds{t});
    for (std::size_t c = 0; c < keys.size(); ++c)
      if (const double error = std::abs(evaluate_keys(keys[c], t) - truth[c]); error > worst) worst = error, worst_channel = whole.channels[c].name;
  }
  EXPECT_LE(worst, 0.0101) << worst_channel;
}

TEST(Passages, ALongTextAnimatedAPassageAtATimeIsTheWholeTextsAnimation) { expect_whole_text_animation({}); }

TEST(Passages, ThePaceAskedForIsTheWholeTextsPace) {
  AnimationSettings settings;
  settings.syllables_per_second = 7.0;
  expect_whole_text_animation(settings);
}

TEST(Passages, OnePassageWritesWhatTheInMemoryExportWrites) {
  const Utterance u = phonemize(kPassagesText);
  const Tracks t = animate(u);
  EXPECT_EQ(keys_document(kPassagesText, {}, 0.01, KeysFormat::Json, 24.0, 1u << 30).str(), animation_keys_to_json(t, u, fit_keys(t), 24.0));
  EXPECT_EQ(keys_document(kPassagesText, {}, 0.01, KeysFormat::Csv, 24.0, 1u << 30).str(), animation_keys_to_csv(t, fit_keys(t), 24.0));
}

// The fits run on other threads and join the document in order: any number of threads writes
// the same document, byte for byte, in both formats.
TEST(Passages, TheDocumentIsTheSameOnAnyNumberOfThreads) {
  for (const KeysFormat format : {KeysFormat::Json, KeysFormat::Csv}) {
    const std::string alone = keys_document(kPassagesText, {}, 0.01, format, 24.0, 1, 1).str();
    for (const unsigned threads : {2u, 3u, 8u}) EXPECT_EQ(keys_document(kPassagesText, {}, 0.01, format, 24.0, 1, threads).str(), alone) << threads;
  }
}

// Numbers are written to six decimals: each key reads back within half a millionth of what the
// fit made, and whole numbers keep ".0" in JSON.
TEST(Passages, KeysReadBackWithinHalfAMillionth) {
  const Utterance u = phonemize(kPassagesText);
  const Tracks t = animate(u);
  const KeySet keys = fit_keys(t);
  const std::string text = animation_keys_to_json(t, u, keys, 24.0);
  const nlohmann::json doc = nlohmann::json::parse(text);
  std::size_t compared = 0;
  for (const ChannelKeys& ck : keys.channels) {
    const auto& written = doc["channels"][ck.channel]["keys"];
    ASSERT_EQ(written.size(), ck.keys.size()) << t.channels[ck.channel].name;
    for (std::size_t k = 0; k < ck.keys.size(); ++k, ++compared) {
      const auto made = key_numbers(ck.keys[k]);
      const auto read = json_key_numbers(written[k]);
      for (std::size_t f = 0; f < made.size(); ++f) {
        ASSERT_TRUE(read[f].is_number_float()) << "every number has a decimal point";
        EXPECT_NEAR(read[f].get<double>(), made[f], 5e-7 + 1e-12);
      }
    }
  }
  EXPECT_GT(compared, 100u);
  EXPECT_NE(text.find("\"fps\":24.0,"), std::string::npos);
  const std::string channels = text.substr(0, text.find("\"timeline\""));
  EXPECT_EQ(channels.find("e-"), std::string::npos) << "no exponents: tiny handles are written as decimals";
}

// The same late in a long text, where times have up to five whole digits (a day is 86,400 s),
// and for weights and handles of every sign and size the fit can give, in JSON and CSV.
TEST(Passages, LateKeysReadBackWithinHalfAMillionth) {
  const Utterance u = phonemize("Bună ziua! Ce mai faci?");
  const Tracks t = animate(u);
  const KeySet fitted = fit_keys(t);
  for (const double offset : {0.0, 9.5, 99.25, 999.125, 12345.0, 86399.0}) {
    KeySet keys = fitted;
    std::size_t k = 0;
    for (ChannelKeys& ck : keys.channels)
      for (Key& key : ck.keys) {
        const double scale = (++k % 3 == 0) ? -123.456789 : 1.0;  // negative and larger handles too
        key.time += offset, key.left_time += offset, key.right_time += offset;
        key.value *= scale, key.left_value *= scale, key.right_value *= scale;
      }
    const nlohmann::json doc = nlohmann::json::parse(animation_keys_to_json(t, u, keys, 24.0));
    const auto lines = lines_of(animation_keys_to_csv(t, keys, 24.0));
    std::size_t row = 2;
    for (const ChannelKeys& ck : keys.channels) {
      const auto& written = doc["channels"][ck.channel]["keys"];
      ASSERT_EQ(written.size(), ck.keys.size());
      for (std::size_t n = 0; n < ck.keys.size(); ++n, ++row) {
        const auto made = key_numbers(ck.keys[n]);
        const auto read = json_key_numbers(written[n]);
        std::istringstream fields(lines.at(row));
        std::string field;
        std::getline(fields, field, ',');
        for (std::size_t f = 0; f < made.size(); ++f) {
          EXPECT_NEAR(read[f].get<double>(), made[f], 5e-7 + 1e-9 * std::abs(made[f])) << offset;
          std::getline(fields, field, ',');
          EXPECT_NEAR(std::stod(field), made[f], 5e-7 + 1e-9 * std::abs(made[f])) << lines.at(row);
        }
      }
    }
  }
}

// The cuts are found reading the markup a window of lines at a time: small windows must find
// the same passages (an emotion open over several lines is never cut), and an error in a later
// window is named at its place in the whole text.
TEST(Passages, SmallWindowsOfLinesCutWhereTheWholeTextWould) {
  const std::string text = std::string(kPassagesText) + "\n<vesel> Unu.\nDoi.\nTrei. <vesel>\nPatru.\n";
  const std::vector<TextPassage> whole = split_into_passages(text, 1, 1u << 30), windowed = split_into_passages(text, 1, 16);
  ASSERT_EQ(windowed.size(), whole.size());
  for (std::size_t k = 0; k < whole.size(); ++k) {
    EXPECT_EQ(windowed[k].byte_begin, whole[k].byte_begin);
    EXPECT_EQ(windowed[k].char_begin, whole[k].char_begin);
    EXPECT_EQ(windowed[k].origin.line, whole[k].origin.line);
    EXPECT_EQ(windowed[k].origin.column, whole[k].origin.column);
  }
  const std::size_t emotion = text.find("<vesel> Unu."), emotion_end = text.find("Patru.");
  for (const TextPassage& p : windowed) EXPECT_FALSE(p.byte_begin > emotion && p.byte_begin < emotion_end) << "cut inside an open emotion";
  try {
    split_into_passages("Unu.\nDoi.\nTrei.\nAzi <nutag> plouă.\n", 1, 4);
    FAIL() << "an unknown tag is an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 4u);
    EXPECT_EQ(e.where().column, 5u);
  }
  EXPECT_THROW(split_into_passages("Unu.\n<vesel> Doi.\nTrei.\n", 1, 4), InputError) << "an emotion never closed";
}

TEST(Passages, ErrorsNameTheirPlaceInTheWholeText) {
  try {
    keys_document("Bună ziua. Ce faci?\nAzi <nutag> plouă.", {}, 0.01, KeysFormat::Json, 24.0, 1);
    FAIL() << "an unknown tag is an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2u);
    EXPECT_EQ(e.where().column, 5u);
  }
  AnimationSettings cohen_massaro;
  cohen_massaro.model = Model::CohenMassaro;
  EXPECT_THROW(PassageAnimator{cohen_massaro}, Error) << "its dominances reach across every pause";
  EXPECT_THROW(keys_document("mama", {}, 1e-300, KeysFormat::Json, 24.0), Error);
}

}  // namespace
}  // namespace rovis

// Praat allows no zero-length interval: a word the timing squeezed to nothing still gets one, so
// that the TextGrid, like the Audacity labels and the JSON, holds every word when read back.
TEST(TimingExport, EveryWordSurvivesTheTextGridEvenWithNoTime) {
  const rovis::Utterance u = rovis::phonemize("Bună ziua, copii.");
  rovis::Alignment a = rovis::timing_from_labels(u, {{rovis::Seconds{0.1}, rovis::Seconds{0.5}, "bună"},
                                                     {rovis::Seconds{0.5}, rovis::Seconds{0.5}, "ziua"},
                                                     {rovis::Seconds{0.5}, rovis::Seconds{0.9}, "copii"}});
  a.times.word_start[1] = a.times.word_end[1] = a.times.word_end[0];  // squeezed to nothing
  a.duration = rovis::Seconds{1.0};
  const rovis::LabelTiers back = rovis::read_textgrid(rovis::alignment_to_textgrid(u, a), "back.TextGrid");
  std::vector<std::string> words;
  for (const rovis::Label& l : back.words)
    if (!l.text.empty()) words.push_back(l.text);
  EXPECT_EQ(words, (std::vector<std::string>{"bună", "ziua", "copii"}));
  std::istringstream audacity(rovis::alignment_to_audacity(u, a));
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(audacity), {}, '\n'), 3);
}
