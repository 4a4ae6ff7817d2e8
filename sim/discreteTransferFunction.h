#pragma once
/// @file discreteTransferFunction.h
/// A fixed-order SISO discrete transfer function
///   H(z) = (b0 + b1 z^-1 + ... + bN z^-N) / (1 + a1 z^-1 + ... + aN z^-N),
/// run in transposed direct form II with its memory in a std::array (no allocation).

#include <array>
#include <complex>
#include <cstddef>

namespace rigbench::sim {

template <std::size_t N>
class DiscreteTransferFunction {
 public:
  using Coefficients = std::array<double, N + 1>;

  DiscreteTransferFunction() = default;
  /// @param b numerator in powers of z^-1; @param a denominator, a[0] must be 1 (normalised).
  DiscreteTransferFunction(const Coefficients& b, const Coefficients& a) : b_(b), a_(a) {}

  /// One sample: returns y[k] for input u[k].
  /// @note real-time safe: no allocation, no locks, no I/O.
  double step(double u) {
    const double y = b_[0] * u + z_[0];
    for (std::size_t i = 0; i + 1 < N; ++i) z_[i] = z_[i + 1] + b_[i + 1] * u - a_[i + 1] * y;
    z_[N - 1] = b_[N] * u - a_[N] * y;
    return y;
  }

  /// Sets the memory to the steady state of a constant input u (output dcGain() u).
  void reset(double u) {
    const double y = dcGain() * u;
    for (std::size_t i = 0; i < N; ++i) {
      double sum = 0.0;
      for (std::size_t j = i + 1; j <= N; ++j) sum += b_[j] * u - a_[j] * y;
      z_[i] = sum;
    }
  }

  /// H(1).
  double dcGain() const { return response(std::complex<double>(1.0, 0.0)).real(); }

  /// H(z) at any complex z (z^-1 powers evaluated directly).
  std::complex<double> response(std::complex<double> z) const {
    std::complex<double> num = 0.0;
    std::complex<double> den = 0.0;
    std::complex<double> power = 1.0;
    const std::complex<double> inverse = 1.0 / z;
    for (std::size_t i = 0; i <= N; ++i) {
      num += b_[i] * power;
      den += a_[i] * power;
      power *= inverse;
    }
    return num / den;
  }

  const Coefficients& numerator() const { return b_; }
  const Coefficients& denominator() const { return a_; }

 private:
  Coefficients b_{};
  Coefficients a_{};
  std::array<double, N> z_{};
};

}  // namespace rigbench::sim
