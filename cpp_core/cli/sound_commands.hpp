#pragma once
// `rovis speak` and `rovis align` (sound_commands.cpp): timing to a sound.
namespace rovis::cli {
// Return the exit status; bad options throw std::invalid_argument, bad input rovis::Error.
int speak_command(int argc, char** argv);
int align_command(int argc, char** argv);
}  // namespace rovis::cli
