#include "core/filters/biquad.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

bool BiquadCoefficients::isValid(std::string* error) const {
  Validator v("BiquadCoefficients");
  v.finite("b0", b0).finite("b1", b1).finite("b2", b2).finite("a1", a1).finite("a2", a2);
  // Jury conditions for 1 + a1 z^-1 + a2 z^-2: both poles strictly inside the unit circle.
  v.require(std::abs(a2) < 1.0, "a2", a2, "must satisfy |a2| < 1 (poles inside the unit circle)");
  v.require(std::abs(a1) < 1.0 + a2, "a1", a1,
            "must satisfy |a1| < 1 + a2 (poles inside the unit circle)");
  return v.report(error);
}

Biquad::Biquad(const BiquadCoefficients& coefficients) : k_(coefficients) {
  std::string error;
  if (!k_.isValid(&error)) throw std::invalid_argument(error);
}

double Biquad::step(double x) noexcept {
  double y = std::numeric_limits<double>::quiet_NaN();
  static_cast<void>(step(x, y));
  return y;
}

Status Biquad::step(double x, double& y) noexcept {
  if (!std::isfinite(x)) return Status::InvalidInput;
  // Direct form II transposed.
  const double out = k_.b0 * x + state_.s1;
  state_.s1 = k_.b1 * x - k_.a1 * out + state_.s2;
  state_.s2 = k_.b2 * x - k_.a2 * out;
  y = out;
  return Status::Ok;
}

void Biquad::resetTo(double x) noexcept {
  // Steady state for constant input x: y = g x, s2 = b2 x - a2 y, s1 = y - b0 x.
  const double y = dcGain() * x;
  state_.s2 = k_.b2 * x - k_.a2 * y;
  state_.s1 = y - k_.b0 * x;
}

double Biquad::dcGain() const { return (k_.b0 + k_.b1 + k_.b2) / (1.0 + k_.a1 + k_.a2); }

}  // namespace rigbench
