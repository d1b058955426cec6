#pragma once
// Reads the project's documented data files: tab-separated fields, '#' starts a comment,
// blank lines are skipped. Each row keeps its line number for DataError messages.
#include <cstddef>
#include <string_view>
#include <vector>

namespace rovis {

struct TsvRow {
  std::size_t line = 0;
  std::vector<std::string_view> fields;
};

std::vector<TsvRow> parse_tsv(std::string_view contents);

// The embedded file `name`, or a DataError naming it when the build did not embed it.
std::string_view require_embedded_file(std::string_view name);

}  // namespace rovis
