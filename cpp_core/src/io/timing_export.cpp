// Alignment times as JSON, TextGrid and Audacity labels (rovis/io/timing_export.hpp).
#include "rovis/io/timing_export.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "rovis/text/normalize.hpp"

namespace rovis {
namespace {

std::string word_text(const Utterance& u, std::size_t w) { return to_utf8(u.script.word(u.script.tokens[u.words[w].token])); }

std::string seconds(Seconds t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", t.count());
  return buffer;
}

// TextGrid strings double their quotes.
std::string textgrid_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

struct Interval {
  Seconds start, end;
  std::string text;
};

// A tier's intervals cover [0, duration] without gaps: the gaps become empty intervals. Praat
// allows no interval of zero length, so a word that has none (a guess squeezed between its
// neighbours) gets a millisecond, and the words after it move on by as much: reading the file
// back must find every word.
std::string tier(const std::string& name, const std::vector<Interval>& marks, Seconds duration, std::size_t number) {
  constexpr Seconds kShortest{0.001};
  std::vector<Interval> all;
  Seconds at{0.0};
  for (const Interval& m : marks) {
    if (m.text.empty() && m.end <= m.start) continue;
    if (m.start > at + Seconds{1e-6}) all.push_back({at, m.start, ""});
    const Seconds start = std::max(at, m.start);
    all.push_back({start, std::max(m.end, start + kShortest), m.text});
    at = all.back().end;
  }
  duration = std::max(duration, at);
  if (duration > at + Seconds{1e-6}) all.push_back({at, duration, ""});
  std::string out = "    item [" + std::to_string(number) + "]:\n        class = \"IntervalTier\"\n        name = " + textgrid_string(name) +
                    "\n        xmin = 0\n        xmax = " + seconds(duration) + "\n        intervals: size = " + std::to_string(all.size()) + "\n";
  for (std::size_t i = 0; i < all.size(); ++i)
    out += "        intervals [" + std::to_string(i + 1) + "]:\n            xmin = " + seconds(all[i].start) + "\n            xmax = " +
           seconds(all[i].end) + "\n            text = " + textgrid_string(all[i].text) + "\n";
  return out;
}

}  // namespace

std::string alignment_to_json(const Utterance& u, const Alignment& a) {
  nlohmann::ordered_json j;
  j["format"] = "rovis.alignment";
  j["version"] = 1;
  j["duration"] = a.duration.count();
  nlohmann::ordered_json words = nlohmann::ordered_json::array();
  for (std::size_t w = 0; w < u.words.size(); ++w)
    words.push_back({{"text", word_text(u, w)}, {"start", a.times.word_start[w].count()}, {"end", a.times.word_end[w].count()},
                     {"confidence", a.word_confidence[w]}, {"span", {u.words[w].source.begin, u.words[w].source.end}}});
  if (a.word_fit.size() == u.words.size())
    for (std::size_t w = 0; w < u.words.size(); ++w) words[w]["fit"] = a.word_fit[w];
  if (a.word_edges.size() == u.words.size())
    for (std::size_t w = 0; w < u.words.size(); ++w)
      words[w]["edges"] = {std::string(edge_name(a.word_edges[w].first)), std::string(edge_name(a.word_edges[w].second))};
  j["words"] = words;
  nlohmann::ordered_json phonemes = nlohmann::ordered_json::array();
  for (std::size_t p = 0; p < u.phonemes.size(); ++p) {
    const Phoneme& ph = u.phonemes[p];
    const bool pause = ph.phoneme_class == PhonemeClass::Pause;
    phonemes.push_back({{"ipa", std::string(ph.ipa)}, {"start", a.times.phonemes.start[p].count()}, {"end", a.times.phonemes.end[p].count()},
                        {"word", pause ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(ph.word)}});
  }
  j["phonemes"] = phonemes;
  nlohmann::ordered_json silences = nlohmann::ordered_json::array();
  for (const auto& [s0, s1] : a.silences) silences.push_back({s0.count(), s1.count()});
  j["silences"] = silences;
  nlohmann::ordered_json diagnostics = nlohmann::ordered_json::array();
  for (const Diagnostic& d : a.diagnostics) diagnostics.push_back(d.message);
  j["diagnostics"] = diagnostics;
  if (!a.method.empty()) j["method"] = a.method;
  if (std::isfinite(a.fit)) j["fit"] = a.fit;
  return j.dump(1);
}

std::string alignment_to_textgrid(const Utterance& u, const Alignment& a) {
  std::vector<Interval> words, phones;
  for (std::size_t w = 0; w < u.words.size(); ++w) words.push_back({a.times.word_start[w], a.times.word_end[w], word_text(u, w)});
  for (std::size_t p = 0; p < u.phonemes.size(); ++p)
    if (u.phonemes[p].phoneme_class != PhonemeClass::Pause)
      phones.push_back({a.times.phonemes.start[p], a.times.phonemes.end[p], std::string(u.phonemes[p].ipa)});
  Seconds duration = a.duration;
  for (const Interval& i : words) duration = std::max(duration, i.end);
  return "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = " + seconds(duration) +
         "\ntiers? <exists>\nsize = 2\nitem []:\n" + tier("words", words, duration, 1) + tier("phones", phones, duration, 2);
}

std::string alignment_to_audacity(const Utterance& u, const Alignment& a) {
  std::string out;
  for (std::size_t w = 0; w < u.words.size(); ++w)
    out += seconds(a.times.word_start[w]) + "\t" + seconds(a.times.word_end[w]) + "\t" + word_text(u, w) + "\n";
  return out;
}

Alignment alignment_from_json(const Utterance& u, std::string_view json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("format") || j["format"] != "rovis.alignment")  // (== on any type, never a throw)
    throw DataError("alignment", 1, "not a rovis.alignment JSON document");
  try {
    const auto& words = j.at("words");
    const auto& phonemes = j.at("phonemes");
    if (words.size() != u.words.size() || phonemes.size() != u.phonemes.size())
      throw DataError("alignment", 1, "the alignment has " + std::to_string(words.size()) + " words and " + std::to_string(phonemes.size()) +
                                          " phonemes; the text has " + std::to_string(u.words.size()) + " and " + std::to_string(u.phonemes.size()));
    Alignment a;
    a.duration = Seconds{j.value("duration", 0.0)};
    for (const auto& w : words) {
      a.times.word_start.emplace_back(w.at("start").get<double>());
      a.times.word_end.emplace_back(w.at("end").get<double>());
      a.word_confidence.push_back(w.value("confidence", 1.0));
    }
    for (const auto& p : phonemes) {
      a.times.phonemes.start.emplace_back(p.at("start").get<double>());
      a.times.phonemes.end.emplace_back(p.at("end").get<double>());
    }
    for (const auto& s : j.value("silences", nlohmann::json::array())) a.silences.emplace_back(Seconds{s.at(0).get<double>()}, Seconds{s.at(1).get<double>()});
    for (const auto& d : j.value("diagnostics", nlohmann::json::array())) a.diagnostics.push_back({Diagnostic::Severity::Warning, d.get<std::string>(), {}});
    return a;
  } catch (const nlohmann::json::exception& e) {  // a field missing or of the wrong type
    throw DataError("alignment", 1, e.what());
  }
}

}  // namespace rovis
