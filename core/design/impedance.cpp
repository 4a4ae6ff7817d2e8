#include "core/design/impedance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rigbench {

using lti::Polynomial;
using lti::TransferFunction;

TransferFunction disturbanceAdmittance(const TransferFunction& loop,
                                       const TransferFunction& plant) {
  if (loop.domain() != lti::Domain::Continuous || plant.domain() != lti::Domain::Continuous) {
    throw std::invalid_argument("disturbanceAdmittance: loop and plant must be continuous");
  }
  // s G / (1 + L) = s nG dL / (dG (dL + nL)); the double integrator leaves factors of s in both.
  const Polynomial& nl = loop.numerator();
  const Polynomial& dl = loop.denominator();
  Polynomial num = Polynomial({0.0, 1.0}) * plant.numerator() * dl;
  Polynomial den = plant.denominator() * (dl + nl);
  // Cancel common factors of s (the double integrator gives them).
  auto lowest = [](const Polynomial& p) {
    std::size_t k = 0;
    while (k < p.coefficients().size() && p.coefficients()[k] == 0.0) ++k;
    return k;
  };
  const std::size_t common = std::min(lowest(num), lowest(den));
  if (common > 0) {
    std::vector<double> n(num.coefficients().begin() + static_cast<long>(common),
                          num.coefficients().end());
    std::vector<double> d(den.coefficients().begin() + static_cast<long>(common),
                          den.coefficients().end());
    num = Polynomial(n);
    den = Polynomial(d);
  }
  return TransferFunction(num, den);
}

double staticCompliance(const TransferFunction& loop, const TransferFunction& plant) {
  // gamma / tau_d = G / (1 + L) = admittance / s.
  const TransferFunction y = disturbanceAdmittance(loop, plant);
  const auto& n = y.numerator().coefficients();
  const auto& d = y.denominator().coefficients();
  // y(s) ~ (n1 s) / d0 near 0 when n0 = 0; compliance = n1 / d0.
  if (d.empty() || d[0] == 0.0) return std::numeric_limits<double>::infinity();
  if (!n.empty() && n[0] != 0.0) return std::numeric_limits<double>::infinity();
  return n.size() > 1 ? n[1] / d[0] : 0.0;
}

SecondOrderApproximation lowOrderApproximation(const Polynomial& denominator) {
  const auto& a = denominator.coefficients();
  const double a0 = a.size() > 0 ? a[0] : 0.0;
  const double a1 = a.size() > 1 ? a[1] : 0.0;
  const double a2 = a.size() > 2 ? a[2] : 0.0;
  if (!(a0 * a2 > 0.0)) {
    std::ostringstream m;
    m << "lowOrderApproximation: a0 = " << a0 << " and a2 = " << a2
      << " must be non-zero with the same sign";
    throw std::invalid_argument(m.str());
  }
  return SecondOrderApproximation{std::sqrt(a0 / a2), a1 / (2.0 * std::sqrt(a0 * a2))};
}

}  // namespace rigbench
