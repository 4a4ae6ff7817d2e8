#pragma once
/// @file transferFunction.h
/// Single-input single-output rational transfer functions, continuous (in s) or discrete (in z).

#include <complex>
#include <vector>

#include "core/lti/polynomial.h"

namespace rigbench::lti {

enum class Domain { Continuous, Discrete };

/// H = numerator / denominator, both polynomials in ascending powers of s (continuous) or of z
/// (discrete). Always proper (deg num <= deg den), with finite coefficients and a non-zero
/// denominator; no cancellation of common roots is done. Value type (copyable).
class TransferFunction {
 public:
  /// A continuous transfer function num(s)/den(s).
  /// @throws std::invalid_argument if den is zero, a coefficient is not finite, or
  ///         deg num > deg den (the message gives both degrees).
  TransferFunction(Polynomial numerator, Polynomial denominator);

  /// A discrete transfer function num(z)/den(z), polynomials in ascending powers of z.
  /// @param sampleTime [s], > 0.
  /// @throws std::invalid_argument as the constructor, and for sampleTime <= 0 or not finite.
  static TransferFunction discrete(Polynomial numerator, Polynomial denominator, double sampleTime);

  /// gain * prod (x - zeros) / prod (x - poles), x = s or z.
  /// @param sampleTime [s]: must be 0 for Domain::Continuous and > 0 for Domain::Discrete.
  /// @throws std::invalid_argument for non-conjugate roots, more zeros than poles, bad sampleTime.
  static TransferFunction fromZPK(const std::vector<std::complex<double>>& zeros,
                                  const std::vector<std::complex<double>>& poles, double gain,
                                  Domain domain = Domain::Continuous, double sampleTime = 0.0);

  /// A static gain k in the given domain.
  static TransferFunction gain(double k, Domain domain = Domain::Continuous,
                               double sampleTime = 0.0);

  const Polynomial& numerator() const { return num_; }
  const Polynomial& denominator() const { return den_; }
  Domain domain() const { return domain_; }
  bool isDiscrete() const { return domain_ == Domain::Discrete; }
  /// [s]; 0 for continuous transfer functions.
  double sampleTime() const { return sampleTime_; }

  /// H at a point of the complex plane (s or z). Infinite/NaN at a pole.
  std::complex<double> evaluate(std::complex<double> x) const;
  /// H(j w) (continuous) or H(exp(j w T)) (discrete). @param omegaRadPerS [rad/s].
  std::complex<double> frequencyResponse(double omegaRadPerS) const;

  std::vector<std::complex<double>> poles() const;
  /// Finite zeros (roots of the numerator); empty for a constant numerator.
  std::vector<std::complex<double>> zeros() const;

  /// H(0) (continuous) or H(1) (discrete). Common roots of numerator and denominator at that
  /// point are cancelled first; +infinity when a pole remains there (integrator).
  double dcGain() const;
  /// All poles strictly in the open left half plane (continuous) or strictly inside the unit
  /// circle (discrete). Poles on the boundary (integrators) are not stable.
  bool isStable() const;

  TransferFunction scaled(double k) const;
  /// deg den - deg num (>= 0).
  int relativeDegree() const { return den_.degree() - num_.degree(); }

 private:
  TransferFunction(Polynomial numerator, Polynomial denominator, Domain domain, double sampleTime);
  Polynomial num_;
  Polynomial den_;
  Domain domain_ = Domain::Continuous;
  double sampleTime_ = 0.0;
};

/// a b. @throws std::invalid_argument when the domains or sample times differ.
TransferFunction series(const TransferFunction& a, const TransferFunction& b);
/// a + b. @throws std::invalid_argument when the domains or sample times differ.
TransferFunction parallel(const TransferFunction& a, const TransferFunction& b);
/// forward / (1 - sign forward backward); sign = -1 is negative feedback.
/// @throws std::invalid_argument when domains/sample times differ, sign is not +-1, or the
///         closed loop is not proper (1 - sign F B vanishes at infinity).
TransferFunction feedback(const TransferFunction& forward, const TransferFunction& backward,
                          int sign = -1);
/// L / (1 + L): unity negative feedback.
TransferFunction unityFeedback(const TransferFunction& loop);

TransferFunction operator*(const TransferFunction& a, const TransferFunction& b);
TransferFunction operator+(const TransferFunction& a, const TransferFunction& b);

}  // namespace rigbench::lti
