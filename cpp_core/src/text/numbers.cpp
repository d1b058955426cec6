// Romanian number words from numbers.tsv: cardinals up to 999 999 999 999, ordinals.
#include <array>
#include <string>
#include <unordered_map>
#include <vector>

#include "rovis/core/error.hpp"
#include "rovis/core/tsv.hpp"
#include "rovis/text/markup.hpp"
#include "split_words.hpp"

namespace rovis {
namespace {

constexpr std::string_view kFile = "numbers.tsv";

struct Scale {
  std::uint64_t value = 0;
  std::string singular, plural, article;
};

struct NumberTables {
  std::array<std::string, 20> counting;         // unu, doi, ... nouăsprezece
  std::array<std::string, 20> before_multiple;  // o, două, ... douăsprezece
  std::array<std::string, 10> tens;             // [2..9]
  std::array<std::string, 3> after_tens_masculine, after_tens_feminine;  // [1..2]
  std::vector<Scale> scales;                    // ascending: 100, 1000, 10^6, 10^9
  std::unordered_map<std::string, std::string> words;
  std::unordered_map<std::string, std::pair<std::string, std::string>> ordinals;
  std::string first_masculine, first_feminine;
};

std::uint64_t parse_value(const TsvRow& row, std::size_t field) {
  if (row.fields.size() <= field) throw DataError(kFile, row.line, "missing value");
  std::uint64_t v = 0;
  for (char c : row.fields[field]) {
    if (c < '0' || c > '9') throw DataError(kFile, row.line, "value must be a whole number");
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return v;
}

void require_fields(const TsvRow& row, std::size_t n) {
  if (row.fields.size() != n)
    throw DataError(kFile, row.line, "expected " + std::to_string(n) + " fields for '" + std::string(row.fields[0]) + "'");
}

NumberTables load_number_tables() {
  NumberTables t;
  for (const auto& row : parse_tsv(require_embedded_file(kFile))) {
    const std::string_view kind = row.fields[0];
    if (kind == "unit") {
      require_fields(row, 4);
      const auto v = parse_value(row, 1);
      if (v >= 20) throw DataError(kFile, row.line, "unit values run from 0 to 19");
      t.counting[v] = row.fields[2];
      t.before_multiple[v] = row.fields[3];
    } else if (kind == "tens") {
      require_fields(row, 3);
      const auto v = parse_value(row, 1);
      if (v % 10 != 0 || v < 20 || v > 90) throw DataError(kFile, row.line, "tens run 20, 30 ... 90");
      t.tens[v / 10] = row.fields[2];
    } else if (kind == "after_tens") {
      require_fields(row, 4);
      const auto v = parse_value(row, 1);
      if (v < 1 || v > 2) throw DataError(kFile, row.line, "after_tens rows are for 1 and 2");
      t.after_tens_masculine[v] = row.fields[2];
      t.after_tens_feminine[v] = row.fields[3];
    } else if (kind == "scale") {
      require_fields(row, 5);
      t.scales.push_back({parse_value(row, 1), std::string(row.fields[2]), std::string(row.fields[3]), std::string(row.fields[4])});
    } else if (kind == "word") {
      require_fields(row, 3);
      t.words[std::string(row.fields[1])] = row.fields[2];
    } else if (kind == "ordinal") {
      require_fields(row, 4);
      t.ordinals[std::string(row.fields[1])] = {std::string(row.fields[2]), std::string(row.fields[3])};
    } else if (kind == "first") {
      require_fields(row, 3);
      t.first_masculine = row.fields[1];
      t.first_feminine = row.fields[2];
    } else {
      throw DataError(kFile, row.line, "unknown row kind '" + std::string(kind) + "'");
    }
  }
  for (std::size_t i = 0; i < 20; ++i)
    if (t.counting[i].empty()) throw DataError(kFile, 0, "unit " + std::to_string(i) + " is missing");
  for (const char* w : {"and", "of", "comma", "percent", "minus"})
    if (!t.words.count(w)) throw DataError(kFile, 0, std::string("word '") + w + "' is missing");
  if (t.scales.size() != 4) throw DataError(kFile, 0, "expected the scales 100, 1000, 1000000, 1000000000");
  return t;
}

const NumberTables& tables() {
  static const NumberTables t = load_number_tables();
  return t;
}

enum class Form { Counting, Feminine, BeforeMultiple };

void below_hundred(std::uint64_t n, Form form, std::vector<std::string>& out) {
  const auto& t = tables();
  if (n < 20) {
    if (form == Form::Counting) out.push_back(t.counting[n]);
    // una: a feminine one, and the one of a compound count (o sută una de mii); a count of
    // exactly one takes the scale's article instead (o mie, un milion).
    else if (n == 1) out.push_back(t.after_tens_feminine[1]);
    else out.push_back(t.before_multiple[n]);
    return;
  }
  out.push_back(t.tens[n / 10]);
  const std::uint64_t unit = n % 10;
  if (unit == 0) return;
  out.push_back(t.words.at("and"));
  if (unit <= 2) out.push_back(form == Form::Counting ? t.after_tens_masculine[unit] : t.after_tens_feminine[unit]);
  else out.push_back(t.counting[unit]);
}

void below_thousand(std::uint64_t n, Form form, std::vector<std::string>& out) {
  const auto& t = tables();
  const Scale& hundred = t.scales[0];
  if (const std::uint64_t h = n / 100; h == 1) {
    out.push_back(hundred.article);
    out.push_back(hundred.singular);
  } else if (h > 1) {
    out.push_back(t.before_multiple[h]);
    out.push_back(hundred.plural);
  }
  if (n % 100 != 0) below_hundred(n % 100, form, out);
}

}  // namespace

std::vector<std::string> cardinal_words(std::uint64_t value, bool feminine) {
  const auto& t = tables();
  std::vector<std::string> out;
  if (value == 0) {
    out.push_back(t.counting[0]);
    return out;
  }
  const Form last_form = feminine ? Form::Feminine : Form::Counting;
  if (value >= 1000ull * t.scales[3].value) {  // beyond the scale words: digit by digit
    const std::string digits = std::to_string(value);
    for (char d : digits) out.push_back(t.counting[static_cast<std::size_t>(d - '0')]);
    return out;
  }
  std::uint64_t rest = value;
  for (std::size_t s = t.scales.size(); s-- > 1;) {  // miliard, milion, mie
    const Scale& scale = t.scales[s];
    const std::uint64_t count = rest / scale.value;
    rest %= scale.value;
    if (count == 0) continue;
    if (count == 1) {
      out.push_back(scale.article);
      out.push_back(scale.singular);
      continue;
    }
    below_thousand(count, Form::BeforeMultiple, out);
    // "de" joins a count to its noun once the count's last two digits are 00 or >= 20.
    if (count % 100 == 0 || count % 100 >= 20) out.push_back(t.words.at("of"));
    out.push_back(scale.plural);
  }
  if (rest != 0) below_thousand(rest, last_form, out);
  return out;
}

std::vector<std::string> ordinal_words(std::uint64_t value, bool feminine) {
  const auto& t = tables();
  if (value == 1) return {feminine ? t.first_feminine : t.first_masculine};
  std::vector<std::string> out = cardinal_words(value, feminine);
  std::string& last = out.back();
  if (const auto found = t.ordinals.find(last); found != t.ordinals.end()) {
    last = feminine ? found->second.second : found->second.first;
  } else if (last.ends_with("sprezece")) {  // unsprezece -> unsprezecelea / unsprezecea
    last += feminine ? "a" : "lea";
  } else if (last.ends_with("zeci")) {      // douăzeci -> douăzecilea / douăzecea
    last = feminine ? last.substr(0, last.size() - 1) + "ea" : last + "lea";
  }
  return out;
}

// Used by markup.cpp for "virgulă", "la sută", "minus".
std::vector<std::string> number_phrase(std::string_view key) { return split_words(tables().words.at(std::string(key))); }

}  // namespace rovis
