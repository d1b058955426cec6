// Word boundaries on acoustic landmarks (rovis/speech/landmarks.hpp).
#include "rovis/speech/landmarks.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>

#include "rovis/core/error.hpp"
#include "rovis/speech/features.hpp"

namespace rovis {

SoundClass sound_class(std::string_view name) {
  static constexpr std::pair<std::string_view, SoundClass> kNames[] = {
      {"vowel", SoundClass::Vowel},   {"glide", SoundClass::Glide},       {"sonorant", SoundClass::Sonorant},
      {"stop", SoundClass::Stop},     {"voiceless_stop", SoundClass::VoicelessStop},
      {"sibilant", SoundClass::Sibilant}, {"fricative", SoundClass::Fricative}};
  for (const auto& [text, value] : kNames)
    if (text == name) return value;
  throw Error("'" + std::string(name) + "' is not a sound class (vowel, glide, sonorant, stop, voiceless_stop, sibilant, fricative)");
}

std::string_view edge_name(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::Landmark: return "landmark";
    case EdgeKind::Pause: return "pause";
    case EdgeKind::Junction: return "junction";
  }
  return "junction";
}

namespace {

// The spectrogram a boundary is read from: 6 ms Hann windows every millisecond (wideband, so a
// burst or a closure's onset is sharp), smoothed over 5 ms.
constexpr double kWindowSeconds = 0.006;
constexpr int kSmooth = 5;            // ms
constexpr int kSlope = 10;            // a change is found over +-10 ms
constexpr int kFineSlope = 3;         // and placed over +-3 ms
constexpr double kSharp = 12.0;       // dB over 20 ms: a landmark; slower changes are not
constexpr double kClosureDepth = 10.0;  // dB above the closure's quietest: still the closure
constexpr int kPauseClosure = 100;    // ms: a voiceless closure this long is a pause (normal ones are 50-90)
// Where each landmark is looked for, in ms around the decoder's boundary (a few frames either way).
constexpr int kClosureBefore = 60, kClosureAfter = 80, kClosureOnset = 60;
constexpr int kVoicingBefore = 50, kVoicingAfter = 30;
constexpr int kFricationBefore = 50, kFricationAfter = 50;
constexpr int kBurstBefore = 40, kBurstAfter = 80;
constexpr int kMargin = 150, kReach = 450;  // the stretch analysed round a boundary: enough for all of the above

struct FftwFree {
  void operator()(void* p) const { fftwf_free(p); }
};

// Band energies in dB, one value a millisecond from `first_ms`: 0-500 Hz (the voice bar, which a
// voiced closure keeps), 0.5-8 kHz (what any closure silences), 3-8 kHz (a sibilant's hiss).
struct Bands {
  int first_ms = 0;
  std::vector<double> voicing, broadband, hiss;
  int size() const { return static_cast<int>(broadband.size()); }
};

class Spectrogram {
 public:
  explicit Spectrogram(SampleSource& samples)
      : samples_(samples), rate_(samples.rate()), window_(static_cast<std::size_t>(std::lround(kWindowSeconds * rate_))) {
    fft_ = 1;
    while (fft_ < 2 * window_) fft_ *= 2;
    hann_.resize(window_);
    for (std::size_t i = 0; i < window_; ++i) hann_[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * (static_cast<double>(i) + 0.5) / static_cast<double>(window_));
    in_.reset(static_cast<float*>(fftwf_malloc(sizeof(float) * fft_)));
    out_.reset(static_cast<fftwf_complex*>(fftwf_malloc(sizeof(fftwf_complex) * (fft_ / 2 + 1))));
    const std::lock_guard<std::mutex> hold(fftw_planner_lock());
    plan_ = fftwf_plan_dft_r2c_1d(static_cast<int>(fft_), in_.get(), out_.get(), FFTW_ESTIMATE);
  }
  ~Spectrogram() {
    const std::lock_guard<std::mutex> hold(fftw_planner_lock());
    fftwf_destroy_plan(plan_);
  }
  Spectrogram(const Spectrogram&) = delete;
  Spectrogram& operator=(const Spectrogram&) = delete;

  // Milliseconds [first, last) of the recording, each a window centred on its time.
  Bands bands(int first, int last) {
    first = std::max(0, first);
    // The samples the windows reach; the sound's end cuts the stretch short.
    const long long half = static_cast<long long>(window_ / 2);
    const long long from = std::max(0LL, static_cast<long long>(first) * rate_ / 1000 - half);
    const std::vector<std::int16_t> stretch = samples_.fetch(static_cast<std::size_t>(from), static_cast<std::size_t>(static_cast<long long>(last) * rate_ / 1000 + half));
    last = static_cast<int>(std::min<long long>(last, (from + static_cast<long long>(stretch.size())) * 1000 / rate_));
    Bands out;
    out.first_ms = first;
    const double bin_hz = static_cast<double>(rate_) / static_cast<double>(fft_);
    std::vector<double> voicing, broadband, hiss;
    for (int ms = first; ms < last; ++ms) {
      const long long start = static_cast<long long>(ms) * rate_ / 1000 - half - from;
      for (std::size_t i = 0; i < fft_; ++i) {
        const long long at = start + static_cast<long long>(i);
        const bool inside = i < window_ && at >= 0 && at < static_cast<long long>(stretch.size());
        in_.get()[i] = inside ? static_cast<float>(stretch[static_cast<std::size_t>(at)] / 32768.0 * hann_[i]) : 0.0f;
      }
      fftwf_execute(plan_);
      double low = 0.0, broad = 0.0, high = 0.0;
      for (std::size_t b = 0; b <= fft_ / 2; ++b) {
        const double hz = static_cast<double>(b) * bin_hz;
        const double power = static_cast<double>(out_.get()[b][0]) * out_.get()[b][0] + static_cast<double>(out_.get()[b][1]) * out_.get()[b][1];
        if (hz < 500.0) low += power;
        else if (hz < 8000.0) broad += power;
        if (hz >= 3000.0 && hz < 8000.0) high += power;
      }
      voicing.push_back(10.0 * std::log10(low + 1e-10));
      broadband.push_back(10.0 * std::log10(broad + 1e-10));
      hiss.push_back(10.0 * std::log10(high + 1e-10));
    }
    out.voicing = smoothed(voicing), out.broadband = smoothed(broadband), out.hiss = smoothed(hiss);
    return out;
  }

 private:
  static std::vector<double> smoothed(const std::vector<double>& v) {
    std::vector<double> out(v.size());
    const int n = static_cast<int>(v.size()), half = kSmooth / 2;
    for (int i = 0; i < n; ++i) {
      double sum = 0.0;
      int count = 0;
      for (int k = std::max(0, i - half); k <= std::min(n - 1, i + half); ++k) sum += v[static_cast<std::size_t>(k)], ++count;
      out[static_cast<std::size_t>(i)] = sum / count;
    }
    return out;
  }

  SampleSource& samples_;
  int rate_;
  std::size_t window_, fft_ = 0;
  std::vector<double> hann_;
  std::unique_ptr<float, FftwFree> in_;
  std::unique_ptr<fftwf_complex, FftwFree> out_;
  fftwf_plan plan_;
};

// The change of `v` over +-kSlope ms at index i (0 near the ends).
double slope(const std::vector<double>& v, int i) {
  const int n = static_cast<int>(v.size());
  return i - kSlope < 0 || i + kSlope >= n ? 0.0 : v[static_cast<std::size_t>(i + kSlope)] - v[static_cast<std::size_t>(i - kSlope)];
}

// The index in [from, to] (clipped to the bands) where `v`'s slope is steepest: most negative for a
// fall, most positive for a rise; -1 when none is sharp enough. An abrupt step's slope is flat
// for the width of the slope's span, so the middle of the steepest stretch (within 1 dB) counts.
int steepest(const std::vector<double>& v, int from, int to, bool fall) {
  from = std::max(from, kSlope), to = std::min(to, static_cast<int>(v.size()) - 1 - kSlope);
  const auto change = [&](int i) { return fall ? -slope(v, i) : slope(v, i); };
  int best = -1;
  double best_change = kSharp;
  for (int i = from; i <= to; ++i)
    if (change(i) > best_change) best_change = change(i), best = i;
  if (best < 0) return best;
  int first = best, last = best;
  while (first > from && change(first - 1) >= best_change - 1.0) --first;
  while (last < to && change(last + 1) >= best_change - 1.0) ++last;
  // The coarse slope finds the change; a fine one (+-3 ms) finds its sharpest millisecond.
  const int coarse = (first + last) / 2, n = static_cast<int>(v.size());
  const auto fine = [&](int i) {
    const double d = v[static_cast<std::size_t>(std::min(n - 1, i + kFineSlope))] - v[static_cast<std::size_t>(std::max(0, i - kFineSlope))];
    return fall ? -d : d;
  };
  int sharpest = coarse;
  for (int i = std::max(0, coarse - kSlope); i <= std::min(n - 1, coarse + kSlope); ++i)
    if (fine(i) > fine(sharpest)) sharpest = i;
  return sharpest;
}

bool sonorous(SoundClass c) { return c == SoundClass::Vowel || c == SoundClass::Glide || c == SoundClass::Sonorant; }
bool closes(SoundClass c) { return c == SoundClass::Stop || c == SoundClass::VoicelessStop; }

Seconds at_ms(const Bands& b, int index) { return Seconds{(b.first_ms + index) / 1000.0}; }

struct Junction {
  Seconds end_before, start_after;  // equal unless a pause was found
};

// A boundary between two touching words, between sounds `left` and `right`, near `at`.
std::optional<Junction> landmark_between(Spectrogram& spectrogram, SoundClass left, SoundClass right, Seconds at) {
  const int b_ms = static_cast<int>(std::lround(at.count() * 1000.0));
  const Bands bands = spectrogram.bands(b_ms - kMargin, b_ms + kReach);
  const int b = b_ms - bands.first_ms;
  if (sonorous(left) && closes(right)) {
    // A closure: the quietest stretch above the voice bar, entered by a steep fall.
    const int from = std::max(0, b - kClosureBefore), to = std::min(bands.size(), b + kClosureAfter);
    if (from >= to) return std::nullopt;
    const int quietest = static_cast<int>(std::min_element(bands.broadband.begin() + from, bands.broadband.begin() + to) - bands.broadband.begin());
    const int onset = steepest(bands.broadband, quietest - kClosureOnset, quietest, true);
    if (onset < 0) return std::nullopt;
    if (right == SoundClass::VoicelessStop) {
      // A closure far longer than a stop's is a pause; the next word starts at the burst.
      const double ceiling = bands.broadband[static_cast<std::size_t>(quietest)] + kClosureDepth;
      int first = quietest, last = quietest;
      while (first > 0 && bands.broadband[static_cast<std::size_t>(first - 1)] < ceiling) --first;
      while (last + 1 < bands.size() && bands.broadband[static_cast<std::size_t>(last + 1)] < ceiling) ++last;
      if (last - first >= kPauseClosure && last + 1 < bands.size()) return Junction{at_ms(bands, onset), at_ms(bands, last + 1)};
    }
    return Junction{at_ms(bands, onset), at_ms(bands, onset)};
  }
  int found = -1;
  if (closes(left) && (right == SoundClass::Vowel || right == SoundClass::Glide))
    found = steepest(bands.voicing, b - kVoicingBefore, b + kVoicingAfter, false);  // the release: voicing starts
  else if (sonorous(left) && right == SoundClass::Sibilant)
    found = steepest(bands.hiss, b - kFricationBefore, b + kFricationAfter, false);  // the hiss starts
  if (found < 0) return std::nullopt;
  return Junction{at_ms(bands, found), at_ms(bands, found)};
}

// A word that starts after a pause with a voiceless stop starts at its burst (its closure is
// silent like the pause).
std::optional<Seconds> burst_after_pause(Spectrogram& spectrogram, Seconds at) {
  const int b_ms = static_cast<int>(std::lround(at.count() * 1000.0));
  const Bands bands = spectrogram.bands(b_ms - kMargin, b_ms + kReach);
  const int b = b_ms - bands.first_ms;
  const int found = steepest(bands.broadband, b - kBurstBefore, b + kBurstAfter, false);
  if (found < 0) return std::nullopt;
  return at_ms(bands, found);
}

}  // namespace

std::vector<std::pair<Seconds, Seconds>> refine_at_landmarks(std::vector<WordEdges>& words, SampleSource& samples) {
  std::vector<std::pair<Seconds, Seconds>> pauses;
  if (words.empty()) return pauses;
  Spectrogram spectrogram(samples);
  constexpr Seconds kTouching{1e-6};
  for (WordEdges& word : words) word.start_kind = word.end_kind = EdgeKind::Junction;
  for (std::size_t w = 0; w < words.size(); ++w) {
    WordEdges& word = words[w];
    // (A start that the junction before placed after a closure-long pause is a landmark already.)
    const bool after_pause = w == 0 || word.start - words[w - 1].end > kTouching;
    if (after_pause && word.start_kind != EdgeKind::Landmark) {
      word.start_kind = EdgeKind::Pause;
      if (word.first == SoundClass::VoicelessStop) {
        const Seconds earliest = w == 0 ? Seconds{0.0} : words[w - 1].end, latest = word.end - word.shortest;
        if (const auto burst = burst_after_pause(spectrogram, word.start); burst && *burst >= earliest && *burst <= latest) {
          word.start = *burst;
          word.start_kind = EdgeKind::Landmark;
        }
      }
    }
    if (w + 1 == words.size() || words[w + 1].start - word.end > kTouching) {
      word.end_kind = EdgeKind::Pause;
      continue;
    }
    WordEdges& next = words[w + 1];
    word.end_kind = next.start_kind = EdgeKind::Junction;
    const auto junction = landmark_between(spectrogram, word.last, next.first, word.end);
    // A landmark never squeezes either word below what its phones need.
    if (!junction || junction->end_before < word.start + word.shortest || junction->start_after > next.end - next.shortest) continue;
    word.end = junction->end_before, next.start = junction->start_after;
    word.end_kind = next.start_kind = EdgeKind::Landmark;
    if (next.start > word.end) pauses.emplace_back(word.end, next.start);
  }
  return pauses;
}

}  // namespace rovis
