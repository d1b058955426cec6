// Timing an utterance to a recorded voice (rovis/speech/align.hpp).
#include "rovis/speech/align.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include "rovis/core/limits.hpp"
#include "rovis/core/tsv.hpp"
#include "rovis/speech/acoustic.hpp"
#include "rovis/speech/dtw.hpp"
#include "rovis/speech/features.hpp"
#include "rovis/speech/labels.hpp"
#include "rovis/text/normalize.hpp"

namespace rovis {
namespace {

constexpr double kHop = Features::kHop;
constexpr std::size_t kMargin = 5;  // frames of silence kept round the speech on both sides
constexpr double kLongPause = 0.25;  // seconds: a silence this long is a pause wherever it falls

// Synthesized time -> recorded time along the warp path: each synthesized frame's mean recorded
// frame, interpolated between frames; outside the path, time runs on at the same rate.
class PathMap {
 public:
  explicit PathMap(const WarpPath& path) : first_(path.a.front()) {
    const std::size_t frames = path.a.back() - first_ + 1;
    std::vector<double> sum(frames, 0.0), count(frames, 0.0);
    for (std::size_t k = 0; k < path.a.size(); ++k) sum[path.a[k] - first_] += path.b[k], count[path.a[k] - first_] += 1.0;
    mean_.resize(frames);
    for (std::size_t i = 0; i < frames; ++i) mean_[i] = sum[i] / count[i];
  }
  Seconds operator()(Seconds synthesized) const {
    const double x = synthesized.count() / kHop - static_cast<double>(first_);
    if (x <= 0.0) return Seconds{std::max(0.0, (mean_.front() + x) * kHop)};
    if (x >= static_cast<double>(mean_.size() - 1)) return Seconds{(mean_.back() + x - static_cast<double>(mean_.size() - 1)) * kHop};
    const auto i = static_cast<std::size_t>(x);
    const double f = x - static_cast<double>(i);
    return Seconds{(mean_[i] * (1.0 - f) + mean_[i + 1] * f) * kHop};
  }

 private:
  std::size_t first_;
  std::vector<double> mean_;
};

// Whether a word's first phoneme is loud enough for the silence before it to end exactly where
// it starts: a vowel or a sonorant (a weak fricative's start may stay under the threshold).
bool loud_onset(const Utterance& u, const Word& w) {
  if (w.phonemes_begin == w.phonemes_end) return false;
  const Phoneme& p = u.phonemes[w.phonemes_begin];
  if (p.phoneme_class != PhonemeClass::Consonant) return true;
  return p.ipa == "m" || p.ipa == "n" || p.ipa == "l" || p.ipa == "r";
}

// Moves `t` from the word's interval [from0, from1] to [to0, to1], in proportion.
Seconds rescaled(Seconds t, Seconds from0, Seconds from1, Seconds to0, Seconds to1) {
  if (from1 <= from0) return to0;
  return to0 + (t - from0) * ((to1 - to0) / (from1 - from0));
}

// The time warp against a synthesized voice: the fallback without an acoustic model.
Alignment warp_alignment(const Utterance& u, const Sound& recording, const AlignSettings& settings) {
  const Synthesis tts = synthesize(u, settings.voice);
  const Features a = speech_features(resampled(tts.sound, kAnalysisRate));
  const Features b = speech_features(resampled(recording, kAnalysisRate));
  const auto [b_first, b_last] = speech_span(b);
  if (b_first > b_last) throw Error("the recording has no speech in it: it is silent or empty");
  auto [a_first, a_last] = speech_span(a);
  if (a_first > a_last) a_first = 0, a_last = a.frames() - 1;
  const std::size_t a0 = a_first >= kMargin ? a_first - kMargin : 0, a1 = std::min(a.frames(), a_last + 1 + kMargin);
  const std::size_t b0 = b_first >= kMargin ? b_first - kMargin : 0, b1 = std::min(b.frames(), b_last + 1 + kMargin);
  const WarpPath path = warp_features(a, a0, a1, b, b0, b1, settings.radius);
  const PathMap to_recording(path);

  Alignment out;
  out.duration = Seconds{recording.seconds()};
  out.silences = silences(b, settings.shortest_pause);
  const std::size_t words = u.words.size();
  std::vector<Seconds> mapped_start(words), mapped_end(words);
  for (std::size_t w = 0; w < words; ++w) {
    mapped_start[w] = to_recording(tts.times.word_start[w]);
    mapped_end[w] = std::max(mapped_start[w], to_recording(tts.times.word_end[w]));
  }
  std::vector<Seconds> start = mapped_start, end = mapped_end;
  // A silence inside the speech is a pause when it is long, or when the synthesizer paused there
  // too (a weak fricative or a stop's closure is quiet for a while as well). A word end the warp
  // put well inside it moves back to its start (not one near its start: a fading vowel, or a
  // reverberant room's tail, keeps the silence's start late); the next word starts no earlier
  // than its end.
  const Seconds speech_start{static_cast<double>(b_first) * kHop}, speech_end{static_cast<double>(b_last + 1) * kHop};
  std::vector<bool> tts_pause(words, false);  // after word w
  for (std::size_t w = 0; w + 1 < words; ++w) tts_pause[w] = (tts.times.word_start[w + 1] - tts.times.word_end[w]).count() >= 0.05;
  for (const auto& [s0, s1] : out.silences) {
    if (s0 <= speech_start || s1 >= speech_end) continue;
    const Seconds centre = (s0 + s1) / 2.0;
    std::size_t best = words;
    double distance = std::max(0.25, (s1 - s0).count() / 2 + 0.15);
    for (std::size_t w = 0; w + 1 < words; ++w) {
      const double d = std::abs(((end[w] + start[w + 1]) / 2.0 - centre).count());
      if (d < distance) distance = d, best = w;
    }
    if (best == words || ((s1 - s0).count() < kLongPause && !tts_pause[best])) continue;
    if (end[best] > s0 + Seconds{0.08}) end[best] = s0;  // a fading vowel runs on below the threshold: trust the warp near the edge
    // A word that starts loud (a vowel, m n l r) starts where the silence ends: the warp may
    // have given its first frames to a like sound before the pause (era | acoperit).
    start[best + 1] = loud_onset(u, u.words[best + 1]) ? s1 : std::max(start[best + 1], s1);
  }
  start.front() = std::max(start.front(), std::min(speech_start, start.front() + Seconds{0.3}));
  end.back() = std::min(end.back(), std::max(speech_end, end.back() - Seconds{0.3}));
  for (std::size_t w = 0; w < words; ++w) {  // keep the words in order after the moves
    if (w > 0) start[w] = std::max(start[w], end[w - 1]);
    end[w] = std::max(end[w], start[w]);
  }
  out.times.word_start = start;
  out.times.word_end = end;

  // Phonemes: carried across the path, then moved with their word.
  const std::size_t n = u.phonemes.size();
  out.times.phonemes.start.assign(n, Seconds{0.0});
  out.times.phonemes.end.assign(n, Seconds{0.0});
  for (std::size_t w = 0; w < words; ++w)
    for (std::uint32_t p = u.words[w].phonemes_begin; p < u.words[w].phonemes_end; ++p) {
      auto move = [&](Seconds t) { return std::clamp(rescaled(to_recording(t), mapped_start[w], mapped_end[w], start[w], end[w]), start[w], end[w]); };
      out.times.phonemes.start[p] = move(tts.times.phonemes.start[p]);
      out.times.phonemes.end[p] = std::max(out.times.phonemes.start[p], move(tts.times.phonemes.end[p]));
    }
  time_pauses(u, out.times, out.duration);

  // Confidence: how well the word's frames matched, against the whole path's median.
  std::vector<float> costs = path.cost;
  const auto middle = costs.begin() + static_cast<std::ptrdiff_t>(costs.size() / 2);
  std::nth_element(costs.begin(), middle, costs.end());
  const double median = middle == costs.end() ? 1.0 : std::max(1e-6, static_cast<double>(*middle));
  const double synthesized = static_cast<double>(a_last + 1 - a_first) * kHop, recorded = (speech_end - speech_start).count();
  const double ratio = recorded / std::max(1e-3, synthesized);
  out.word_confidence.assign(words, 0.0);
  for (std::size_t w = 0; w < words; ++w) {
    const auto first = static_cast<std::uint32_t>(tts.times.word_start[w].count() / kHop), last = static_cast<std::uint32_t>(tts.times.word_end[w].count() / kHop);
    // path.a only grows: the word's steps are one run of it.
    const auto from = std::lower_bound(path.a.begin(), path.a.end(), first), to = std::upper_bound(from, path.a.end(), last);
    const auto begin = path.cost.begin() + (from - path.a.begin()), stop = path.cost.begin() + (to - path.a.begin());
    const double sum = std::accumulate(begin, stop, 0.0), count = static_cast<double>(stop - begin);
    double c = count > 0.0 ? std::exp(-1.5 * std::max(0.0, sum / count / median - 1.0)) : 0.0;
    // A word squeezed or stretched far beyond the recording's pace is suspect.
    const double own = (end[w] - start[w]).count() / std::max(1e-3, (tts.times.word_end[w] - tts.times.word_start[w]).count()) / ratio;
    if (own < 1.0 / 3.0 || own > 3.0) c *= 0.5;
    out.word_confidence[w] = c;
  }
  if (ratio > 2.5 || ratio < 0.4) {
    const std::string what = ratio > 2.5 ? "the recording's speech lasts " + std::to_string(ratio).substr(0, 4) + " times the text's: is the text missing words?"
                                         : "the text takes " + std::to_string(1.0 / ratio).substr(0, 4) + " times longer to say than the recording's speech: does the recording hold all of it?";
    out.diagnostics.push_back({Diagnostic::Severity::Warning, "alignment: " + what, {}});
    for (double& c : out.word_confidence) c *= ratio > 5.0 || ratio < 0.2 ? 0.2 : 0.5;
  }
  const double mean = std::accumulate(out.word_confidence.begin(), out.word_confidence.end(), 0.0) / static_cast<double>(words);
  if (mean < 0.35)
    out.diagnostics.push_back({Diagnostic::Severity::Warning, "alignment: low confidence (" + std::to_string(mean).substr(0, 4) + "): check that the text is what the recording says", {}});
  out.method = "warp";
  return out;
}

// Calibrated on the development recordings (docs/audio.md, benchmarks/align_human.py). A whole
// text that matches fits at -1.6 to -3.1 nats a frame; another sentence of the same length
// needed the wide search, or fitted at -5.7.
// A whole text fitting worse than this is not what was said: nearer the wrong texts (-5.7) than
// the right ones, since other speakers and rooms than the development speaker's fit worse.
constexpr double kWrongText = -4.5;
constexpr double kTextSpread = 0.3;  // the text's part of each confidence: 0.5 at kWrongText, 0.02 at -5.7
// A word's own fit is a few frames' worth, noisy for a short word (the 236 words of the 26
// development recordings fit at -1 to -9.6, the worst all under 210 ms: au, are, trei). It is
// pulled toward the text's fit as if 20 frames of the text's were added; then the words said
// fit at -5.3 and above, and a word swapped for another of the same length at -5.4 to -6.5.
constexpr double kFitPrior = 20.0;      // frames
constexpr double kConfidentFit = -6.5;  // nats a frame: the word's part 0.5 here
constexpr double kFitSpread = 0.4;      // -5.3 gives 0.95, -7 gives 0.22
constexpr double kWrongWord = 0.1;      // a word whose own fit gives less is named in the diagnostic
// Speech the text lacks: loud time on silence or noise beyond a second and a tenth of the
// recording (breaths, and a synthesizer's weak vowels before pauses, stay under it).
Seconds untranscribed_limit_of(Seconds recording) { return std::max(Seconds{1.0}, 0.1 * recording); }

// The chance that an edge of each kind lies within 20 ms of a hand annotation (boundary_confidence.tsv).
double edge_rate(EdgeKind kind) {
  static const auto rates = [] {
    std::map<std::string, double, std::less<>> out;
    for (const TsvRow& row : parse_tsv(require_embedded_file("boundary_confidence.tsv"))) {
      if (row.fields.size() < 2) throw DataError("boundary_confidence.tsv", row.line, "expected kind <TAB> rate");
      double rate = 0.0;
      try {
        rate = parse_number(row.fields[1], "a rate");  // strict, as every number RoVis reads
      } catch (const std::invalid_argument& e) {
        throw DataError("boundary_confidence.tsv", row.line, e.what());
      }
      if (!(rate > 0.0 && rate <= 1.0)) throw DataError("boundary_confidence.tsv", row.line, "a rate must lie in (0, 1]");
      out.emplace(std::string(row.fields[0]), rate);
    }
    return out;
  }();
  const auto found = rates.find(edge_name(kind));
  if (found == rates.end()) throw DataError("boundary_confidence.tsv", 0, "no rate for the edge kind '" + std::string(edge_name(kind)) + "'");
  return found->second;
}

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

std::string fixed(double x, int decimals) {
  char out[32];
  std::snprintf(out, sizeof out, "%.*f", decimals, x);
  return out;
}

// The acoustic aligner's result as an alignment, or nothing (with the reason in `notes`) when the
// text does not fit the recording or no model is installed: then the warp times the words.
// `run` aligns with a model's folder.
template <typename RunAcoustic>
std::optional<Alignment> acoustic_alignment(const Utterance& u, const AlignSettings& settings, RunAcoustic run, std::vector<Diagnostic>& notes) {
  const std::filesystem::path model = settings.acoustic_model.empty() ? default_acoustic_model() : settings.acoustic_model;
  if (model.empty()) {
    notes.push_back({Diagnostic::Severity::Warning, "alignment: no acoustic model was found (install pocketsphinx-en-us or set "
                     "ROVIS_ACOUSTIC_MODEL): aligned by time warping against a synthesized voice, less accurate on human voices", {}});
    return std::nullopt;
  }
  const std::optional<AcousticAlignment> acoustic = run(model);
  const Seconds untranscribed_limit = acoustic ? untranscribed_limit_of(acoustic->duration) : Seconds{0.0};
  if (acoustic && (!acoustic->strained || acoustic->fit >= kWrongText) && acoustic->noise < untranscribed_limit) {
    // A widened search's placement is kept only when it fits like a matching text; the noise
    // model taking seconds of the recording means the text leaves speech out.
    std::vector<Label> labels;
    for (std::size_t w = 0; w < u.words.size(); ++w)
      labels.push_back({acoustic->words[w].start, acoustic->words[w].end, to_utf8(u.script.word(u.script.tokens[u.words[w].token]))});
    Alignment out = timing_from_labels(u, labels);
    out.diagnostics.clear();  // every word has its label: nothing was guessed
    out.method = "acoustic";
    out.fit = acoustic->fit;
    for (const AcousticWord& w : acoustic->words) out.word_fit.push_back(w.fit);
    out.duration = acoustic->duration;
    out.silences.clear();
    for (const auto& [s0, s1] : acoustic->silences)
      if (s1 - s0 >= settings.shortest_pause) out.silences.emplace_back(s0, s1);
    // The chance that both edges are within 20 ms of a hand annotation, for sounds that are the
    // words' own, in a text that is what was said.
    const double text_part = logistic((acoustic->fit - kWrongText) / kTextSpread);
    std::string doubtful;  // the words whose own fit says they were not said
    for (std::size_t w = 0; w < u.words.size(); ++w) {
      const AcousticWord& word = acoustic->words[w];
      const double frames = (word.end - word.start).count() / 0.01;
      const double evidence = (frames * word.fit + kFitPrior * acoustic->fit) / (frames + kFitPrior);
      const double said = logistic((evidence - kConfidentFit) / kFitSpread);
      out.word_edges.emplace_back(word.start_kind, word.end_kind);
      out.word_confidence[w] = edge_rate(word.start_kind) * edge_rate(word.end_kind) * said * text_part;
      if (said < kWrongWord) doubtful += (doubtful.empty() ? "" : ", ") + labels[w].text;
    }
    // Single words of a long text may fit poorly (their confidence says so); only the text as a
    // whole decides whether it is what was said.
    if (acoustic->fit < kWrongText) {
      std::string why = "its sounds fit the text's phones " + fixed(-acoustic->fit, 2) +
                        " nats a frame worse than the best phones (a matching text stays within " + fixed(-kWrongText, 1) + ")";
      if (!doubtful.empty()) why += "; the words that fit worst: " + doubtful;
      out.diagnostics.push_back({Diagnostic::Severity::Warning, "alignment: the recording does not seem to say this text: " + why +
                                 "; check the transcript", {}});
    }
    return out;
  }
  if (acoustic && acoustic->noise >= untranscribed_limit) {
    notes.push_back({Diagnostic::Severity::Warning, "alignment: the recording does not seem to say this text: " + fixed(acoustic->noise.count(), 1) +
                     " s of it fit none of the text's words; is the text missing words? (aligned by time warping instead)", {}});
  } else if (acoustic) {
    notes.push_back({Diagnostic::Severity::Warning, "alignment: the recording does not seem to say this text: only a widened search placed "
                     "its words, and they fit " + fixed(-acoustic->fit, 2) + " nats a frame worse than the best phones; check the transcript "
                     "(aligned by time warping instead)", {}});
  } else {
    notes.push_back({Diagnostic::Severity::Warning, "alignment: the recording does not seem to say this text: the acoustic model could not "
                     "place its words in order; check the transcript (aligned by time warping instead)", {}});
  }
  return std::nullopt;
}

}  // namespace

Alignment align_recording(const Utterance& u, const Sound& recording, const AlignSettings& settings) {
  if (u.words.empty()) throw Error("the text has no words to align");
  if (recording.samples.empty()) throw Error("the recording has no speech in it: it is silent or empty");
  require_numbers(recording, "the recording");
  std::vector<Diagnostic> notes;
  if (settings.method == AlignMethod::Acoustic)
    if (auto out = acoustic_alignment(u, settings, [&](const std::filesystem::path& model) { return align_acoustic(u, recording, model); }, notes))
      return std::move(*out);
  Alignment out = warp_alignment(u, recording, settings);
  out.diagnostics.insert(out.diagnostics.begin(), notes.begin(), notes.end());
  return out;
}

Alignment align_recording(const Utterance& u, const std::filesystem::path& recording, const AlignSettings& settings) {
  if (u.words.empty()) throw Error("the text has no words to align");
  std::vector<Diagnostic> notes;
  if (settings.method == AlignMethod::Acoustic)
    if (auto out = acoustic_alignment(u, settings, [&](const std::filesystem::path& model) { return align_acoustic(u, recording, model); }, notes))
      return std::move(*out);
  // The warp needs the whole sound.
  Alignment out = warp_alignment(u, read_sound(recording, kAnalysisRate), settings);
  out.diagnostics.insert(out.diagnostics.begin(), notes.begin(), notes.end());
  return out;
}

Alignment synthesis_alignment(const Synthesis& synthesis) {
  Alignment out;
  out.times = synthesis.times;
  out.word_confidence.assign(synthesis.times.word_start.size(), 1.0);
  out.duration = Seconds{synthesis.sound.seconds()};
  return out;
}

}  // namespace rovis
