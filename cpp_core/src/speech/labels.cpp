// Timings from label files and markers (rovis/speech/labels.hpp).
#include "rovis/speech/labels.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>

#include "rovis/core/error.hpp"
#include "rovis/core/limits.hpp"
#include "rovis/text/normalize.hpp"

namespace rovis {
namespace {

std::vector<std::string_view> lines_of(std::string_view content) {
  std::vector<std::string_view> lines;
  while (!content.empty()) {
    const std::size_t end = content.find('\n');
    std::string_view line = content.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == std::string_view::npos) break;
    content.remove_prefix(end + 1);
  }
  return lines;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// A time in seconds, from 0 to a day (limits.hpp), all of the text a number.
double number(std::string_view s, std::string_view name, std::size_t line) {
  const std::string_view text = trimmed(s);
  try {
    return checked(parse_number(text, "a time"), limits::kTime, "a time (seconds)");
  } catch (const std::exception& e) {
    throw DataError(name, line, e.what());
  }
}

// "01:02:03,456", "02:03.456" or "03.456" in seconds (SRT and WebVTT): at most hours, minutes
// and seconds, whole hours and minutes, minutes and seconds under 60 after a colon.
double clock_time(std::string_view s, std::string_view name, std::size_t line) {
  std::string text(trimmed(s));
  std::replace(text.begin(), text.end(), ',', '.');
  std::vector<std::string_view> fields;
  for (std::string_view rest = text;;) {
    const std::size_t colon = rest.find(':');
    fields.push_back(rest.substr(0, colon));
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  std::string shown(1, '\'');  // (appended piece by piece: GCC 12 warns falsely of overlap on a chain of +)
  shown.append(trimmed(s).substr(0, 40)).append(1, '\'');
  if (fields.size() > 3) throw DataError(name, line, shown + " is not a time: write hours:minutes:seconds,milliseconds");
  double seconds = 0.0;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const bool last = f + 1 == fields.size();
    double value = 0.0;
    try {
      value = parse_number(fields[f], "a time");
    } catch (const std::exception&) {
      throw DataError(name, line, shown + " is not a time: write hours:minutes:seconds,milliseconds");
    }
    if (value < 0.0 || (!last && value != std::floor(value)) || (f > 0 && value >= 60.0))
      throw DataError(name, line, shown + " is not a time: whole hours and minutes, minutes and seconds from 0 to 59");
    seconds = seconds * 60.0 + value;
  }
  try {
    return checked(seconds, limits::kTime, "a time (seconds)");
  } catch (const Error& e) {
    throw DataError(name, line, e.what());
  }
}

// Subtitle text without its markup (<i>, <v Speaker>, {\an8}).
std::string without_tags(std::string_view s) {
  std::string out;
  char closing = 0;
  for (char c : s) {
    if (closing != 0) {
      if (c == closing) closing = 0;
      continue;
    }
    if (c == '<') closing = '>';
    else if (c == '{') closing = '}';
    else out += c;
  }
  return out;
}

bool is_silence_label(std::string_view text) {
  const std::string_view t = trimmed(text);
  return t.empty() || t == "sil" || t == "sp" || t == "spn" || t == "<eps>" || t == "#" || t == "_";
}

}  // namespace

std::vector<Label> read_audacity_labels(std::string_view content, std::string_view name) {
  std::vector<Label> labels;
  const auto lines = lines_of(content);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = lines[i];
    if (trimmed(line).empty() || line.front() == '\\') continue;  // a spectral label's frequency line
    const std::size_t tab1 = line.find('\t'), tab2 = tab1 == std::string_view::npos ? tab1 : line.find('\t', tab1 + 1);
    if (tab1 == std::string_view::npos) throw DataError(name, i + 1, "an Audacity label line is start<TAB>end<TAB>text");
    const double start = number(line.substr(0, tab1), name, i + 1);
    const double end = number(line.substr(tab1 + 1, tab2 == std::string_view::npos ? std::string_view::npos : tab2 - tab1 - 1), name, i + 1);
    const std::string text(tab2 == std::string_view::npos ? std::string_view() : trimmed(line.substr(tab2 + 1)));
    if (end < start) throw DataError(name, i + 1, "the label ends (" + show_number(end) + " s) before it starts (" + show_number(start) + " s)");
    labels.push_back({Seconds{start}, Seconds{end > start ? end : -1.0}, text});  // a point label runs to the next
  }
  return labels;
}

namespace {
// Every tier of a TextGrid: (name, labels), interval and point tiers alike.
std::vector<std::pair<std::string, std::vector<Label>>> textgrid_tiers(std::string_view content, std::string_view name) {
  // Long and short TextGrids hold the same values in the same order; the long one adds names
  // ("xmin =") and indices ("[3]:"). Read the values only: numbers, strings and flags.
  struct Value {
    std::string text;
    bool is_string;
    std::size_t line;
  };
  std::vector<Value> values;
  std::size_t line = 1;
  for (std::size_t i = 0; i < content.size();) {
    const char c = content[i];
    if (c == '\n') { ++line, ++i; continue; }
    if (c == '"') {
      std::string s;
      const std::size_t at = line;
      for (++i; i < content.size(); ++i) {
        if (content[i] == '"') {
          if (i + 1 < content.size() && content[i + 1] == '"') { s += '"', ++i; continue; }
          break;
        }
        if (content[i] == '\n') ++line;
        s += content[i];
      }
      if (i >= content.size()) throw DataError(name, at, "a string is not closed");
      ++i;
      values.push_back({s, true, at});
    } else if (c == '[') {
      while (i < content.size() && content[i] != ']') ++i;  // an index: [3]
      ++i;
    } else if (c == '<') {
      const std::size_t end = content.find('>', i);
      values.push_back({std::string(content.substr(i, end - i + 1)), false, line});
      i = end == std::string_view::npos ? content.size() : end + 1;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.') {
      std::size_t end = i;
      while (end < content.size() && (std::isdigit(static_cast<unsigned char>(content[end])) || std::strchr("-+.eE", content[end]) != nullptr)) ++end;
      values.push_back({std::string(content.substr(i, end - i)), false, line});
      i = end;
    } else {
      ++i;  // names, '=', ':' and spaces
    }
  }
  std::size_t at = 0;
  auto next = [&](bool string) -> const Value& {
    if (at >= values.size()) throw DataError(name, line, "the TextGrid ends early");
    const Value& v = values[at++];
    if (v.is_string != string) throw DataError(name, v.line, string ? "expected a string, found " + v.text : "expected a number, found \"" + v.text + "\"");
    return v;
  };
  auto seconds = [&]() { const Value& v = next(false); return number(v.text, name, v.line); };
  if (next(true).text != "ooTextFile" || next(true).text != "TextGrid") throw DataError(name, 1, "not a Praat TextGrid (File type = \"ooTextFile\", Object class = \"TextGrid\")");
  seconds(), seconds();
  if (at < values.size() && values[at].text == "<exists>") ++at;
  const auto tiers = static_cast<std::size_t>(seconds());
  std::vector<std::pair<std::string, std::vector<Label>>> out;
  for (std::size_t t = 0; t < tiers; ++t) {
    const std::string kind = next(true).text, tier_name = next(true).text;
    seconds(), seconds();
    const auto count = static_cast<std::size_t>(seconds());
    std::vector<Label> labels;
    for (std::size_t k = 0; k < count; ++k) {
      if (kind == "IntervalTier") {
        const double start = seconds(), end = seconds();
        labels.push_back({Seconds{start}, Seconds{end}, next(true).text});
      } else {
        const double time = seconds();
        labels.push_back({Seconds{time}, Seconds{-1.0}, next(true).text});
      }
    }
    out.emplace_back(kind == "IntervalTier" ? tier_name : "", std::move(labels));  // point tiers time no words
  }
  return out;
}

const std::vector<Label>* tier_named(const std::vector<std::pair<std::string, std::vector<Label>>>& tiers,
                                     std::initializer_list<std::string_view> names) {
  for (const auto& [tier, labels] : tiers)
    for (std::string_view n : names)
      if (tier == n) return &labels;
  return nullptr;
}
}  // namespace

LabelTiers read_textgrid(std::string_view content, std::string_view name) {
  const auto tiers = textgrid_tiers(content, name);
  LabelTiers out;
  if (const auto* words = tier_named(tiers, {"words", "word", "cuvinte"})) {
    out.words = *words;
  } else {
    for (const auto& [tier, labels] : tiers)
      if (!tier.empty()) {  // the first interval tier
        out.words = labels;
        break;
      }
  }
  if (const auto* phones = tier_named(tiers, {"phones", "phone", "foneme"})) out.phones = *phones;
  return out;
}

std::vector<Label> read_subtitles(std::string_view content, std::string_view name) {
  std::vector<Label> labels;
  const auto lines = lines_of(content);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t arrow = lines[i].find("-->");
    if (arrow == std::string_view::npos) continue;
    std::string_view after = trimmed(lines[i].substr(arrow + 3));
    after = after.substr(0, after.find(' '));  // WebVTT cue settings follow the end time
    Label l{Seconds{clock_time(lines[i].substr(0, arrow), name, i + 1)}, Seconds{clock_time(after, name, i + 1)}, ""};
    if (l.end < l.start)
      throw DataError(name, i + 1, "the cue ends (" + show_number(l.end.count()) + " s) before it starts (" + show_number(l.start.count()) + " s)");
    for (++i; i < lines.size() && !trimmed(lines[i]).empty(); ++i) {
      if (!l.text.empty()) l.text += ' ';
      l.text += without_tags(trimmed(lines[i]));
    }
    labels.push_back(std::move(l));
  }
  if (labels.empty()) throw DataError(name, 1, "no subtitle cues (lines with \"start --> end\")");
  return labels;
}

std::vector<Label> read_alignment_json(std::string_view content, std::string_view name) {
  const nlohmann::json j = nlohmann::json::parse(content, nullptr, false);
  // value() throws a raw type_error on anything but an object, or on a field of another type.
  if (j.is_discarded() || !j.is_object() || !j.contains("format") || j["format"] != "rovis.alignment" || !j.contains("words"))  // (== on any type, never a throw)
    throw DataError(name, 1, "not a rovis.alignment JSON file");
  std::vector<Label> labels;
  try {
    for (const auto& w : j["words"]) labels.push_back({Seconds{w.value("start", 0.0)}, Seconds{w.value("end", -1.0)}, w.value("text", "")});
  } catch (const nlohmann::json::exception&) {  // a word that is not an object, a time that is not a number
    throw DataError(name, 1, "word " + std::to_string(labels.size() + 1) + " is not {\"text\": ..., \"start\": seconds, \"end\": seconds}");
  }
  return labels;
}

namespace {
std::string lower_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string file_content(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path.string());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}
}  // namespace

LabelTiers read_label_file(const std::filesystem::path& path) {
  const std::string extension = lower_extension(path), name = path.filename().string();
  using Reader = std::vector<Label> (*)(std::string_view, std::string_view);
  Reader read = extension == ".txt" || extension == ".labels" ? read_audacity_labels
                : extension == ".srt" || extension == ".vtt"   ? read_subtitles
                : extension == ".json"                         ? read_alignment_json
                                                               : nullptr;
  if (read == nullptr && extension != ".textgrid")
    throw Error("unknown label format " + path.string() + ": use Audacity labels (.txt), a Praat TextGrid, subtitles (.srt, .vtt) or RoVis's alignment (.json)");
  const std::string content = file_content(path);
  return read == nullptr ? read_textgrid(content, name) : LabelTiers{read(content, name), {}};
}

Alignment timing_from_labels(const Utterance& u, const std::vector<Label>& given, const std::vector<Label>& phones) {
  // Times from a script or a binding are checked as a file's are: finite, from 0 to a day, and an
  // end no earlier than its start unless it is open (negative: it runs to the next label).
  for (const std::vector<Label>* tier : {&given, &phones})
    for (std::size_t i = 0; i < tier->size(); ++i) {
      const Label& l = (*tier)[i];
      const std::string which = std::string(tier == &given ? "label " : "phone label ") + std::to_string(i + 1) + " ('" + l.text.substr(0, 40) + "')";
      checked(l.start.count(), limits::kTime, which + "'s start (seconds)");
      if (!std::isfinite(l.end.count()) || l.end.count() > limits::kLongestAnimation || (l.end.count() >= 0.0 && l.end < l.start))
        throw Error(which + " ends at " + show_number(l.end.count()) + " s: an end is finite, no earlier than its start (" +
                    show_number(l.start.count()) + " s) and within a day, or negative for a label that runs to the next");
    }
  // Labels in time order; an open end runs to the next label's start.
  std::vector<Label> labels;
  for (const Label& l : given)
    if (!is_silence_label(l.text)) labels.push_back(l);
  std::stable_sort(labels.begin(), labels.end(), [](const Label& a, const Label& b) { return a.start < b.start; });
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i].end < labels[i].start) labels[i].end = i + 1 < labels.size() ? labels[i + 1].start : labels[i].start + Seconds{0.5};
  // The labels' words as the front end says them (numbers spelled out, lower case).
  std::vector<std::string> label_words;
  std::vector<std::size_t> label_of;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    try {
      const Utterance said = phonemize(labels[i].text);
      for (const Word& w : said.words) label_words.push_back(to_utf8(said.script.word(said.script.tokens[w.token]))), label_of.push_back(i);
    } catch (const InputError&) {
      label_words.push_back(labels[i].text), label_of.push_back(i);  // compared as it is
    }
  }
  const std::size_t n = u.words.size(), m = label_words.size();
  std::vector<std::string> words(n);
  for (std::size_t w = 0; w < n; ++w) words[w] = to_utf8(u.script.word(u.script.tokens[u.words[w].token]));
  // Edit distance between the two word lists: a word matches a word of the same text, stands for
  // a like one (the same first two letters: a typo, another ending), or one side lacks it. An
  // unlike word never stands for another (a filler "ăăă" for "și").
  auto replace = [&](std::size_t i, std::size_t j) -> std::uint32_t {
    if (words[i] == label_words[j]) return 0;
    return words[i].size() >= 2 && label_words[j].starts_with(std::string_view(words[i]).substr(0, 2)) ? 1 : 3;
  };
  // Words that open or close both lists alike match as they stand (an optimal alignment keeps
  // them), so the table covers only the stretch between: an aligner's labels, one a word, need none.
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> label_for(n, kNone);
  std::size_t head = 0, tail = 0;
  while (head < n && head < m && words[head] == label_words[head]) label_for[head] = label_of[head], ++head;
  while (tail < n - head && tail < m - head && words[n - 1 - tail] == label_words[m - 1 - tail]) label_for[n - 1 - tail] = label_of[m - 1 - tail], ++tail;
  const std::size_t rows = n - head - tail, columns = m - head - tail;
  std::vector<std::uint32_t> cost((rows + 1) * (columns + 1));
  auto at = [columns](std::size_t i, std::size_t j) { return i * (columns + 1) + j; };
  auto step = [&](std::size_t i, std::size_t j) { return replace(head + i, head + j); };
  for (std::size_t i = 0; i <= rows; ++i)
    for (std::size_t j = 0; j <= columns; ++j) {
      if (i == 0 || j == 0) { cost[at(i, j)] = static_cast<std::uint32_t>(i + j); continue; }
      cost[at(i, j)] = std::min({cost[at(i - 1, j - 1)] + step(i - 1, j - 1), cost[at(i - 1, j)] + 1, cost[at(i, j - 1)] + 1});
    }
  for (std::size_t i = rows, j = columns; i > 0 && j > 0;) {
    if (cost[at(i, j)] == cost[at(i - 1, j - 1)] + step(i - 1, j - 1)) --i, --j, label_for[head + i] = label_of[head + j];
    else if (cost[at(i, j)] == cost[at(i - 1, j)] + 1) --i;
    else --j;
  }
  // The engine's own durations share out each label's time.
  const Tracks engine = animate(u);
  std::vector<double> word_length(n, 0.1), phoneme_length(u.phonemes.size(), 0.05);
  for (const TimedWord& w : engine.words) word_length[w.word] = std::max(0.02, (w.end - w.start).count());
  for (const TimedPhoneme& p : engine.phonemes) phoneme_length[p.phoneme] = std::max(0.01, (p.end - p.start).count());
  Alignment out;
  out.times.word_start.assign(n, Seconds{0.0});
  out.times.word_end.assign(n, Seconds{0.0});
  out.word_confidence.assign(n, 0.0);
  std::vector<bool> timed(n, false);
  for (std::size_t w = 0; w < n;) {
    if (label_for[w] == kNone) { ++w; continue; }
    std::size_t end = w;
    double total = 0.0;
    while (end < n && label_for[end] == label_for[w]) total += word_length[end++];
    const Label& l = labels[label_for[w]];
    double t = l.start.count();
    for (std::size_t k = w; k < end; ++k) {
      const double share = (l.end - l.start).count() * word_length[k] / total;
      out.times.word_start[k] = Seconds{t}, out.times.word_end[k] = Seconds{t + share};
      t += share;
      timed[k] = true;
      out.word_confidence[k] = 1.0;
    }
    w = end;
  }
  std::string guessed;
  for (std::size_t w = 0; w < n;) {
    if (timed[w]) { ++w; continue; }
    std::size_t end = w;
    double total = 0.0;
    while (end < n && !timed[end]) total += word_length[end++];
    const double from = w > 0 ? out.times.word_end[w - 1].count() : 0.0;
    const double to = end < n ? std::max(from, out.times.word_start[end].count()) : from + total;
    double t = from;
    for (std::size_t k = w; k < end; ++k) {
      const double share = (to - from) * word_length[k] / total;
      out.times.word_start[k] = Seconds{t}, out.times.word_end[k] = Seconds{t + share};
      t += share;
      if (!guessed.empty()) guessed += ", ";
      guessed += words[k];
    }
    w = end;
  }
  if (!guessed.empty()) out.diagnostics.push_back({Diagnostic::Severity::Warning, "labels: no label times these words, so they share the time around them: " + guessed, {}});
  out.duration = n > 0 ? out.times.word_end.back() : Seconds{0.0};
  for (const Label& l : labels) out.duration = std::max(out.duration, l.end);
  // Phonemes share their word's time; pauses fill the gaps between words.
  out.times.phonemes.start.assign(u.phonemes.size(), Seconds{0.0});
  out.times.phonemes.end.assign(u.phonemes.size(), Seconds{0.0});
  for (std::size_t w = 0; w < n; ++w) {
    const Word& word = u.words[w];
    double total = 0.0;
    for (std::uint32_t p = word.phonemes_begin; p < word.phonemes_end; ++p) total += phoneme_length[p];
    double t = out.times.word_start[w].count();
    for (std::uint32_t p = word.phonemes_begin; p < word.phonemes_end; ++p) {
      const double share = (out.times.word_end[w] - out.times.word_start[w]).count() * phoneme_length[p] / total;
      out.times.phonemes.start[p] = Seconds{t}, out.times.phonemes.end[p] = Seconds{t + share};
      t += share;
    }
  }
  // A phone tier (the Montreal Forced Aligner's) times the phonemes of the words it falls in,
  // matched to RoVis's as the synthesizer's are.
  if (!phones.empty()) {
    std::vector<SpokenPhoneme> spoken;
    for (const Label& l : phones) {
      if (is_silence_label(l.text) || l.end <= l.start) continue;
      // The word the phone's middle falls in: the words are in order, so the last to start before it.
      const Seconds middle = (l.start + l.end) / 2.0;
      const auto after = std::upper_bound(out.times.word_start.begin(), out.times.word_start.end(), middle);
      if (after == out.times.word_start.begin()) continue;
      const auto w = static_cast<std::uint32_t>(after - out.times.word_start.begin() - 1);
      if (timed[w] && middle < out.times.word_end[w]) spoken.push_back({std::string(trimmed(l.text)), l.start, l.end, w});
    }
    const SpeechTimes fine = match_phonemes(u, spoken, out.duration);
    std::vector<bool> has_phones(n, false);
    for (const SpokenPhoneme& p : spoken) has_phones[p.word] = true;
    for (std::uint32_t w = 0; w < n; ++w) {
      if (!has_phones[w]) continue;
      for (std::uint32_t p = u.words[w].phonemes_begin; p < u.words[w].phonemes_end; ++p)
        out.times.phonemes.start[p] = fine.phonemes.start[p], out.times.phonemes.end[p] = fine.phonemes.end[p];
    }
  }
  for (std::size_t w = 0; w + 1 < n; ++w)
    if ((out.times.word_start[w + 1] - out.times.word_end[w]).count() >= 0.15) out.silences.emplace_back(out.times.word_end[w], out.times.word_start[w + 1]);
  time_pauses(u, out.times, out.duration);
  return out;
}

}  // namespace rovis
