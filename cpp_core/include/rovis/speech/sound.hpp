#pragma once
// Stage "speech", its audio: reading a voice recording (libsndfile), resampling it (libsamplerate)
// and writing WAV. Everything downstream works on mono floats at kAnalysisRate.
#include <filesystem>
#include <vector>

namespace rovis {

// Mono samples in [-1, 1] at `rate` samples a second.
struct Sound {
  int rate = 0;
  std::vector<float> samples;
  double seconds() const { return rate > 0 ? static_cast<double>(samples.size()) / rate : 0.0; }
};

constexpr int kAnalysisRate = 16000;  // the features' rate: speech lives below 8 kHz
constexpr int kMinimumRate = 8000, kMaximumRate = 192000;

// Any file libsndfile reads (WAV, FLAC, Ogg, AIFF...), channels mixed to mono. Throws
// rovis::Error naming the file for an unreadable or unsupported file, a sample rate outside
// [kMinimumRate, kMaximumRate] or a file with no samples.
Sound read_sound(const std::filesystem::path& path);
// The same file at `rate`, resampled as it is read: the file's own samples are never all held
// (an hour at 48 kHz would be 690 MB). The same errors.
Sound read_sound(const std::filesystem::path& path, int rate);

// `sound` at `rate` (sinc resampling). Throws rovis::Error for a rate outside the range.
Sound resampled(const Sound& sound, int rate);

// 16-bit PCM WAV, written under a temporary name and renamed. Throws rovis::Error.
void write_wav(const std::filesystem::path& path, const Sound& sound);

}  // namespace rovis
