#pragma once
// Files the CLI writes (files.cpp).
#include <filesystem>
#include <string>

namespace rovis::cli {
// `content` into `path` through an unpredictable temporary beside it, renamed when complete: a
// stopped run never leaves a half-written file under the real name; links, modes, FIFOs and
// devices are respected, "-" is stdout (rovis::write_file). Throws rovis::Error.
void write_atomically(const std::filesystem::path& path, const std::string& content);
}  // namespace rovis::cli
