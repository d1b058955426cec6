#pragma once
// Stage "speech", its audio: reading a voice recording (libsndfile), resampling it (libsamplerate)
// and writing WAV. Everything downstream works on mono floats at kAnalysisRate.
#include <filesystem>
#include <memory>
#include <string>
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

// A sound file read front to back at `rate`, channels mixed to mono and resampled a block at a
// time, so that neither the file's samples nor the whole result are ever held. The same errors
// as read_sound, thrown by the constructor for the file and by read() for what lies inside it.
class SoundStream {
 public:
  SoundStream(const std::filesystem::path& path, int rate);
  ~SoundStream();
  SoundStream(const SoundStream&) = delete;
  SoundStream& operator=(const SoundStream&) = delete;
  // Appends the next samples (a few thousand) to `out`; false, with nothing appended, at the end.
  bool read(std::vector<float>& out);
  int rate() const { return rate_; }
  std::size_t expected_samples() const;  // from the file's header: what read() will about give

 private:
  struct State;
  std::unique_ptr<State> state_;
  int rate_;
};

// Any file libsndfile reads (WAV, FLAC, Ogg, AIFF...), channels mixed to mono. Throws
// rovis::Error naming the file for an unreadable or unsupported file, a sample rate outside
// [kMinimumRate, kMaximumRate] or a file with no samples.
Sound read_sound(const std::filesystem::path& path);
// The same file at `rate`, resampled as it is read: the file's own samples are never all held
// (an hour at 48 kHz would be 690 MB). The same errors.
Sound read_sound(const std::filesystem::path& path, int rate);

// Throws rovis::Error naming `what` and the time of the first sample that is NaN or infinite.
void require_numbers(const Sound& sound, const std::string& what);

// `sound` at `rate` (sinc resampling). Throws rovis::Error for a rate outside the range.
Sound resampled(const Sound& sound, int rate);

// 16-bit PCM WAV, written as rovis::write_file writes (a temporary renamed when complete; links,
// modes and devices respected). Throws rovis::Error.
void write_wav(const std::filesystem::path& path, const Sound& sound);

}  // namespace rovis
