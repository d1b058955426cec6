#include "rovis/text/markup.hpp"

#include <utf8proc.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <unordered_map>

#include "rovis/core/limits.hpp"
#include "rovis/core/tsv.hpp"
#include "split_words.hpp"

namespace rovis {

std::vector<std::string> number_phrase(std::string_view key);  // numbers.cpp

namespace {

constexpr std::array<std::string_view, kEmotionCount> kEmotionIds{"happy", "sad", "angry", "disgusted", "scared", "surprised"};

// ---------------------------------------------------------------------------------------------
// Data tables: emotions.tsv, punctuation.tsv, abbreviations.tsv

struct PunctuationRule {
  double pause = 0.0;
  Cue cue = Cue::None;
};

struct MarkupTables {
  std::unordered_map<std::u32string, Emotion> emotion_names;
  std::array<std::string, kEmotionCount> canonical;  // first name listed for each emotion
  std::vector<std::string> tag_names;                // canonical names, for "valid tags are"
  std::vector<std::pair<std::u32string, std::string>> all_names;  // for "did you mean"
  std::unordered_map<char32_t, PunctuationRule> punctuation;
  std::vector<std::pair<std::u32string, std::string>> abbreviations;  // longest first
  std::unordered_map<char32_t, std::vector<std::size_t>> abbreviations_by_first;  // indices, longest first
};

char32_t lower(char32_t c) {
  if (c < 0x80) return (c >= 'A' && c <= 'Z') ? c + 32 : c;
  return static_cast<char32_t>(utf8proc_tolower(static_cast<utf8proc_int32_t>(c)));
}

MarkupTables load_markup_tables() {
  MarkupTables t;
  for (const auto& row : parse_tsv(require_embedded_file("emotions.tsv"))) {
    if (row.fields.size() != 2) throw DataError("emotions.tsv", row.line, "expected: name, emotion");
    const auto id = std::find(kEmotionIds.begin(), kEmotionIds.end(), row.fields[1]);
    if (id == kEmotionIds.end()) throw DataError("emotions.tsv", row.line, "unknown emotion '" + std::string(row.fields[1]) + "'");
    const auto emotion = static_cast<Emotion>(id - kEmotionIds.begin());
    const std::u32string name = to_codes(row.fields[0]);
    if (!t.emotion_names.emplace(name, emotion).second) throw DataError("emotions.tsv", row.line, "name listed twice");
    t.all_names.emplace_back(name, std::string(row.fields[0]));
    auto& canonical = t.canonical[static_cast<std::size_t>(emotion)];
    if (canonical.empty()) {
      canonical = row.fields[0];
      t.tag_names.push_back(canonical);
    }
  }
  for (std::size_t e = 0; e < kEmotionCount; ++e)
    if (t.canonical[e].empty()) throw DataError("emotions.tsv", 0, "no name for emotion " + std::string(kEmotionIds[e]));
  for (const auto& row : parse_tsv(require_embedded_file("punctuation.tsv"))) {
    if (row.fields.size() != 3) throw DataError("punctuation.tsv", row.line, "expected: mark, pause_seconds, cue");
    const std::u32string mark = to_codes(row.fields[0]);
    if (mark.size() != 1) throw DataError("punctuation.tsv", row.line, "a mark is one character");
    PunctuationRule rule;
    const auto [ptr, ec] = std::from_chars(row.fields[1].data(), row.fields[1].data() + row.fields[1].size(), rule.pause);
    if (ec != std::errc() || rule.pause < 0.0) throw DataError("punctuation.tsv", row.line, "pause_seconds must be a number >= 0");
    const std::string_view cue = row.fields[2];
    if (cue == "none") rule.cue = Cue::None;
    else if (cue == "sentence") rule.cue = Cue::Sentence;
    else if (cue == "question") rule.cue = Cue::Question;
    else if (cue == "exclamation") rule.cue = Cue::Exclamation;
    else throw DataError("punctuation.tsv", row.line, "cue must be none, sentence, question or exclamation");
    t.punctuation[mark[0]] = rule;
  }
  for (const auto& row : parse_tsv(require_embedded_file("abbreviations.tsv"))) {
    if (row.fields.size() != 2) throw DataError("abbreviations.tsv", row.line, "expected: abbreviation, words");
    t.abbreviations.emplace_back(to_codes(row.fields[0]), std::string(row.fields[1]));
  }
  std::stable_sort(t.abbreviations.begin(), t.abbreviations.end(),
                   [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  for (std::size_t i = 0; i < t.abbreviations.size(); ++i) t.abbreviations_by_first[t.abbreviations[i].first[0]].push_back(i);
  return t;
}

const MarkupTables& markup_tables() {
  static const MarkupTables t = load_markup_tables();
  return t;
}

// ---------------------------------------------------------------------------------------------
// Character classes

bool is_letter(char32_t c) {
  if (c < 0x80) return (c | 0x20) >= 'a' && (c | 0x20) <= 'z';
  const auto cat = utf8proc_category(static_cast<utf8proc_int32_t>(c));
  return cat >= UTF8PROC_CATEGORY_LU && cat <= UTF8PROC_CATEGORY_LO;
}
bool is_combining(char32_t c) {
  if (c < 0x300) return false;
  const auto cat = utf8proc_category(static_cast<utf8proc_int32_t>(c));
  return cat == UTF8PROC_CATEGORY_MN || cat == UTF8PROC_CATEGORY_MC || cat == UTF8PROC_CATEGORY_ME;
}
bool is_digit(char32_t c) { return c >= '0' && c <= '9'; }
bool is_space(char32_t c) {
  if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') return true;
  if (c < 0x80) return false;
  const auto cat = utf8proc_category(static_cast<utf8proc_int32_t>(c));
  return cat == UTF8PROC_CATEGORY_ZS || cat == UTF8PROC_CATEGORY_ZL || cat == UTF8PROC_CATEGORY_ZP;
}
bool is_quote(char32_t c) {
  switch (c) {
    case U'"': case U'\'': case U'„': case U'”': case U'“': case U'«': case U'»': case U'‘': case U'’':
    case U'‚': case U'‹': case U'›': case U'`': case U'[': case U']': case U'{': case U'}': case U'*': case U'_':
      return true;
    default: return false;
  }
}
bool is_hyphen(char32_t c) { return c == U'-' || c == U'\u2010' || c == U'\u2011'; }

// An acute accent marks the syllabic (and stressed) vowel: haínă. Returns the plain letter.
char32_t strip_acute(char32_t c, bool& accented) {
  switch (c) {
    case U'á': accented = true; return U'a';
    case U'é': accented = true; return U'e';
    case U'í': accented = true; return U'i';
    case U'ó': accented = true; return U'o';
    case U'ú': accented = true; return U'u';
    case U'ý': accented = true; return U'y';
    case U'ắ': accented = true; return U'ă';
    default: return c;
  }
}

bool is_romanian_letter(char32_t c) {
  if (c >= 'a' && c <= 'z') return true;
  return c == U'ă' || c == U'â' || c == U'î' || c == U'ș' || c == U'ț';
}

// Foreign letters (ö, ç, ñ...) are read as their base letter.
char32_t base_letter(char32_t c) {
  if (is_romanian_letter(c)) return c;
  utf8proc_int32_t buffer[8];
  utf8proc_int32_t code = static_cast<utf8proc_int32_t>(c);
  const auto n = utf8proc_decompose_char(code, buffer, 8, UTF8PROC_DECOMPOSE, nullptr);
  if (n >= 1 && buffer[0] < 0x80) return static_cast<char32_t>(buffer[0]);
  return c;
}

std::size_t edit_distance(std::u32string_view a, std::u32string_view b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t previous = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = previous + (a[i - 1] != b[j - 1]);
      previous = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, substitution});
    }
  }
  return d[b.size()];
}

// ---------------------------------------------------------------------------------------------

class ScriptParser {
 public:
  explicit ScriptParser(const NormalizedText& text) : text_(text), units_(text.units), t_(markup_tables()) {
    // Character offset -> byte offset in the source, for InputError positions.
    char_bytes_.reserve(text.units.empty() ? 1 : text.units.back().source.end + 1);
    const auto* bytes = reinterpret_cast<const unsigned char*>(text.source.data());
    for (std::size_t b = 0; b < text.source.size(); ++b)
      if ((bytes[b] & 0xC0u) != 0x80u) char_bytes_.push_back(b);
    char_bytes_.push_back(text.source.size());
    script_.letters.reserve(units_.size());
    script_.letter_spans.reserve(units_.size());
    script_.letter_flags.reserve(units_.size());
    script_.tokens.reserve(units_.size() / 4 + 4);
  }

  Script parse(TextEnd end) {
    while (at_ < units_.size()) step();
    if (end == TextEnd::Continues) return std::move(script_);
    for (std::size_t e = 0; e < kEmotionCount; ++e)
      if (open_[e]) fail(open_at_[e], "tag <" + t_.canonical[e] + "> is never closed; close it with <" + t_.canonical[e] + "> or </" + t_.canonical[e] + ">");
    const bool has_words = std::any_of(script_.tokens.begin(), script_.tokens.end(),
                                       [](const Token& tok) { return tok.kind == TokenKind::Word; });
    if (!has_words) fail(0, units_.empty() ? "the text is empty" : "the text has no words to speak");
    return std::move(script_);
  }

 private:
  [[noreturn]] void fail(std::size_t unit_index, const std::string& message) const {
    const std::size_t c = unit_index < units_.size() ? units_[unit_index].source.begin
                                                     : (units_.empty() ? 0 : units_.back().source.end);
    throw InputError(text_.source, char_bytes_[std::min(c, char_bytes_.size() - 1)], message);
  }

  void warn(std::size_t unit_index, const std::string& message) {
    Diagnostic d;
    d.message = message;
    d.where = locate(text_.source, char_bytes_[units_[unit_index].source.begin]);
    script_.diagnostics.push_back(std::move(d));
  }

  char32_t code(std::size_t i) const { return i < units_.size() ? units_[i].code : 0; }
  Span span(std::size_t begin, std::size_t end) const {
    return {units_[begin].source.begin, units_[end - 1].source.end};
  }

  void step() {
    const char32_t c = code(at_);
    if (c == U'<') return parse_tag();
    if (c == U'\n') return parse_newlines();
    if (is_space(c) || is_quote(c)) { ++at_; return; }
    if (is_digit(c) || ((c == U'-' || c == U'−') && is_digit(code(at_ + 1)) && !previous_is_word_char())) return parse_number();
    if (is_letter(c)) {
      if (skip_url_or_handle()) return;
      if (match_abbreviation()) return;
      return parse_word();
    }
    if (c == U'@' || c == U'#') {
      if (is_letter(code(at_ + 1)) || is_digit(code(at_ + 1))) return skip_symbol_run("a handle or hashtag");
    }
    if (c == U'.' && code(at_ + 1) == U'.' && code(at_ + 2) == U'.') return punctuation(at_, at_ + 3, U'…');
    if (is_hyphen(c)) {  // a free-standing hyphen is a dash: "vine - pleacă"
      const bool spaced = (at_ == 0 || is_space(code(at_ - 1))) && is_space(code(at_ + 1));
      if (spaced) return punctuation(at_, at_ + 1, U'–');
      ++at_;
      return;
    }
    if (t_.punctuation.count(c)) return punctuation(at_, at_ + 1, c);
    return skip_symbol_run("a non-speech symbol");
  }

  bool previous_is_word_char() const {
    return at_ > 0 && (is_letter(code(at_ - 1)) || is_digit(code(at_ - 1)));
  }

  // ---- punctuation and pauses

  void punctuation(std::size_t begin, std::size_t end, char32_t mark) {
    const PunctuationRule& rule = t_.punctuation.at(mark);
    add_pause(span(begin, end), rule.pause, rule.cue);
    at_ = end;
  }

  // Runs of marks ("?!", ". ..") make one pause: the longest, with the strongest cue.
  void add_pause(Span source, double seconds, Cue cue) {
    if (!script_.tokens.empty() && script_.tokens.back().kind == TokenKind::Pause && !last_pause_from_tag_) {
      Token& previous = script_.tokens.back();
      previous.value = std::max(previous.value, seconds);
      previous.cue = std::max(previous.cue, cue);
      previous.source.end = source.end;
      return;
    }
    Token token;
    token.kind = TokenKind::Pause;
    token.source = source;
    token.value = seconds;
    token.cue = cue;
    script_.tokens.push_back(token);
    last_pause_from_tag_ = false;
  }

  void parse_newlines() {
    const std::size_t begin = at_;
    std::size_t newlines = 0;
    while (at_ < units_.size() && is_space(code(at_))) newlines += code(at_++) == U'\n';
    if (newlines >= 2) {
      const PunctuationRule& rule = t_.punctuation.at(U'¶');
      add_pause(span(begin, at_), rule.pause, rule.cue);
    }
  }

  // ---- tags

  void parse_tag() {
    const std::size_t open = at_;
    std::size_t close = at_ + 1;
    while (close < units_.size() && code(close) != U'>' && code(close) != U'<' && code(close) != U'\n') ++close;
    if (code(close) != U'>') fail(open, "'<' starts a tag that is not closed by '>' on this line");
    std::size_t i = open + 1;
    while (i < close && is_space(code(i))) ++i;
    bool closing = false;
    if (code(i) == U'/') { closing = true; ++i; }
    std::u32string name;
    while (i < close && !is_space(code(i))) name.push_back(lower(code(i++)));
    while (i < close && is_space(code(i))) ++i;
    std::string argument;
    const std::size_t argument_at = i;
    while (i < close) argument += static_cast<char>(code(i) < 0x80 ? code(i) : '?'), ++i;
    while (!argument.empty() && argument.back() == ' ') argument.pop_back();
    at_ = close + 1;
    if (name.empty()) fail(open, "empty tag; " + valid_tags());

    if (name == U"pauză" || name == U"pauza" || name == U"pause") {
      if (closing) fail(open, "a pause tag has no closing form; write <pauză 0.5>");
      const auto seconds = parse_number_argument(argument);
      if (!seconds || *seconds <= 0.0 || *seconds > 10.0)
        fail(argument.empty() ? open : argument_at, "a pause needs its length in seconds, between 0 and 10: <pauză 0.5>");
      Token token;
      token.kind = TokenKind::Pause;
      token.source = span(open, close + 1);
      token.value = *seconds;
      script_.tokens.push_back(token);
      last_pause_from_tag_ = true;
      return;
    }
    const auto found = t_.emotion_names.find(name);
    if (found == t_.emotion_names.end()) fail(open, "unknown tag <" + to_utf8(name) + ">; " + valid_tags() + suggestion(name));
    const auto e = static_cast<std::size_t>(found->second);
    double intensity = 1.0;
    if (!argument.empty()) {
      if (closing) fail(argument_at, "a closing tag takes no intensity");
      const auto value = parse_number_argument(argument);
      if (!value || *value <= 0.0 || *value > 1.0)
        fail(argument_at, "an emotion's intensity is a number above 0 and at most 1: <" + t_.canonical[e] + " 0.6>");
      intensity = *value;
    }
    Token token;
    token.source = span(open, close + 1);
    token.emotion = found->second;
    if (closing || (open_[e] && argument.empty())) {
      // The paper's syntax: the same tag opens and closes. </x> only closes.
      if (!open_[e]) fail(open, "closing tag </" + to_utf8(name) + "> has no opening <" + t_.canonical[e] + "> before it");
      token.kind = TokenKind::EmotionEnd;
      open_[e] = false;
    } else {
      if (open_[e]) fail(open, "<" + t_.canonical[e] + "> is already open; close it before opening it again");
      token.kind = TokenKind::EmotionStart;
      token.value = intensity;
      open_[e] = true;
      open_at_[e] = open;
    }
    script_.tokens.push_back(token);
  }

  static std::optional<double> parse_number_argument(std::string text) {
    std::replace(text.begin(), text.end(), ',', '.');  // Romanian decimal comma: <vesel 0,6>
    while (!text.empty() && text.back() == 's') text.pop_back();  // <pauză 0.5s>
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    // from_chars reads "nan" and "inf": neither is a length or an intensity.
    if (ec != std::errc() || ptr != text.data() + text.size() || text.empty() || !std::isfinite(value)) return std::nullopt;
    return value;
  }

  std::string valid_tags() const {
    std::string out = "valid tags are";
    for (std::size_t i = 0; i < t_.tag_names.size(); ++i) out += (i ? ", <" : " <") + t_.tag_names[i] + ">";
    return out + " (each also as </name>) and <pauză SECONDS>";
  }

  std::string suggestion(const std::u32string& name) const {
    std::size_t best = 3;  // suggest only close misspellings
    std::string nearest;
    for (const auto& [candidate, spelled] : t_.all_names) {
      const std::size_t d = edit_distance(name, candidate);
      if (d < best) { best = d; nearest = spelled; }
    }
    if (const std::size_t d = edit_distance(name, U"pauză"); d < best) nearest = "pauză 0.5";
    return nearest.empty() ? "" : "; did you mean <" + nearest + ">?";
  }

  // ---- symbols, links

  void skip_symbol_run(const char* what) {
    const std::size_t begin = at_;
    if (is_letter(code(at_)) || code(at_) == U'@' || code(at_) == U'#') {
      while (at_ < units_.size() && !is_space(code(at_))) ++at_;
      // Trailing punctuation after a link still counts as punctuation: "vezi www.x.ro."
      while (at_ > begin + 1 && t_.punctuation.count(code(at_ - 1))) --at_;
    } else {
      ++at_;
    }
    std::string snippet;
    for (std::size_t i = begin; i < at_ && i < begin + 40; ++i) snippet += to_utf8(std::u32string(1, code(i)));
    warn(begin, std::string("skipped ") + what + ": " + snippet);
  }

  bool starts_with_at(std::size_t i, std::u32string_view prefix) const {
    if (i + prefix.size() > units_.size()) return false;
    for (std::size_t k = 0; k < prefix.size(); ++k)
      if (lower(code(i + k)) != prefix[k]) return false;
    return true;
  }

  bool skip_url_or_handle() {
    if (starts_with_at(at_, U"http://") || starts_with_at(at_, U"https://") || starts_with_at(at_, U"www.")) {
      skip_symbol_run("a link");
      return true;
    }
    return false;
  }

  // ---- abbreviations

  bool match_abbreviation() {
    if (previous_is_word_char()) return false;
    const auto candidates = t_.abbreviations_by_first.find(lower(code(at_)));
    if (candidates == t_.abbreviations_by_first.end()) return false;
    for (std::size_t index : candidates->second) {
      const auto& [abbreviation, words] = t_.abbreviations[index];
      if (at_ + abbreviation.size() > units_.size()) continue;
      // A sentence may start with one: "Dl." matches "dl.".
      bool same = true;
      for (std::size_t k = 0; k < abbreviation.size() && same; ++k) same = lower(code(at_ + k)) == abbreviation[k];
      if (!same) continue;
      const char32_t after = code(at_ + abbreviation.size());
      if (is_letter(after) || is_digit(after)) continue;
      add_spelled_words(split_words(words), span(at_, at_ + abbreviation.size()));
      at_ += abbreviation.size();
      // "etc." at the end of a sentence also ends it.
      if (abbreviation.back() == U'.' && (at_ >= units_.size() || code(at_) == U'\n'))
        add_pause(span(at_ - 1, at_), t_.punctuation.at(U'.').pause, Cue::Sentence);
      return true;
    }
    return false;
  }

  void add_spelled_words(const std::vector<std::string>& words, Span source) {
    for (const auto& w : words) {
      Token token;
      token.kind = TokenKind::Word;
      token.source = source;
      token.spelled_out = true;
      token.letters_begin = static_cast<std::uint32_t>(script_.letters.size());
      for (const auto& unit : normalize_text(w).units) {
        script_.letters.push_back(unit.code);
        script_.letter_spans.push_back(source);
        script_.letter_flags.push_back(0);
      }
      token.letters_end = static_cast<std::uint32_t>(script_.letters.size());
      script_.tokens.push_back(token);
    }
  }

  // ---- words

  void parse_word() {
    Token token;
    token.kind = TokenKind::Word;
    token.letters_begin = static_cast<std::uint32_t>(script_.letters.size());
    const std::size_t begin = at_;
    std::uint8_t pending_flags = 0;
    while (at_ < units_.size()) {
      const char32_t c = code(at_);
      if (is_letter(c)) {
        bool accented = false;
        const char32_t plain = base_letter(strip_acute(lower(c), accented));
        script_.letters.push_back(plain);
        script_.letter_spans.push_back(units_[at_].source);
        script_.letter_flags.push_back(static_cast<std::uint8_t>((accented ? kLetterAccented : 0) | pending_flags));
        pending_flags = 0;
        ++at_;
      } else if (is_combining(c)) {  // a combining acute after a vowel (î́) marks it too
        if (c == U'\u0301' && !script_.letter_flags.empty()) script_.letter_flags.back() |= kLetterAccented;
        if (!script_.letter_spans.empty()) script_.letter_spans.back().end = units_[at_].source.end;
        ++at_;
      } else if ((is_hyphen(c) || c == U'\'' || c == U'’') && is_letter(code(at_ + 1))) {
        ++at_;  // s-a, într-o, dă-mi: one phonological word
        if (is_hyphen(c)) pending_flags = kLetterAfterHyphen;
      } else {
        break;
      }
    }
    token.letters_end = static_cast<std::uint32_t>(script_.letters.size());
    token.source = span(begin, at_);
    // No Romanian word comes near this (limits.hpp); a run of letters this long is not a word,
    // and the stages after would spend quadratic time on it.
    if (token.letters_end - token.letters_begin > limits::kLongestWord)
      fail(begin, "a word of " + std::to_string(token.letters_end - token.letters_begin) + " letters; at most " +
                      std::to_string(limits::kLongestWord) + " are read as one word (put spaces between words)");
    script_.tokens.push_back(token);
  }

  // ---- numbers

  void parse_number() {
    const std::size_t begin = at_;
    bool negative = false;
    if (code(at_) == U'-' || code(at_) == U'−') { negative = true; ++at_; }
    std::uint64_t value = 0;
    bool overflow = false;
    std::string digits;
    auto read_digits = [&] {
      while (is_digit(code(at_))) {
        digits += static_cast<char>(code(at_));
        if (value > 99'999'999'999'999ull) overflow = true;
        else value = value * 10 + (code(at_) - U'0');
        ++at_;
      }
    };
    read_digits();
    // 1.000.000: a dot followed by exactly three digits groups thousands.
    while (code(at_) == U'.' && is_digit(code(at_ + 1)) && is_digit(code(at_ + 2)) && is_digit(code(at_ + 3)) &&
           !is_digit(code(at_ + 4))) {
      ++at_;
      read_digits();
    }
    std::vector<std::string> words;
    if (negative) words = number_phrase("minus");
    auto append = [&](const std::vector<std::string>& more) { words.insert(words.end(), more.begin(), more.end()); };

    // Ordinals as written: "al 2-lea", "a 3-a".
    if (!negative && is_hyphen(code(at_)) && starts_with_at(at_ + 1, U"lea") && !is_letter(code(at_ + 4))) {
      append(ordinal_words(value, false));
      at_ += 4;
    } else if (!negative && is_hyphen(code(at_)) && lower(code(at_ + 1)) == U'a' && !is_letter(code(at_ + 2))) {
      append(ordinal_words(value, true));
      at_ += 2;
    } else if (overflow) {
      for (char d : digits) append(cardinal_words(static_cast<std::uint64_t>(d) - '0'));
    } else {
      append(cardinal_words(value));
      // 3,5: a decimal comma directly between digits. Leading zeros are read: 3,05.
      if (code(at_) == U',' && is_digit(code(at_ + 1))) {
        ++at_;
        append(number_phrase("comma"));
        std::string decimals;
        while (is_digit(code(at_))) decimals += static_cast<char>(code(at_++));
        std::size_t zeros = 0;
        while (zeros + 1 < decimals.size() && decimals[zeros] == '0') ++zeros;
        for (std::size_t z = 0; z < zeros; ++z) append(cardinal_words(0));
        if (decimals.size() - zeros <= 9) append(cardinal_words(std::stoull(decimals.substr(zeros))));
        else for (std::size_t k = zeros; k < decimals.size(); ++k) append(cardinal_words(static_cast<std::uint64_t>(decimals[k]) - '0'));
      }
      if (code(at_) == U'%' || (is_space(code(at_)) && code(at_ + 1) == U'%')) {
        at_ += code(at_) == U'%' ? std::size_t{1} : std::size_t{2};
        append(number_phrase("percent"));
      }
    }
    add_spelled_words(words, span(begin, at_));
  }

  const NormalizedText& text_;
  const std::vector<TextUnit>& units_;
  const MarkupTables& t_;
  std::vector<std::size_t> char_bytes_;
  Script script_;
  std::size_t at_ = 0;
  std::array<bool, kEmotionCount> open_{};
  std::array<std::size_t, kEmotionCount> open_at_{};
  bool last_pause_from_tag_ = false;
};

}  // namespace

std::string_view to_string(Emotion e) noexcept { return kEmotionIds[static_cast<std::size_t>(e)]; }

std::string_view romanian_name(Emotion e) noexcept { return markup_tables().canonical[static_cast<std::size_t>(e)]; }

std::string_view to_string(Cue c) noexcept {
  switch (c) {
    case Cue::None: return "none";
    case Cue::Sentence: return "sentence";
    case Cue::Question: return "question";
    case Cue::Exclamation: return "exclamation";
  }
  return "none";
}

std::string_view to_string(TokenKind k) noexcept {
  switch (k) {
    case TokenKind::Word: return "word";
    case TokenKind::Pause: return "pause";
    case TokenKind::EmotionStart: return "emotion_start";
    case TokenKind::EmotionEnd: return "emotion_end";
  }
  return "word";
}

Script parse_script(const NormalizedText& text, TextEnd end) { return ScriptParser(text).parse(end); }

}  // namespace rovis
