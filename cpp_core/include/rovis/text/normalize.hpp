#pragma once
// Stage "normalize": UTF-8 text in, NFC code points out, each tied to the characters of the
// source it came from (for error messages, UI highlighting and captions).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace rovis {

// A half-open range [begin, end) of character (code point) offsets into the source text.
struct Span {
  std::size_t begin = 0;
  std::size_t end = 0;
  friend bool operator==(const Span&, const Span&) = default;
};

struct TextUnit {
  char32_t code = 0;
  Span source;
};

struct NormalizedText {
  std::string source;            // the text as given
  std::vector<TextUnit> units;   // NFC, with Romanian comma-below letters
  std::string utf8() const;      // the units, encoded again
};

// The NFC code points of `utf8` (data files and tests; throws InputError on bad UTF-8).
std::u32string to_codes(std::string_view utf8);

// Encodes code points as UTF-8.
std::string to_utf8(std::u32string_view codes);
void append_utf8(std::string& out, std::u32string_view codes);

// Validates UTF-8 (an InputError names the first bad byte), composes to NFC with utf8proc, one
// grapheme cluster at a time so every unit keeps its span, and turns the cedilla letters
// ş ţ Ş Ţ, still common in Romanian text, into the correct comma-below ș ț Ș Ț.
NormalizedText normalize_text(std::string_view utf8);

}  // namespace rovis
