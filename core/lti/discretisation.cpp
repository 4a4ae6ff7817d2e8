#include "core/lti/discretisation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/lti/stateSpace.h"

namespace rigbench::lti {
namespace {

constexpr double kPi = 3.14159265358979323846;

void checkInput(const TransferFunction& continuous, double sampleTime, const char* where) {
  if (continuous.isDiscrete()) {
    throw std::invalid_argument(std::string(where) + ": the transfer function is already discrete");
  }
  if (!(sampleTime > 0.0) || !std::isfinite(sampleTime)) {
    std::ostringstream msg;
    msg << where << ": sampleTime = " << sampleTime << ": must be finite and > 0";
    throw std::invalid_argument(msg.str());
  }
}

// (z - 1)^i (z + 1)^j in ascending powers of z.
Polynomial bilinearTerm(int i, int j) {
  Polynomial p({1.0});
  for (int k = 0; k < i; ++k) p = p * Polynomial({-1.0, 1.0});
  for (int k = 0; k < j; ++k) p = p * Polynomial({1.0, 1.0});
  return p;
}

// Coefficients of a polynomial of degree <= n from its values at the n+1 roots of unity.
std::vector<double> interpolateOnUnitCircle(const std::vector<std::complex<double>>& values) {
  const std::size_t m = values.size();
  std::vector<double> c(m);
  for (std::size_t j = 0; j < m; ++j) {
    std::complex<double> sum = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      sum += values[k] *
             std::polar(1.0, -2.0 * kPi * static_cast<double>(j * k % m) / static_cast<double>(m));
    }
    c[j] = sum.real() / static_cast<double>(m);
  }
  return c;
}

}  // namespace

TransferFunction tustin(const TransferFunction& continuous, double sampleTime,
                        double prewarpRadPerS) {
  checkInput(continuous, sampleTime, "tustin");
  double c = 2.0 / sampleTime;
  if (prewarpRadPerS != 0.0) {
    if (!(prewarpRadPerS > 0.0 && prewarpRadPerS < kPi / sampleTime)) {
      std::ostringstream msg;
      msg << "tustin: prewarpRadPerS = " << prewarpRadPerS
          << ": must lie in (0, pi/Ts = " << kPi / sampleTime << ") or be 0 for none";
      throw std::invalid_argument(msg.str());
    }
    c = prewarpRadPerS / std::tan(prewarpRadPerS * sampleTime / 2.0);
  }
  // Multiply num(s) and den(s) by (z + 1)^n after substituting s = c (z - 1)/(z + 1).
  const int n = continuous.denominator().degree();
  auto substitute = [&](const Polynomial& p) {
    Polynomial out;
    double ck = 1.0;
    for (int k = 0; k <= p.degree(); ++k) {
      out = out + bilinearTerm(k, n - k).scaled(p.coefficient(k) * ck);
      ck *= c;
    }
    return out;
  };
  Polynomial num = substitute(continuous.numerator());
  Polynomial den = substitute(continuous.denominator());
  const double lead = den.leadingCoefficient();
  return TransferFunction::discrete(num.scaled(1.0 / lead), den.scaled(1.0 / lead), sampleTime);
}

TransferFunction zeroOrderHold(const TransferFunction& continuous, double sampleTime) {
  checkInput(continuous, sampleTime, "zeroOrderHold");
  const StateSpace ss = toStateSpace(continuous);
  const int n = static_cast<int>(ss.a.rows());
  if (n == 0) return TransferFunction::gain(ss.d, Domain::Discrete, sampleTime);
  // exp([[A, B], [0, 0]] Ts) = [[Ad, Bd], [0, 1]].
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
  augmented.topLeftCorner(n, n) = ss.a * sampleTime;
  augmented.topRightCorner(n, 1) = ss.b * sampleTime;
  const Eigen::MatrixXd e = augmented.exp();
  const Eigen::MatrixXd ad = e.topLeftCorner(n, n);
  const Eigen::VectorXd bd = e.topRightCorner(n, 1);
  // Denominator det(zI - Ad): a polynomial of degree n, evaluated at the roots of unity (LU
  // determinants, fine even with poles on the unit circle) and interpolated; it is monic.
  const std::size_t m = static_cast<std::size_t>(n) + 1;
  std::vector<std::complex<double>> denValues(m);
  const Eigen::MatrixXcd adc = ad.cast<std::complex<double>>();
  for (std::size_t k = 0; k < m; ++k) {
    const std::complex<double> z =
        std::polar(1.0, 2.0 * kPi * static_cast<double>(k) / static_cast<double>(m));
    denValues[k] = (z * Eigen::MatrixXcd::Identity(n, n) - adc).partialPivLu().determinant();
  }
  std::vector<double> den = interpolateOnUnitCircle(denValues);
  den[m - 1] = 1.0;
  // Numerator from the Markov parameters h0 = D, hk = C Ad^(k-1) Bd: G(z) den(z) is a polynomial,
  // so num_(n-j) = sum_(i=0..j) den_(n-i) h_(j-i). This avoids subtracting two nearly equal
  // determinants (B Ts^2-small against O(1)).
  std::vector<double> h{ss.d};
  Eigen::VectorXd power = bd;
  for (std::size_t k = 1; k < m; ++k) {
    h.push_back(ss.c.dot(power));
    power = ad * power;
  }
  std::vector<double> num(m, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    double sum = 0.0;
    for (std::size_t i = 0; i <= j; ++i) sum += den[m - 1 - i] * h[j - i];
    num[m - 1 - j] = sum;
  }
  return TransferFunction::discrete(Polynomial(num), Polynomial(den), sampleTime);
}

}  // namespace rigbench::lti
