#include "app/cli/textFormat.h"

#include <cmath>
#include <cstdio>
#include <vector>

namespace rigbench::cli {

std::string formatNumber(double value, int digits) {
  if (std::isnan(value)) return "none";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string formatComplex(std::complex<double> value, int digits) {
  if (value.imag() == 0.0) return formatNumber(value.real(), digits);
  return formatNumber(value.real(), digits) + (value.imag() < 0 ? " - " : " + ") +
         formatNumber(std::abs(value.imag()), digits) + "j";
}

namespace {
// Terms in the given order of powers; `power(k)` renders the variable to the k-th power.
template <typename PowerName>
std::string joinTerms(const std::vector<double>& c, const std::vector<int>& order,
                      PowerName power) {
  std::string out;
  for (int k : order) {
    const double a = c[static_cast<std::size_t>(k)];
    if (a == 0.0) continue;
    const std::string name = power(k);
    const double shown = out.empty() ? a : std::abs(a);
    if (!out.empty()) out += a < 0 ? " - " : " + ";
    if (name.empty()) {
      out += formatNumber(shown, 7);
    } else if (shown == 1.0) {
      out += name;
    } else if (shown == -1.0) {
      out += "-" + name;
    } else {
      out += formatNumber(shown, 7) + " " + name;
    }
  }
  return out.empty() ? "0" : out;
}
}  // namespace

std::string formatPolynomial(const lti::Polynomial& p, const std::string& variable) {
  const std::vector<double>& c = p.coefficients();
  std::vector<int> order;
  for (int k = static_cast<int>(c.size()) - 1; k >= 0; --k) order.push_back(k);
  return joinTerms(c, order, [&](int k) {
    if (k == 0) return std::string();
    if (k == 1) return variable;
    return variable + "^" + std::to_string(k);
  });
}

std::string formatTransferFunction(const lti::TransferFunction& tf) {
  if (!tf.isDiscrete()) {
    return "(" + formatPolynomial(tf.numerator(), "s") + ") / (" +
           formatPolynomial(tf.denominator(), "s") + ")";
  }
  // Discrete: divide by z^n (n = denominator degree) to show powers of z^-1, the form a
  // difference equation is written in.
  const int n = tf.denominator().degree();
  auto inverse = [n](const lti::Polynomial& p) {
    std::vector<double> c(static_cast<std::size_t>(n + 1), 0.0);
    for (int k = 0; k <= p.degree(); ++k) c[static_cast<std::size_t>(n - k)] = p.coefficient(k);
    return c;
  };
  auto render = [](const std::vector<double>& c) {
    std::vector<int> order;
    for (int k = 0; k < static_cast<int>(c.size()); ++k) order.push_back(k);
    return joinTerms(c, order, [](int k) {
      if (k == 0) return std::string();
      if (k == 1) return std::string("z^-1");
      return "z^-" + std::to_string(k);
    });
  };
  return "(" + render(inverse(tf.numerator())) + ") / (" + render(inverse(tf.denominator())) + ")";
}

}  // namespace rigbench::cli
