#include "rovis/io/json_export.hpp"
#include "rovis/io/keys_document.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>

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

namespace {
nlohmann::ordered_json span(const Span& s) { return nlohmann::ordered_json::array({s.begin, s.end}); }

nlohmann::ordered_json diagnostics_json(const std::vector<Diagnostic>& diagnostics) {
  auto out = nlohmann::ordered_json::array();
  for (const auto& d : diagnostics) out.push_back({{"message", d.message}, {"line", d.where.line}, {"column", d.where.column}});
  return out;
}
}  // namespace

std::string utterance_to_json(const Utterance& u) {
  using nlohmann::ordered_json;
  ordered_json words = ordered_json::array();
  for (const auto& w : u.words) {
    ordered_json phonemes = ordered_json::array();
    for (std::uint32_t p = w.phonemes_begin; p < w.phonemes_end; ++p) {
      const Phoneme& ph = u.phonemes[p];
      ordered_json j{{"ipa", std::string(ph.ipa)}, {"class", std::string(to_string(ph.phoneme_class))},
                     {"syllable", ph.syllable - w.syllables_begin}, {"span", span(ph.source)}};
      if (ph.stressed) j["stressed"] = true;
      phonemes.push_back(std::move(j));
    }
    ordered_json syllables = ordered_json::array();
    for (std::uint32_t s = w.syllables_begin; s < w.syllables_end; ++s)
      syllables.push_back(to_utf8(u.syllable_letters(u.syllables[s])));
    words.push_back({{"text", to_utf8(u.script.word(u.script.tokens[w.token]))},
                     {"span", span(w.source)},
                     {"syllables", std::move(syllables)},
                     {"phonemes", std::move(phonemes)}});
  }
  ordered_json events = ordered_json::array();
  for (const auto& t : u.script.tokens) {
    if (t.kind == TokenKind::Word) continue;
    ordered_json e{{"kind", std::string(to_string(t.kind))}, {"span", span(t.source)}};
    if (t.kind == TokenKind::Pause) {
      e["seconds"] = t.value;
      e["cue"] = std::string(to_string(t.cue));
    } else {
      e["emotion"] = std::string(to_string(t.emotion));
      if (t.kind == TokenKind::EmotionStart) e["intensity"] = t.value;
    }
    events.push_back(std::move(e));
  }
  const ordered_json doc{{"words", std::move(words)}, {"events", std::move(events)},
                         {"diagnostics", diagnostics_json(u.script.diagnostics)}};
  return doc.dump();
}

namespace {
nlohmann::ordered_json timeline_json(const Tracks& t, const Utterance& u) {
  using nlohmann::ordered_json;
  ordered_json words = ordered_json::array();
  for (const auto& w : t.words)
    words.push_back({{"text", w.text}, {"start", w.start.count()}, {"end", w.end.count()}, {"span", span(w.span)}});
  ordered_json syllables = ordered_json::array();
  for (const auto& s : t.syllables)
    syllables.push_back({{"text", s.text}, {"start", s.start.count()}, {"end", s.end.count()}, {"word", s.word}, {"span", span(s.span)}});
  ordered_json phonemes = ordered_json::array();
  for (const auto& p : t.phonemes) {
    const Phoneme& ph = u.phonemes[p.phoneme];
    ordered_json j{{"ipa", std::string(ph.ipa)}, {"start", p.start.count()}, {"end", p.end.count()}, {"span", span(ph.source)}};
    if (ph.phoneme_class == PhonemeClass::Pause) j["word"] = nullptr;
    else j["word"] = ph.word;
    phonemes.push_back(std::move(j));
  }
  return {{"words", std::move(words)}, {"syllables", std::move(syllables)}, {"phonemes", std::move(phonemes)}};
}

// Both JSON forms: identification first, then the channels (samples or keys) and the timeline.
std::string animation_document(const Tracks& t, const Utterance& u, double fps, nlohmann::ordered_json channels) {
  const nlohmann::ordered_json doc{{"format", std::string(kTracksFormat)}, {"version", kTracksVersion}, {"fps", fps},
                                   {"duration", t.duration.count()}, {"channels", std::move(channels)},
                                   {"timeline", timeline_json(t, u)}, {"diagnostics", diagnostics_json(t.diagnostics)}};
  return doc.dump();
}

}  // namespace

std::string tracks_csv_version_line(double fps) {
  char line[64];
  std::snprintf(line, sizeof line, "# %.*s %d, fps %g\n", static_cast<int>(kTracksFormat.size()), kTracksFormat.data(),
                kTracksVersion, fps);
  return line;
}

std::string animation_to_json(const Tracks& t, const Utterance& u, const SampledTracks& s) {
  using nlohmann::ordered_json;
  ordered_json channels = ordered_json::array();
  for (std::size_t c = 0; c < t.channels.size(); ++c) {
    auto samples = ordered_json::array();
    for (std::size_t f = 0; f < s.frame_count; ++f) samples.push_back(s.at(f, c));
    channels.push_back({{"name", t.channels[c].name}, {"group", t.channels[c].group}, {"samples", std::move(samples)}});
  }
  return animation_document(t, u, s.fps, std::move(channels));
}

std::string animation_keys_to_json(const Tracks& t, const Utterance& u, const KeySet& keys, double fps) {
  KeysDocument document(KeysFormat::Json, fps);
  document.add(t, u, keys);
  return document.str();
}

std::string animation_to_csv(const SampledTracks& s) {
  std::string out = tracks_csv_version_line(s.fps);
  out.append("time");
  for (const auto& c : s.channels) out.append(1, ',').append(c);
  out.append(1, '\n');
  char number[32];
  for (std::size_t f = 0; f < s.frame_count; ++f) {
    std::snprintf(number, sizeof number, "%.6g", static_cast<double>(f) / s.fps);
    out.append(number);
    for (std::size_t c = 0; c < s.channels.size(); ++c) {
      std::snprintf(number, sizeof number, ",%.5g", static_cast<double>(s.at(f, c)));
      out.append(number);
    }
    out.append(1, '\n');
  }
  return out;
}

std::string animation_keys_to_csv(const Tracks& t, const KeySet& keys, double fps) {
  KeysDocument document(KeysFormat::Csv, fps);
  document.add(t, Utterance{}, keys);  // CSV has no timeline: the utterance is not read
  return document.str();
}

}  // namespace rovis
