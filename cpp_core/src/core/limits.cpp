// Limits and strict numbers (rovis/core/limits.hpp).
#include "rovis/core/limits.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "rovis/core/error.hpp"

namespace rovis {
namespace {

// What the user typed, for a message: printable ASCII only, and short.
std::string quoted(std::string_view text) {
  std::string out = "'";
  for (const char c : text.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (text.size() > 40) out += "...";
  return out + "'";
}

}  // namespace

std::string show_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

double checked(double value, Range range, std::string_view what) {
  if (!std::isfinite(value) || value < range.lowest || value > range.highest)
    throw Error(std::string(what) + " must be between " + show_number(range.lowest) + " and " + show_number(range.highest) + ", not " +
                show_number(value));
  return value;
}

double parse_number(std::string_view text, std::string_view what) {
  // from_chars takes no leading '+' and no spaces; it does take "nan" and "inf", refused below.
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error == std::errc::invalid_argument || end != text.data() + text.size())
    throw std::invalid_argument(std::string(what) + ": " + quoted(text) + " is not a number");
  if (error == std::errc::result_out_of_range || !std::isfinite(value))
    throw std::invalid_argument(std::string(what) + ": " + quoted(text) + " is not a finite number");
  return value;
}

double parse_number(std::string_view text, std::string_view what, Range range) {
  const double value = parse_number(text, what);
  try {
    return checked(value, range, what);
  } catch (const Error& e) {
    throw std::invalid_argument(e.what());
  }
}

std::size_t sampled_frame_count(double fps, double seconds) {
  checked(fps, limits::kFps, "fps");
  checked(seconds, {0.0, limits::kLongestAnimation}, "the sampled length (seconds)");
  // The small epsilon keeps a length that is a whole number of frames from losing its last frame
  // to rounding (0.1 s at 30 fps is frame 3, not 2.9999).
  const double frames = std::floor(seconds * fps + 1e-9) + 1.0;
  if (frames > static_cast<double>(limits::kMostFrames))
    throw Error("sampling " + show_number(seconds) + " s at " + show_number(fps) + " fps makes " + show_number(frames) + " frames; at most " +
                std::to_string(limits::kMostFrames) + " are sampled at once (use keys, a lower fps or a shorter range)");
  return static_cast<std::size_t>(frames);
}

void check_text_size(std::string_view utf8) {
  if (utf8.size() <= limits::kLongestText) return;
  std::size_t byte = limits::kLongestText;
  while (byte > 0 && (static_cast<unsigned char>(utf8[byte]) & 0xC0) == 0x80) --byte;  // a character's first byte
  throw InputError(utf8, byte, "the text goes on past " + std::to_string(limits::kLongestText) +
                                   " bytes (16 MiB, more than a day of speech); at most that much is read at once");
}

long long parse_whole(std::string_view text, std::string_view what, long long lowest, long long highest) {
  long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size() || value < lowest || value > highest)
    throw std::invalid_argument(std::string(what) + ": " + quoted(text) + " is not a whole number from " + std::to_string(lowest) + " to " +
                                std::to_string(highest));
  return value;
}

}  // namespace rovis
