#include "core/allocation/forceAllocation.h"

#include <cmath>

namespace rigbench {

namespace {

// Below this magnitude a null-space component cannot move its actuator's force.
constexpr double kNullComponentZero = 1e-12;

double sgn(double x) { return x < 0.0 ? -1.0 : 1.0; }  // sgn(0) = +1 (eq. 4.30)

}  // namespace

Status minimumTwoNorm(const Eigen::Vector2d& J, double tau, Eigen::Vector2d* f) noexcept {
  if (f == nullptr || !J.allFinite() || !std::isfinite(tau)) return Status::InvalidInput;
  const double jj = J.squaredNorm();
  if (!(std::sqrt(jj) >= kSingularJacobianNorm)) return Status::Singular;
  *f = (tau / jj) * J;
  return Status::Ok;
}

Status minimumInfinityNorm(const Eigen::Vector2d& J, double tau, Eigen::Vector2d* f) noexcept {
  if (f == nullptr || !J.allFinite() || !std::isfinite(tau)) return Status::InvalidInput;
  const double sum = std::fabs(J(0)) + std::fabs(J(1));
  if (!(sum >= kSingularJacobianNorm)) return Status::Singular;
  const double magnitude = tau / sum;
  *f = Eigen::Vector2d(magnitude * sgn(J(0)), magnitude * sgn(J(1)));
  return Status::Ok;
}

Eigen::Vector2d nullSpaceDirection(const Eigen::Vector2d& J) noexcept {
  const double norm = J.norm();
  if (!std::isfinite(norm) || !(norm >= kSingularJacobianNorm)) return Eigen::Vector2d::Zero();
  return Eigen::Vector2d(-J(1), J(0)) / norm;
}

Status addPreload(const Eigen::Vector2d& J, double preloadN, Eigen::Vector2d* f) noexcept {
  if (f == nullptr || !J.allFinite() || !std::isfinite(preloadN) || !f->allFinite()) {
    return Status::InvalidInput;
  }
  if (!(J.norm() >= kSingularJacobianNorm)) return Status::Singular;
  *f += preloadN * nullSpaceDirection(J);
  return Status::Ok;
}

Status variableBandwidth(const Eigen::Vector2d& J, const Eigen::Vector2d& fc, double Fa,
                         VariableBandwidthResult* out, double maxNullForce) noexcept {
  if (out == nullptr || !J.allFinite() || !fc.allFinite() || !std::isfinite(Fa) || !(Fa >= 0.0) ||
      !(maxNullForce > 0.0)) {
    return Status::InvalidInput;
  }
  if (!(J.norm() >= kSingularJacobianNorm)) return Status::Singular;
  const Eigen::Vector2d n = nullSpaceDirection(J);

  // |fc_i + F n_i| >= Fa  <=>  F outside the open interval (low_i, high_i) whose ends are
  // (+-Fa - fc_i) / n_i. An actuator with n_i = 0 keeps fc_i whatever F is.
  bool movable[2] = {false, false};
  double low[2] = {0.0, 0.0};
  double high[2] = {0.0, 0.0};
  bool unreachable = false;
  for (int i = 0; i < 2; ++i) {
    if (std::fabs(n(i)) > kNullComponentZero) {
      movable[i] = true;
      const double a = (-Fa - fc(i)) / n(i);
      const double b = (Fa - fc(i)) / n(i);
      low[i] = std::fmin(a, b);
      high[i] = std::fmax(a, b);
    } else if (std::fabs(fc(i)) < Fa) {
      unreachable = true;
    }
  }
  auto admissible = [&](double F) {
    for (int i = 0; i < 2; ++i) {
      if (movable[i] && low[i] < F && F < high[i]) return false;
    }
    return true;
  };

  // The admissible set is the complement of (at most) two open intervals, so when 0 is excluded
  // the admissible point nearest 0 is an end of one interval that the other does not contain.
  double nullForce = 0.0;
  int binding = 0;
  if (!admissible(0.0)) {
    bool found = false;
    for (int i = 0; i < 2; ++i) {
      if (!movable[i]) continue;
      for (double candidate : {low[i], high[i]}) {
        if (!admissible(candidate)) continue;
        const bool better = !found || std::fabs(candidate) < std::fabs(nullForce) ||
                            (std::fabs(candidate) == std::fabs(nullForce) && candidate > nullForce);
        if (better) {
          nullForce = candidate;
          binding = i + 1;
          found = true;
        }
      }
    }
    if (!found) return Status::Error;  // cannot happen: the union of the intervals is bounded
  }

  Status status = unreachable ? Status::Saturated : Status::Ok;
  if (std::fabs(nullForce) > maxNullForce) {
    nullForce = std::copysign(maxNullForce, nullForce);
    status = Status::Saturated;
  }
  out->nullForce = nullForce;
  out->force = fc + nullForce * n;
  out->bindingActuator = binding;
  return status;
}

}  // namespace rigbench
