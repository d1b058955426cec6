// Forced alignment with a trained acoustic model (rovis/speech/acoustic.hpp).
#include "rovis/speech/acoustic.hpp"

#include <pocketsphinx.h>
#ifdef ROVIS_POCKETSPHINX_PREALPHA  // Debian 12's 5prealpha, with sphinxbase
#include <sphinxbase/err.h>
#else  // 5.x (Debian sid, 13)
#include <pocketsphinx/err.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <string_view>

#include "rovis/core/error.hpp"
#include "rovis/core/tsv.hpp"
#include "rovis/speech/features.hpp"
#include "rovis/speech/landmarks.hpp"

#include "rovis/core/files.hpp"

#ifndef ROVIS_ACOUSTIC_MODEL_DIR
#define ROVIS_ACOUSTIC_MODEL_DIR ""
#endif

namespace rovis {
namespace {

constexpr int kRate = 16000;      // the model's sample rate
constexpr double kFrame = 0.01;   // its frame shift
// A frame's window (410 samples) starts at its frame time, so its centre lies 12.8 ms later; a
// boundary between two frames lies midway between their centres: 7.8 ms after the later
// frame's start. Not a shift tuned on references: the front end's geometry.
constexpr double kBoundaryOffset = (410.0 / 2.0 - 160.0 / 2.0) / kRate;
constexpr double kScoreScale = 1 << 10;

struct AcousticPhones {
  std::string phones;  // ARPAbet, space-separated
  SoundClass kind;
};

const std::map<std::string, AcousticPhones, std::less<>>& phone_table() {
  static const auto table = [] {
    std::map<std::string, AcousticPhones, std::less<>> out;
    for (const TsvRow& row : parse_tsv(require_embedded_file("acoustic_phones.tsv"))) {
      if (row.fields.size() < 3) throw DataError("acoustic_phones.tsv", row.line, "expected ipa <TAB> phones <TAB> class");
      try {
        out.emplace(row.fields[0], AcousticPhones{std::string(row.fields[1]), sound_class(row.fields[2])});
      } catch (const Error& e) {
        throw DataError("acoustic_phones.tsv", row.line, e.what());
      }
    }
    return out;
  }();
  return table;
}

// A phoneme's base: without palatalization (ʲ) or stress, as acoustic_phones.tsv keys them.
std::string base_of(std::string_view ipa) {
  std::string out(ipa);
  for (std::string_view mark : {"ʲ", "ˈ", "ˌ", "ː"})
    for (std::size_t at; (at = out.find(mark)) != std::string::npos;) out.erase(at, mark.size());
  return out;
}

struct DecoderDeleter {
  void operator()(ps_decoder_t* ps) const { ps_free(ps); }
};
using Decoder = std::unique_ptr<ps_decoder_t, DecoderDeleter>;

// A dictionary file for the decoder to start from (it needs one); the words come later.
class StarterDictionary {
 public:
  StarterDictionary() {
    std::random_device seed;
    const auto folder = std::filesystem::temp_directory_path();
    for (int attempt = 0; attempt < 16 && path_.empty(); ++attempt) {
      auto candidate = folder / ("rovis-dict-" + std::to_string(seed()) + std::to_string(seed()) + ".dict");
      std::FILE* f = std::fopen(candidate.string().c_str(), "wx");  // exclusive: never someone else's file
      if (f == nullptr) continue;
      std::fputs("sil SIL\nnsn +NSN+\n", f);
      std::fclose(f);
      path_ = candidate;
    }
    if (path_.empty()) throw Error("the aligner could not write its dictionary in " + folder.string());
  }
  ~StarterDictionary() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  StarterDictionary(const StarterDictionary&) = delete;
  StarterDictionary& operator=(const StarterDictionary&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The two library generations differ in how a decoder is configured and how a search is named.
// A wide search keeps paths the default beams prune: a text that differs from the recording in a
// word or two still aligns, and the words that do not fit show in their scores.
constexpr const char* kWideBeam = "1e-80";
constexpr const char* kWideWordBeam = "1e-60";

#ifdef ROVIS_POCKETSPHINX_PREALPHA
Decoder configured_decoder(const std::string& hmm, const std::string& dict, bool wide) {
  cmd_ln_t* config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", dict.c_str(),
                                 "-bestpath", "no", "-remove_silence", "no", "-fsgusefiller", "no", nullptr);
  if (config != nullptr && wide) {
    cmd_ln_set_float_r(config, "-beam", std::atof(kWideBeam));
    cmd_ln_set_float_r(config, "-pbeam", std::atof(kWideBeam));
    cmd_ln_set_float_r(config, "-wbeam", std::atof(kWideWordBeam));
  }
  if (config == nullptr) throw Error("the acoustic model in " + hmm + " could not be configured");
  Decoder ps(ps_init(config));
  cmd_ln_free_r(config);
  return ps;
}
int add_grammar(ps_decoder_t* ps, const char* name, const char* jsgf) { return ps_set_jsgf_string(ps, name, jsgf); }
int use_search(ps_decoder_t* ps, const char* name) { return ps_set_search(ps, name); }
#else
Decoder configured_decoder(const std::string& hmm, const std::string& dict, bool wide) {
  ps_config_t* config = ps_config_init(nullptr);
  if (config == nullptr || ps_config_set_str(config, "hmm", hmm.c_str()) == nullptr || ps_config_set_str(config, "dict", dict.c_str()) == nullptr ||
      ps_config_set_bool(config, "bestpath", FALSE) == nullptr || ps_config_set_bool(config, "fsgusefiller", FALSE) == nullptr ||
      (wide && (ps_config_set_float(config, "beam", std::atof(kWideBeam)) == nullptr ||
                ps_config_set_float(config, "pbeam", std::atof(kWideBeam)) == nullptr ||
                ps_config_set_float(config, "wbeam", std::atof(kWideWordBeam)) == nullptr))) {
    if (config != nullptr) ps_config_free(config);
    throw Error("the acoustic model in " + hmm + " could not be configured");
  }
  Decoder ps(ps_init(config));
  ps_config_free(config);  // the decoder keeps its own reference
  return ps;
}
int add_grammar(ps_decoder_t* ps, const char* name, const char* jsgf) { return ps_add_jsgf_string(ps, name, jsgf); }
int use_search(ps_decoder_t* ps, const char* name) { return ps_activate_search(ps, name); }
#endif

Decoder load_decoder(const std::filesystem::path& model, const std::filesystem::path& dictionary, bool wide) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { err_set_logfp(nullptr); });  // the library logs to stderr by default
  const std::string hmm = model.string();
  Decoder ps = configured_decoder(hmm, dictionary.string(), wide);
  if (!ps) throw Error("the acoustic model in " + hmm + " could not be loaded");
  return ps;
}

struct Segment {
  std::string word;
  int first = 0, last = 0;  // frames, inclusive
  double ascr = 0.0;        // nats
};

std::vector<Segment> decode(ps_decoder_t* ps, const char* search, const std::vector<std::int16_t>& samples) {
  if (use_search(ps, search) < 0) throw Error(std::string("the aligner's search '") + search + "' could not be set");
  ps_start_utt(ps);
  ps_process_raw(ps, samples.data(), samples.size(), FALSE, TRUE);
  ps_end_utt(ps);
  std::vector<Segment> out;
  logmath_t* lmath = ps_get_logmath(ps);
  for (ps_seg_t* seg = ps_seg_iter(ps); seg != nullptr; seg = ps_seg_next(seg)) {
    Segment s;
    s.word = ps_seg_word(seg);
    if (s.word.empty() || s.word.front() == '(') continue;  // the grammar's null transitions: no frames of their own
    ps_seg_frames(seg, &s.first, &s.last);
    std::int32_t ascr = 0, lscr = 0, lback = 0;
    ps_seg_prob(seg, &ascr, &lscr, &lback);
    // The decoder keeps senone scores shifted down by SENSCR_SHIFT (10 bits) and relative to each
    // frame's best senone; shifted back they are log-likelihood ratios in nats.
    s.ascr = logmath_log_to_ln(lmath, ascr) * kScoreScale;
    out.push_back(std::move(s));
  }
  return out;
}

// Each frame's share of its segment's acoustic score.
std::vector<double> per_frame(const std::vector<Segment>& segments, std::size_t frames) {
  std::vector<double> out(frames, 0.0);
  for (const Segment& s : segments) {
    const int length = s.last - s.first + 1;
    if (length <= 0) continue;
    for (int f = std::max(0, s.first); f <= s.last && static_cast<std::size_t>(f) < frames; ++f)
      out[static_cast<std::size_t>(f)] = s.ascr / length;
  }
  return out;
}

Seconds boundary(int frame) { return Seconds{frame * kFrame + kBoundaryOffset}; }

}  // namespace

namespace {

// Releases carry the model with them, in acoustic-model/ beside this module (the Python module in
// rovis/, or the rovis program): the build machine's ROVIS_ACOUSTIC_MODEL_DIR means nothing on a
// user's machine. pocketsphinx opens its files by narrow names (files.hpp, narrow_path). Empty when
// there is none.
std::filesystem::path bundled_acoustic_model() {
  const std::filesystem::path model = own_module_folder() / "acoustic-model";
  std::error_code ignored;
  if (!std::filesystem::exists(model / "mdef", ignored)) return {};
  const std::string narrow = narrow_path(model);
  return narrow.empty() ? model : std::filesystem::path(narrow);
}

}  // namespace

std::filesystem::path default_acoustic_model() {
  if (const char* chosen = std::getenv("ROVIS_ACOUSTIC_MODEL"); chosen != nullptr && *chosen != '\0') return chosen;
  const std::filesystem::path built = ROVIS_ACOUSTIC_MODEL_DIR;
  std::error_code ignored;
  if (built.empty() || !std::filesystem::exists(built / "mdef", ignored)) return bundled_acoustic_model();
  return built;
}

std::vector<std::string> acoustic_pronunciations(const Utterance& u) {
  const auto& table = phone_table();
  std::vector<std::string> out;
  out.reserve(u.words.size());
  for (const Word& w : u.words) {
    std::string phones;
    for (std::uint32_t p = w.phonemes_begin; p < w.phonemes_end; ++p) {
      const auto found = table.find(base_of(u.phonemes[p].ipa));
      if (found == table.end()) continue;  // a sound the table lacks takes its neighbours' frames
      if (!phones.empty()) phones += ' ';
      phones += found->second.phones;
    }
    out.push_back(std::move(phones));
  }
  return out;
}

namespace {

// Long recordings are aligned a window at a time, so that the decoder's time and memory stay
// those of a minute: each window's grammar is a prefix of the words not yet placed, the window
// ends in a pause near its target length, and its last word (which the edge may cut) is placed
// again by the next window.
constexpr double kWindow = 60.0;        // seconds a window aims at
constexpr double kSingleWindow = 90.0;  // a recording up to this long is one window
constexpr std::size_t kWindowWords = 400;  // at most this many words in a window's grammar

// Where the window starting at `start` (seconds) ends: the middle of the pause nearest its target
// length, else the target itself; the end of the recording for the last window.
double window_end(double start, double total, const std::vector<std::pair<Seconds, Seconds>>& quiet) {
  if (total - start <= kSingleWindow) return total;
  const double target = start + kWindow;
  double best = target, distance = 0.3 * kWindow;
  for (const auto& [q0, q1] : quiet) {
    const double middle = (q0 + q1).count() / 2;
    if ((q1 - q0).count() >= 0.2 && std::abs(middle - target) < distance) best = middle, distance = std::abs(middle - target);
  }
  return best;
}

std::string word_name(std::size_t w) {
  std::string name = "w";
  name += std::to_string(w);
  return name;
}

std::optional<AcousticAlignment> attempt(const Utterance& u, SampleSource& samples, std::size_t total_samples, const std::filesystem::path& model,
                                         bool wide, const std::vector<std::pair<Seconds, Seconds>>& quiet) {
  StarterDictionary dictionary;
  Decoder ps = load_decoder(model, dictionary.path(), wide);
  const std::vector<std::string> pronunciations = acoustic_pronunciations(u);
  std::vector<std::size_t> spoken;  // utterance words that have phones
  for (std::size_t w = 0; w < u.words.size(); ++w)
    if (!pronunciations[w].empty()) spoken.push_back(w);
  if (spoken.empty()) return std::nullopt;
  for (std::size_t i = 0; i < spoken.size(); ++i)
    // Only the last word updates the search: rebuilding it after every word is quadratic.
    if (ps_add_word(ps.get(), word_name(spoken[i]).c_str(), pronunciations[spoken[i]].c_str(), i + 1 == spoken.size()) < 0)
      throw Error("the acoustic model does not know the phones '" + pronunciations[spoken[i]] + "'");

  AcousticAlignment out;
  out.words.resize(u.words.size());
  std::vector<bool> placed(u.words.size(), false);
  const double total = static_cast<double>(total_samples) / kRate;
  double fit_sum = 0.0;
  std::size_t fit_frames = 0, next = 0;  // next: the first word of `spoken` not yet placed
  double start = 0.0;
  while (next < spoken.size()) {
    const double end = window_end(start, total, quiet);
    const bool last = end >= total;
    const std::size_t words = last ? spoken.size() - next : std::min(kWindowWords, spoken.size() - next);
    // The words in order, each optionally after silence or noise (a breath); in a window that is
    // not the last, any prefix of them (nested optionals).
    std::string grammar = "#JSGF V1.0;\ngrammar forced;\n<pause> = [(sil | nsn)+];\npublic <text> =";
    for (std::size_t i = 0; i < words; ++i) {
      grammar += (i == 0 || last) ? " <pause> " : " [<pause> ";
      grammar += word_name(spoken[next + i]);
    }
    if (!last) grammar += std::string(words - 1, ']');
    grammar += " <pause>;\n";
    if (add_grammar(ps.get(), "forced", grammar.c_str()) < 0) throw Error("the aligner's grammar could not be built");
    const auto first_sample = static_cast<std::size_t>(start * kRate), last_sample = std::min(total_samples, static_cast<std::size_t>(end * kRate));
    const std::vector<std::int16_t> window = samples.fetch(first_sample, last_sample);
    const std::vector<Segment> path = decode(ps.get(), "forced", window);
    const auto frames = static_cast<std::size_t>(std::max(0, ps_get_n_frames(ps.get())));
    const Seconds offset{static_cast<double>(first_sample) / kRate};
    // The words come back in order; outside the last window the last one is placed again.
    std::vector<const Segment*> found;
    for (const Segment& seg : path) {
      if (seg.word.size() < 2 || seg.word[0] != 'w') continue;
      if (next + found.size() >= spoken.size() || std::stoul(seg.word.substr(1)) != spoken[next + found.size()]) return std::nullopt;
      found.push_back(&seg);
    }
    if (frames == 0 || (last && found.size() != words) || (!last && found.size() < 2)) return std::nullopt;
    const std::size_t keep = last ? found.size() : found.size() - 1;
    const Seconds kept_end = last ? Seconds{total} : offset + boundary(found[keep - 1]->last + 1);
    const std::vector<double> score = per_frame(path, frames);
    for (std::size_t i = 0; i < keep; ++i) {
      const Segment& seg = *found[i];
      AcousticWord& w = out.words[spoken[next + i]];
      w.start = offset + boundary(seg.first), w.end = offset + boundary(seg.last + 1);
      double sum = 0.0;
      for (int f = std::max(0, seg.first); f <= seg.last && static_cast<std::size_t>(f) < frames; ++f) sum += score[static_cast<std::size_t>(f)];
      const int length = std::max(1, seg.last - seg.first + 1);
      w.fit = sum / length;
      fit_sum += sum, fit_frames += static_cast<std::size_t>(length);
      placed[spoken[next + i]] = true;
    }
    for (const Segment& seg : path) {
      const bool pause = seg.word == "sil" || seg.word == "nsn" || seg.word.front() == '<' || seg.word.front() == '[' || seg.word.front() == '+';
      if (!pause || offset + boundary(seg.first) >= kept_end) continue;
      out.silences.emplace_back(offset + boundary(seg.first), std::min(kept_end, offset + boundary(seg.last + 1)));
      if (seg.word == "nsn") out.noise += out.silences.back().second - out.silences.back().first;
    }
    next += keep;
    start = kept_end.count();
  }
  out.fit = fit_frames ? fit_sum / static_cast<double>(fit_frames) : 0.0;
  // Words without phones (none in Romanian text today) sit at the end of the word before them.
  for (std::size_t w = 0; w < u.words.size(); ++w)
    if (!placed[w]) out.words[w].start = out.words[w].end = w > 0 ? out.words[w - 1].end : Seconds{0.0};
  out.strained = wide;
  return out;
}

// The decoder's boundaries moved onto the recording's landmarks (rovis/speech/landmarks.hpp).
// The pauses are then the gaps between the words, with the silence before the first and after
// the last as the decoder placed them.
void place_on_landmarks(const Utterance& u, SampleSource& samples, AcousticAlignment& found) {
  const auto& table = phone_table();
  std::vector<std::size_t> spoken;
  std::vector<WordEdges> edges;
  for (std::size_t w = 0; w < u.words.size(); ++w) {
    WordEdges e{found.words[w].start, found.words[w].end};
    std::size_t phones = 0;
    bool any = false;
    for (std::uint32_t p = u.words[w].phonemes_begin; p < u.words[w].phonemes_end; ++p) {
      const auto row = table.find(base_of(u.phonemes[p].ipa));
      if (row == table.end()) continue;
      if (!any) e.first = row->second.kind;
      e.last = row->second.kind, any = true;
      phones += 1 + static_cast<std::size_t>(std::count(row->second.phones.begin(), row->second.phones.end(), ' '));
    }
    if (!any) continue;  // a word without phones was not placed by the decoder
    e.shortest = Seconds{0.03 * static_cast<double>(phones)};
    spoken.push_back(w);
    edges.push_back(e);
  }
  if (edges.empty()) return;
  const Seconds first_start = edges.front().start, last_end = edges.back().end;
  refine_at_landmarks(edges, samples);
  std::vector<std::pair<Seconds, Seconds>> pauses;
  constexpr Seconds kTouching{1e-6};
  for (const auto& [s0, s1] : found.silences)  // the one touching the first word follows its start
    if (s1 <= first_start + kTouching) pauses.emplace_back(s0, s1 >= first_start - kTouching ? edges.front().start : s1);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    AcousticWord& w = found.words[spoken[i]];
    w.start = edges[i].start, w.end = edges[i].end;
    w.start_kind = edges[i].start_kind, w.end_kind = edges[i].end_kind;
    if (i + 1 < edges.size() && edges[i + 1].start > edges[i].end) pauses.emplace_back(edges[i].end, edges[i + 1].start);
  }
  for (const auto& [s0, s1] : found.silences)
    if (s0 >= last_end - kTouching) pauses.emplace_back(s0 <= last_end + kTouching ? edges.back().end : s0, s1);
  found.silences = std::move(pauses);
}

std::optional<AcousticAlignment> align_samples(const Utterance& u, SampleSource& samples, const std::filesystem::path& model) {
  if (u.words.empty()) throw Error("the text has no words to align");
  std::size_t total = 0;
  const Features energy = speech_energy(samples, total);
  // Checked before any decoding: six hours of silence took 2.35 GB before saying so.
  if (const auto [first, last] = speech_span(energy); total == 0 || first > last) throw Error("the recording has no speech in it: it is silent or empty");
  const std::vector<std::pair<Seconds, Seconds>> quiet = silences(energy, Seconds{0.05});  // by energy: window cuts, and the check below
  // A widened search also places a text that differs from the recording: the caller judges it by
  // its fit (`strained`).
  std::optional<AcousticAlignment> found = attempt(u, samples, total, model, false, quiet);
  if (!found) found = attempt(u, samples, total, model, true, quiet);
  if (found) {
    found->duration = Seconds{static_cast<double>(total) / kRate};
    // Speech the text leaves out lands on silence or noise: their time, less what the energy
    // detector finds quiet in it (a short text in a long recording puts its speech there).
    Seconds loud{0.0};
    for (const auto& [s0, s1] : found->silences) {
      Seconds covered{0.0};
      for (const auto& [q0, q1] : quiet) covered += std::max(Seconds{0.0}, std::min(s1, q1) - std::max(s0, q0));
      loud += std::max(Seconds{0.0}, (s1 - s0) - covered);
    }
    found->noise = std::max(found->noise, loud);
    place_on_landmarks(u, samples, *found);
  }
  return found;
}

}  // namespace

std::optional<AcousticAlignment> align_acoustic(const Utterance& u, const Sound& recording, const std::filesystem::path& model) {
  // A resampled copy only when the recording is not at the model's rate; its 16-bit samples are held.
  MemorySamples samples(recording.rate == kRate ? recording : resampled(recording, kRate));
  return align_samples(u, samples, model);
}

std::optional<AcousticAlignment> align_acoustic(const Utterance& u, const std::filesystem::path& recording, const std::filesystem::path& model) {
  StreamedSamples samples(recording, kRate);
  return align_samples(u, samples, model);
}

}  // namespace rovis
