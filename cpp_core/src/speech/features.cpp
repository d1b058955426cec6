// Cepstra, energy and silences of a sound (rovis/speech/features.hpp).
#include "rovis/speech/features.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>

#include "rovis/core/error.hpp"

namespace rovis {
namespace {

constexpr std::size_t kWindow = 400, kHopSamples = 160, kFft = 512, kBins = kFft / 2 + 1, kMel = 26, kCepstra = 12;
constexpr double kLowHz = 80.0, kHighHz = 7600.0;

double mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double hz(double m) { return 700.0 * (std::pow(10.0, m / 2595.0) - 1.0); }

// Triangular filters evenly spaced on the mel scale: kMel x kBins weights.
std::vector<float> mel_filters() {
  std::vector<float> w(kMel * kBins, 0.0f);
  std::vector<double> centre(kMel + 2);
  for (std::size_t i = 0; i < centre.size(); ++i)
    centre[i] = hz(mel(kLowHz) + (mel(kHighHz) - mel(kLowHz)) * static_cast<double>(i) / static_cast<double>(kMel + 1)) * kFft / kAnalysisRate;
  for (std::size_t m = 0; m < kMel; ++m)
    for (std::size_t b = 0; b < kBins; ++b) {
      const double x = static_cast<double>(b);
      const double up = (x - centre[m]) / (centre[m + 1] - centre[m]), down = (centre[m + 2] - x) / (centre[m + 2] - centre[m + 1]);
      w[m * kBins + b] = static_cast<float>(std::max(0.0, std::min(up, down)));
    }
  return w;
}

struct FftwFree {
  void operator()(void* p) const { fftwf_free(p); }
};

}  // namespace

std::mutex& fftw_planner_lock() {
  static std::mutex lock;
  return lock;
}

Features speech_features(const Sound& sound) {
  if (sound.rate != kAnalysisRate) throw Error("features need " + std::to_string(kAnalysisRate) + " Hz sound, not " + std::to_string(sound.rate));
  static const std::vector<float> filters = mel_filters();
  static const std::vector<float> window = [] {
    std::vector<float> h(kWindow);
    for (std::size_t i = 0; i < kWindow; ++i) h[i] = static_cast<float>(0.54 - 0.46 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / (kWindow - 1)));
    return h;
  }();
  const std::size_t n = sound.samples.size(), frames = n == 0 ? 0 : (n + kHopSamples - 1) / kHopSamples;
  Features out;
  out.energy_db.resize(frames);
  std::vector<float> cepstra(frames * kCepstra);
  std::unique_ptr<float, FftwFree> in(static_cast<float*>(fftwf_malloc(sizeof(float) * kFft)));
  std::unique_ptr<fftwf_complex, FftwFree> spectrum(static_cast<fftwf_complex*>(fftwf_malloc(sizeof(fftwf_complex) * kBins)));
  fftwf_plan plan;
  {
    const std::lock_guard<std::mutex> hold(fftw_planner_lock());
    plan = fftwf_plan_dft_r2c_1d(static_cast<int>(kFft), in.get(), spectrum.get(), FFTW_ESTIMATE);
  }
  std::vector<double> log_mel(kMel);
  for (std::size_t f = 0; f < frames; ++f) {
    // A window centred on the frame's time, pre-emphasized (speech's spectrum falls with frequency).
    const std::ptrdiff_t centre = static_cast<std::ptrdiff_t>(f * kHopSamples), first = centre - static_cast<std::ptrdiff_t>(kWindow / 2);
    double power = 0.0;
    float previous = first > 0 && first - 1 < static_cast<std::ptrdiff_t>(n) ? sound.samples[static_cast<std::size_t>(first - 1)] : 0.0f;
    for (std::size_t i = 0; i < kFft; ++i) {
      float x = 0.0f;
      if (i < kWindow) {
        const std::ptrdiff_t at = first + static_cast<std::ptrdiff_t>(i);
        const float sample = at >= 0 && at < static_cast<std::ptrdiff_t>(n) ? sound.samples[static_cast<std::size_t>(at)] : 0.0f;
        power += static_cast<double>(sample) * sample;
        x = (sample - 0.97f * previous) * window[i];
        previous = sample;
      }
      in.get()[i] = x;
    }
    out.energy_db[f] = static_cast<float>(10.0 * std::log10(power / kWindow + 1e-12));
    fftwf_execute(plan);
    for (std::size_t m = 0; m < kMel; ++m) {
      double e = 0.0;
      for (std::size_t b = 0; b < kBins; ++b) {
        const float w = filters[m * kBins + b];
        if (w > 0.0f) e += w * (static_cast<double>(spectrum.get()[b][0]) * spectrum.get()[b][0] + static_cast<double>(spectrum.get()[b][1]) * spectrum.get()[b][1]);
      }
      log_mel[m] = std::log(e + 1e-8);  // the floor stands for a quiet room, not digital zero
    }
    for (std::size_t c = 1; c <= kCepstra; ++c) {
      double sum = 0.0;
      for (std::size_t m = 0; m < kMel; ++m) sum += log_mel[m] * std::cos(std::numbers::pi * static_cast<double>(c) * (static_cast<double>(m) + 0.5) / kMel);
      cepstra[f * kCepstra + c - 1] = static_cast<float>(sum);
    }
  }
  {
    const std::lock_guard<std::mutex> hold(fftw_planner_lock());
    fftwf_destroy_plan(plan);
  }
  // Cepstra and their deltas (regression over +-2 frames), each normalized to mean 0, variance 1.
  out.values.assign(frames * Features::kDimensions, 0.0f);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t c = 0; c < kCepstra; ++c) {
      out.values[f * Features::kDimensions + c] = cepstra[f * kCepstra + c];
      double delta = 0.0;
      for (std::size_t k = 1; k <= 2; ++k) {
        const std::size_t later = std::min(frames - 1, f + k), earlier = f >= k ? f - k : 0;
        delta += static_cast<double>(k) * (cepstra[later * kCepstra + c] - cepstra[earlier * kCepstra + c]);
      }
      out.values[f * Features::kDimensions + kCepstra + c] = static_cast<float>(delta / 10.0);
    }
  for (std::size_t d = 0; d < Features::kDimensions && frames > 0; ++d) {
    double sum = 0.0, squares = 0.0;
    for (std::size_t f = 0; f < frames; ++f) sum += out.values[f * Features::kDimensions + d];
    const double mean = sum / static_cast<double>(frames);
    for (std::size_t f = 0; f < frames; ++f) squares += std::pow(out.values[f * Features::kDimensions + d] - mean, 2);
    const double scale = 1.0 / std::sqrt(squares / static_cast<double>(frames) + 1e-9);
    for (std::size_t f = 0; f < frames; ++f) {
      float& v = out.values[f * Features::kDimensions + d];
      v = static_cast<float>((v - mean) * scale);
    }
  }
  return out;
}

Features speech_energy(SampleSource& source, std::size_t& samples) {
  if (source.rate() != kAnalysisRate) throw Error("features need " + std::to_string(kAnalysisRate) + " Hz sound, not " + std::to_string(source.rate()));
  constexpr std::size_t kBlockFrames = 1000;  // 10 s at a time
  constexpr std::size_t kHalf = kWindow / 2;
  Features out;
  for (std::size_t f0 = 0;; f0 += kBlockFrames) {
    // The block's frames, with the half windows either side that its first and last frames reach.
    const std::size_t first = f0 * kHopSamples >= kHalf ? f0 * kHopSamples - kHalf : 0, last = (f0 + kBlockFrames) * kHopSamples + kHalf;
    const std::vector<std::int16_t> block = source.fetch(first, last);
    const std::size_t end = first + block.size();
    for (std::size_t f = f0; f < f0 + kBlockFrames && f * kHopSamples < end; ++f) {
      const std::size_t centre = f * kHopSamples, from = centre >= kHalf ? centre - kHalf : 0, to = std::min(end, centre + kHalf);
      double power = 0.0;
      for (std::size_t i = from; i < to; ++i) {
        const double x = block[i - first] / 32767.0;
        power += x * x;
      }
      out.energy_db.push_back(static_cast<float>(10.0 * std::log10(power / kWindow + 1e-12)));
    }
    if (block.size() < last - first) {
      samples = end;
      return out;
    }
  }
}

namespace {
// Quieter than this is silence: between the noise floor (10th percentile of frame energy) and
// the speech level (90th), at least 6 dB above the floor, and never more than 45 dB below speech.
float silence_threshold(const std::vector<float>& energy) {
  if (energy.empty()) return 0.0f;
  std::vector<float> sorted = energy;
  auto percentile = [&](double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
    return sorted[k];
  };
  const float floor = percentile(0.1), speech = percentile(0.9);
  return std::max({floor + 6.0f, floor + 0.35f * (speech - floor), speech - 45.0f});
}

std::vector<bool> quiet_frames(const Features& features) {
  const float threshold = silence_threshold(features.energy_db);
  const std::size_t n = features.frames();
  std::vector<bool> quiet(n);
  for (std::size_t f = 0; f < n; ++f) {
    // The median of three frames: a click is not speech, a stop's burst is not silence.
    float a = features.energy_db[f > 0 ? f - 1 : f], b = features.energy_db[f], c = features.energy_db[f + 1 < n ? f + 1 : f];
    quiet[f] = std::max(std::min(a, b), std::min(std::max(a, b), c)) < threshold;
  }
  return quiet;
}
}  // namespace

std::vector<std::pair<Seconds, Seconds>> silences(const Features& features, Seconds shortest) {
  const std::vector<bool> quiet = quiet_frames(features);
  std::vector<std::pair<Seconds, Seconds>> out;
  const auto minimum = static_cast<std::size_t>(std::ceil(shortest.count() / Features::kHop));
  for (std::size_t f = 0; f < quiet.size();) {
    if (!quiet[f]) { ++f; continue; }
    std::size_t end = f;
    while (end < quiet.size() && quiet[end]) ++end;
    if (end - f >= minimum) out.emplace_back(Seconds{static_cast<double>(f) * Features::kHop}, Seconds{static_cast<double>(end) * Features::kHop});
    f = end;
  }
  return out;
}

std::pair<std::size_t, std::size_t> speech_span(const Features& features) {
  const std::vector<bool> quiet = quiet_frames(features);
  std::size_t first = 0, last = quiet.size();
  while (first < quiet.size() && quiet[first]) ++first;
  while (last > first && quiet[last - 1]) --last;
  if (first == quiet.size()) return {1, 0};
  return {first, last - 1};
}

}  // namespace rovis
