// `rovis speak TEXT --wav F` and `rovis align VOICE TEXT` (sound_commands.hpp).
#include "sound_commands.hpp"

#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "files.hpp"
#include "rovis/core/limits.hpp"
#include "rovis/io/json_export.hpp"
#include "rovis/io/timing_export.hpp"
#include "rovis/speech/align.hpp"

namespace rovis::cli {
namespace {

// The options both commands share: where the timings go, and the voice.
struct Outputs {
  std::optional<std::string> json, textgrid, labels, tracks, wav;
  double fps = 24.0;
  VoiceSettings voice;
  AlignMethod method = AlignMethod::Acoustic;
  std::optional<std::string> model;
  std::vector<std::string> words;  // the positional arguments
};

Outputs parse(int argc, char** argv) {
  Outputs o;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--json") o.json = value();
    else if (arg == "--textgrid") o.textgrid = value();
    else if (arg == "--labels") o.labels = value();
    else if (arg == "--tracks") o.tracks = value();
    else if (arg == "--wav") o.wav = value();
    else if (arg == "--fps") o.fps = parse_number(value(), "--fps", limits::kFps);
    else if (arg == "--voice") o.voice.voice = value();
    else if (arg == "--wpm")
      o.voice.words_per_minute = static_cast<int>(parse_whole(value(), "--wpm", static_cast<long long>(limits::kWordsPerMinute.lowest),
                                                              static_cast<long long>(limits::kWordsPerMinute.highest)));
    else if (arg == "--method") {
      const std::string method = value();
      if (method != "acoustic" && method != "warp") throw std::invalid_argument("--method must be acoustic or warp, not " + method);
      o.method = method == "acoustic" ? AlignMethod::Acoustic : AlignMethod::Warp;
    } else if (arg == "--model") o.model = value();
    else if (arg.starts_with("--")) throw std::invalid_argument("unknown option " + arg);
    else o.words.push_back(arg);
  }
  return o;
}

std::string joined(const std::vector<std::string>& words, std::size_t from) {
  std::string text;
  for (std::size_t i = from; i < words.size(); ++i) text += (i > from ? " " : "") + words[i];
  return text;
}

// Everything is computed before the first file is written; the JSON goes to stdout when no
// file is named for anything.
int write_outputs(const Outputs& o, const Utterance& u, const Alignment& a, const Synthesis* synthesis) {
  std::vector<std::pair<std::string, std::string>> files;
  const std::string json = alignment_to_json(u, a) + "\n";
  if (o.json) files.emplace_back(*o.json, json);
  if (o.textgrid) files.emplace_back(*o.textgrid, alignment_to_textgrid(u, a));
  if (o.labels) files.emplace_back(*o.labels, alignment_to_audacity(u, a));
  if (o.tracks) {
    const Tracks t = animate(u, a.times.phonemes);
    files.emplace_back(*o.tracks, animation_to_json(t, u, t.sample(o.fps)) + "\n");
  }
  if (o.wav && synthesis != nullptr) write_wav(*o.wav, synthesis->sound);
  for (const auto& [path, content] : files) write_atomically(path, content);
  if (!o.json && !o.textgrid && !o.labels && !o.tracks && !o.wav) std::fwrite(json.data(), 1, json.size(), stdout);
  for (const Diagnostic& d : a.diagnostics) std::fprintf(stderr, "rovis: warning: %s\n", printable_text(d.message).c_str());
  return 0;
}

}  // namespace

int speak_command(int argc, char** argv) {
  const Outputs o = parse(argc, argv);
  if (o.words.empty()) throw std::invalid_argument("usage: rovis speak TEXT [--wav F] [--json F] [--textgrid F] [--labels F] [--tracks F]");
  const Utterance u = phonemize(joined(o.words, 0));
  const Synthesis s = synthesize(u, o.voice);
  return write_outputs(o, u, synthesis_alignment(s), &s);
}

int align_command(int argc, char** argv) {
  const Outputs o = parse(argc, argv);
  if (o.words.size() < 2) throw std::invalid_argument("usage: rovis align VOICE.wav TEXT [--json F] [--textgrid F] [--labels F] [--tracks F] [--method acoustic|warp] [--model DIR]");
  if (o.wav) throw std::invalid_argument("--wav is for rovis speak: align reads the recording");
  const Utterance u = phonemize(joined(o.words, 1));
  AlignSettings settings;
  settings.voice = o.voice;
  settings.method = o.method;
  if (o.model) settings.acoustic_model = *o.model;
  // The file is streamed, not read whole (an hour's recording takes a minute's memory).
  return write_outputs(o, u, align_recording(u, std::filesystem::path(o.words[0]), settings), nullptr);
}

}  // namespace rovis::cli
