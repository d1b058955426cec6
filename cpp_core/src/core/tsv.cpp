#include "rovis/core/tsv.hpp"

#include <string>

#include "rovis/core/embedded_data.hpp"
#include "rovis/core/error.hpp"

namespace rovis {

std::vector<TsvRow> parse_tsv(std::string_view contents) {
  std::vector<TsvRow> rows;
  std::size_t line_number = 0;
  while (!contents.empty()) {
    ++line_number;
    const std::size_t newline = contents.find('\n');
    std::string_view line = contents.substr(0, newline);
    contents = newline == std::string_view::npos ? std::string_view{} : contents.substr(newline + 1);
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
      line.remove_suffix(1);
    if (line.empty()) continue;
    TsvRow row{line_number, {}};
    std::size_t start = 0;
    while (true) {
      const std::size_t tab = line.find('\t', start);
      row.fields.push_back(line.substr(start, tab == std::string_view::npos ? line.npos : tab - start));
      if (tab == std::string_view::npos) break;
      start = tab + 1;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string_view require_embedded_file(std::string_view name) {
  if (auto contents = embedded_file(name)) return *contents;
  throw DataError(name, 0, "this data file was not embedded by the build");
}

}  // namespace rovis
