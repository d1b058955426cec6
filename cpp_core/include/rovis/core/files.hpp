#pragma once
// Writing a file the way trusted tools do (files.cpp). The content goes to an unpredictably named
// temporary beside the destination (created exclusively, never through a link someone placed),
// which takes the existing file's mode and is renamed over it when complete; on any failure the
// temporary is removed and the destination is as it was. A symlink is written through: its target
// is replaced, and the link stays. A destination that is not a regular file (a FIFO, a device,
// /dev/stdout) is written directly, with no rename; "-" is standard output.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

namespace rovis {

// `write` gets an open descriptor and writes everything to it; it throws on failure. Throws
// rovis::Error naming the path.
void write_file(const std::filesystem::path& path, const std::function<void(int descriptor)>& write);
void write_file(const std::filesystem::path& path, const std::string& content);

// All `size` bytes to `descriptor` (a short write or EINTR goes on); throws rovis::Error naming
// `path` for a writer of write_file.
void write_all(int descriptor, const void* data, std::size_t size, const std::filesystem::path& path);

}  // namespace rovis
