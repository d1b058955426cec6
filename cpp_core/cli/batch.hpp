#pragma once
// `rovis batch DIALOGUE.tsv --out DIR [--rig FILE.blend] [--jobs N] [--render]` (batch.cpp).
namespace rovis::cli {
// Returns the exit status: 0 when every clip is done (or was before), 1 if any failed.
// Bad options throw std::invalid_argument.
int batch_command(int argc, char** argv);
}  // namespace rovis::cli
