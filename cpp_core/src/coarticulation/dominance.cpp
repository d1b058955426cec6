#include "rovis/coarticulation/dominance.hpp"

#include <cmath>
#include <numbers>

#include "rovis/core/error.hpp"

namespace rovis {
namespace {
constexpr double kHalfPi = std::numbers::pi / 2.0;

// Eq. 6, rising part, for tau in [0, 1]: a cosine ease-in blended into a sine ease-out.
double rise(double tau, double omega) {
  // pow is most of the cost of a curve; the common exponents need none.
  const double blend = omega == 1.0 ? tau : omega == 2.0 ? tau * tau : std::pow(tau, omega);
  return (1.0 - blend) * (1.0 - std::cos(kHalfPi * tau)) + blend * std::sin(kHalfPi * tau);
}

// Falling part, for tau in [0, 1]: the mirror image of the rise, fall(tau) = rise(1 - tau).
// For omega = 1 this is eq. 6 exactly. The paper prints the fall with tau^omega in place of
// (1 - tau)^omega, which makes omega2 < 1 *narrow* the fall, against its own text ("values
// between 0 and 1" for a vowel that spreads widely). The mirror keeps that stated meaning for
// both ramps: omega < 1 spreads, omega > 1 narrows.
double fall(double tau, double omega) { return rise(1.0 - tau, omega); }
}  // namespace

void validate(const Occurrence& o) {
  if (!(o.t1 <= o.t2 && o.t2 <= o.t3 && o.t3 <= o.t4))
    throw Error("occurrence times must satisfy t1 <= t2 <= t3 <= t4");
  if (!(o.alpha >= 0.0 && o.alpha <= 1.0)) throw Error("occurrence magnitude alpha must lie in [0, 1]");
  if (!(o.omega1 > 0.0 && o.omega2 > 0.0)) throw Error("occurrence exponents omega1, omega2 must be > 0");
}

double dominance(const Occurrence& o, Seconds t) noexcept {
  if (t < o.t1 || t > o.t4) return 0.0;
  if (t < o.t2) return o.alpha * rise((t - o.t1) / (o.t2 - o.t1), o.omega1);  // t2 > t1 here
  if (t <= o.t3) return o.alpha;
  return o.alpha * fall((t - o.t3) / (o.t4 - o.t3), o.omega2);                // t4 > t3 here
}

}  // namespace rovis
