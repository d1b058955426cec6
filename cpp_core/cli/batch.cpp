// `rovis batch`: a dialogue script (id<TAB>text[<TAB>speaker] per line) to one .json (the
// tracks, written here) and one .glb (and with --render an .mp4, written by Blender) per clip.
//
// The core reads every line first, so a bad text fails at once with its position and never
// reaches Blender. Blender runs as N worker processes (scripts/batch_worker.py) that take clips
// one at a time over a pipe: a slow clip does not hold up the others.
//
// Each run has its own folder, DIR/.rovis-batch/run-<UTC time>-<random>/, for the workers' logs
// and every file of a clip while it is made. A run holds a lock on its folder (flock) as long as
// it lives; the system drops it when the run ends, however it ends. A new run keeps the newest
// five folders and removes older ones that no run holds. Only when Blender reports the clip
// done, and the batch was not stopped, does the core rename the files to their final names and
// then write the clip's manifest, DIR/.<id>.manifest.json: a hash of what made the clip and the
// files with their sizes. A stopped batch resumes where it was: a clip is skipped only when its
// manifest matches the line and every file it lists is there, whole.
#include "batch.hpp"
#include "files.hpp"
#include "rovis/core/limits.hpp"

#ifdef _WIN32
// Windows port pending: the batch runner is built on fork-free POSIX process control
// (posix_spawnp + pipes + poll, waitpid/kill, flock on the run folder, mkdtemp, sigaction).
#include <stdexcept>
namespace rovis::cli {
int batch_command(int, char**) {
  throw std::runtime_error("rovis batch is not available on Windows yet");
}
}  // namespace rovis::cli
#else

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <unordered_set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "rovis/io/json_export.hpp"
#include "rovis/phonology/phonemize.hpp"

extern char** environ;

namespace rovis::cli {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr std::string_view kProtocol = "rovis-batch: ";  // a worker's lines for us start so

struct Options {
  fs::path script, out, rig;
  std::string blender = "blender";
  fs::path addon_dir = ROVIS_SOURCE_DIR "/blender_addon";
  fs::path worker = ROVIS_SOURCE_DIR "/scripts/batch_worker.py";
  unsigned jobs = 0;
  double fps = 24.0;
  bool render = false;
  std::string rig_stamp;  // the rig's path, size and time: a changed rig redoes the clips
};

// SIGINT/SIGTERM while workers run: the batch stops taking results, so nothing more is renamed.
volatile std::sig_atomic_t stop_signal = 0;
void note_stop(int signal) { stop_signal = signal; }

enum class Status { kPending, kSkipped, kDone, kFailed };

struct Clip {
  std::size_t line = 0;
  std::string id, text, speaker;
  Status status = Status::kPending;
  std::string error;
  double speech = 0.0, seconds = 0.0;
  long keys = -1;
};

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Each job is a Blender: twice the cores at most.
long long most_jobs() { return 2LL * std::max(1u, std::thread::hardware_concurrency()); }

Options parse_options(int argc, char** argv) {
  Options o;
  if (const char* dir = std::getenv("ROVIS_ADDON_DIR")) o.addon_dir = dir;
  if (const char* blender = std::getenv("ROVIS_BLENDER")) o.blender = blender;
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(arg) + " needs a value");
      return argv[++i];
    };
    if (arg == "--out") o.out = value();
    else if (arg == "--rig") o.rig = value();
    else if (arg == "--jobs") o.jobs = static_cast<unsigned>(parse_whole(value(), "--jobs", 1, most_jobs()));  // one Blender each
    else if (arg == "--fps") o.fps = parse_number(value(), "--fps", limits::kFps);
    else if (arg == "--blender") o.blender = value();
    else if (arg == "--render") o.render = true;
    else if (arg.starts_with("--")) throw std::invalid_argument("unknown option " + std::string(arg));
    else if (o.script.empty()) o.script = arg;
    else throw std::invalid_argument("one dialogue file at a time, not also " + std::string(arg));
  }
  if (o.script.empty() || o.out.empty()) throw std::invalid_argument("usage: rovis batch DIALOGUE.tsv --out DIR [--rig FILE.blend] [--jobs N] [--render]");
  if (!o.rig.empty() && !fs::is_regular_file(o.rig)) throw std::invalid_argument("no rig file " + o.rig.string());
  if (o.jobs == 0) o.jobs = std::max(1u, std::thread::hardware_concurrency());
  if (!o.rig.empty())
    o.rig_stamp = fs::absolute(o.rig).string() + " " + std::to_string(fs::file_size(o.rig)) + " " +
                  // libc++ counts file times in __int128; 64 bits of nanoseconds last 292 years
                  std::to_string(static_cast<long long>(fs::last_write_time(o.rig).time_since_epoch().count()));
  return o;
}

bool is_safe_id(std::string_view id) {
  return !id.empty() && id.front() != '.' && std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
  });
}

std::vector<Clip> read_dialogue(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + path.string());
  std::vector<Clip> clips;
  std::unordered_set<std::string> ids;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line.front() == '#') continue;
    Clip clip;
    clip.line = number;
    std::vector<std::string> fields;
    std::stringstream split(line);
    for (std::string field; std::getline(split, field, '\t');) fields.push_back(field);
    clip.id = fields[0];
    if (fields.size() >= 2) clip.text = fields[1];
    if (fields.size() >= 3) clip.speaker = fields[2];
    if (fields.size() < 2 || fields.size() > 3) {
      clip.status = Status::kFailed;
      clip.error = "a line is id<TAB>text or id<TAB>text<TAB>speaker";
    } else if (!is_safe_id(clip.id)) {
      clip.status = Status::kFailed;
      clip.error = "the id names the output files: letters, digits, '.', '_' and '-' only";
    } else if (!ids.insert(clip.id).second) {  // a set: comparing with every earlier line was quadratic
      clip.status = Status::kFailed;
      clip.error = "the id is used on an earlier line";
    }
    clips.push_back(std::move(clip));
  }
  return clips;
}

fs::path output(const Options& o, const Clip& c, std::string_view ext) { return o.out / (c.id + std::string(ext)); }
fs::path partial(const fs::path& run, const Clip& c, std::string_view ext) { return run / (c.id + std::string(ext)); }
fs::path manifest_path(const Options& o, const Clip& c) { return o.out / ("." + c.id + ".manifest.json"); }  // ids never start with '.'

std::vector<std::string_view> clip_files(const Options& o) {
  if (o.render) return {".json", ".glb", ".mp4"};
  return {".json", ".glb"};
}

// What made the clip: a change to any of it (or a new rig file) makes the clip's files stale.
std::string clip_key(const Options& o, const Clip& c) {
  const Json made = {{"text", c.text}, {"speaker", c.speaker}, {"rig", o.rig_stamp}, {"fps", o.fps}, {"render", o.render}};
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a: telling changes apart, not a defence
  for (const char ch : made.dump()) hash = (hash ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

// Done before: the manifest (written last) was made from this same line, and every file it
// lists is there with the size it had, so a file replaced or cut short since is made again.
bool done_before(const Options& o, const Clip& c) {
  std::ifstream in(manifest_path(o, c));
  const Json m = Json::parse(in, nullptr, false);
  if (m.is_discarded() || !m.is_object() || m.value("key", "") != clip_key(o, c) || !m.contains("files") ||
      !m["files"].is_array() || m["files"].size() != clip_files(o).size())
    return false;
  for (const Json& file : m["files"]) {
    if (!file.is_object()) return false;
    const fs::path path = o.out / file.value("name", "");
    std::error_code error;
    if (!fs::is_regular_file(fs::symlink_status(path, error)) ||
        fs::file_size(path, error) != file.value("size", std::uintmax_t{0}) || error)
      return false;
  }
  return true;
}

// The core's part: the tracks as JSON (docs/tracks.md), with the clip's line added, into the run's folder.
void write_tracks(const Options& o, const fs::path& run, Clip& c) {
  const Utterance u = phonemize(c.text);
  const Tracks t = animate(u, AnimationSettings{});
  Json j = Json::parse(animation_to_json(t, u, t.sample(o.fps)));
  j["clip"] = {{"id", c.id}, {"text", c.text}, {"speaker", c.speaker}, {"line", c.line}};
  write_atomically(partial(run, c, ".json"), j.dump() + "\n");
  c.speech = t.duration.count();
}

// Blender has reported the clip done: its files go to their final names, the manifest first
// removed and last written, so a stop in between leaves a clip that the next run makes again.
void finish_clip(const Options& o, const fs::path& run, const Clip& c) {
  for (const std::string_view ext : clip_files(o))
    if (!fs::is_regular_file(partial(run, c, ext))) throw std::runtime_error("Blender wrote no " + std::string(ext) + " for it");
  fs::remove(manifest_path(o, c));
  Json files = Json::array();
  for (const std::string_view ext : clip_files(o)) {
    const auto size = fs::file_size(partial(run, c, ext));
    fs::rename(partial(run, c, ext), output(o, c, ext));
    files.push_back({{"name", c.id + std::string(ext)}, {"size", size}});
  }
  const Json manifest = {{"format", "rovis.batch-clip"}, {"version", 1}, {"key", clip_key(o, c)}, {"files", files}};
  write_atomically(manifest_path(o, c), manifest.dump() + "\n");
}

// An open descriptor, closed (and any lock on it dropped) when it goes.
class Descriptor {
 public:
  Descriptor() = default;
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(Descriptor&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  Descriptor& operator=(Descriptor&&) = delete;
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_ = -1;
};

// A folder opened without following a link, or -1.
Descriptor open_folder(const fs::path& path) {
  return Descriptor(::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
}

// A run's folder, locked by this run while `lock` is open: in use, no other run removes it.
struct RunFolder {
  fs::path path;
  Descriptor lock;
};

constexpr std::size_t kKeptRuns = 5;  // the newest run folders, kept with their logs whatever their state

// Removes the run folders in `base` older than the newest kKeptRuns that no run holds (a run
// that ended, or was killed, let its lock go). Names sort by their UTC time. Called while
// holding base's lock, under which every run makes and locks its folder, so a folder never
// goes between its making and its locking. What cannot be removed now stays for the next run.
void prune_runs(const fs::path& base, const fs::path& own) {
  std::vector<std::string> runs;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(base, error)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("run-") && entry.is_directory(error) && !entry.is_symlink(error)) runs.push_back(name);
  }
  if (runs.size() <= kKeptRuns) return;
  std::sort(runs.begin(), runs.end(), std::greater<>());
  for (std::size_t i = kKeptRuns; i < runs.size(); ++i) {
    const fs::path run = base / runs[i];
    if (run == own) continue;
    const Descriptor folder = open_folder(run);
    if (folder.get() < 0 || ::flock(folder.get(), LOCK_EX | LOCK_NB) != 0) continue;  // in use by a run
    fs::remove_all(run, error);
  }
}

// DIR/.rovis-batch must be ours: a link there (or someone else's folder) would take the logs
// and the clips' files anywhere. In it, a fresh folder per run, so no run overwrites another's.
RunFolder make_run_folder(const Options& o) {
  const fs::path base = o.out / ".rovis-batch";
  if (::mkdir(base.c_str(), 0700) != 0 && errno != EEXIST) throw std::runtime_error("cannot make " + base.string());
  const Descriptor base_lock = open_folder(base);
  struct stat info {};
  if (base_lock.get() < 0 || ::fstat(base_lock.get(), &info) != 0 || !S_ISDIR(info.st_mode) || info.st_uid != ::geteuid())
    throw std::runtime_error(base.string() + " is a link, not a folder, or not yours: remove it and run again");
  // Runs starting at once take turns here: each makes and locks its folder, then prunes.
  const auto cannot_lock = [](const fs::path& path) {
    std::string message = "cannot lock ";  // (appended: GCC 12 warns falsely of overlap on a chain of +)
    return std::runtime_error(message.append(path.string()).append(": ").append(std::strerror(errno)));
  };
  while (::flock(base_lock.get(), LOCK_EX) != 0)
    if (errno != EINTR) throw cannot_lock(base);
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  std::string name = (base / "run-").string();
  name.append(stamp).append("-XXXXXX");
  if (::mkdtemp(name.data()) == nullptr) throw std::runtime_error("cannot make a folder in " + base.string());
  RunFolder run{name, open_folder(name)};
  if (run.lock.get() < 0 || ::flock(run.lock.get(), LOCK_EX | LOCK_NB) != 0)
    throw cannot_lock(name);
  prune_runs(base, run.path);
  return run;
}

struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;  // its stdin, its stdout
  std::string pending;     // bytes read but not yet a whole line
  long clip = -1;          // the clip it is working on
  std::FILE* log = nullptr;
  fs::path log_path;
};

// A pipe neither end of which a worker inherits. macOS has no pipe2 before macOS 27; the
// workers are started by this thread alone, so nothing can spawn between pipe and fcntl.
bool pipe_closed_on_exec(int ends[2]) {
#ifdef __linux__
  return ::pipe2(ends, O_CLOEXEC) == 0;
#else
  if (::pipe(ends) != 0) return false;
  return ::fcntl(ends[0], F_SETFD, FD_CLOEXEC) == 0 && ::fcntl(ends[1], F_SETFD, FD_CLOEXEC) == 0;
#endif
}

Worker spawn_worker(const Options& o, unsigned index, const fs::path& run) {
  const fs::path log_path = run / ("worker-" + std::to_string(index) + ".log");
  // A new name in the run's own folder: never a file (or link) that was there before.
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (log_fd < 0) throw std::runtime_error("cannot write " + log_path.string());
  int in[2], out[2];
  if (!pipe_closed_on_exec(in) || !pipe_closed_on_exec(out)) {
    ::close(log_fd);
    throw std::runtime_error("cannot make a pipe");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, log_fd, 2);
  std::vector<std::string> args = {o.blender, "-b"};
  // Absolute, so that a rig named "-P x.py" cannot read as Blender's option to run a script.
  if (!o.rig.empty()) args.push_back(fs::absolute(o.rig).string());
  for (const char* a : {"--factory-startup", "--python-exit-code", "1", "--python"}) args.emplace_back(a);
  args.push_back(o.worker.string());
  for (const char* a : {"--", "--addon-dir"}) args.emplace_back(a);
  args.push_back(o.addon_dir.string());
  args.emplace_back("--fps");
  args.push_back(std::to_string(o.fps));
  if (o.render) args.emplace_back("--render");
  if (!o.rig.empty()) args.emplace_back("--rig");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  Worker w;
  const int failed = posix_spawnp(&w.pid, o.blender.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(in[0]);
  ::close(out[1]);
  if (failed != 0) {
    ::close(in[1]);
    ::close(out[0]);
    ::close(log_fd);
    throw std::runtime_error("cannot start " + o.blender + " (install Blender, or give --blender PATH)");
  }
  w.to = in[1];
  w.from = out[0];
  w.log = ::fdopen(log_fd, "a");
  w.log_path = log_path;
  return w;
}

struct Progress {
  std::size_t total = 0, finished = 0;
  bool tty = ::isatty(2) != 0;

  void report(const Clip& c) {
    ++finished;
    if (tty) {
      constexpr std::size_t kWidth = 30;
      const std::size_t filled = total == 0 ? kWidth : kWidth * finished / total;
      std::fprintf(stderr, "\r[%s%s] %zu/%zu %-24.24s", std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, '.').c_str(), finished, total, c.id.c_str());
      if (finished == total) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "rovis batch: %zu/%zu %s %s\n", finished, total, c.id.c_str(),
                   c.status == Status::kFailed ? "failed" : "done");
    }
    std::fflush(stderr);
  }
};

void send(Worker& w, const Options& o, const fs::path& run, std::vector<Clip>& clips, std::size_t index, Progress& progress) {
  const Clip& c = clips[index];
  Json job = {{"id", c.id}, {"text", c.text}, {"speaker", c.speaker}, {"glb", partial(run, c, ".glb").string()}};
  if (o.render) {
    job["mp4"] = partial(run, c, ".mp4").string();
    job["wav"] = partial(run, c, ".wav").string();
  }
  const std::string line = job.dump() + "\n";
  w.clip = static_cast<long>(index);
  if (::write(w.to, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
    clips[index].status = Status::kFailed;
    clips[index].error = "the Blender worker stopped taking clips";
    w.clip = -1;
    progress.report(clips[index]);
  }
}

void finish_worker(Worker& w) {
  if (w.to >= 0) ::close(w.to);
  if (w.from >= 0) ::close(w.from);
  w.to = w.from = -1;
  int status = 0;
  if (w.pid > 0) ::waitpid(w.pid, &status, 0);
  w.pid = -1;
  if (w.log != nullptr) std::fclose(w.log);
  w.log = nullptr;
}

// A worker's line: "ready", or a clip's result as JSON. Others (Blender's own) go to its log.
void take_line(Worker& w, std::string_view line, std::vector<Clip>& clips, Progress& progress, const Options& o,
               const fs::path& run, std::deque<std::size_t>& queue) {
  if (!line.starts_with(kProtocol)) {
    std::fprintf(w.log, "%.*s\n", static_cast<int>(line.size()), line.data());
    return;
  }
  line.remove_prefix(kProtocol.size());
  if (line != "ready") {
    const Json result = Json::parse(line, nullptr, false);
    if (w.clip >= 0 && !result.is_discarded()) {
      Clip& c = clips[static_cast<std::size_t>(w.clip)];
      c.status = result.value("status", "") == "done" ? Status::kDone : Status::kFailed;
      c.error = result.value("error", "");
      // Stopped: Blender ends a render it was stopped in as if complete, so "done" is not believed.
      if (stop_signal != 0) {
        c.status = Status::kFailed;
        c.error = "the batch was stopped";
      }
      if (c.status == Status::kDone) {
        try {
          finish_clip(o, run, c);
        } catch (const std::exception& e) {
          c.status = Status::kFailed;
          c.error = e.what();
        }
      }
      c.keys = result.value("keys", -1L);
      c.seconds = result.value("seconds", 0.0);
      progress.report(c);
    }
    w.clip = -1;
  }
  if (queue.empty()) {
    ::close(w.to);  // no more clips: the worker ends at end of input
    w.to = -1;
    return;
  }
  send(w, o, run, clips, queue.front(), progress);
  queue.pop_front();
}

void run_workers(const Options& o, const fs::path& run, std::vector<Clip>& clips, std::deque<std::size_t> queue, Progress& progress) {
  std::vector<Worker> workers;
  const auto count = std::min<std::size_t>(o.jobs, queue.size());
  for (unsigned i = 0; i < count; ++i) workers.push_back(spawn_worker(o, i, run));
  while (stop_signal == 0) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers)
      if (w.from >= 0) fds.push_back({w.from, POLLIN, 0});
    if (fds.empty()) break;
    if (::poll(fds.data(), static_cast<nfds_t>(fds.size()), -1) < 0) continue;  // EINTR: a signal, checked above
    for (Worker& w : workers) {
      if (w.from < 0) continue;
      const auto it = std::find_if(fds.begin(), fds.end(), [&](const pollfd& p) { return p.fd == w.from; });
      if (it == fds.end() || it->revents == 0) continue;
      char buffer[8192];
      const ssize_t n = ::read(w.from, buffer, sizeof buffer);
      if (n > 0) {
        w.pending.append(buffer, static_cast<std::size_t>(n));
        for (std::size_t end; (end = w.pending.find('\n')) != std::string::npos;) {
          const std::string line = w.pending.substr(0, end);
          w.pending.erase(0, end + 1);
          take_line(w, line, clips, progress, o, run, queue);
        }
        continue;
      }
      if (n < 0 && errno == EINTR) continue;  // a signal, not the worker's end
      // The worker has ended. A clip it held fails; what is left goes to the others.
      if (w.clip >= 0) {
        Clip& c = clips[static_cast<std::size_t>(w.clip)];
        c.status = Status::kFailed;
        c.error = "Blender stopped on this clip; see " + w.log_path.string();
        progress.report(c);
      }
      finish_worker(w);
    }
    const bool any_alive = std::any_of(workers.begin(), workers.end(), [](const Worker& w) { return w.from >= 0; });
    if (!any_alive) break;
  }
  for (Worker& w : workers) {
    if (stop_signal != 0 && w.pid > 0) {  // a SIGTERM sent to the batch alone must stop its Blenders too
      ::kill(w.pid, SIGTERM);
      if (w.clip >= 0) {
        clips[static_cast<std::size_t>(w.clip)].status = Status::kFailed;
        clips[static_cast<std::size_t>(w.clip)].error = "the batch was stopped";
      }
    }
    finish_worker(w);
  }
  for (std::size_t index : queue) {  // left over if every worker stopped, or the batch was
    clips[index].status = Status::kFailed;
    clips[index].error = stop_signal != 0 ? "the batch was stopped" : "no Blender worker was left to take this clip";
    if (stop_signal == 0) progress.report(clips[index]);
  }
}

// The run's folder keeps only its logs: what is left besides them is a clip's unfinished files.
void remove_unfinished(const fs::path& run) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(run, error)) {
    const std::string name = entry.path().filename().string();
    if (!(name.starts_with("worker-") && name.ends_with(".log"))) fs::remove(entry.path(), error);
  }
}

void print_summary(const std::vector<Clip>& clips, double seconds) {
  std::size_t width = 2;
  for (const Clip& c : clips) width = std::max(width, c.id.size());
  std::printf("%-*s  %-7s  %8s  %6s  %7s  %s\n", static_cast<int>(width), "id", "status", "speech", "keys", "time", "line / error");
  std::size_t done = 0, skipped = 0, failed = 0;
  for (const Clip& c : clips) {
    const char* status = c.status == Status::kDone ? "done" : c.status == Status::kSkipped ? "skipped" : "FAILED";
    done += c.status == Status::kDone;
    skipped += c.status == Status::kSkipped;
    failed += c.status == Status::kFailed;
    std::string speech = c.speech > 0.0 ? std::to_string(c.speech).substr(0, 5) + " s" : "-";
    std::string keys = c.keys >= 0 ? std::to_string(c.keys) : "-";
    std::string time = c.seconds > 0.0 ? std::to_string(c.seconds).substr(0, 5) + " s" : "-";
    const std::string error = c.error.substr(0, c.error.find('\n'));  // the snippet was shown above
    std::printf("%-*s  %-7s  %8s  %6s  %7s  %zu%s%s\n", static_cast<int>(width), c.id.c_str(), status, speech.c_str(),
                keys.c_str(), time.c_str(), c.line, error.empty() ? "" : ": ", error.c_str());
  }
  std::printf("%zu clips: %zu done, %zu skipped (done before), %zu failed, in %.1f s\n", clips.size(), done, skipped,
              failed, seconds);
}
}  // namespace

int batch_command(int argc, char** argv) {
  const auto start = Clock::now();
  const Options o = parse_options(argc, argv);
  std::signal(SIGPIPE, SIG_IGN);  // a worker that dies must not take the batch with it
  std::vector<Clip> clips = read_dialogue(o.script);
  fs::create_directories(o.out);
  for (Clip& c : clips)
    if (c.status != Status::kFailed && done_before(o, c)) c.status = Status::kSkipped;
  const bool work = std::any_of(clips.begin(), clips.end(), [](const Clip& c) { return c.status == Status::kPending; });
  const RunFolder folder = work ? make_run_folder(o) : RunFolder{};  // locked until the batch returns
  const fs::path& run = folder.path;
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    Clip& c = clips[i];
    if (c.status != Status::kPending) continue;
    try {
      write_tracks(o, run, c);
      queue.push_back(i);
    } catch (const Error& e) {  // the text's own error, with line:column inside the text
      c.status = Status::kFailed;
      c.error = e.what();
    }
  }
  Progress progress;
  progress.total = queue.size();
  for (const Clip& c : clips)
    if (c.status == Status::kFailed)
      std::fprintf(stderr, "rovis batch: %s:%zu: %s: %s\n", printable_text(o.script.string()).c_str(), c.line, printable_text(c.id).c_str(),
                   printable_text(c.error).c_str());
  if (!queue.empty()) {
    struct sigaction stop {};
    stop.sa_handler = note_stop;  // no SA_RESTART: poll() returns at once
    ::sigaction(SIGINT, &stop, nullptr);
    ::sigaction(SIGTERM, &stop, nullptr);
    try {
      run_workers(o, run, clips, std::move(queue), progress);
    } catch (...) {  // Blender missing: the tracks written for it go too
      remove_unfinished(run);
      throw;
    }
  }
  if (!run.empty()) remove_unfinished(run);
  if (stop_signal != 0) std::fprintf(stderr, "\nrovis batch: stopped; run it again to go on\n");
  print_summary(clips, seconds_since(start));
  if (stop_signal != 0) return 128 + stop_signal;
  return std::any_of(clips.begin(), clips.end(), [](const Clip& c) { return c.status == Status::kFailed; }) ? 1 : 0;
}

}  // namespace rovis::cli
#endif  // _WIN32
