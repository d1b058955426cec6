#include "rovis/phonology/letter_classes.hpp"

#include <utf8proc.h>

#include <string>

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

LetterClassTable LetterClassTable::parse(std::string_view contents, std::string_view file_name) {
  LetterClassTable table;
  for (const auto& row : parse_tsv(contents)) {
    if (row.fields.size() < 2)
      throw DataError(file_name, row.line, "expected tab-separated fields: letter, class, ...");
    if (row.fields[1] == "digraph") continue;  // ch, gh: two letters, each classed on its own row
    utf8proc_int32_t code = 0;
    const auto* bytes = reinterpret_cast<const utf8proc_uint8_t*>(row.fields[0].data());
    const auto length = utf8proc_iterate(bytes, static_cast<utf8proc_ssize_t>(row.fields[0].size()), &code);
    if (length <= 0 || static_cast<std::size_t>(length) != row.fields[0].size())
      throw DataError(file_name, row.line, "the first field must be exactly one letter");
    if (utf8proc_tolower(code) != code)
      throw DataError(file_name, row.line, "letters are listed in lower case");
    LetterClass letter_class;
    if (row.fields[1] == "vowel") letter_class = LetterClass::Vowel;
    else if (row.fields[1] == "consonant") letter_class = LetterClass::Consonant;
    else throw DataError(file_name, row.line, "class must be 'vowel' or 'consonant', not '" + std::string(row.fields[1]) + "'");
    if (!table.classes_.emplace(static_cast<char32_t>(code), letter_class).second)
      throw DataError(file_name, row.line, "letter listed twice");
  }
  return table;
}

const LetterClassTable& LetterClassTable::romanian() {
  static const LetterClassTable table = parse(require_embedded_file("letters.tsv"), "letters.tsv");
  return table;
}

LetterClass LetterClassTable::classify(char32_t lower_case_letter) const {
  const auto found = classes_.find(lower_case_letter);
  return found == classes_.end() ? LetterClass::Other : found->second;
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
