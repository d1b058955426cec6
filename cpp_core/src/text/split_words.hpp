#pragma once
// Private to the text stage: a phrase from a data file ("la sută") as its words.
#include <string>
#include <string_view>
#include <vector>

namespace rovis {

inline std::vector<std::string> split_words(std::string_view phrase) {
  std::vector<std::string> out;
  while (!phrase.empty()) {
    const std::size_t space = phrase.find(' ');
    if (space != 0) out.emplace_back(phrase.substr(0, space));
    if (space == std::string_view::npos) break;
    phrase.remove_prefix(space + 1);
  }
  return out;
}

}  // namespace rovis
