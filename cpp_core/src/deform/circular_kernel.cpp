// The circular-interpolation loop for the baseline instruction set (circular_kernel.hpp).
#include "circular_kernel.hpp"

#if defined(__x86_64__) || defined(_M_X64)
#include <cpuid.h>
#endif

namespace rovis::circular_kernel {
void evaluate_block_baseline(const BlockJob& job) { evaluate_block(job, store_row); }

// CPUID itself, not __builtin_cpu_supports: that answers "no" on every CPU in builds linked with
// compiler-rt instead of libgcc (zig's), which would never take the fast loop.
bool cpu_runs_avx2_with_fma() {
#if defined(__x86_64__) || defined(_M_X64)
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid(1, &eax, &ebx, &ecx, &edx) == 0) return false;
  const bool fma = (ecx >> 12) & 1u, os_saves_registers = (ecx >> 27) & 1u, avx = (ecx >> 28) & 1u;
  if (!fma || !os_saves_registers || !avx) return false;
  unsigned xcr0_low = 0, xcr0_high = 0;  // the system saves the YMM registers: XCR0 bits 1 and 2
  __asm__ volatile("xgetbv" : "=a"(xcr0_low), "=d"(xcr0_high) : "c"(0));
  if ((xcr0_low & 6u) != 6u) return false;
  if (__get_cpuid_count(7, 0, &eax, &ebx, &ecx, &edx) == 0) return false;
  return (ebx >> 5) & 1u;
#else
  return false;
#endif
}
}  // namespace rovis::circular_kernel
