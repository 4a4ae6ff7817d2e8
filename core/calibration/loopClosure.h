#pragma once
/// @file loopClosure.h
/// The loop-closure residual F_B of the joint's two kinematic chains (thesis eq. 3.15) and its
/// partial derivatives (appendix A), the equation the autonomous kinematic calibration solves.
///
/// The law of cosines on chain A gives cos(gamma) (eq. 3.13) and, for gamma > 0, sin(gamma)
/// (eq. 3.14); substituted into chain B's law of cosines (eq. 3.11-3.12):
///
///     c   = (l1^2 + r^2 - rho1^2) / (2 l1 r),   s = sqrt(1 - c^2)
///     F_B = 2 l2 r (cos(psi) c + sin(psi) s) - l2^2 - r^2 + rho2^2
///
/// with rho_i = rho_i0 + rho_im and l_i = k_i + r (m). F_B is 0 (m^2) for every pose of a
/// mechanism with exactly these parameters. Valid only where 0 < gamma < pi (the s > 0 branch).
/// docs/calibration.md restates the derivatives.

#include <array>
#include <string>

#include <Eigen/Core>

#include "core/kinematics/jointGeometry.h"

namespace rigbench {

/// Index of a kinematic parameter in the calibration's parameter vector.
enum class KinematicParameter : int { K1 = 0, K2 = 1, R = 2, Rho10 = 3, Rho20 = 4, Psi = 5 };

/// Number of kinematic parameters (k1, k2, r, rho10, rho20, psi).
inline constexpr int kKinematicParameterCount = 6;

/// Parameter vector [k1, k2, r, rho10, rho20, psi] (m, m, m, m, m, rad).
using KinematicParameterVector = Eigen::Matrix<double, kKinematicParameterCount, 1>;

/// The parameter's name as the thesis and the parameter file write it ("k1", ..., "psi").
const char* kinematicParameterName(KinematicParameter p);
/// The unit of the parameter ("m" or "rad").
const char* kinematicParameterUnit(KinematicParameter p);
/// Parses a name of kinematicParameterName(); returns false for anything else.
bool parseKinematicParameter(const std::string& name, KinematicParameter* out);

/// The geometry as a parameter vector, and back.
KinematicParameterVector toParameterVector(const JointGeometry& g);
JointGeometry toJointGeometry(const KinematicParameterVector& p);

/// One static pose: the measured parts rho_im of the actuator lengths (rho_i = rho_i0 + rho_im),
/// m, e.g. LVDT_i - F_s,i / k_s,i averaged over a dwell.
struct MeasuredPose {
  double rho1m = 0.0;  ///< m
  double rho2m = 0.0;  ///< m
};

/// F_B and its derivatives at one pose.
struct LoopClosureEvaluation {
  double residual = 0.0;              ///< F_B, m^2
  KinematicParameterVector partials;  ///< dF_B / d[k1 k2 r rho10 rho20 psi], m or m^2/rad
  Eigen::Vector2d lengthPartials;     ///< dF_B / d[rho1m rho2m], m
};

/// Templated F_B (eq. 3.15), usable with automatic differentiation (Ceres Jet); returns false
/// (and leaves *residual alone) when rho1 is unreachable for the parameters (|c| >= 1, where
/// the square root of eq. 3.14 is not real or its derivative is infinite).
template <typename T>
bool loopClosureResidual(const T* p, double rho1m, double rho2m, T* residual) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T& k1 = p[0];
  const T& k2 = p[1];
  const T& r = p[2];
  const T rho1 = p[3] + rho1m;
  const T rho2 = p[4] + rho2m;
  const T& psi = p[5];
  const T l1 = k1 + r;
  const T l2 = k2 + r;
  const T c = (l1 * l1 + r * r - rho1 * rho1) / (2.0 * l1 * r);
  const T oneMinusC2 = 1.0 - c * c;
  if (!(oneMinusC2 > 0.0)) return false;
  const T s = sqrt(oneMinusC2);
  *residual = 2.0 * l2 * r * (cos(psi) * c + sin(psi) * s) - l2 * l2 - r * r + rho2 * rho2;
  return true;
}

/// F_B at one pose with the analytic partial derivatives (appendix A, re-derived; target C5
/// checks them against automatic differentiation).
/// @param parameters [k1 k2 r rho10 rho20 psi]; @param pose measured lengths.
/// @param out receives the evaluation; untouched when false is returned.
/// @return false when rho1 is unreachable (see loopClosureResidual).
bool evaluateLoopClosure(const KinematicParameterVector& parameters, const MeasuredPose& pose,
                         LoopClosureEvaluation* out);

}  // namespace rigbench
