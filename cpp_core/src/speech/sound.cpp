// Reading, resampling and writing sound (rovis/speech/sound.hpp).
#include "rovis/speech/sound.hpp"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "rovis/core/error.hpp"
#include "rovis/core/files.hpp"

namespace rovis {
namespace {

struct CloseSoundFile {
  void operator()(SNDFILE* file) const { sf_close(file); }
};
using SoundFile = std::unique_ptr<SNDFILE, CloseSoundFile>;

void require_rate(int rate, const std::string& what) {
  if (rate < kMinimumRate || rate > kMaximumRate)
    throw Error(what + " has a sample rate of " + std::to_string(rate) + " Hz; RoVis reads " +
                std::to_string(kMinimumRate) + " to " + std::to_string(kMaximumRate) + " Hz");
}

// The file opened for reading, with its rate and length checked.
SoundFile open_sound(const std::filesystem::path& path, SF_INFO& info) {
  info = SF_INFO{};
#ifdef _WIN32
  SoundFile file(sf_wchar_open(path.c_str(), SFM_READ, &info));  // a UTF-16 path: any name opens
#else
  SoundFile file(sf_open(path.c_str(), SFM_READ, &info));
#endif
  if (!file) throw Error("cannot read the audio file " + path.string() + ": " + sf_strerror(nullptr));
  require_rate(info.samplerate, path.string());
  if (info.frames <= 0 || info.channels <= 0) throw Error(path.string() + " holds no audio samples");
  return file;
}

constexpr sf_count_t kStreamBlock = 4096;  // frames of the file read at a time

// What a header claims is not trusted for an allocation (a broken one claims exabytes): room for
// up to an hour at 48 kHz is reserved ahead, and more grows as it is read.
std::size_t reservable(double claimed) { return static_cast<std::size_t>(std::clamp(claimed, 0.0, 48000.0 * 3600.0)); }

}  // namespace

Sound read_sound(const std::filesystem::path& path) {
  SF_INFO info;
  const SoundFile file = open_sound(path, info);
  const auto channels = static_cast<std::size_t>(info.channels);
  Sound sound{info.samplerate, {}};
  sound.samples.reserve(reservable(static_cast<double>(info.frames)));
  std::vector<float> block(4096 * channels);
  for (;;) {
    const sf_count_t frames = sf_readf_float(file.get(), block.data(), 4096);
    if (frames <= 0) break;
    for (sf_count_t f = 0; f < frames; ++f) {
      float sum = 0.0f;
      for (std::size_t c = 0; c < channels; ++c) sum += block[static_cast<std::size_t>(f) * channels + c];
      sound.samples.push_back(sum / static_cast<float>(channels));
    }
  }
  if (sf_error(file.get()) != SF_ERR_NO_ERROR) throw Error("cannot read the audio file " + path.string() + ": " + sf_strerror(file.get()));
  if (sound.samples.empty()) throw Error(path.string() + " holds no audio samples");
  require_numbers(sound, path.string());
  return sound;
}

namespace {
// A NaN or an infinite sample would poison every feature after it (the warp then "found no path").
void require_numbers(const float* samples, std::size_t count, std::size_t first, int rate, const std::string& what) {
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isfinite(samples[i]))
      throw Error(what + " has a sample that is not a number (NaN or infinite) at " + std::to_string(static_cast<double>(first + i) / rate).substr(0, 8) +
                  " s");
}
}  // namespace

void require_numbers(const Sound& sound, const std::string& what) { require_numbers(sound.samples.data(), sound.samples.size(), 0, sound.rate, what); }

struct SoundStream::State {
  std::filesystem::path path;
  SF_INFO info{};
  SoundFile file;
  std::unique_ptr<SRC_STATE, SRC_STATE* (*)(SRC_STATE*)> converter{nullptr, src_delete};
  double ratio = 1.0;
  std::vector<float> block, mono, converted;
  bool finished = false;  // the file is read and the converter drained
  bool any = false;       // the file held samples
  std::size_t read = 0;   // frames of the file read so far
};

SoundStream::SoundStream(const std::filesystem::path& path, int rate) : state_(std::make_unique<State>()), rate_(rate) {
  require_rate(rate, "the asked rate");
  State& s = *state_;
  s.path = path;
  s.file = open_sound(path, s.info);
  int status = 0;
  s.converter.reset(src_new(SRC_SINC_FASTEST, 1, &status));
  if (!s.converter) throw Error(std::string("cannot resample the sound: ") + src_strerror(status));
  s.ratio = static_cast<double>(rate) / s.info.samplerate;
  s.block.resize(static_cast<std::size_t>(kStreamBlock) * static_cast<std::size_t>(s.info.channels));
  s.mono.resize(kStreamBlock);
  s.converted.resize(static_cast<std::size_t>(std::ceil(kStreamBlock * s.ratio)) + 64);
}

SoundStream::~SoundStream() = default;

std::size_t SoundStream::expected_samples() const {
  return reservable(static_cast<double>(state_->info.frames) * state_->ratio + 16.0);
}

bool SoundStream::read(std::vector<float>& out) {
  State& s = *state_;
  const auto channels = static_cast<std::size_t>(s.info.channels);
  const std::size_t before = out.size();
  while (!s.finished && out.size() == before) {
    const sf_count_t frames = sf_readf_float(s.file.get(), s.block.data(), kStreamBlock);
    if (sf_error(s.file.get()) != SF_ERR_NO_ERROR) throw Error("cannot read the audio file " + s.path.string() + ": " + sf_strerror(s.file.get()));
    const bool done = frames < kStreamBlock;
    for (sf_count_t f = 0; f < std::max<sf_count_t>(frames, 0); ++f) {
      float sum = 0.0f;
      for (std::size_t c = 0; c < channels; ++c) sum += s.block[static_cast<std::size_t>(f) * channels + c];
      s.mono[static_cast<std::size_t>(f)] = sum / static_cast<float>(channels);
    }
    require_numbers(s.mono.data(), static_cast<std::size_t>(std::max<sf_count_t>(frames, 0)), s.read, s.info.samplerate, s.path.string());
    s.read += static_cast<std::size_t>(std::max<sf_count_t>(frames, 0));
    s.any = s.any || frames > 0;
    SRC_DATA data{};
    data.data_in = s.mono.data();
    data.input_frames = static_cast<long>(std::max<sf_count_t>(frames, 0));
    data.src_ratio = s.ratio;
    data.end_of_input = done ? 1 : 0;
    // The converter keeps some input back; at the end it is drained until nothing comes out.
    int status = 0;
    do {
      data.data_out = s.converted.data();
      data.output_frames = static_cast<long>(s.converted.size());
      if ((status = src_process(s.converter.get(), &data)) != 0) throw Error(std::string("cannot resample the sound: ") + src_strerror(status));
      out.insert(out.end(), s.converted.begin(), s.converted.begin() + data.output_frames_gen);
      data.data_in += data.input_frames_used;
      data.input_frames -= data.input_frames_used;
    } while (data.input_frames > 0 || (done && data.output_frames_gen > 0));
    s.finished = done;
  }
  if (s.finished && !s.any) throw Error(s.path.string() + " holds no audio samples");
  return out.size() > before;
}

Sound read_sound(const std::filesystem::path& path, int rate) {
  SoundStream stream(path, rate);
  Sound sound{rate, {}};
  sound.samples.reserve(stream.expected_samples());
  while (stream.read(sound.samples)) {
  }
  if (sound.samples.empty()) throw Error(path.string() + " holds no audio samples");
  return sound;
}

Sound resampled(const Sound& sound, int rate) {
  require_rate(rate, "the asked rate");
  require_rate(sound.rate, "the sound");
  if (sound.rate == rate || sound.samples.empty()) return Sound{rate, sound.samples};
  const double ratio = static_cast<double>(rate) / sound.rate;
  Sound out{rate, std::vector<float>(static_cast<std::size_t>(std::ceil(static_cast<double>(sound.samples.size()) * ratio)) + 16)};
  SRC_DATA data{};
  data.data_in = sound.samples.data();
  data.input_frames = static_cast<long>(sound.samples.size());
  data.data_out = out.samples.data();
  data.output_frames = static_cast<long>(out.samples.size());
  data.src_ratio = ratio;
  // SINC_FASTEST keeps speech below 8 kHz clean (its band edge is 80% of Nyquist), at
  // hundreds of times real time.
  if (const int status = src_simple(&data, SRC_SINC_FASTEST, 1); status != 0)
    throw Error(std::string("cannot resample the sound: ") + src_strerror(status));
  out.samples.resize(static_cast<std::size_t>(data.output_frames_gen));
  return out;
}

void write_wav(const std::filesystem::path& path, const Sound& sound) {
  require_rate(sound.rate, "the sound");
  write_file(path, [&](int descriptor) {
    SF_INFO info{};
    info.samplerate = sound.rate;
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    SoundFile file(sf_open_fd(descriptor, SFM_WRITE, &info, SF_FALSE));  // write_file closes the descriptor
    if (!file) throw Error("cannot write " + path.string() + ": " + sf_strerror(nullptr));
    sf_command(file.get(), SFC_SET_CLIPPING, nullptr, SF_TRUE);
    const auto count = static_cast<sf_count_t>(sound.samples.size());
    if (sf_writef_float(file.get(), sound.samples.data(), count) != count) throw Error("cannot write " + path.string() + ": " + sf_strerror(file.get()));
    file.reset();  // the header's sizes are written on close
  });
}

}  // namespace rovis
