// build/bin/rovis: the command-line face of the core.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>

#include "batch.hpp"
#include "sound_commands.hpp"
#include "rovis/core/limits.hpp"
#include "rovis/core/version.hpp"
#include "rovis/io/json_export.hpp"
#include "rovis/io/keys_document.hpp"
#include "rovis/io/moho_export.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/speech/labels.hpp"

#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#ifndef NOMINMAX
#define NOMINMAX
#endif
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#include <shellapi.h>  // CommandLineToArgvW (shell32, in MinGW's default libraries)

#include <vector>
#endif
#ifdef __linux__
#include <fcntl.h>
#endif

namespace {
// A long document through a pipe goes in pieces of the pipe's size, each a switch to the reader:
// on Linux the pipe is made 1 MiB (as far as the system allows; nothing else changes if not).
void widen_output_pipe() {
#ifdef __linux__
  ::fcntl(1, F_SETPIPE_SZ, 1 << 20);
#endif
}

constexpr std::string_view kUsage =
    "usage: rovis [--help] [--version] COMMAND [ARGS]\n"
    "\n"
    "RoVis turns Romanian text into visual speech: viseme, tongue, emotion and blink\n"
    "tracks for a 3D character in Blender.\n"
    "\n"
    "commands:\n"
    "  phonemize [--json]   read UTF-8 lines from stdin; for each, print\n"
    "                       input<TAB>syl-la-bles<TAB>IPA segments separated by spaces\n"
    "                       (--json: one JSON object per line with classes, spans, events)\n"
    "  tracks [--fps N] [--rate R | --syllables-per-second S] [--model paper|cohen-massaro]\n"
    "         [--format json|csv|moho]\n"
    "         [--sample | --keys [--tolerance T]] [--timing LABELS] [TEXT]\n"
    "                       the tracks of TEXT (or stdin): samples at N fps (default 24), or\n"
    "                       Bezier keys within T (default 0.01); moho: Papagayo's MohoSwitch1\n"
    "                       mouths, one per frame change; schemas in docs/tracks.md;\n"
    "                       --timing: word times from Audacity labels (.txt), a Praat\n"
    "                       TextGrid, subtitles (.srt, .vtt) or rovis align's JSON\n"
    "  speak TEXT [--voice V] [--wpm N] [--wav F] [--json F] [--textgrid F] [--labels F]\n"
    "        [--tracks F [--fps N]]\n"
    "                       say TEXT with espeak-ng (voice ro, ro+m3, ro+f2...): the WAV, its\n"
    "                       word and phoneme times, and tracks timed to it\n"
    "  align VOICE.wav TEXT [--json F] [--textgrid F] [--labels F] [--tracks F [--fps N]]\n"
    "                       time TEXT to a recording of it (any format libsndfile reads):\n"
    "                       JSON (stdout by default), Praat TextGrid, Audacity labels, tracks\n"
    "\n"
    "options:\n"
    "  -h, --help     show this help and exit\n"
    "  --version      print the RoVis version and exit\n";

void print(std::FILE* to, std::string_view text) { std::fwrite(text.data(), 1, text.size(), to); }

// Standard input, up to `most` bytes: an endless pipe is not read to the end of memory.
std::string read_standard_input(std::size_t most) {
  std::string text;
  char buffer[1 << 16];
  while (text.size() < most) {
    const std::size_t got = std::fread(buffer, 1, std::min(sizeof buffer, most - text.size()), stdin);
    if (got == 0) break;
    text.append(buffer, got);
  }
  return text;
}

// One output line per input line. A line that cannot be read prints its error to stderr and an
// empty result, so line numbers stay aligned; the exit code is 1 if any line failed.
int phonemize_lines(bool json) {
  std::string line;
  std::string out;
  int status = 0;
  std::size_t line_number = 0;
  while (std::getline(std::cin, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.clear();
    try {
      const rovis::Utterance u = rovis::phonemize(line);
      if (json) {
        out = rovis::utterance_to_json(u);
      } else {
        out = line;
        std::replace(out.begin(), out.end(), '\t', ' ');  // a TAB in the input would make a fourth column
        out += '\t';
        for (std::size_t k = 0; k < u.words.size(); ++k) {
          if (k > 0) out += ' ';
          rovis::append_syllables_text(out, u, u.words[k]);
        }
        out += '\t';
        for (std::size_t k = 0; k < u.words.size(); ++k) {
          if (k > 0) out += ' ';
          rovis::append_ipa_text(out, u, u.words[k]);
        }
      }
    } catch (const rovis::InputError& e) {
      std::fprintf(stderr, "rovis: line %zu: %s\n", line_number, rovis::printable_text(e.what()).c_str());
      out = json ? "{}" : line + "\t\t";
      status = 1;
    }
    out += '\n';
    std::fwrite(out.data(), 1, out.size(), stdout);
  }
  return status;
}
int tracks_command(int argc, char** argv) {
  double fps = 24.0, rate = 1.0, tolerance = 0.01;
  std::string model = "paper";
  double syllables_per_second = 0.0;
  bool keys = false;
  std::string format = "json", text, timing;
  bool have_text = false;
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
      return argv[++i];
    };
    if (arg == "--fps") fps = rovis::parse_number(value("--fps"), "--fps", rovis::limits::kFps);
    else if (arg == "--rate") rate = rovis::parse_number(value("--rate"), "--rate", rovis::limits::kRate);
    else if (arg == "--format") format = value("--format");
    else if (arg == "--sample") keys = false;
    else if (arg == "--keys") keys = true;
    else if (arg == "--tolerance") tolerance = rovis::parse_number(value("--tolerance"), "--tolerance", rovis::limits::kTolerance);
    else if (arg == "--model") model = value("--model");
    else if (arg == "--timing") timing = value("--timing");
    else if (arg == "--syllables-per-second")
      syllables_per_second = rovis::parse_number(value("--syllables-per-second"), "--syllables-per-second", rovis::limits::kSyllablesPerSecond);
    else if (arg.starts_with("--")) throw std::invalid_argument("unknown option " + std::string(arg));
    else {
      if (have_text) text += ' ';
      text += arg;
      have_text = true;
    }
  }
  if (format != "json" && format != "csv" && format != "moho") throw std::invalid_argument("--format is json, csv or moho");
  if (keys && format == "moho") throw std::invalid_argument("--format moho draws one mouth per frame: it takes --fps, not --keys");
  if (!have_text) text = read_standard_input(rovis::limits::kLongestText + 1);  // one byte more: the reader names the limit
  rovis::AnimationSettings settings;
  settings.rate = rate;
  settings.model = rovis::parse_model(model);
  settings.syllables_per_second = syllables_per_second;
  if (keys && timing.empty() && settings.model == rovis::Model::Paper) {
    // A passage at a time: memory stays that of a few passages, whatever the text's length.
    const rovis::KeysFormat keys_format = format == "json" ? rovis::KeysFormat::Json : rovis::KeysFormat::Csv;
    rovis::KeysDocument document = rovis::keys_document(text, settings, tolerance, keys_format, fps);
    text = std::string();  // its passages are done with
    widen_output_pipe();
    std::fflush(stdout);
#ifdef _WIN32
    document.write_to(_fileno(stdout), "standard output");
#else
    document.write_to(::fileno(stdout), "standard output");
#endif
    if (keys_format == rovis::KeysFormat::Json) print(stdout, "\n");
    return 0;
  }
  const rovis::Utterance u = rovis::phonemize(text);
  rovis::Tracks t;
  if (timing.empty()) {
    t = rovis::animate(u, settings);
  } else {  // word or phrase times from a label file: the engine stretches to fit them
    const rovis::LabelTiers labels = rovis::read_label_file(timing);
    const rovis::Alignment a = rovis::timing_from_labels(u, labels.words, labels.phones);
    for (const rovis::Diagnostic& d : a.diagnostics) std::fprintf(stderr, "rovis: warning: %s\n", rovis::printable_text(d.message).c_str());
    t = rovis::animate(u, a.times.phonemes, settings);
  }
  std::string out;
  if (keys) {
    const rovis::KeySet k = rovis::fit_keys(t, tolerance);
    out = format == "json" ? rovis::animation_keys_to_json(t, u, k, fps) + "\n" : rovis::animation_keys_to_csv(t, k, fps);
  } else {
    const rovis::SampledTracks s = t.sample(fps);
    if (format == "json") out = rovis::animation_to_json(t, u, s) + "\n";
    else if (format == "csv") out = rovis::animation_to_csv(s);
    else out = rovis::animation_to_moho_switch(t.channels, s);
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
#ifdef _WIN32
  // Windows hands main() its arguments in the ANSI code page, which has no ă, ș or ț: they are
  // rebuilt as UTF-8 from the UTF-16 command line, the encoding every command expects. And the
  // C runtime's text mode would turn \n into \r\n in the output and drop \r from the input.
  _setmode(_fileno(stdin), _O_BINARY);
  _setmode(_fileno(stdout), _O_BINARY);
  static std::vector<std::string> utf8_args;
  static std::vector<char*> utf8_argv;
  int wide_count = 0;
  if (wchar_t** wide = ::CommandLineToArgvW(::GetCommandLineW(), &wide_count); wide != nullptr) {
    for (int i = 0; i < wide_count; ++i) {
      const int size = ::WideCharToMultiByte(CP_UTF8, 0, wide[i], -1, nullptr, 0, nullptr, nullptr);
      std::string arg(size > 0 ? static_cast<std::size_t>(size) : 1, '\0');
      if (size > 0) ::WideCharToMultiByte(CP_UTF8, 0, wide[i], -1, arg.data(), size, nullptr, nullptr);
      arg.resize(arg.size() - 1);  // the terminating NUL
      utf8_args.push_back(std::move(arg));
    }
    ::LocalFree(wide);
    for (std::string& arg : utf8_args) utf8_argv.push_back(arg.data());
    utf8_argv.push_back(nullptr);
    argc = wide_count;
    argv = utf8_argv.data();
  }
#endif
  const std::string_view command = argc >= 2 ? argv[1] : "";
  if (command == "--help" || command == "-h") {
    print(stdout, kUsage);
    return 0;
  }
  if (command == "--version") {
    std::printf("rovis %.*s\n", static_cast<int>(rovis::version().size()), rovis::version().data());
    return 0;
  }
  // `rovis COMMAND --help` is help, not an unknown option.
  for (int i = 2; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      print(stdout, kUsage);
      return 0;
    }
  try {
    if (command == "phonemize") {
      const bool json = argc == 3 && std::strcmp(argv[2], "--json") == 0;
      if (argc > 3 || (argc == 3 && !json)) {
        std::fprintf(stderr, "rovis phonemize: unknown argument '%s'\n", rovis::printable_text(argv[2]).c_str());
        return 2;
      }
      std::ios::sync_with_stdio(false);
      return phonemize_lines(json);
    }
    if (command == "tracks") return tracks_command(argc, argv);
    if (command == "batch") return rovis::cli::batch_command(argc, argv);
    if (command == "speak") return rovis::cli::speak_command(argc, argv);
    if (command == "align") return rovis::cli::align_command(argc, argv);
  } catch (const std::invalid_argument& e) {  // bad options and numbers (rovis::parse_number)
    std::fprintf(stderr, "rovis %.*s: %s\n", static_cast<int>(command.size()), command.data(), rovis::printable_text(e.what()).c_str());
    return 2;
  } catch (const rovis::Error& e) {  // unreadable text, bad settings, a broken data file
    std::fprintf(stderr, "rovis: %s\n", rovis::printable_text(e.what()).c_str());
    return 1;
  } catch (const std::bad_alloc&) {  // its own message is only "std::bad_alloc"
    std::fprintf(stderr, "rovis %.*s: out of memory: the input is too large for this machine (docs/limits.md)\n", static_cast<int>(command.size()),
                 command.data());
    return 1;
  } catch (const std::exception& e) {  // batch: a file that cannot be written, Blender missing
    std::fprintf(stderr, "rovis %.*s: %s\n", static_cast<int>(command.size()), command.data(), rovis::printable_text(e.what()).c_str());
    return 1;
  }
  if (!command.empty()) std::fprintf(stderr, "rovis: unknown command '%s'\n\n", rovis::printable_text(command).c_str());
  print(stderr, kUsage);
  return 2;
}
