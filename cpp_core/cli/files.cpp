// Files the CLI writes (files.hpp).
#include "files.hpp"

#include "rovis/core/files.hpp"

namespace rovis::cli {

void write_atomically(const std::filesystem::path& path, const std::string& content) { write_file(path, content); }

}  // namespace rovis::cli
