#include "rovis/text/normalize.hpp"

#include <utf8proc.h>

#include <cstdlib>
#include <memory>

#include "rovis/core/error.hpp"
#include "rovis/core/limits.hpp"

namespace rovis {
namespace {

using Codepoint = utf8proc_int32_t;

char32_t comma_below(char32_t c) {
  switch (c) {
    case U'\u015F': return U'\u0219';  // ş -> ș
    case U'\u0163': return U'\u021B';  // ţ -> ț
    case U'\u015E': return U'\u0218';  // Ş -> Ș
    case U'\u0162': return U'\u021A';  // Ţ -> Ț
    default: return c;
  }
}

struct DecodedCharacter {
  Codepoint code;
  std::size_t byte;
};

std::vector<DecodedCharacter> decode_utf8(std::string_view text) {
  std::vector<DecodedCharacter> out;
  out.reserve(text.size());
  const auto* bytes = reinterpret_cast<const utf8proc_uint8_t*>(text.data());
  std::size_t at = 0;
  while (at < text.size()) {
    Codepoint code = 0;
    const auto length = utf8proc_iterate(bytes + at, static_cast<utf8proc_ssize_t>(text.size() - at), &code);
    if (length < 0)
      throw InputError(text, at, "invalid UTF-8 at byte " + std::to_string(at) + "; save the text as UTF-8");
    out.push_back({code, at});
    at += static_cast<std::size_t>(length);
  }
  return out;
}

// NFC of one grapheme cluster (its source bytes); composition never crosses a cluster boundary.
std::u32string compose_cluster(std::string_view cluster) {
  utf8proc_uint8_t* mapped = nullptr;
  const auto length = utf8proc_map(reinterpret_cast<const utf8proc_uint8_t*>(cluster.data()),
                                   static_cast<utf8proc_ssize_t>(cluster.size()), &mapped,
                                   static_cast<utf8proc_option_t>(UTF8PROC_STABLE | UTF8PROC_COMPOSE));
  std::unique_ptr<utf8proc_uint8_t, decltype(&std::free)> owner(mapped, &std::free);
  std::u32string out;
  if (length < 0) return out;  // unreachable: the bytes were validated by decode_utf8
  for (utf8proc_ssize_t at = 0; at < length;) {
    Codepoint code = 0;
    at += utf8proc_iterate(mapped + at, length - at, &code);
    out.push_back(comma_below(static_cast<char32_t>(code)));
  }
  return out;
}

}  // namespace

void append_utf8(std::string& out, std::u32string_view codes) {
  utf8proc_uint8_t buffer[4];
  for (char32_t code : codes) {
    if (code < 0x80) {
      out += static_cast<char>(code);
      continue;
    }
    const auto length = utf8proc_encode_char(static_cast<Codepoint>(code), buffer);
    out.append(reinterpret_cast<const char*>(buffer), static_cast<std::size_t>(length));
  }
}

std::string to_utf8(std::u32string_view codes) {
  std::string out;
  append_utf8(out, codes);
  return out;
}

std::u32string to_codes(std::string_view utf8) {
  std::u32string out;
  for (const auto& unit : normalize_text(utf8).units) out.push_back(unit.code);
  return out;
}

std::string NormalizedText::utf8() const {
  std::u32string codes;
  for (const auto& unit : units) codes.push_back(unit.code);
  return to_utf8(codes);
}

NormalizedText normalize_text(std::string_view utf8) {
  check_text_size(utf8);
  NormalizedText result{std::string(utf8), {}};
  const auto chars = decode_utf8(utf8);
  result.units.reserve(chars.size());
  utf8proc_int32_t state = 0;
  std::size_t cluster_begin = 0;
  for (std::size_t i = 1; i <= chars.size(); ++i) {
    // Fast path: below U+0300 every character is already NFC and none combines with a
    // neighbour, so a pair of them is always a cluster boundary (but CR LF, one cluster).
    const Codepoint here = chars[i - 1].code;
    if (i - 1 == cluster_begin && here < 0x300 && (i == chars.size() || (chars[i].code < 0x300 && !(here == '\r' && chars[i].code == '\n')))) {
      result.units.push_back({comma_below(static_cast<char32_t>(here)), {cluster_begin, i}});
      cluster_begin = i;
      state = 0;
      continue;
    }
    const bool boundary = i == chars.size() || utf8proc_grapheme_break_stateful(chars[i - 1].code, chars[i].code, &state);
    if (!boundary) continue;
    const std::size_t byte_end = i == chars.size() ? utf8.size() : chars[i].byte;
    const auto cluster = utf8.substr(chars[cluster_begin].byte, byte_end - chars[cluster_begin].byte);
    for (char32_t code : compose_cluster(cluster)) result.units.push_back({code, {cluster_begin, i}});
    cluster_begin = i;
  }
  return result;
}

}  // namespace rovis
