#include "core/lti/polynomial.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

namespace rigbench::lti {

Polynomial::Polynomial() : c_{0.0} {}

Polynomial::Polynomial(std::vector<double> ascending) : c_(std::move(ascending)) { trim(); }

Polynomial::Polynomial(std::initializer_list<double> ascending) : c_(ascending) { trim(); }

void Polynomial::trim() {
  while (c_.size() > 1 && c_.back() == 0.0) c_.pop_back();
  if (c_.empty()) c_.push_back(0.0);
}

Polynomial Polynomial::fromRoots(const std::vector<std::complex<double>>& roots, double gain) {
  std::vector<std::complex<double>> c{1.0};
  double scale = 1.0;
  for (const auto& r : roots) {
    if (!std::isfinite(r.real()) || !std::isfinite(r.imag())) {
      std::ostringstream msg;
      msg << "Polynomial::fromRoots: root " << r << " is not finite";
      throw std::invalid_argument(msg.str());
    }
    scale = std::max(scale, std::abs(r));
    // Multiply by (x - r).
    c.push_back(0.0);
    for (std::size_t k = c.size() - 1; k > 0; --k) c[k] = c[k - 1] - r * c[k];
    c[0] = -r * c[0];
  }
  std::vector<double> real(c.size());
  double largest = 0.0;
  for (const auto& ck : c) largest = std::max(largest, std::abs(ck));
  for (std::size_t k = 0; k < c.size(); ++k) {
    // A product of conjugate pairs is real; anything left is a caller error.
    if (std::abs(c[k].imag()) > 1e-9 * largest) {
      std::ostringstream msg;
      msg << "Polynomial::fromRoots: the roots are not closed under conjugation (coefficient " << k
          << " has imaginary part " << c[k].imag() << ")";
      throw std::invalid_argument(msg.str());
    }
    real[k] = gain * c[k].real();
  }
  return Polynomial(std::move(real));
}

int Polynomial::degree() const { return static_cast<int>(c_.size()) - 1; }

double Polynomial::coefficient(int k) const {
  return (k >= 0 && k < static_cast<int>(c_.size())) ? c_[static_cast<std::size_t>(k)] : 0.0;
}

std::complex<double> Polynomial::evaluate(std::complex<double> x) const {
  std::complex<double> p = 0.0;
  for (auto it = c_.rbegin(); it != c_.rend(); ++it) p = p * x + *it;
  return p;
}

double Polynomial::evaluate(double x) const {
  double p = 0.0;
  for (auto it = c_.rbegin(); it != c_.rend(); ++it) p = p * x + *it;
  return p;
}

Polynomial Polynomial::derivative() const {
  if (c_.size() <= 1) return Polynomial();
  std::vector<double> d(c_.size() - 1);
  for (std::size_t k = 1; k < c_.size(); ++k) d[k - 1] = static_cast<double>(k) * c_[k];
  return Polynomial(std::move(d));
}

std::vector<std::complex<double>> Polynomial::roots() const {
  if (isZero()) throw std::invalid_argument("Polynomial::roots: the zero polynomial has no roots");
  if (!isFinite()) {
    throw std::invalid_argument("Polynomial::roots: coefficients must be finite");
  }
  std::vector<std::complex<double>> r;
  // Exact roots at zero first: they are the vanishing low-order coefficients.
  std::size_t first = 0;
  while (c_[first] == 0.0) {
    r.emplace_back(0.0, 0.0);
    ++first;
  }
  const int n = degree() - static_cast<int>(first);
  if (n == 0) return r;
  // Companion matrix of the monic remainder; its eigenvalues are the roots.
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  const double lead = c_.back();
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    companion(i, n - 1) = -c_[first + static_cast<std::size_t>(i)] / lead;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
  const Eigen::VectorXcd& values = solver.eigenvalues();
  for (int i = 0; i < n; ++i) r.push_back(values(i));
  return r;
}

Polynomial Polynomial::scaled(double k) const {
  std::vector<double> c = c_;
  for (auto& ck : c) ck *= k;
  return Polynomial(std::move(c));
}

bool Polynomial::isZero() const { return c_.size() == 1 && c_[0] == 0.0; }

bool Polynomial::isFinite() const {
  return std::all_of(c_.begin(), c_.end(), [](double v) { return std::isfinite(v); });
}

Polynomial operator+(const Polynomial& a, const Polynomial& b) {
  const auto& ca = a.coefficients();
  const auto& cb = b.coefficients();
  std::vector<double> c(std::max(ca.size(), cb.size()), 0.0);
  for (std::size_t k = 0; k < ca.size(); ++k) c[k] += ca[k];
  for (std::size_t k = 0; k < cb.size(); ++k) c[k] += cb[k];
  return Polynomial(std::move(c));
}

Polynomial operator-(const Polynomial& a) { return a.scaled(-1.0); }

Polynomial operator-(const Polynomial& a, const Polynomial& b) { return a + (-b); }

Polynomial operator*(const Polynomial& a, const Polynomial& b) {
  const auto& ca = a.coefficients();
  const auto& cb = b.coefficients();
  std::vector<double> c(ca.size() + cb.size() - 1, 0.0);
  for (std::size_t i = 0; i < ca.size(); ++i) {
    for (std::size_t j = 0; j < cb.size(); ++j) c[i + j] += ca[i] * cb[j];
  }
  return Polynomial(std::move(c));
}

bool operator==(const Polynomial& a, const Polynomial& b) {
  return a.coefficients() == b.coefficients();
}

bool operator!=(const Polynomial& a, const Polynomial& b) { return !(a == b); }

}  // namespace rigbench::lti
