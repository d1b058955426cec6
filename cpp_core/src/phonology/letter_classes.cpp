#include "rovis/phonology/letter_classes.hpp"

#include <utf8proc.h>

#include <string>
#include <unordered_map>

#include "rovis/core/error.hpp"
#include "rovis/core/tsv.hpp"

namespace rovis {

std::string_view to_string(LetterClass c) noexcept {
  switch (c) {
    case LetterClass::Vowel: return "vowel";
    case LetterClass::Consonant: return "consonant";
    case LetterClass::Other: break;
  }
  return "other";
}

namespace {
// The one letter of `field`, or 0 if it holds none or more than one.
char32_t single_letter(std::string_view field) {
  utf8proc_int32_t code = 0;
  const auto* bytes = reinterpret_cast<const utf8proc_uint8_t*>(field.data());
  const auto length = utf8proc_iterate(bytes, static_cast<utf8proc_ssize_t>(field.size()), &code);
  if (length <= 0 || static_cast<std::size_t>(length) != field.size()) return 0;
  return static_cast<char32_t>(code);
}
}  // namespace

LetterClassTable LetterClassTable::parse(std::string_view contents, std::string_view file_name) {
  LetterClassTable table;
  std::unordered_map<char32_t, std::size_t> digraph_lines;
  for (const auto& row : parse_tsv(contents)) {
    if (row.fields.size() != 5)
      throw DataError(file_name, row.line, "expected 5 tab-separated fields: letter, class, ipa, semivowel_ipa, ipa_before_e_i");
    auto sound = [&](std::size_t i) { return row.fields[i] == "-" ? std::string{} : std::string(row.fields[i]); };
    if (row.fields[1] == "digraph") {  // ch, gh: two letters, each classed on its own row
      const std::string_view letters = row.fields[0];
      const char32_t first = letters.size() == 2 ? single_letter(letters.substr(0, 1)) : 0;
      if (first == 0 || letters[1] != 'h') throw DataError(file_name, row.line, "a digraph is a letter followed by h");
      if (sound(4).empty()) throw DataError(file_name, row.line, "a digraph needs its ipa_before_e_i");
      if (!table.digraphs_.emplace(first, sound(4)).second) throw DataError(file_name, row.line, "digraph listed twice");
      digraph_lines[first] = row.line;
      continue;
    }
    const char32_t code = single_letter(row.fields[0]);
    if (code == 0) throw DataError(file_name, row.line, "the first field must be exactly one letter");
    if (static_cast<char32_t>(utf8proc_tolower(static_cast<utf8proc_int32_t>(code))) != code)
      throw DataError(file_name, row.line, "letters are listed in lower case");
    LetterEntry entry;
    if (row.fields[1] == "vowel") entry.letter_class = LetterClass::Vowel;
    else if (row.fields[1] == "consonant") entry.letter_class = LetterClass::Consonant;
    else throw DataError(file_name, row.line, "class must be 'vowel', 'consonant' or 'digraph', not '" + std::string(row.fields[1]) + "'");
    entry.ipa = sound(2);
    entry.semivowel = sound(3);
    entry.before_e_i = sound(4);
    if (entry.ipa.empty()) throw DataError(file_name, row.line, "every letter needs an ipa");
    if (entry.letter_class == LetterClass::Consonant && !entry.semivowel.empty())
      throw DataError(file_name, row.line, "only a vowel has a semivowel_ipa");
    if (!table.letters_.emplace(code, std::move(entry)).second)
      throw DataError(file_name, row.line, "letter listed twice");
  }
  for (const auto& [first, line] : digraph_lines)
    if (!table.letters_.count(first)) throw DataError(file_name, line, "a digraph's first letter needs its own row");
  return table;
}

const LetterClassTable& LetterClassTable::romanian() {
  static const LetterClassTable table = parse(require_embedded_file("letters.tsv"), "letters.tsv");
  return table;
}

LetterClass LetterClassTable::classify(char32_t lower_case_letter) const {
  const auto found = letters_.find(lower_case_letter);
  return found == letters_.end() ? LetterClass::Other : found->second.letter_class;
}

std::vector<Letter> classify_letters(const NormalizedText& text, const LetterClassTable& table) {
  std::vector<Letter> letters;
  letters.reserve(text.units.size());
  for (const auto& unit : text.units) {
    const auto lower = static_cast<char32_t>(utf8proc_tolower(static_cast<utf8proc_int32_t>(unit.code)));
    letters.push_back({lower, table.classify(lower), unit.source});
  }
  return letters;
}

}  // namespace rovis
