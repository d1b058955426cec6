#include "rovis/core/error.hpp"

#include <utf8proc.h>

#include <algorithm>

namespace rovis {
namespace {
// The code points of `text`, each bad byte as U+FFFD.
std::u32string code_points(std::string_view text) {
  std::u32string out;
  const auto* bytes = reinterpret_cast<const utf8proc_uint8_t*>(text.data());
  for (std::size_t at = 0; at < text.size();) {
    utf8proc_int32_t code = 0;
    const auto length = utf8proc_iterate(bytes + at, static_cast<utf8proc_ssize_t>(text.size() - at), &code);
    out += length > 0 ? static_cast<char32_t>(code) : U'\uFFFD';
    at += length > 0 ? static_cast<std::size_t>(length) : 1;
  }
  return out;
}

// A code point that would act on a terminal or reorder the line around it: C0 and C1 controls
// (an escape starts a terminal command), DEL, and the bidirectional marks and overrides.
bool is_hostile(char32_t c) {
  return c < 0x20 || (c >= 0x7F && c <= 0x9F) || c == 0x061C || c == 0x200E || c == 0x200F || (c >= 0x202A && c <= 0x202E) ||
         (c >= 0x2066 && c <= 0x2069);
}

std::string utf8_of(char32_t c) {
  utf8proc_uint8_t buffer[4];
  const auto n = utf8proc_encode_char(static_cast<utf8proc_int32_t>(c), buffer);
  return std::string(reinterpret_cast<const char*>(buffer), static_cast<std::size_t>(n));
}

// Code points [first, last) of `line`, each hostile one as U+FFFD (one column, like the original).
std::string shown(const std::u32string& line, std::size_t first, std::size_t last) {
  std::string out;
  for (std::size_t i = first; i < last && i < line.size(); ++i)
    out += line[i] == U'\t' ? std::string(" ") : is_hostile(line[i]) ? std::string("\xEF\xBF\xBD") : utf8_of(line[i]);
  return out;
}

bool is_continuation_byte(char c) { return (static_cast<unsigned char>(c) & 0xC0u) == 0x80u; }

std::string format_input_error(const TextPosition& where, const std::string& reason,
                               const std::string& snippet) {
  return std::to_string(where.line) + ":" + std::to_string(where.column) + ": " + reason + "\n" +
         snippet;
}
}  // namespace

TextPosition locate(std::string_view text, std::size_t byte_offset) { return locate(text, byte_offset, TextPosition{}); }

TextPosition locate(std::string_view text, std::size_t byte_offset, TextPosition from) {
  TextPosition p = from;
  p.byte = std::min(byte_offset, text.size());
  for (std::size_t i = std::min(from.byte, p.byte); i < p.byte; ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else if (!is_continuation_byte(text[i])) {
      ++p.column;
    }
  }
  return p;
}

std::string printable_text(std::string_view text) {
  const std::u32string codes = code_points(text);
  std::string out;
  for (const char32_t c : codes) out += c == U'\n' || c == U'\t' ? std::string(1, static_cast<char>(c)) : is_hostile(c) ? std::string("\xEF\xBF\xBD") : utf8_of(c);
  return out;
}

std::string caret_snippet(std::string_view text, std::size_t byte_offset) {
  const std::size_t at = std::min(byte_offset, text.size());
  const std::size_t previous_newline = text.substr(0, at).rfind('\n');
  const std::size_t begin = previous_newline == std::string_view::npos ? 0 : previous_newline + 1;
  std::size_t end = text.find('\n', at);
  if (end == std::string_view::npos) end = text.size();
  const std::u32string line = code_points(text.substr(begin, end - begin));
  const std::size_t caret = std::min(code_points(text.substr(begin, at - begin)).size(), line.size());
  // About 80 characters round the caret: a megabyte-long line is not echoed whole.
  constexpr std::size_t kReach = 40;
  const std::size_t first = caret > kReach ? caret - kReach : 0, last = std::min(line.size(), caret + kReach);
  const std::string before = first > 0 ? "\xE2\x80\xA6" : "", after = last < line.size() ? "\xE2\x80\xA6" : "";
  return "  " + before + shown(line, first, last) + after + "\n  " + std::string(caret - first + (first > 0 ? 1 : 0), ' ') + "^";
}

InputError::InputError(std::string_view text, std::size_t byte_offset, const std::string& message)
    : Error(format_input_error(locate(text, byte_offset), printable_text(message), caret_snippet(text, byte_offset))),
      where_(locate(text, byte_offset)),
      reason_(printable_text(message)),
      snippet_(caret_snippet(text, byte_offset)) {}

DataError::DataError(std::string_view file, std::size_t line, const std::string& message)
    : Error(printable_text(std::string(file) + ":" + std::to_string(line) + ": " + message)),
      file_(file),
      line_(line) {}

}  // namespace rovis
