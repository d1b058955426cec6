// build/bin/rovis: the command-line face of the core. Subcommands arrive with later issues.
#include <cstdio>
#include <cstring>
#include <string_view>

#include "rovis/core/version.hpp"

namespace {
constexpr std::string_view kUsage =
    "usage: rovis [--help] [--version]\n"
    "\n"
    "RoVis turns Romanian text into visual speech: viseme, tongue, emotion and blink\n"
    "tracks for a 3D character in Blender.\n"
    "\n"
    "options:\n"
    "  -h, --help     show this help and exit\n"
    "  --version      print the RoVis version and exit\n";

void print(std::FILE* to, std::string_view text) { std::fwrite(text.data(), 1, text.size(), to); }
}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    print(stdout, kUsage);
    return 0;
  }
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::printf("rovis %.*s\n", static_cast<int>(rovis::version().size()), rovis::version().data());
    return 0;
  }
  if (argc > 1) std::fprintf(stderr, "rovis: unknown argument '%s'\n\n", argv[1]);
  print(stderr, kUsage);
  return 2;
}
