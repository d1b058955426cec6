// Writing files safely (rovis/core/files.hpp).
#include "rovis/core/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <random>
#include <system_error>

#include "rovis/core/error.hpp"

namespace rovis {
namespace fs = std::filesystem;
namespace {

std::string reason() { return std::strerror(errno); }

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }
  // Closes now, so that a failure to flush (a full disk, NFS) is seen.
  bool close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0;
  }

 private:
  int fd_;
};

// Where a path leads: a symlink's final target (which may not exist yet), else the path.
fs::path destination_of(const fs::path& path) {
  std::error_code error;
  if (!fs::is_symlink(fs::symlink_status(path, error))) return path;
  const fs::path target = fs::weakly_canonical(path, error);
  if (error) throw Error("cannot write " + path.string() + ": its link cannot be followed (" + error.message() + ")");
  return target;
}

}  // namespace

void write_file(const fs::path& path, const std::function<void(int)>& write) {
  if (path == "-") {
    write(STDOUT_FILENO);
    return;
  }
  const fs::path target = destination_of(path);
  struct stat existing {};
  const bool exists = ::stat(target.c_str(), &existing) == 0;
  if (exists && !S_ISREG(existing.st_mode)) {
    // A FIFO, a device or a terminal: written in place; renaming over it would replace it.
    Descriptor out(::open(target.c_str(), O_WRONLY | O_CLOEXEC));
    if (out.get() < 0) throw Error("cannot write " + path.string() + ": " + reason());
    write(out.get());
    if (!out.close()) throw Error("cannot write " + path.string() + ": " + reason());
    return;
  }
  // A new name nobody can predict, created exclusively and never through a link.
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::random_device random;
  fs::path temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 32 && fd < 0; ++attempt) {
    std::string name(1, '.');  // (appended piece by piece: GCC 12 warns falsely of overlap on a chain of +)
    name.append(target.filename().string()).append(1, '.').append(std::to_string(random())).append(std::to_string(random())).append(".partial");
    temporary = folder / name;
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, exists ? (existing.st_mode & 07777) : 0666);
    if (fd < 0 && errno != EEXIST) throw Error("cannot write " + path.string() + ": " + reason());
  }
  if (fd < 0) throw Error("cannot write " + path.string() + ": no free temporary name beside it");
  Descriptor out(fd);
  auto discard = [&] {
    std::error_code ignored;
    fs::remove(temporary, ignored);
  };
  try {
    // The mode the file had (open's mode passed through the umask).
    if (exists && ::fchmod(out.get(), existing.st_mode & 07777) != 0) throw Error("cannot write " + path.string() + ": " + reason());
    write(out.get());
    if (!out.close()) throw Error("cannot write " + path.string() + ": " + reason());
    if (::rename(temporary.c_str(), target.c_str()) != 0) throw Error("cannot write " + path.string() + ": " + reason());
  } catch (...) {
    discard();
    throw;
  }
}

void write_all(int descriptor, const void* data, std::size_t size, const fs::path& path) {
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::write(descriptor, static_cast<const char*>(data) + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error("cannot write " + path.string() + ": " + reason());
    done += static_cast<std::size_t>(n);
  }
}

void write_file(const fs::path& path, const std::string& content) {
  write_file(path, [&](int fd) { write_all(fd, content.data(), content.size(), path); });
}

Spill::~Spill() {
  if (file_ != nullptr) std::fclose(file_);
}

Spill::Spill(Spill&& other) noexcept
    : memory_limit_(other.memory_limit_), buffer_(std::move(other.buffer_)), file_(other.file_), size_(other.size_) {
  other.file_ = nullptr;
  other.size_ = 0;
}

void Spill::append(const void* data, std::size_t size) {
  size_ += size;
  buffer_.append(static_cast<const char*>(data), size);
  if (buffer_.size() < memory_limit_) return;
  if (file_ == nullptr) {
    std::error_code error;
    const fs::path folder = fs::temp_directory_path(error);
    if (error) throw Error("no temporary folder for a long document: " + error.message());
    std::string name = (folder / "rovis-spill-XXXXXX").string();
    const int fd = ::mkstemp(name.data());  // O_EXCL with an unpredictable name
    if (fd < 0) throw Error("cannot make a temporary file in " + folder.string() + ": " + reason());
    ::unlink(name.c_str());  // unnamed from now on: nothing is left behind
    file_ = ::fdopen(fd, "w+b");
    if (file_ == nullptr) {
      ::close(fd);
      throw Error("cannot open a temporary file in " + folder.string() + ": " + reason());
    }
  }
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    throw Error("cannot write a temporary file (is the temporary folder full?): " + reason());
  buffer_.clear();
}

void Spill::read(const std::function<void(const char*, std::size_t)>& sink, std::size_t unit) const {
  if (file_ != nullptr) {
    if (std::fflush(file_) != 0 || std::fseek(file_, 0, SEEK_SET) != 0) throw Error("cannot read a temporary file back: " + reason());
    std::string piece(unit * ((1u << 20) / unit + 1), '\0');
    std::size_t held = 0;  // bytes of a unit cut by the end of a read
    for (;;) {
      const std::size_t got = std::fread(piece.data() + held, 1, piece.size() - held, file_);
      held += got;
      const std::size_t whole = held - held % unit;
      if (whole > 0) sink(piece.data(), whole);
      std::copy(piece.begin() + static_cast<std::ptrdiff_t>(whole), piece.begin() + static_cast<std::ptrdiff_t>(held), piece.begin());
      held -= whole;
      if (got == 0) break;
    }
    if (std::ferror(file_) != 0) throw Error("cannot read a temporary file back: " + reason());
    std::fseek(file_, 0, SEEK_END);
  }
  if (!buffer_.empty()) sink(buffer_.data(), buffer_.size());
}

}  // namespace rovis
