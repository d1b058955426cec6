#pragma once
// Writing a file the way trusted tools do (files.cpp). The content goes to an unpredictably named
// temporary beside the destination (created exclusively, never through a link someone placed),
// which takes the existing file's mode and is renamed over it when complete; on any failure the
// temporary is removed and the destination is as it was. A symlink is written through: its target
// is replaced, and the link stays. A destination that is not a regular file (a FIFO, a device,
// /dev/stdout) is written directly, with no rename; "-" is standard output.
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace rovis {

// `write` gets an open descriptor and writes everything to it; it throws on failure. Throws
// rovis::Error naming the path.
void write_file(const std::filesystem::path& path, const std::function<void(int descriptor)>& write);
void write_file(const std::filesystem::path& path, const std::string& content);

// All `size` bytes to `descriptor` (a short write or EINTR goes on); throws rovis::Error naming
// `path` for a writer of write_file.
void write_all(int descriptor, const void* data, std::size_t size, const std::filesystem::path& path);

// Bytes that wait for the end of a long document (a channel's keys while later passages are
// fitted): in memory up to `memory_limit`, then in an unnamed temporary file in the temporary
// folder (TMPDIR), which the system deletes when it is closed, whatever happens.
class Spill {
 public:
  explicit Spill(std::size_t memory_limit = 256 * 1024) : memory_limit_(memory_limit) {}
  ~Spill();
  Spill(Spill&& other) noexcept;
  Spill& operator=(Spill&&) = delete;
  Spill(const Spill&) = delete;
  Spill& operator=(const Spill&) = delete;

  void append(const void* data, std::size_t size);
  void append(std::string_view text) { append(text.data(), text.size()); }
  // A whole piece, kept as it is until it goes to the file: no copy of a passage's keys.
  void take(std::string&& piece);
  std::size_t size() const { return size_; }
  // Everything appended, in order, in pieces whose sizes are multiples of `unit` (a record's
  // size, when whole records were appended). Throws rovis::Error when the temporary file cannot be read back.
  void read(const std::function<void(const char* data, std::size_t size)>& sink, std::size_t unit = 1) const;
  // Everything appended, to `descriptor` (named `path` in errors). On Linux the temporary file
  // goes by sendfile, without passing through this process's memory: a long document's keys are
  // most of its time to write.
  void copy_to(int descriptor, const std::filesystem::path& path) const;

 private:
  void spill_if_full();

  std::size_t memory_limit_;
  std::vector<std::string> pieces_;  // what is not in the file yet, in order
  bool last_piece_open_ = false;     // the last piece takes small appends
  std::size_t in_memory_ = 0;        // their bytes
  std::FILE* file_ = nullptr;
  std::size_t size_ = 0;
};

// The folder of the binary that holds RoVis's code (the Python module, or the rovis program): a
// release carries its data beside it (docs/platforms.md). Empty if the system cannot say.
std::filesystem::path own_module_folder();
// `path` spelled for C libraries that open files by narrow names (espeak-ng, pocketsphinx). On
// Windows, in the ANSI code page: its 8.3 short name, which is ASCII; else its ANSI form; "" when
// neither can spell it. Elsewhere names are bytes, and this is the path itself.
std::string narrow_path(const std::filesystem::path& path);

}  // namespace rovis
