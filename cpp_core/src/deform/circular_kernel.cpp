// The circular-interpolation loop for the baseline instruction set (circular_kernel.hpp).
#include "circular_kernel.hpp"

namespace rovis::circular_kernel {
void evaluate_block_baseline(const BlockJob& job) { evaluate_block(job, store_row); }
}  // namespace rovis::circular_kernel
