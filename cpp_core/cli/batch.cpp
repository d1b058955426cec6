// `rovis batch`: a dialogue script (id<TAB>text[<TAB>speaker] per line) to one .json (the
// tracks, written here) and one .glb (and with --render an .mp4, written by Blender) per clip.
//
// The core reads every line first, so a bad text fails at once with its position and never
// reaches Blender. Blender runs as N worker processes (scripts/batch_worker.py) that take clips
// one at a time over a pipe: a slow clip does not hold up the others. Every file is written
// under a temporary name and renamed when complete, so a stopped batch resumes where it was:
// a clip whose outputs exist and whose .json names the same text is skipped.
#include "batch.hpp"
#include "files.hpp"
#include "rovis/core/limits.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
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
};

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

// Done before: every output is there and the .json says it was made from this same line.
bool done_before(const Options& o, const Clip& c) {
  if (!fs::exists(output(o, c, ".glb")) || (o.render && !fs::exists(output(o, c, ".mp4")))) return false;
  std::ifstream in(output(o, c, ".json"));
  const Json j = Json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("clip")) return false;
  const Json& clip = j["clip"];
  return clip.value("text", "") == c.text && clip.value("speaker", "") == c.speaker && j.value("fps", 0.0) == o.fps;
}

// The core's part: the tracks as JSON (docs/tracks.md), with the clip's line added.
void write_tracks(const Options& o, Clip& c) {
  const Utterance u = phonemize(c.text);
  const Tracks t = animate(u, AnimationSettings{});
  Json j = Json::parse(animation_to_json(t, u, t.sample(o.fps)));
  j["clip"] = {{"id", c.id}, {"text", c.text}, {"speaker", c.speaker}, {"line", c.line}};
  write_atomically(output(o, c, ".json"), j.dump() + "\n");
  c.speech = t.duration.count();
}

struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;  // its stdin, its stdout
  std::string pending;     // bytes read but not yet a whole line
  long clip = -1;          // the clip it is working on
  std::FILE* log = nullptr;
};

Worker spawn_worker(const Options& o, unsigned index, const fs::path& log_dir) {
  int in[2], out[2];
  if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("cannot make a pipe");
  const fs::path log_path = log_dir / ("worker-" + std::to_string(index) + ".log");
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw std::runtime_error("cannot write " + log_path.string());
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

void send(Worker& w, const Options& o, std::vector<Clip>& clips, std::size_t index, Progress& progress) {
  const Clip& c = clips[index];
  Json job = {{"id", c.id}, {"text", c.text}, {"speaker", c.speaker}, {"glb", output(o, c, ".glb").string()}};
  if (o.render) job["mp4"] = output(o, c, ".mp4").string();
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
               std::deque<std::size_t>& queue) {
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
  send(w, o, clips, queue.front(), progress);
  queue.pop_front();
}

void run_workers(const Options& o, std::vector<Clip>& clips, std::deque<std::size_t> queue, Progress& progress) {
  const fs::path log_dir = o.out / ".rovis-batch";
  fs::create_directories(log_dir);
  std::vector<Worker> workers;
  const auto count = std::min<std::size_t>(o.jobs, queue.size());
  for (unsigned i = 0; i < count; ++i) workers.push_back(spawn_worker(o, i, log_dir));
  while (true) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers)
      if (w.from >= 0) fds.push_back({w.from, POLLIN, 0});
    if (fds.empty()) break;
    if (::poll(fds.data(), fds.size(), -1) < 0) continue;  // EINTR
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
          take_line(w, line, clips, progress, o, queue);
        }
        continue;
      }
      // The worker has ended. A clip it held fails; what is left goes to the others.
      if (w.clip >= 0) {
        Clip& c = clips[static_cast<std::size_t>(w.clip)];
        c.status = Status::kFailed;
        c.error = "Blender stopped on this clip; see " + (log_dir / "worker-*.log").string();
        progress.report(c);
      }
      finish_worker(w);
    }
    const bool any_alive = std::any_of(workers.begin(), workers.end(), [](const Worker& w) { return w.from >= 0; });
    if (!any_alive) break;
  }
  for (Worker& w : workers) finish_worker(w);
  for (std::size_t index : queue) {  // left over only if every worker stopped
    clips[index].status = Status::kFailed;
    clips[index].error = "no Blender worker was left to take this clip";
    progress.report(clips[index]);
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
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    Clip& c = clips[i];
    if (c.status == Status::kFailed) continue;
    if (done_before(o, c)) {
      c.status = Status::kSkipped;
      continue;
    }
    try {
      write_tracks(o, c);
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
  if (!queue.empty()) run_workers(o, clips, std::move(queue), progress);
  print_summary(clips, seconds_since(start));
  return std::any_of(clips.begin(), clips.end(), [](const Clip& c) { return c.status == Status::kFailed; }) ? 1 : 0;
}

}  // namespace rovis::cli
