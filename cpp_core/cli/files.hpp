#pragma once
// Files the CLI writes (files.cpp).
#include <filesystem>
#include <string>

namespace rovis::cli {
// `content` into `path` through a hidden temporary beside it, renamed when complete: a stopped
// run never leaves a half-written file under the real name. Throws std::runtime_error.
void write_atomically(const std::filesystem::path& path, const std::string& content);
}  // namespace rovis::cli
