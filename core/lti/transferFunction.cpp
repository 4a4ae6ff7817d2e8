#include "core/lti/transferFunction.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rigbench::lti {
namespace {

void checkPolynomial(const Polynomial& p, const char* what, const char* where) {
  const auto& c = p.coefficients();
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!std::isfinite(c[k])) {
      std::ostringstream msg;
      msg << where << ": " << what << " coefficient " << k << " = " << c[k] << ": must be finite";
      throw std::invalid_argument(msg.str());
    }
  }
}

// Divides p by (x - r) for a real root r (synthetic division, remainder dropped).
Polynomial deflate(const Polynomial& p, double r) {
  const auto& c = p.coefficients();
  if (c.size() <= 1) return Polynomial();
  std::vector<double> q(c.size() - 1);
  double carry = 0.0;
  for (std::size_t k = c.size() - 1; k > 0; --k) {
    carry = c[k] + carry * r;
    q[k - 1] = carry;
  }
  return Polynomial(std::move(q));
}

bool sameSampleTime(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}

void checkCompatible(const TransferFunction& a, const TransferFunction& b, const char* where) {
  if (a.domain() != b.domain()) {
    throw std::invalid_argument(std::string(where) +
                                ": cannot combine a continuous and a discrete transfer function");
  }
  if (a.isDiscrete() && !sameSampleTime(a.sampleTime(), b.sampleTime())) {
    std::ostringstream msg;
    msg << where << ": sample times differ (" << a.sampleTime() << " s and " << b.sampleTime()
        << " s)";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

TransferFunction::TransferFunction(Polynomial numerator, Polynomial denominator)
    : TransferFunction(std::move(numerator), std::move(denominator), Domain::Continuous, 0.0) {}

TransferFunction::TransferFunction(Polynomial numerator, Polynomial denominator, Domain domain,
                                   double sampleTime)
    : num_(std::move(numerator)),
      den_(std::move(denominator)),
      domain_(domain),
      sampleTime_(sampleTime) {
  const char* where = "TransferFunction";
  checkPolynomial(num_, "numerator", where);
  checkPolynomial(den_, "denominator", where);
  if (den_.isZero()) throw std::invalid_argument("TransferFunction: denominator is zero");
  if (num_.degree() > den_.degree()) {
    std::ostringstream msg;
    msg << "TransferFunction: not proper: numerator degree " << num_.degree()
        << " > denominator degree " << den_.degree();
    throw std::invalid_argument(msg.str());
  }
  if (domain_ == Domain::Discrete && !(sampleTime_ > 0.0 && std::isfinite(sampleTime_))) {
    std::ostringstream msg;
    msg << "TransferFunction: sampleTime = " << sampleTime_ << ": must be finite and > 0";
    throw std::invalid_argument(msg.str());
  }
  if (domain_ == Domain::Continuous && sampleTime_ != 0.0) {
    std::ostringstream msg;
    msg << "TransferFunction: sampleTime = " << sampleTime_
        << ": must be 0 for a continuous transfer function";
    throw std::invalid_argument(msg.str());
  }
}

TransferFunction TransferFunction::discrete(Polynomial numerator, Polynomial denominator,
                                            double sampleTime) {
  return TransferFunction(std::move(numerator), std::move(denominator), Domain::Discrete,
                          sampleTime);
}

TransferFunction TransferFunction::fromZPK(const std::vector<std::complex<double>>& zeros,
                                           const std::vector<std::complex<double>>& poles,
                                           double gain, Domain domain, double sampleTime) {
  return TransferFunction(Polynomial::fromRoots(zeros, gain), Polynomial::fromRoots(poles), domain,
                          sampleTime);
}

TransferFunction TransferFunction::gain(double k, Domain domain, double sampleTime) {
  return TransferFunction(Polynomial({k}), Polynomial({1.0}), domain, sampleTime);
}

std::complex<double> TransferFunction::evaluate(std::complex<double> x) const {
  return num_.evaluate(x) / den_.evaluate(x);
}

std::complex<double> TransferFunction::frequencyResponse(double omegaRadPerS) const {
  if (isDiscrete()) return evaluate(std::polar(1.0, omegaRadPerS * sampleTime_));
  return evaluate(std::complex<double>(0.0, omegaRadPerS));
}

std::vector<std::complex<double>> TransferFunction::poles() const { return den_.roots(); }

std::vector<std::complex<double>> TransferFunction::zeros() const {
  if (num_.isZero() || num_.degree() == 0) return {};
  return num_.roots();
}

double TransferFunction::dcGain() const {
  const double x = isDiscrete() ? 1.0 : 0.0;
  Polynomial n = num_;
  Polynomial d = den_;
  // Cancel common factors (x - point) so that e.g. s/s has DC gain 1.
  auto vanishes = [x](const Polynomial& p) {
    double scale = 0.0;
    for (double c : p.coefficients()) scale += std::abs(c);
    return std::abs(p.evaluate(x)) <= 1e-12 * scale;
  };
  while (!n.isZero() && d.degree() > 0 && vanishes(n) && vanishes(d)) {
    n = deflate(n, x);
    d = deflate(d, x);
  }
  const double dv = d.evaluate(x);
  const double nv = n.evaluate(x);
  if (vanishes(d)) {
    if (nv == 0.0) return std::numeric_limits<double>::quiet_NaN();
    return std::numeric_limits<double>::infinity();
  }
  return nv / dv;
}

bool TransferFunction::isStable() const {
  for (const auto& p : poles()) {
    if (isDiscrete() ? !(std::abs(p) < 1.0) : !(p.real() < 0.0)) return false;
  }
  return true;
}

TransferFunction TransferFunction::scaled(double k) const {
  return TransferFunction(num_.scaled(k), den_, domain_, sampleTime_);
}

TransferFunction series(const TransferFunction& a, const TransferFunction& b) {
  checkCompatible(a, b, "series");
  if (a.isDiscrete()) {
    return TransferFunction::discrete(a.numerator() * b.numerator(),
                                      a.denominator() * b.denominator(), a.sampleTime());
  }
  return TransferFunction(a.numerator() * b.numerator(), a.denominator() * b.denominator());
}

TransferFunction parallel(const TransferFunction& a, const TransferFunction& b) {
  checkCompatible(a, b, "parallel");
  Polynomial num = a.numerator() * b.denominator() + b.numerator() * a.denominator();
  Polynomial den = a.denominator() * b.denominator();
  if (a.isDiscrete()) return TransferFunction::discrete(num, den, a.sampleTime());
  return TransferFunction(num, den);
}

TransferFunction feedback(const TransferFunction& forward, const TransferFunction& backward,
                          int sign) {
  checkCompatible(forward, backward, "feedback");
  if (sign != -1 && sign != 1) {
    std::ostringstream msg;
    msg << "feedback: sign = " << sign << ": must be -1 (negative) or +1 (positive)";
    throw std::invalid_argument(msg.str());
  }
  // F/(1 - sign F B) = nF dB / (dF dB - sign nF nB).
  Polynomial num = forward.numerator() * backward.denominator();
  Polynomial den = forward.denominator() * backward.denominator() -
                   (forward.numerator() * backward.numerator()).scaled(static_cast<double>(sign));
  if (den.isZero() || num.degree() > den.degree()) {
    throw std::invalid_argument(
        "feedback: the closed loop is not proper (1 - sign F B vanishes at infinity)");
  }
  if (forward.isDiscrete()) return TransferFunction::discrete(num, den, forward.sampleTime());
  return TransferFunction(num, den);
}

TransferFunction unityFeedback(const TransferFunction& loop) {
  return feedback(loop, TransferFunction::gain(1.0, loop.domain(), loop.sampleTime()));
}

TransferFunction operator*(const TransferFunction& a, const TransferFunction& b) {
  return series(a, b);
}

TransferFunction operator+(const TransferFunction& a, const TransferFunction& b) {
  return parallel(a, b);
}

}  // namespace rigbench::lti
