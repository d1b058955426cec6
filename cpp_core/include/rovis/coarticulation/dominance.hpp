#pragma once
// Stage "curves": the paper's dominance function of one viseme occurrence (eq. 6 and 7).
#include "rovis/core/time.hpp"

namespace rovis {

// One occurrence of a channel: it starts at t1, reaches alpha at t2, holds to t3 and is gone
// at t4. omega1 and omega2 shape the rise and fall: 1 is the paper's neutral curve, below 1 a
// vowel spreads wider, above 1 the peak narrows.
struct Occurrence {
  Seconds t1{0.0};
  Seconds t2{0.0};
  Seconds t3{0.0};
  Seconds t4{0.0};
  double alpha = 1.0;
  double omega1 = 1.0;
  double omega2 = 1.0;
};

// Throws rovis::Error unless t1 <= t2 <= t3 <= t4, alpha is in [0, 1] and both omegas are > 0.
void validate(const Occurrence& occurrence);

// V(t) of eq. 6: 0 outside [t1, t4], alpha on [t2, t3], the blended sine/cosine ramps between
// (the fall mirrors the rise; see dominance.cpp). A zero-length ramp is a step.
double dominance(const Occurrence& occurrence, Seconds t) noexcept;

}  // namespace rovis
