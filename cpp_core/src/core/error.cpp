#include "rovis/core/error.hpp"

#include <utf8proc.h>

#include <algorithm>

namespace rovis {
namespace {
// The line as valid UTF-8: a snippet of text that failed to decode must still print (and
// convert to a Python str), so each bad byte shows as U+FFFD.
std::string printable(std::string_view line) {
  std::string out;
  const auto* bytes = reinterpret_cast<const utf8proc_uint8_t*>(line.data());
  for (std::size_t at = 0; at < line.size();) {
    utf8proc_int32_t code = 0;
    const auto length = utf8proc_iterate(bytes + at, static_cast<utf8proc_ssize_t>(line.size() - at), &code);
    if (length > 0) {
      out.append(line.substr(at, static_cast<std::size_t>(length)));
      at += static_cast<std::size_t>(length);
    } else {
      out += "\xEF\xBF\xBD";
      ++at;
    }
  }
  return out;
}

bool is_continuation_byte(char c) { return (static_cast<unsigned char>(c) & 0xC0u) == 0x80u; }

std::string format_input_error(const TextPosition& where, const std::string& reason,
                               const std::string& snippet) {
  return std::to_string(where.line) + ":" + std::to_string(where.column) + ": " + reason + "\n" +
         snippet;
}
}  // namespace

TextPosition locate(std::string_view text, std::size_t byte_offset) {
  TextPosition p;
  p.byte = std::min(byte_offset, text.size());
  for (std::size_t i = 0; i < p.byte; ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else if (!is_continuation_byte(text[i])) {
      ++p.column;
    }
  }
  return p;
}

std::string caret_snippet(std::string_view text, std::size_t byte_offset) {
  const std::size_t at = std::min(byte_offset, text.size());
  const std::size_t previous_newline = text.substr(0, at).rfind('\n');
  const std::size_t begin = previous_newline == std::string_view::npos ? 0 : previous_newline + 1;
  std::size_t end = text.find('\n', at);
  if (end == std::string_view::npos) end = text.size();
  const std::string_view line = text.substr(begin, end - begin);
  const std::size_t column = locate(text, at).column;
  return "  " + printable(line) + "\n  " + std::string(column - 1, ' ') + "^";
}

InputError::InputError(std::string_view text, std::size_t byte_offset, const std::string& message)
    : Error(format_input_error(locate(text, byte_offset), message, caret_snippet(text, byte_offset))),
      where_(locate(text, byte_offset)),
      reason_(message),
      snippet_(caret_snippet(text, byte_offset)) {}

DataError::DataError(std::string_view file, std::size_t line, const std::string& message)
    : Error(std::string(file) + ":" + std::to_string(line) + ": " + message),
      file_(file),
      line_(line) {}

}  // namespace rovis
