#include "rovis/tracks/expressions.hpp"

#include <algorithm>

#include "rovis/core/error.hpp"
#include "rovis/core/tsv.hpp"

namespace rovis {
namespace {

std::vector<ExpressionTrack> load_expression_channels() {
  std::vector<ExpressionTrack> out;
  for (const auto& row : parse_tsv(require_embedded_file("expressions.tsv"))) {
    if (row.fields.size() != 3) throw DataError("expressions.tsv", row.line, "expected: channel, group, articulation");
    out.push_back({std::string(row.fields[0]), std::string(row.fields[1]), std::string(row.fields[2]), {}});
  }
  for (std::size_t e = 0; e < kEmotionCount; ++e) {
    const std::string name = "emotion." + std::string(romanian_name(static_cast<Emotion>(e)));
    if (std::none_of(out.begin(), out.end(), [&](const ExpressionTrack& t) { return t.channel == name; }))
      throw DataError("expressions.tsv", 0, "no channel " + name + " for the emotion tag <" + std::string(romanian_name(static_cast<Emotion>(e))) + ">");
  }
  return out;
}

ExpressionTrack& find(std::vector<ExpressionTrack>& tracks, const std::string& channel) {
  for (auto& t : tracks)
    if (t.channel == channel) return t;
  throw DataError("expressions.tsv", 0, "channel " + channel + " is missing");
}

// The time a token happens: the start of the next phoneme after it, or the end of the last one.
struct TokenClock {
  const Utterance& u;
  const std::vector<std::pair<Seconds, Seconds>>& times;
  std::vector<std::uint32_t> first_phoneme_of_token;  // per token, the first phoneme at or after it

  TokenClock(const Utterance& utterance, const std::vector<std::pair<Seconds, Seconds>>& phoneme_times)
      : u(utterance), times(phoneme_times) {
    // Phonemes follow the tokens in order: words make their phonemes, pauses one phoneme each.
    first_phoneme_of_token.resize(u.script.tokens.size() + 1);
    std::uint32_t next = 0;
    std::uint32_t word = 0;
    for (std::size_t k = 0; k < u.script.tokens.size(); ++k) {
      first_phoneme_of_token[k] = next;
      const Token& t = u.script.tokens[k];
      if (t.kind == TokenKind::Pause) ++next;
      else if (t.kind == TokenKind::Word && word < u.words.size() && u.words[word].token == k) next = u.words[word++].phonemes_end;
    }
    first_phoneme_of_token[u.script.tokens.size()] = next;
  }

  Seconds starting_at(std::size_t token) const {
    const std::uint32_t p = first_phoneme_of_token[token];
    return p < times.size() ? times[p].first : (times.empty() ? Seconds{0.0} : times.back().second);
  }
  Seconds ending_before(std::size_t token) const {
    const std::uint32_t p = first_phoneme_of_token[token];
    return p == 0 ? Seconds{0.0} : times[p - 1].second;
  }
};

}  // namespace

BlinkTimes::BlinkTimes(std::uint64_t seed, double gap_min, double gap_max) : generator_(seed), gap_min_(gap_min), gap_max_(gap_max) {
  if (!(gap_min > 0.0) || gap_max < gap_min) throw Error("blink gaps need 0 < min <= max");
  next_ = gap();
}

double BlinkTimes::gap() {
  // [0, 1) from the top 53 bits: the same on every platform
  return gap_min_ + (gap_max_ - gap_min_) * (static_cast<double>(generator_() >> 11) * 0x1.0p-53);
}

std::vector<Seconds> blink_starts(Seconds duration, std::uint64_t seed, double gap_min, double gap_max) {
  std::vector<Seconds> starts;
  for (BlinkTimes times(seed, gap_min, gap_max); times.next() < duration; times.advance()) starts.push_back(times.next());
  return starts;
}

Occurrence blink_occurrence(Seconds start, const TimingTable& table) {
  const Seconds close{table.rule("blink_close")}, length{table.rule("blink_duration")};
  return {start, start + close, start + close, start + length, 1.0, 1.0, 1.0};
}

BlinkTimes blink_times(const ExpressionSettings& settings, const TimingTable& table) {
  return BlinkTimes(settings.blink_seed, table.rule("blink_gap_min"), table.rule("blink_gap_max"));
}

std::vector<ExpressionTrack> expression_tracks(const Utterance& u, const std::vector<std::pair<Seconds, Seconds>>& phoneme_times,
                                               Seconds duration, const ExpressionSettings& settings, const TimingTable& table) {
  if (settings.emotion_scale < 0.0) throw Error("the emotion intensity must not be negative");
  static const std::vector<ExpressionTrack> channels = load_expression_channels();  // parsed once
  std::vector<ExpressionTrack> tracks = channels;
  const TokenClock clock(u, phoneme_times);

  // Emotions: from the opening tag to the closing one, rise and fall from timing.tsv.
  const Seconds rise{table.rule("emotion_rise")}, fall{table.rule("emotion_fall")};
  std::array<std::pair<std::size_t, double>, kEmotionCount> open{};
  for (std::size_t k = 0; k < u.script.tokens.size(); ++k) {
    const Token& t = u.script.tokens[k];
    const auto e = static_cast<std::size_t>(t.emotion);
    if (t.kind == TokenKind::EmotionStart) open[e] = {k, t.value};
    if (t.kind != TokenKind::EmotionEnd || settings.emotion_scale == 0.0) continue;
    const Seconds start = clock.starting_at(open[e].first);
    const Seconds end = std::max(clock.ending_before(k), start + rise);
    const double alpha = std::min(1.0, open[e].second * settings.emotion_scale);
    find(tracks, "emotion." + std::string(romanian_name(t.emotion))).occurrences.push_back({start, start + rise, end, end + fall, alpha, 1.0, 1.0});
  }

  // Cues: each sentence that ends in ? or ! (its words since the previous sentence end).
  std::size_t sentence_start = 0;
  for (std::size_t k = 0; k < u.script.tokens.size(); ++k) {
    const Token& t = u.script.tokens[k];
    if (t.kind != TokenKind::Pause || t.cue == Cue::None) continue;
    const Seconds begin = clock.starting_at(sentence_start), end = clock.ending_before(k);
    const Seconds release{table.rule("cue_release")};
    if (end > begin && t.cue == Cue::Question)
      find(tracks, "brows.raise").occurrences.push_back({begin, end, end, end + release, table.rule("brow_raise_alpha"), table.rule("brow_raise_shape"), 1.0});
    if (end > begin && t.cue == Cue::Exclamation)
      find(tracks, "mouth.widen").occurrences.push_back({begin, std::min(end, begin + release), end, end + release, table.rule("mouth_widen_alpha"), 1.0, 1.0});
    sentence_start = k + 1;
  }

  // Blinks over the whole animation.
  if (settings.blinks) {
    auto& blink = find(tracks, "eyes.blink");
    for (BlinkTimes times = blink_times(settings, table); times.next() < duration; times.advance())
      blink.occurrences.push_back(blink_occurrence(times.next(), table));
  }
  return tracks;
}

}  // namespace rovis
