// Speech from libespeak-ng and its timing on RoVis's phonemes (rovis/speech/synthesis.hpp).
#include "rovis/speech/synthesis.hpp"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "rovis/core/error.hpp"
#include "rovis/core/limits.hpp"
#include "rovis/text/normalize.hpp"

#include <cstdlib>
#include <filesystem>

#include "rovis/core/files.hpp"
// Forking Blender on macOS (a threaded Cocoa process) and going on in the child without exec is
// outside what macOS promises, so there each synthesis runs in this process, as on Windows.
#if !defined(_WIN32) && !defined(__APPLE__)
#define ROVIS_SYNTHESIS_IN_A_CHILD 1
#endif
#ifndef _WIN32
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

namespace rovis {
namespace {

// What the callback collects during one espeak_Synth.
struct Collected {
  std::vector<std::int16_t> samples;
  struct Event {
    std::int32_t milliseconds;
    std::int32_t text_position;  // 1-based code point in the text given to espeak
    std::string ipa;
  };
  std::vector<Event> phonemes;
};

int collect(short* wav, int count, espeak_EVENT* events) {
  auto* into = static_cast<Collected*>(events->user_data);
  if (wav != nullptr && count > 0) into->samples.insert(into->samples.end(), wav, wav + count);
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e)
    if (e->type == espeakEVENT_PHONEME)
      into->phonemes.push_back({e->audio_position, e->text_position, std::string(e->id.string, strnlen(e->id.string, sizeof e->id.string))});
  return 0;
}

// espeak-ng keeps one global synthesizer: it is set up once, and calls on it take turns.
std::mutex& espeak_lock() {
  static std::mutex lock;
  return lock;
}

// The folder holding espeak-ng-data beside this module (the Python module or the program), so that
// a release can carry its data with it: "" when there is none or ESPEAK_DATA_PATH is set
// (espeak-ng's own lookup: the argument, ESPEAK_DATA_PATH, then the path built in, or the registry).
std::string bundled_espeak_data() {
  if (const char* set = std::getenv("ESPEAK_DATA_PATH"); set != nullptr && *set != '\0') return {};
  const std::filesystem::path folder = own_module_folder();
  std::error_code error;
  if (folder.empty() || !std::filesystem::exists(folder / "espeak-ng-data" / "phontab", error)) return {};
  return narrow_path(folder);
}

// Started once: espeak_Terminate waits forever in synchronous mode (espeak-ng 1.51), so the
// library cannot be restarted. The voice list is read here too, once: it is no part of the
// synthesizer's state, and every child would read it again (1.3 ms). Call with espeak_lock()
// held. Returns the sample rate.
int start_espeak() {
  static const int rate = [] {
    const std::string data = bundled_espeak_data();
    const int r = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, data.empty() ? nullptr : data.c_str(),
                                    espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_PHONEME_IPA | espeakINITIALIZE_DONT_EXIT);
    if (r > 0) {
      espeak_SetSynthCallback(collect);
      espeak_ListVoices(nullptr);
    }
    return r;
  }();
  if (rate <= 0)
    throw Error(
        "espeak-ng cannot start: is espeak-ng-data (with phontab) beside the rovis module, ESPEAK_DATA_PATH set, "
        "or the system's espeak-ng data installed (Debian package espeak-ng-data)?");
  return rate;
}

enum class Said : std::uint32_t { Ok = 0, NoVoice = 1, Failed = 2 };

// One synthesis on espeak-ng's state as it stands, which it changes (see synthesize_afresh).
Said say(const std::string& text, const VoiceSettings& voice, Collected& into) {
  if (espeak_SetVoiceByName(voice.voice.c_str()) != EE_OK) return Said::NoVoice;
  espeak_SetParameter(espeakRATE, voice.words_per_minute, 0);
  if (espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, &into) != EE_OK ||
      espeak_Synchronize() != EE_OK)
    return Said::Failed;
  return Said::Ok;
}

#ifdef ROVIS_SYNTHESIS_IN_A_CHILD
// What the child sends back: the payload's size, then the outcome, the samples and the events,
// each count before its items, in this machine's byte order.
void put(std::string& out, const void* data, std::size_t size) { out.append(static_cast<const char*>(data), size); }
template <class T>
void put(std::string& out, T value) { put(out, &value, sizeof value); }

std::string message(Said said, const Collected& c) {
  std::string out;
  out.reserve(32 + c.samples.size() * sizeof(std::int16_t) + c.phonemes.size() * 24);
  put(out, std::uint64_t{0});  // the payload's size, filled in below
  put(out, static_cast<std::uint32_t>(said));
  put(out, static_cast<std::uint64_t>(c.samples.size()));
  put(out, c.samples.data(), c.samples.size() * sizeof(std::int16_t));
  put(out, static_cast<std::uint64_t>(c.phonemes.size()));
  for (const Collected::Event& e : c.phonemes) {
    put(out, e.milliseconds);
    put(out, e.text_position);
    put(out, static_cast<std::uint32_t>(e.ipa.size()));
    put(out, e.ipa.data(), e.ipa.size());
  }
  const auto size = static_cast<std::uint64_t>(out.size() - sizeof(std::uint64_t));
  std::memcpy(out.data(), &size, sizeof size);
  return out;
}

// The message read back; throws when it is cut short or malformed.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  void take(void* into, std::size_t size) {
    if (size > bytes_.size() - at_) throw Error("espeak-ng's synthesis process sent a malformed reply");
    std::memcpy(into, bytes_.data() + at_, size);
    at_ += size;
  }
  template <class T>
  T take() {
    T value{};
    take(&value, sizeof value);
    return value;
  }
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
};

Said read_message(std::string_view bytes, Collected& into) {
  Reader r(bytes);
  const auto said = static_cast<Said>(r.take<std::uint32_t>());
  const auto samples = r.take<std::uint64_t>();
  if (samples > r.left() / sizeof(std::int16_t)) throw Error("espeak-ng's synthesis process sent a malformed reply");
  into.samples.resize(static_cast<std::size_t>(samples));
  r.take(into.samples.data(), into.samples.size() * sizeof(std::int16_t));
  const auto events = r.take<std::uint64_t>();
  if (events > r.left() / 12) throw Error("espeak-ng's synthesis process sent a malformed reply");
  into.phonemes.resize(static_cast<std::size_t>(events));
  for (Collected::Event& e : into.phonemes) {
    e.milliseconds = r.take<std::int32_t>();
    e.text_position = r.take<std::int32_t>();
    e.ipa.resize(r.take<std::uint32_t>());
    r.take(e.ipa.data(), e.ipa.size());
  }
  return said;
}

bool write_all(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads exactly `size` bytes; false when the pipe ends first.
bool read_all(int fd, char* into, std::size_t size) {
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::read(fd, into + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads the length-prefixed reply, not to the end of the pipe: a process that another thread
// forks meanwhile may hold a copy of its write end. False when the child ends before all of it.
bool read_reply(int fd, std::string& payload) {
  std::uint64_t size = 0;
  if (!read_all(fd, reinterpret_cast<char*>(&size), sizeof size)) return false;
  payload.resize(static_cast<std::size_t>(size));
  return read_all(fd, payload.data(), payload.size());
}

// The child: it only synthesizes, writes its reply and leaves with _exit, so that nothing of the
// parent's (Blender's threads, Python, atexit handlers, stdio buffers) runs in it. A crash in
// espeak-ng ends the child with the default action, not with the parent's crash handler.
[[noreturn]] void synthesize_in_child(int out, const std::string& text, const VoiceSettings& voice) {
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) {
    struct sigaction action {};
    action.sa_handler = SIG_DFL;
    sigemptyset(&action.sa_mask);
    sigaction(sig, &action, nullptr);
  }
  int code = 0;
  try {
    Collected c;
    const Said said = say(text, voice, c);
    code = write_all(out, message(said, c)) ? 0 : 2;
  } catch (...) {
    code = 3;
  }
  _exit(code);
}

// Runs say() in a child process forked from this one. This process calls espeak_Initialize and
// never synthesizes, so every child starts from the state a fresh process has, the state the CLI's
// one synthesis starts from. Several children may run at once. nullopt when no child could be
// started (fork or pipe failed: out of processes or memory).
std::optional<Said> say_in_a_child(const std::string& text, const VoiceSettings& voice, Collected& into) {
  std::array<int, 2> pipe_fds{};
#ifdef __linux__
  if (::pipe2(pipe_fds.data(), O_CLOEXEC) != 0) return std::nullopt;
#else
  if (::pipe(pipe_fds.data()) != 0) return std::nullopt;
  for (int fd : pipe_fds) ::fcntl(fd, F_SETFD, FD_CLOEXEC);
#endif
  pid_t child = -1;
  {
    // Not while an in-process synthesis (the fallback below) is half done in another thread.
    const std::lock_guard<std::mutex> hold(espeak_lock());
    child = ::fork();
    if (child == 0) synthesize_in_child(pipe_fds[1], text, voice);
  }
  ::close(pipe_fds[1]);
  if (child < 0) {
    ::close(pipe_fds[0]);
    return std::nullopt;
  }
  std::string payload;
  bool complete = false;
  try {
    complete = read_reply(pipe_fds[0], payload);
  } catch (...) {  // no memory for the reply: the child is still reaped
    complete = false;
  }
  ::close(pipe_fds[0]);
  int status = 0;
  pid_t waited = -1;
  do waited = ::waitpid(child, &status, 0);
  while (waited < 0 && errno == EINTR);
  // waitpid fails (ECHILD) when the application ignores SIGCHLD or reaps every child itself; a
  // complete reply is enough then.
  if (!complete) {
    std::string why = "espeak-ng's synthesis process ended before it replied";
    if (waited == child && WIFSIGNALED(status)) why.append(" (signal ").append(std::to_string(WTERMSIG(status))).append(")");
    else if (waited == child && WIFEXITED(status)) why.append(" (exit code ").append(std::to_string(WEXITSTATUS(status))).append(")");
    throw Error(why);
  }
  return read_message(payload, into);
}
#endif

// Says the text from the state espeak-ng has right after espeak_Initialize, whatever was said
// before (issue 17). espeak-ng 1.51 carries state from one synthesis to the next that nothing
// outside it can reset (the pitch flutter's phase and the roughness cycle, statics in wavegen.c;
// a stale lead-in pause in phonemelist.c, fixed in 1.52), which made a later call up to a few
// hundred samples longer and its events up to 17 ms later (docs/audio.md). So on POSIX each
// synthesis runs in a child process. Where there is no fork (Windows) or none should be (macOS), or none could be
// started, it runs in this process, and the calls after that one may differ slightly again.
// Call after start_espeak().
Said synthesize_afresh(const std::string& text, const VoiceSettings& voice, Collected& into) {
#ifdef ROVIS_SYNTHESIS_IN_A_CHILD
  if (const std::optional<Said> said = say_in_a_child(text, voice, into)) return *said;
  into = Collected{};
#endif
  const std::lock_guard<std::mutex> hold(espeak_lock());
  return say(text, voice, into);
}

// The capital of a Romanian small letter (the words come lower case from the front end).
char32_t capital(char32_t c) {
  if (c >= U'a' && c <= U'z') return c - U'a' + U'A';
  static constexpr std::array<std::pair<char32_t, char32_t>, 7> kCapitals = {
      {{U'ă', U'Ă'}, {U'â', U'Â'}, {U'î', U'Î'}, {U'ș', U'Ș'}, {U'ț', U'Ț'}, {U'ş', U'Ş'}, {U'ţ', U'Ţ'}}};
  for (const auto& [small, big] : kCapitals)
    if (c == small) return big;
  return c;
}

// The text espeak-ng reads: the words as spoken, a comma or a full stop where the utterance
// pauses. `first` gets each word's first code point (1-based, as espeak counts).
std::string espeak_text(const Utterance& u, std::vector<int>& first) {
  std::string text;
  int position = 1;
  auto add = [&](std::string_view s, std::size_t code_points) {
    text += s;
    position += static_cast<int>(code_points);
  };
  std::uint32_t next_phoneme = 0;
  first.assign(u.words.size(), -1);
  for (std::uint32_t w = 0; w < u.words.size(); ++w) {
    const Word& word = u.words[w];
    double pause = 0.0;
    for (; next_phoneme < word.phonemes_begin; ++next_phoneme)
      if (u.phonemes[next_phoneme].phoneme_class == PhonemeClass::Pause) pause += u.phonemes[next_phoneme].pause_seconds;
    next_phoneme = std::max(next_phoneme, word.phonemes_end);
    if (w > 0) pause > 0.35 ? add(". ", 2) : pause > 0.0 ? add(", ", 2) : add(" ", 1);
    std::u32string spoken(u.script.word(u.script.tokens[word.token]));
    // A capital after a full stop: espeak-ng reads "copii. astăzi" as one sentence.
    if (w == 0 || pause > 0.35) spoken[0] = capital(spoken[0]);
    first[w] = position;
    add(to_utf8(spoken), spoken.size());
  }
  text += ".";
  return text;
}

// Phonemes compared by their base: stress, length, palatalization and the non-syllabic mark
// dropped, and espeak-ng's variants mapped onto RoVis's letters.
std::string phoneme_base(std::string_view ipa) {
  std::string s;
  for (std::size_t i = 0; i < ipa.size();) {
    static constexpr std::array<std::string_view, 5> kMarks = {"\u032F", "\u02B2", "\u02D0", "\u02C8", "\u02CC"};
    bool mark = false;
    for (std::string_view m : kMarks)
      if (ipa.substr(i).starts_with(m)) i += m.size(), mark = true;
    if (!mark) s += ipa[i++];
  }
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kSame = {{
      {"i\u026A", "i"}, {"\u026A", "i"}, {"j", "i"}, {"w", "u"}, {"\u028A", "u"}, {"\u025B", "e"},
      {"\u0254", "o"}, {"\u0261", "g"}, {"\u027E", "r"}, {"c", "k"}, {"\u025F", "g"}, {"\u00E6", "a"}}};
  for (const auto& [from, to] : kSame)
    if (s == from) return std::string(to);
  return s;
}

bool is_vowel_base(std::string_view base) {
  static constexpr std::array<std::string_view, 7> kVowels = {"a", "e", "i", "o", "u", "\u0259", "\u0268"};
  return std::find(kVowels.begin(), kVowels.end(), base) != kVowels.end();
}

struct Interval {
  double start = 0.0, end = 0.0;
  bool known = false;
};

// Spreads [from, to) evenly over the intervals [begin, end) that are not known.
void spread(std::vector<Interval>& times, std::size_t begin, std::size_t end, double from, double to) {
  const double step = (to - from) / static_cast<double>(std::max<std::size_t>(1, end - begin));
  for (std::size_t i = begin; i < end; ++i) times[i] = {from + step * static_cast<double>(i - begin), from + step * static_cast<double>(i - begin + 1), true};
}

// One word: RoVis's phonemes R against espeak-ng's E by weighted edit distance; each R gets the
// time of the E it matched, plus the E's espeak inserted after it.
void time_word(const std::vector<std::string>& rovis, const std::vector<const SpokenPhoneme*>& spoken, std::vector<Interval>& times) {
  const std::size_t n = rovis.size(), m = spoken.size();
  std::vector<std::string> bases(m);
  for (std::size_t j = 0; j < m; ++j) bases[j] = phoneme_base(spoken[j]->ipa);
  constexpr double kGap = 0.6;
  auto substitution = [&](std::size_t i, std::size_t j) {
    if (rovis[i] == bases[j]) return 0.0;
    return is_vowel_base(rovis[i]) == is_vowel_base(bases[j]) ? 0.4 : 1.0;
  };
  std::vector<double> cost((n + 1) * (m + 1));
  std::vector<std::uint8_t> step((n + 1) * (m + 1));  // 0 match, 1 RoVis only, 2 espeak only
  auto at = [m](std::size_t i, std::size_t j) { return i * (m + 1) + j; };
  for (std::size_t i = 0; i <= n; ++i)
    for (std::size_t j = 0; j <= m; ++j) {
      if (i == 0 && j == 0) continue;
      double best = std::numeric_limits<double>::infinity();
      std::uint8_t how = 0;
      if (i > 0 && j > 0) best = cost[at(i - 1, j - 1)] + substitution(i - 1, j - 1);
      if (i > 0 && cost[at(i - 1, j)] + kGap < best) best = cost[at(i - 1, j)] + kGap, how = 1;
      if (j > 0 && cost[at(i, j - 1)] + kGap < best) best = cost[at(i, j - 1)] + kGap, how = 2;
      cost[at(i, j)] = best;
      step[at(i, j)] = how;
    }
  std::vector<int> owner(m, -1);  // the RoVis phoneme each espeak phoneme's time goes to
  for (std::size_t i = n, j = m; i > 0 || j > 0;) {
    const std::uint8_t how = step[at(i, j)];
    if (how == 0) owner[--j] = static_cast<int>(--i);
    else if (how == 1) --i;
    else --j;  // an espeak phoneme RoVis lacks: resolved below, to its left neighbour
  }
  for (std::size_t j = 0; j < m; ++j)
    if (owner[j] < 0) owner[j] = j > 0 ? owner[j - 1] : -1;
  for (std::size_t j = m; j-- > 0;)
    if (owner[j] < 0) owner[j] = j + 1 < m ? owner[j + 1] : -1;
  for (std::size_t j = 0; j < m; ++j) {
    if (owner[j] < 0) continue;
    Interval& t = times[static_cast<std::size_t>(owner[j])];
    t = t.known ? Interval{std::min(t.start, spoken[j]->start.count()), std::max(t.end, spoken[j]->end.count()), true}
                : Interval{spoken[j]->start.count(), spoken[j]->end.count(), true};
  }
  // RoVis phonemes espeak did not say share the time around them (at least 30 ms each, taken
  // from their neighbours when the gap is shorter).
  const double word_start = m > 0 ? spoken.front()->start.count() : 0.0, word_end = m > 0 ? spoken.back()->end.count() : 0.0;
  for (std::size_t i = 0; i < n;) {
    if (times[i].known) { ++i; continue; }
    std::size_t end = i;
    while (end < n && !times[end].known) ++end;
    double from = i > 0 ? times[i - 1].end : word_start, to = end < n ? times[end].start : word_end;
    if (to - from < 0.03 * static_cast<double>(end - i)) {
      // Take half the time of the neighbour the missing phonemes resemble more (copii: RoVis's
      // "i j" for espeak's one "iɪ" splits the iɪ), of both when they resemble them alike.
      auto likeness = [&](std::size_t k) { return k < n ? (rovis[k] == rovis[i] ? 2 : is_vowel_base(rovis[k]) == is_vowel_base(rovis[i]) ? 1 : 0) : -1; };
      const int before = i > 0 ? likeness(i - 1) : -1, after = likeness(end);
      if (i > 0 && before >= after) from = times[i - 1].end = std::max(times[i - 1].start, from - 0.5 * (times[i - 1].end - times[i - 1].start));
      if (end < n && after >= before) to = times[end].start = std::min(times[end].end, to + 0.5 * (times[end].end - times[end].start));
    }
    spread(times, i, end, from, to);
    i = end;
  }
}

}  // namespace

SpeechTimes match_phonemes(const Utterance& u, const std::vector<SpokenPhoneme>& spoken, Seconds total) {
  std::vector<std::vector<const SpokenPhoneme*>> by_word(u.words.size());
  for (const SpokenPhoneme& p : spoken)
    if (p.word < u.words.size() && !p.ipa.empty()) by_word[p.word].push_back(&p);
  std::vector<Interval> times(u.phonemes.size());
  std::vector<Interval> words(u.words.size());
  for (std::uint32_t w = 0; w < u.words.size(); ++w) {
    const Word& word = u.words[w];
    if (by_word[w].empty() || word.phonemes_end == word.phonemes_begin) continue;
    std::vector<std::string> rovis;
    for (std::uint32_t p = word.phonemes_begin; p < word.phonemes_end; ++p) rovis.push_back(phoneme_base(u.phonemes[p].ipa));
    std::vector<Interval> own(rovis.size());
    time_word(rovis, by_word[w], own);
    std::copy(own.begin(), own.end(), times.begin() + word.phonemes_begin);
    words[w] = {own.front().start, own.back().end, true};
  }
  // Words espeak-ng did not say: the gap between their neighbours, by phoneme count.
  for (std::size_t w = 0; w < words.size();) {
    if (words[w].known) { ++w; continue; }
    std::size_t end = w;
    while (end < words.size() && !words[end].known) ++end;
    const double from = w > 0 ? words[w - 1].end : 0.0, to = end < words.size() ? words[end].start : total.count();
    double phonemes = 0.0;
    for (std::size_t k = w; k < end; ++k) phonemes += std::max<std::uint32_t>(1, u.words[k].phonemes_end - u.words[k].phonemes_begin);
    double at = from;
    for (std::size_t k = w; k < end; ++k) {
      const Word& word = u.words[k];
      const double share = (to - from) * std::max<std::uint32_t>(1, word.phonemes_end - word.phonemes_begin) / phonemes;
      words[k] = {at, at + share, true};
      spread(times, word.phonemes_begin, word.phonemes_end, at, at + share);
      at += share;
    }
    w = end;
  }
  SpeechTimes out;
  for (const Interval& w : words) out.word_start.emplace_back(w.start), out.word_end.emplace_back(w.end);
  for (const Interval& t : times) out.phonemes.start.emplace_back(t.start), out.phonemes.end.emplace_back(t.end);
  time_pauses(u, out, total);
  return out;
}

void time_pauses(const Utterance& u, SpeechTimes& times, Seconds total) {
  const std::size_t words = times.word_start.size();
  for (std::size_t p = 0; p < u.phonemes.size(); ++p) {
    if (u.phonemes[p].phoneme_class != PhonemeClass::Pause) continue;
    const std::uint32_t next = u.phonemes[p].word;  // a pause belongs to the word after it
    const Seconds before = next > 0 && next <= words ? times.word_end[next - 1] : Seconds{0.0};
    const Seconds after = next < words ? times.word_start[next] : std::max(before, total);
    times.phonemes.start[p] = before;
    times.phonemes.end[p] = std::max(before, after);
  }
}

Synthesis synthesize(const Utterance& u, const VoiceSettings& voice) {
  checked(voice.words_per_minute, limits::kWordsPerMinute, "espeak-ng's words per minute");
  std::vector<int> first;
  const std::string text = espeak_text(u, first);
  Collected collected;
  int rate = 0;
  {
    const std::lock_guard<std::mutex> hold(espeak_lock());
    rate = start_espeak();
  }
  switch (synthesize_afresh(text, voice, collected)) {
    case Said::Ok: break;
    case Said::NoVoice: throw Error(std::string("espeak-ng has no voice '").append(voice.voice).append("' (try ro, ro+m3, ro+f2)"));
    case Said::Failed:
    default: throw Error("espeak-ng could not synthesize the text");
  }
  Synthesis s;
  std::vector<float> samples(collected.samples.size());
  std::transform(collected.samples.begin(), collected.samples.end(), samples.begin(), [](std::int16_t v) { return static_cast<float>(v) / 32768.0f; });
  s.sound = Sound{rate, std::move(samples)};
  const double total = s.sound.seconds();
  for (std::size_t i = 0; i < collected.phonemes.size(); ++i) {
    const auto& e = collected.phonemes[i];
    SpokenPhoneme p;
    p.ipa = e.ipa;
    p.start = Seconds{std::min(total, e.milliseconds / 1000.0)};
    p.end = Seconds{i + 1 < collected.phonemes.size() ? std::min(total, collected.phonemes[i + 1].milliseconds / 1000.0) : total};
    if (!p.ipa.empty()) {
      // The word whose letters hold the event's position. espeak-ng sometimes names the space
      // before a word (after a full stop followed by a small letter), hence the + 1.
      const auto after = std::upper_bound(first.begin(), first.end(), e.text_position + 1);
      if (after != first.begin()) p.word = static_cast<std::uint32_t>(after - first.begin() - 1);
    }
    s.phonemes.push_back(std::move(p));
  }
  s.times = match_phonemes(u, s.phonemes, Seconds{total});
  return s;
}

}  // namespace rovis
