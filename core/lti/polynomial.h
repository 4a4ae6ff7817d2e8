#pragma once
/// @file polynomial.h
/// Real polynomials with coefficients in ascending powers: c[k] multiplies x^k.

#include <complex>
#include <initializer_list>
#include <vector>

namespace rigbench::lti {

/// A real polynomial p(x) = c[0] + c[1] x + ... + c[n] x^n, stored in ascending powers.
/// Leading (highest-power) coefficients that are exactly zero are trimmed on construction, so
/// coefficients().back() is non-zero unless the polynomial is the zero polynomial, which is held
/// as {0}. Coefficients are not checked for finiteness here (see isFinite()); TransferFunction
/// rejects non-finite ones. Value type: copy and move are cheap and defaulted.
class Polynomial {
 public:
  /// The zero polynomial.
  Polynomial();
  /// @param ascending c[k] multiplies x^k; an empty vector gives the zero polynomial.
  Polynomial(
      std::vector<double> ascending);  // NOLINT(google-explicit-constructor): {1, 2} reads well
  /// Same, from a braced list, so that TransferFunction({1.0}, {0.0, 0.0, 0.71}) works.
  Polynomial(std::initializer_list<double> ascending);  // NOLINT(google-explicit-constructor)

  /// k * prod (x - r_i). Complex roots must come in conjugate pairs (to 1e-9 relative).
  /// @throws std::invalid_argument if the roots are not closed under conjugation or are not finite.
  static Polynomial fromRoots(const std::vector<std::complex<double>>& roots, double gain = 1.0);

  /// Degree after trimming; 0 for constants, including the zero polynomial.
  int degree() const;
  /// Ascending coefficients, trimmed (at least one entry).
  const std::vector<double>& coefficients() const { return c_; }
  /// Coefficient of x^degree().
  double leadingCoefficient() const { return c_.back(); }
  /// Coefficient of x^k (0 beyond the degree); k >= 0.
  double coefficient(int k) const;

  /// p(x) by Horner's rule.
  std::complex<double> evaluate(std::complex<double> x) const;
  double evaluate(double x) const;

  Polynomial derivative() const;
  /// All degree() roots (with multiplicity). Roots at exactly x = 0 (zero low-order coefficients)
  /// are returned exactly; the rest are the eigenvalues of the companion matrix. Multiple roots
  /// are split by the usual numerical amount (about eps^(1/m) for multiplicity m).
  /// @throws std::invalid_argument for the zero polynomial or non-finite coefficients.
  std::vector<std::complex<double>> roots() const;

  Polynomial scaled(double k) const;
  bool isZero() const;
  /// True when every coefficient is finite.
  bool isFinite() const;

 private:
  void trim();
  std::vector<double> c_;
};

Polynomial operator+(const Polynomial& a, const Polynomial& b);
Polynomial operator-(const Polynomial& a, const Polynomial& b);
Polynomial operator-(const Polynomial& a);
Polynomial operator*(const Polynomial& a, const Polynomial& b);
/// Exact coefficient equality after trimming.
bool operator==(const Polynomial& a, const Polynomial& b);
bool operator!=(const Polynomial& a, const Polynomial& b);

}  // namespace rigbench::lti
