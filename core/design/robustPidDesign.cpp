#include "core/design/robustPidDesign.h"

#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "core/common/validation.h"

namespace rigbench {

bool PidGains::isValid(std::string* error) const {
  Validator v("PidGains");
  v.positive("kp", kp).positive("kd", kd).positive("ki", ki);
  if (v.ok()) {
    // Routh-Hurwitz for s^3 + kd s^2 + kp s + ki with positive coefficients.
    v.require(kd * kp > ki, "ki", ki, "must be < kp * kd for a stable loop on the nominal plant");
  }
  return v.report(error);
}

bool RobustPidSpec::isValid(std::string* error) const {
  std::string inner_error;
  Validator v("RobustPidSpec");
  if (!inner.isValid(&inner_error)) v.require(false, "inner.kp", inner.kp, inner_error);
  for (std::size_t i = 0; i < robustPoles.size(); ++i) {
    const auto& p = robustPoles[i];
    const std::string field = "robustPoles[" + std::to_string(i) + "].real";
    v.require(std::isfinite(p.real()) && std::isfinite(p.imag()) && p.real() < 0.0, field.c_str(),
              p.real(), "every robust pole must be finite with real part < 0");
  }
  // Conjugate symmetry: the characteristic polynomial must have real coefficients.
  const std::complex<double> sum = robustPoles[0] + robustPoles[1] + robustPoles[2];
  const std::complex<double> product = robustPoles[0] * robustPoles[1] * robustPoles[2];
  const std::complex<double> pairs = robustPoles[0] * robustPoles[1] +
                                     robustPoles[0] * robustPoles[2] +
                                     robustPoles[1] * robustPoles[2];
  const double scale = 1.0 + std::abs(product);
  v.require(std::abs(sum.imag()) + std::abs(pairs.imag()) + std::abs(product.imag()) < 1e-9 * scale,
            "robustPoles[0].imag", robustPoles[0].imag(),
            "complex poles must come in conjugate pairs");
  return v.report(error);
}

RobustPidDesign designRobustPid(const RobustPidSpec& spec) {
  std::string error;
  if (!spec.isValid(&error)) throw std::invalid_argument(error);
  const double kp = spec.inner.kp;
  const double kd = spec.inner.kd;

  // eq. 5.26: xi = [int y, y, y'], xi' = G xi + H s.
  Eigen::Matrix3d g;
  g << 0, 1, 0, 0, 0, 1, 0, -kp, -kd;
  const Eigen::Vector3d h(0, 0, kp);

  // Desired characteristic polynomial q(s) = s^3 + q2 s^2 + q1 s + q0.
  const auto& p = spec.robustPoles;
  const double q2 = -(p[0] + p[1] + p[2]).real();
  const double q1 = (p[0] * p[1] + p[0] * p[2] + p[1] * p[2]).real();
  const double q0 = -(p[0] * p[1] * p[2]).real();

  // Ackermann: K = [0 0 1] C^-1 q(G), C = [H GH G^2H] (full rank since Kp != 0, eq. 5.29).
  Eigen::Matrix3d controllability;
  controllability << h, g * h, g * g * h;
  const Eigen::Matrix3d qg = g * g * g + q2 * g * g + q1 * g + q0 * Eigen::Matrix3d::Identity();
  const Eigen::RowVector3d k = Eigen::RowVector3d(0, 0, 1) * controllability.inverse() * qg;

  RobustPidDesign design;
  design.k1 = k(0);
  design.k2 = k(1);
  design.k3 = k(2);
  design.gains.kp = kp + kp * design.k2;
  design.gains.kd = kd + kp * design.k3;
  design.gains.ki = kp * design.k1;
  return design;
}

lti::Polynomial pidControllerNumerator(const PidGains& gains, double inertiaEstimate) {
  std::string error;
  if (!gains.isValid(&error)) throw std::invalid_argument(error);
  Validator("pidController").positive("inertiaEstimate", inertiaEstimate).throwIfInvalid();
  const double i = inertiaEstimate;
  return lti::Polynomial({i * gains.ki, i * gains.kp, i * gains.kd});
}

lti::TransferFunction pidLoop(const PidGains& gains, double inertiaEstimate, double inertia) {
  Validator("pidLoop").positive("inertia", inertia).throwIfInvalid();
  return lti::TransferFunction(pidControllerNumerator(gains, inertiaEstimate),
                               lti::Polynomial({0.0, 0.0, 0.0, inertia}));
}

lti::TransferFunction pidDiscreteEquivalent(const PidGains& gains, double inertiaEstimate,
                                            double sampleTime) {
  std::string error;
  if (!gains.isValid(&error)) throw std::invalid_argument(error);
  Validator("pidDiscreteEquivalent")
      .positive("inertiaEstimate", inertiaEstimate)
      .positive("sampleTime", sampleTime)
      .throwIfInvalid();
  const double i = inertiaEstimate, t = sampleTime;
  const double p = i * gains.kp, d = i * gains.kd / t, k = i * gains.ki * t;
  // Over z (z - 1): p z (z - 1) + d (z - 1)^2 + k z^2.
  return lti::TransferFunction::discrete(lti::Polynomial({d, -p - 2.0 * d, p + d + k}),
                                         lti::Polynomial({0.0, -1.0, 1.0}), t);
}

}  // namespace rigbench
