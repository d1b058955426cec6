// Writing files safely (rovis/core/files.hpp).
#include "rovis/core/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#ifdef _WIN32
#include <io.h>
#ifndef NOMINMAX
#define NOMINMAX
#endif
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#else
#include <dlfcn.h>
#ifdef __linux__
#include <sys/sendfile.h>
#endif
#include <sys/uio.h>
#include <unistd.h>
#endif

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
#ifdef _WIN32
  // MinGW's std::filesystem sees no symbolic links (it stats through them), so Windows is asked:
  // a reparse point is opened through, and its handle names the file it reached.
  const DWORD attributes = ::GetFileAttributesW(path.c_str());
  if (attributes == INVALID_FILE_ATTRIBUTES || (attributes & FILE_ATTRIBUTE_REPARSE_POINT) == 0) return path;
  const HANDLE target = ::CreateFileW(path.c_str(), 0, FILE_SHARE_READ | FILE_SHARE_WRITE | FILE_SHARE_DELETE, nullptr,
                                      OPEN_EXISTING, FILE_FLAG_BACKUP_SEMANTICS, nullptr);
  if (target == INVALID_HANDLE_VALUE)
    throw Error("cannot write " + path.string() + ": its link cannot be followed (does what it names exist?)");
  std::wstring name(32768, L'\0');
  name.resize(::GetFinalPathNameByHandleW(target, name.data(), static_cast<DWORD>(name.size()), FILE_NAME_NORMALIZED));
  ::CloseHandle(target);
  if (name.empty()) throw Error("cannot write " + path.string() + ": its link cannot be followed");
  return fs::path(name);
#else
  std::error_code error;
  if (!fs::is_symlink(fs::symlink_status(path, error))) return path;
  const fs::path target = fs::weakly_canonical(path, error);
  if (error) throw Error("cannot write " + path.string() + ": its link cannot be followed (" + error.message() + ")");
  return target;
#endif
}

// The system's side of write_file. Windows: the CRT's wide-character calls, in binary mode (no
// \n -> \r\n), MoveFileExW to replace (rename() does not replace there), and no mode to carry
// over (a read-only file stays a failure to replace, as it should).
#ifdef _WIN32
int standard_output() {
  std::fflush(stdout);
  _setmode(_fileno(stdout), _O_BINARY);
  return _fileno(stdout);
}
int open_in_place(const fs::path& path) { return ::_wopen(path.c_str(), _O_WRONLY | _O_BINARY | _O_NOINHERIT); }
int create_exclusively(const fs::path& path, fs::perms) {
  return ::_wopen(path.c_str(), _O_WRONLY | _O_CREAT | _O_EXCL | _O_BINARY | _O_NOINHERIT, _S_IREAD | _S_IWRITE);
}
bool keep_mode(int, fs::perms) { return true; }
void replace(const fs::path& temporary, const fs::path& target, const fs::path& path) {
  if (!::MoveFileExW(temporary.c_str(), target.c_str(), MOVEFILE_REPLACE_EXISTING | MOVEFILE_WRITE_THROUGH))
    throw Error("cannot write " + path.string() + ": " + std::system_category().message(static_cast<int>(::GetLastError())));
}
#else
int standard_output() { return STDOUT_FILENO; }
int open_in_place(const fs::path& path) { return ::open(path.c_str(), O_WRONLY | O_CLOEXEC); }
int create_exclusively(const fs::path& path, fs::perms mode) {
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, static_cast<mode_t>(mode));
}
// The mode the file had (open's mode passed through the umask).
bool keep_mode(int fd, fs::perms mode) { return ::fchmod(fd, static_cast<mode_t>(mode)) == 0; }
void replace(const fs::path& temporary, const fs::path& target, const fs::path& path) {
  if (::rename(temporary.c_str(), target.c_str()) != 0) throw Error("cannot write " + path.string() + ": " + reason());
}
#endif

}  // namespace

void write_file(const fs::path& path, const std::function<void(int)>& write) {
  if (path == "-") {
    write(standard_output());
    return;
  }
  const fs::path target = destination_of(path);
  std::error_code status_error;
  const fs::file_status existing = fs::status(target, status_error);  // through links, as stat()
  const bool exists = fs::exists(existing);
  if (exists && !fs::is_regular_file(existing)) {
    // A FIFO, a device or a terminal (NUL, CON on Windows): written in place; renaming over it
    // would replace it.
    Descriptor out(open_in_place(target));
    if (out.get() < 0) throw Error("cannot write " + path.string() + ": " + reason());
    write(out.get());
    if (!out.close()) throw Error("cannot write " + path.string() + ": " + reason());
    return;
  }
  // A new name nobody can predict, created exclusively and never through a link.
  const fs::perms mode = exists ? existing.permissions() & fs::perms::mask : fs::perms(0666);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::random_device random;
  fs::path temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 32 && fd < 0; ++attempt) {
    // ".NAME.<random>.partial", joined as paths: no conversion of NAME's characters anywhere.
    fs::path name(".");
    name += target.filename();
    std::string tail(1, '.');  // (appended piece by piece: GCC 12 warns falsely of overlap on a chain of +)
    tail.append(std::to_string(random())).append(std::to_string(random())).append(".partial");
    name += tail;
    temporary = folder / name;
    fd = create_exclusively(temporary, mode);
    if (fd < 0 && errno != EEXIST) throw Error("cannot write " + path.string() + ": " + reason());
  }
  if (fd < 0) throw Error("cannot write " + path.string() + ": no free temporary name beside it");
  Descriptor out(fd);
  try {
    if (exists && !keep_mode(out.get(), mode)) throw Error("cannot write " + path.string() + ": " + reason());
    write(out.get());
    if (!out.close()) throw Error("cannot write " + path.string() + ": " + reason());
    replace(temporary, target, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

void write_all(int descriptor, const void* data, std::size_t size, const fs::path& path) {
  for (std::size_t done = 0; done < size;) {
#ifdef _WIN32
    const int n = ::_write(descriptor, static_cast<const char*>(data) + done, static_cast<unsigned>(std::min<std::size_t>(size - done, 1u << 30)));
#else
    const ssize_t n = ::write(descriptor, static_cast<const char*>(data) + done, size - done);
#endif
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
    : memory_limit_(other.memory_limit_), pieces_(std::move(other.pieces_)), last_piece_open_(other.last_piece_open_),
      in_memory_(other.in_memory_), file_(other.file_), size_(other.size_) {
  other.pieces_.clear();
  other.in_memory_ = 0;
  other.file_ = nullptr;
  other.size_ = 0;
}

void Spill::append(const void* data, std::size_t size) {
  if (!last_piece_open_) pieces_.emplace_back(), last_piece_open_ = true;
  pieces_.back().append(static_cast<const char*>(data), size);
  size_ += size, in_memory_ += size;
  spill_if_full();
}

void Spill::take(std::string&& piece) {
  size_ += piece.size(), in_memory_ += piece.size();
  pieces_.push_back(std::move(piece));
  last_piece_open_ = false;
  spill_if_full();
}

void Spill::spill_if_full() {
  if (in_memory_ < memory_limit_) return;
  if (file_ == nullptr) {
    std::error_code error;
    const fs::path folder = fs::temp_directory_path(error);
    if (error) throw Error("no temporary folder for a long document: " + error.message());
#ifdef _WIN32
    // No unlinking an open file on Windows: _O_TEMPORARY deletes it when the last handle closes.
    std::random_device random;
    int fd = -1;
    for (int attempt = 0; attempt < 32 && fd < 0; ++attempt) {
      const fs::path name = folder / ("rovis-spill-" + std::to_string(random()) + std::to_string(random()));
      fd = ::_wopen(name.c_str(), _O_RDWR | _O_CREAT | _O_EXCL | _O_BINARY | _O_TEMPORARY | _O_NOINHERIT, _S_IREAD | _S_IWRITE);
      if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) throw Error("cannot make a temporary file in " + folder.string() + ": " + reason());
    file_ = ::_fdopen(fd, "w+b");
#else
    std::string name = (folder / "rovis-spill-XXXXXX").string();
    const int fd = ::mkstemp(name.data());  // O_EXCL with an unpredictable name
    if (fd < 0) throw Error("cannot make a temporary file in " + folder.string() + ": " + reason());
    ::unlink(name.c_str());  // unnamed from now on: nothing is left behind
    file_ = ::fdopen(fd, "w+b");
#endif
    if (file_ == nullptr) {
      ::close(fd);
      throw Error("cannot open a temporary file in " + folder.string() + ": " + reason());
    }
  }
  auto failed = [] { return Error("cannot write a temporary file (is the temporary folder full?): " + reason()); };
#ifdef _WIN32
  for (const std::string& piece : pieces_)
    if (std::fwrite(piece.data(), 1, piece.size(), file_) != piece.size()) throw failed();
#else
  // All the pieces in one call where the system takes them (the FILE only reads back, after a
  // seek, so its position follows the descriptor's).
  std::vector<iovec> left;
  for (std::string& piece : pieces_)
    if (!piece.empty()) left.push_back({piece.data(), piece.size()});
  for (std::size_t first = 0; first < left.size();) {
    const int count = static_cast<int>(std::min<std::size_t>(left.size() - first, 16));  // POSIX's least IOV_MAX
    ssize_t written = ::writev(::fileno(file_), left.data() + first, count);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) throw failed();
    for (auto done = static_cast<std::size_t>(written); done > 0;) {  // whole pieces written, then part of one
      iovec& piece = left[first];
      const std::size_t part = std::min(done, piece.iov_len);
      piece.iov_base = static_cast<char*>(piece.iov_base) + part, piece.iov_len -= part, done -= part;
      if (piece.iov_len == 0) ++first;
    }
  }
#endif
  pieces_.clear(), last_piece_open_ = false, in_memory_ = 0;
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
  for (const std::string& piece : pieces_)
    if (!piece.empty()) sink(piece.data(), piece.size());
}

void Spill::copy_to(int descriptor, const fs::path& path) const {
  auto write = [&](const char* data, std::size_t size) { write_all(descriptor, data, size, path); };
#ifdef __linux__
  if (file_ != nullptr) {
    if (std::fflush(file_) != 0) throw Error("cannot read a temporary file back: " + reason());
    const std::size_t spilled = size_ - in_memory_;
    off_t offset = 0;
    while (static_cast<std::size_t>(offset) < spilled) {
      const ssize_t n = ::sendfile(descriptor, ::fileno(file_), &offset, spilled - static_cast<std::size_t>(offset));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && offset == 0 && (errno == EINVAL || errno == ENOSYS)) break;  // a descriptor sendfile cannot write: read below
      if (n <= 0) throw Error("cannot write " + path.string() + ": " + reason());
    }
    if (static_cast<std::size_t>(offset) == spilled) {
      for (const std::string& piece : pieces_) write(piece.data(), piece.size());
      return;
    }
  }
#endif
  read(write);
}

#ifdef _WIN32
fs::path own_module_folder() {
  HMODULE self = nullptr;
  if (!::GetModuleHandleExW(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT,
                            reinterpret_cast<LPCWSTR>(&own_module_folder), &self))
    return {};
  std::wstring name(32768, L'\0');
  name.resize(::GetModuleFileNameW(self, name.data(), static_cast<DWORD>(name.size())));
  return name.empty() ? fs::path{} : fs::path(name).parent_path();
}

std::string narrow_path(const fs::path& path) {
  std::wstring short_name(32768, L'\0');
  short_name.resize(::GetShortPathNameW(path.c_str(), short_name.data(), static_cast<DWORD>(short_name.size())));
  if (short_name.empty()) short_name = path.wstring();
  std::string narrow;
  for (const wchar_t c : short_name) {
    if (c > 0x7f) {  // no 8.3 names on this volume: the ANSI form, where the code page can spell it
      try {
        return path.string();
      } catch (const std::exception&) {
        return {};
      }
    }
    narrow.push_back(static_cast<char>(c));
  }
  return narrow;
}
#else
fs::path own_module_folder() {
  Dl_info self{};
  if (::dladdr(reinterpret_cast<const void*>(&own_module_folder), &self) == 0 || self.dli_fname == nullptr) return {};
  std::error_code error;
  const fs::path file = fs::canonical(self.dli_fname, error);  // a program's name may be relative
  return error ? fs::path{} : file.parent_path();
}

std::string narrow_path(const fs::path& path) { return path.string(); }
#endif

}  // namespace rovis
