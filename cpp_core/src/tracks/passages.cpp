#include "rovis/tracks/passages.hpp"

#include <algorithm>

#include "rovis/core/limits.hpp"
#include "rovis/text/markup.hpp"
#include "rovis/text/normalize.hpp"

namespace rovis {

namespace {

std::size_t code_points(std::string_view utf8) {
  return static_cast<std::size_t>(std::count_if(utf8.begin(), utf8.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

// The byte of the code point `n` code points into `utf8`.
std::size_t byte_of_code_point(std::string_view utf8, std::size_t n) {
  std::size_t byte = 0;
  for (std::size_t seen = 0; byte < utf8.size(); ++byte)
    if ((static_cast<unsigned char>(utf8[byte]) & 0xC0) != 0x80 && seen++ == n) break;
  return byte;
}

}  // namespace

std::vector<TextPassage> split_into_passages(std::string_view utf8, std::size_t target_characters, std::size_t window_bytes) {
  check_text_size(utf8);  // its windows are each within the limit, the whole might not be
  std::vector<TextPassage> passages{{0, 0, 0, TextPosition{}}};
  for (std::size_t window = window_bytes;;) {
    const TextPassage start = passages.back();
    const std::string_view rest = utf8.substr(start.byte_begin);
    std::size_t size = rest.size();
    if (window < rest.size()) {
      const std::size_t line_end = rest.find('\n', window);
      if (line_end != std::string_view::npos) size = line_end + 1;
    }
    const bool final = size == rest.size();
    const std::string_view part = rest.substr(0, size);
    Script script;
    try {
      script = parse_script(normalize_text(part), final ? TextEnd::Final : TextEnd::Continues);
    } catch (const InputError& e) {  // named at its place in the whole text
      throw InputError(utf8, start.byte_begin + e.where().byte, e.reason());
    }
    // A window that goes on may end in the middle of a run of pauses: its last line only
    // starts the next window.
    const std::size_t last_line = final ? code_points(part) : code_points(part.substr(0, part.rfind('\n', size - 2) + 1));
    std::vector<std::size_t> cuts;  // code points into the window
    int open_emotions = 0;
    for (std::size_t k = 0; k + 1 < script.tokens.size(); ++k) {
      const Token& t = script.tokens[k];
      if (t.kind == TokenKind::EmotionStart) ++open_emotions;
      if (t.kind == TokenKind::EmotionEnd) --open_emotions;
      if (t.source.end > last_line) break;
      // After the last pause before a word (or an emotion's opening tag): the pause stays whole
      // in the passage it ends, and a question's or exclamation's sentence in one passage.
      const TokenKind next = script.tokens[k + 1].kind;
      const bool sentence_end = t.kind == TokenKind::Pause && t.cue != Cue::None && (next == TokenKind::Word || next == TokenKind::EmotionStart);
      if (sentence_end && open_emotions == 0 && t.source.end - (cuts.empty() ? 0 : cuts.back()) >= target_characters) cuts.push_back(t.source.end);
    }
    // The passages found; the next window starts at the last cut and reads on from there.
    std::size_t byte = 0, point = 0;
    for (const std::size_t cut : cuts) {
      byte += byte_of_code_point(part.substr(byte), cut - point);
      point = cut;
      const std::size_t at = start.byte_begin + byte;
      passages.back().byte_end = at;
      passages.push_back({at, at, start.char_begin + cut, locate(utf8, at, passages.back().origin)});
    }
    if (final) break;
    window = cuts.empty() ? window * 2 : window_bytes;  // no cut in reach: a larger window from the same start
  }
  passages.back().byte_end = utf8.size();
  return passages;
}

PassageAnimator::PassageAnimator(const AnimationSettings& settings) : settings_(settings), blinks_(blink_times(settings.expressions)) {
  if (settings.model != Model::Paper) throw Error("a text is animated a passage at a time with the paper's model only");
  speech_rate(settings_, pace_);  // the limits, before any passage
}

void PassageAnimator::measure_pace(const Utterance& passage) { time_pace(passage, pace_); }

PassageTracks PassageAnimator::animate(const Utterance& u, bool last) {
  if (rate_ == 0.0) rate_ = speech_rate(settings_, pace_);
  const std::vector<Segment> segments = engine_segments(u, settings_, rate_, state_);
  if (!last && (segments.empty() || !segments.back().pause)) throw Error("a passage other than the last must end with a pause");
  for (const Segment& s : segments)
    speech_end_ = std::max({speech_end_, s.lips.t3, s.lips.t4, s.tongue_knots.t4, s.palatal ? s.palatal_knots.t4 : Seconds{0.0}});

  AnimationSettings own = settings_;
  own.expressions.blinks = false;  // drawn here, at the whole text's moments
  PassageTracks out;
  Tracks& t = out.tracks;
  t = Tracks::from_segments(u, segments, own, nullptr, {});
  const double cut = last ? std::numeric_limits<double>::infinity() : segments.back().lips.t3.count();
  out.range = {cut_, cut};

  for (const auto& [channel, o] : carried_) t.tracks[channel].occurrences.push_back(o);
  carried_.clear();
  if (settings_.expressions.blinks) {
    const auto blink = static_cast<std::size_t>(
        std::find_if(t.channels.begin(), t.channels.end(), [](const Channel& c) { return c.name == "eyes.blink"; }) - t.channels.begin());
    if (blink == t.channels.size()) throw DataError("expressions.tsv", 0, "channel eyes.blink is missing");
    // As in the whole text, blinks start until the speech ends.
    for (const Seconds until = last ? speech_end_ : Seconds{cut}; blinks_.next() < until; blinks_.advance())
      t.tracks[blink].occurrences.push_back(blink_occurrence(blinks_.next()));
  }
  for (std::size_t c = 0; c < t.tracks.size(); ++c)
    for (const Occurrence& o : t.tracks[c].occurrences) {
      t.duration = std::max(t.duration, o.t4);
      if (o.t4.count() > cut) carried_.emplace_back(c, o);
    }
  t.index_occurrences();  // the carried occurrences come first: sorted again

  if (!last) state_ = state_after_pause(segments.back());
  cut_ = cut;
  return out;
}

}  // namespace rovis
