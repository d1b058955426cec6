#pragma once
// The error types of the whole core. Bad input names its place in the text; bad data names
// the data file and line. Non-fatal findings are Diagnostics returned with a result.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rovis {

// A place in the user's text. Lines and columns count from 1; columns count characters
// (code points), which is what an editor shows.
struct TextPosition {
  std::size_t byte = 0;
  std::size_t line = 1;
  std::size_t column = 1;
};

// Where `byte_offset` falls in `text` (offsets past the end clamp to the end).
TextPosition locate(std::string_view text, std::size_t byte_offset);
// The same, counting on from `from`, an earlier place in `text` (for many places in order).
TextPosition locate(std::string_view text, std::size_t byte_offset, TextPosition from);

// The line that holds `byte_offset` (about 80 characters of it round the column, made printable),
// and a caret under its column:
//   "Azi a <plouat"
//   "      ^"
std::string caret_snippet(std::string_view text, std::size_t byte_offset);

// `text` safe to print: valid UTF-8, with every control character but the newline and the tab, and every
// bidirectional mark or override, shown as U+FFFD, so that a message echoing the user's text can
// neither send a terminal an escape sequence nor reorder the line it sits in.
std::string printable_text(std::string_view text);

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The user's text cannot be read: the message carries line:column and a caret snippet.
class InputError : public Error {
 public:
  InputError(std::string_view text, std::size_t byte_offset, const std::string& message);
  const TextPosition& where() const noexcept { return where_; }
  const std::string& reason() const noexcept { return reason_; }
  const std::string& snippet() const noexcept { return snippet_; }

 private:
  TextPosition where_;
  std::string reason_;
  std::string snippet_;
};

// A data file shipped with RoVis (or supplied by a user) is malformed.
class DataError : public Error {
 public:
  DataError(std::string_view file, std::size_t line, const std::string& message);
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

struct Diagnostic {
  enum class Severity { Warning, Info };
  Severity severity = Severity::Warning;
  std::string message;
  TextPosition where;
};

}  // namespace rovis
