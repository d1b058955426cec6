// build/bin/rovis: the command-line face of the core.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <string_view>

#include "rovis/core/version.hpp"
#include "rovis/io/json_export.hpp"
#include "rovis/phonology/phonemize.hpp"

namespace {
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
    "\n"
    "options:\n"
    "  -h, --help     show this help and exit\n"
    "  --version      print the RoVis version and exit\n";

void print(std::FILE* to, std::string_view text) { std::fwrite(text.data(), 1, text.size(), to); }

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
      std::fprintf(stderr, "rovis: line %zu: %s\n", line_number, e.what());
      out = json ? "{}" : line + "\t\t";
      status = 1;
    }
    out += '\n';
    std::fwrite(out.data(), 1, out.size(), stdout);
  }
  return status;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string_view command = argc >= 2 ? argv[1] : "";
  if (command == "--help" || command == "-h") {
    print(stdout, kUsage);
    return 0;
  }
  if (command == "--version") {
    std::printf("rovis %.*s\n", static_cast<int>(rovis::version().size()), rovis::version().data());
    return 0;
  }
  try {
    if (command == "phonemize") {
      const bool json = argc == 3 && std::strcmp(argv[2], "--json") == 0;
      if (argc > 3 || (argc == 3 && !json)) {
        std::fprintf(stderr, "rovis phonemize: unknown argument '%s'\n", argv[2]);
        return 2;
      }
      std::ios::sync_with_stdio(false);
      return phonemize_lines(json);
    }
  } catch (const rovis::Error& e) {  // a broken data file: say so, never crash
    std::fprintf(stderr, "rovis: %s\n", e.what());
    return 1;
  }
  if (!command.empty()) std::fprintf(stderr, "rovis: unknown command '%.*s'\n\n", static_cast<int>(command.size()), command.data());
  print(stderr, kUsage);
  return 2;
}
