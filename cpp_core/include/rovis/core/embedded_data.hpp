#pragma once
// Data files compiled into the binary by cmake/RovisEmbed.cmake (see cpp_core/data/README.md).
#include <optional>
#include <string_view>
#include <vector>

namespace rovis {

// The contents of the embedded file `name` (its file name, e.g. "letters.tsv").
std::optional<std::string_view> embedded_file(std::string_view name);

// Every embedded file name, in build order.
std::vector<std::string_view> embedded_file_names();

}  // namespace rovis
