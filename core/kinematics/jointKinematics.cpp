#include "core/kinematics/jointKinematics.h"

#include <algorithm>
#include <cmath>

namespace rigbench {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Length of the actuator whose pivot lies at distance lambda, for an angle phi between the pivot
// direction and the arm (law of cosines, eq. 3.1-3.2).
double actuatorLength(double lambda, double r, double phi) {
  return std::sqrt(lambda * lambda + r * r - 2.0 * lambda * r * std::cos(phi));
}

// Cosine of that angle from a length (eq. 3.3-3.4); the caller checks the range.
double cosineFromLength(double lambda, double r, double rho) {
  return (lambda * lambda + r * r - rho * rho) / (2.0 * lambda * r);
}

// arccos with the argument clamped to [-1, 1]; false when it lies beyond the tolerance.
bool clampedAcos(double c, double* angle) {
  if (!(std::fabs(c) <= 1.0 + kDirectKinematicsCosineTolerance)) return false;
  *angle = std::acos(std::clamp(c, -1.0, 1.0));
  return true;
}

}  // namespace

Eigen::Vector2d inverseKinematics(const JointGeometry& geometry, double gamma) noexcept {
  return {actuatorLength(geometry.lambda1(), geometry.r, gamma),
          actuatorLength(geometry.lambda2(), geometry.r, geometry.psi - gamma)};
}

Status directKinematics(const JointGeometry& geometry, const Eigen::Vector2d& rho,
                        DirectKinematicsResult* out) noexcept {
  if (out == nullptr || !rho.allFinite() || !(rho(0) > 0.0) || !(rho(1) > 0.0)) {
    return Status::InvalidInput;
  }
  const double l1 = geometry.lambda1();
  const double l2 = geometry.lambda2();
  const double r = geometry.r;
  const double psi = geometry.psi;

  // The longer actuator is the farther from its own singularity (where d rho / d gamma = 0 and the
  // arccos is ill-conditioned), so it gives the angle; the other only picks the branch.
  const int sensor = rho(0) > rho(1) ? 1 : 2;
  double a = 0.0;
  double first = 0.0;
  double second = 0.0;
  double otherMeasured = 0.0;
  double otherFirst = 0.0;
  double otherSecond = 0.0;
  if (sensor == 1) {
    if (!clampedAcos(cosineFromLength(l1, r, rho(0)), &a)) return Status::InvalidInput;
    first = a;  // eq. 3.3, in [0, pi]
    second = -a;
    otherMeasured = rho(1);
    otherFirst = actuatorLength(l2, r, psi - first);
    otherSecond = actuatorLength(l2, r, psi - second);
  } else {
    if (!clampedAcos(cosineFromLength(l2, r, rho(1)), &a)) return Status::InvalidInput;
    first = psi - a;  // eq. 3.4, in [psi - pi, psi]
    second = psi + a;
    otherMeasured = rho(0);
    otherFirst = actuatorLength(l1, r, first);
    otherSecond = actuatorLength(l1, r, second);
  }
  double gamma = std::fabs(otherFirst - otherMeasured) <= std::fabs(otherSecond - otherMeasured)
                     ? first
                     : second;
  // Report in (psi - pi, pi]: only the branch psi + a can exceed pi.
  if (gamma > kPi) gamma -= 2.0 * kPi;
  if (gamma <= psi - kPi) gamma += 2.0 * kPi;
  out->gamma = gamma;
  out->sensorUsed = sensor;
  return Status::Ok;
}

Eigen::Vector2d jacobian(const JointGeometry& geometry, double gamma) noexcept {
  const double l1 = geometry.lambda1();
  const double l2 = geometry.lambda2();
  const double r = geometry.r;
  const Eigen::Vector2d rho = inverseKinematics(geometry, gamma);
  return {l1 * r * std::sin(gamma) / rho(0), -l2 * r * std::sin(geometry.psi - gamma) / rho(1)};
}

double jointTorque(const Eigen::Vector2d& J, const Eigen::Vector2d& f) noexcept { return J.dot(f); }

double jointVelocity(const Eigen::Vector2d& J, const Eigen::Vector2d& rhoDot) noexcept {
  const double jj = J.squaredNorm();
  if (!(jj > 0.0)) return 0.0;
  return J.dot(rhoDot) / jj;
}

Eigen::Vector2d measuredLengths(const JointGeometry& geometry, const Eigen::Vector2d& lvdt,
                                const Eigen::Vector2d& sensedForce,
                                double loadCellStiffness) noexcept {
  return measuredLengths(geometry, lvdt, sensedForce,
                         Eigen::Vector2d(loadCellStiffness, loadCellStiffness));
}

Eigen::Vector2d measuredLengths(const JointGeometry& geometry, const Eigen::Vector2d& lvdt,
                                const Eigen::Vector2d& sensedForce,
                                const Eigen::Vector2d& loadCellStiffness) noexcept {
  // A pushing force compresses the load cell: subtract its deflection F_s / k_s.
  const Eigen::Vector2d rho0(geometry.rho10, geometry.rho20);
  return rho0 + lvdt - sensedForce.cwiseQuotient(loadCellStiffness);
}

}  // namespace rigbench
