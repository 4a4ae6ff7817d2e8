#pragma once
/// @file kinematicCalibration.h
/// Autonomous kinematic calibration of the joint (thesis section 3.3, appendix B): the parameters
/// (k1, k2, r, rho10, rho20, psi) that make the loop-closure residual F_B (eq. 3.15) vanish over M
/// static poses of measured actuator lengths, found by Levenberg-Marquardt (Ceres, with the
/// analytic derivatives of loopClosure.h) with a chosen set of parameters held fixed.
///
/// The result says how good the fit is: standard deviations from the covariance, the residual per
/// pose, the condition of the problem and which parameters it leaves poorly determined, whether the
/// solver converged and whether the residual matches the stated sensor noise. A fit that fails any
/// of these checks is marked refused, with the reasons in numbers (docs/calibration.md).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calibration/loopClosure.h"
#include "core/kinematics/jointGeometry.h"

namespace rigbench {

/// How each pose's F_B is weighted in the least squares.
enum class LoopClosureWeighting {
  None,        ///< plain F_B, m^2: the thesis' appendix B
  LengthNoise  ///< F_B / |dF_B/drho_m|, m: every pose counts as one length measurement
};

/// Settings of one kinematic calibration fit.
struct KinematicCalibrationSettings {
  /// LengthNoise is the maximum-likelihood weighting for equal noise on both lengths; it roughly
  /// halves the spread of k1 and rho10 against the thesis' plain F_B (docs/calibration.md).
  LoopClosureWeighting weighting = LoopClosureWeighting::LengthNoise;
  /// Parameters held at their initial value. Must hold at least one length (F_B is nearly
  /// unchanged when the mechanism is scaled, eq. 3.15). The thesis fixes r, then r and k2.
  std::vector<KinematicParameter> fixed = {KinematicParameter::R, KinematicParameter::K2};
  /// Standard deviation of each measured (dwell-averaged) length, m (> 0). Sets the expected
  /// residual and the predicted standard deviations.
  double lengthNoiseStd = 1e-6;
  /// Refuse when the residual RMS (as an equivalent length) exceeds this many times the one the
  /// stated noise explains (>= 1).
  double residualRatioLimit = 3.0;
  /// A length parameter whose standard deviation predicted from the stated noise exceeds this is
  /// poorly determined, m (> 0). Default 2.5 mm: a 12-bit rig's quantisation gives about 1.4 mm
  /// on k1 and rho10 with 50 poses (their difference, which sets the angle, far better), the
  /// thesis' real rig "within about 1 mm"; with r alone fixed they spread several mm.
  double lengthStdLimit = 2.5e-3;
  /// The same for psi, rad (> 0). Default: the thesis' 0.001 rad on the real rig.
  double angleStdLimit = 1e-3;
  /// Refuse a fit that leaves a parameter poorly determined (the thesis' case of r alone fixed).
  bool refusePoorlyDetermined = true;
  /// Levenberg-Marquardt iteration limit (>= 1).
  int maxIterations = 500;

  /// Checks the fields; messages name the field, the value and the rule.
  bool isValid(std::string* error) const;
  /// True when p is in fixed.
  bool isFixed(KinematicParameter p) const;
};

/// Outcome of calibrateKinematics().
struct KinematicCalibrationResult {
  JointGeometry initial;  ///< the first estimate as given
  JointGeometry start;    ///< the first estimate after making every pose reachable (k1 lowered)
  JointGeometry fitted;   ///< the estimate at the end of the fit
  std::array<bool, kKinematicParameterCount>
      fixed{};  ///< held parameters
                /// A-posteriori standard deviations (from the residual), 0 for fixed ones; m or
                /// rad.
  KinematicParameterVector standardDeviation = KinematicParameterVector::Zero();
  /// Standard deviations predicted from the stated sensor noise, 0 for fixed ones; m or rad.
  KinematicParameterVector predictedStandardDeviation = KinematicParameterVector::Zero();
  /// A-posteriori covariance of all six (zero rows and columns for fixed ones).
  Eigen::Matrix<double, kKinematicParameterCount, kKinematicParameterCount> covariance =
      Eigen::Matrix<double, kKinematicParameterCount, kKinematicParameterCount>::Zero();
  std::vector<double> residuals;        ///< F_B per pose at the fitted parameters, m^2
  std::vector<double> lengthResiduals;  ///< F_B / |dF_B/drho_m| per pose, m (equivalent length)
  double residualRms = 0.0;             ///< RMS of lengthResiduals, m
  double expectedResidualRms = 0.0;     ///< what the stated noise explains, m
  /// Condition number of the Jacobian of the free parameters with unit-norm columns.
  double conditionNumber = 0.0;
  /// Direction of the smallest singular value over the parameters (column-scaled, unit norm, 0
  /// for fixed ones): the combination the poses determine worst.
  KinematicParameterVector weakestDirection = KinematicParameterVector::Zero();
  std::vector<KinematicParameter> poorlyDetermined;  ///< predicted std above the limit
  bool converged = false;                            ///< Ceres reported convergence
  int iterations = 0;                                ///< Levenberg-Marquardt iterations
  std::string solverReport;                          ///< Ceres' one-line report
  bool accepted = false;              ///< converged, residual explained by noise, all determined
  std::vector<std::string> refusals;  ///< why not accepted, with numbers

  /// A multi-line human-readable report (parameters, deviations, verdict).
  std::string summary() const;
};

/// Fits the kinematic parameters to the poses.
/// @param poses M >= (number of free parameters + 1) measured poses, all with gamma > 0.
/// @param initial first estimate; fixed parameters keep its values. When a pose's rho1 is shorter
///   than k1 (unreachable: the square root of eq. 3.14 would not be real) and k1 is free, k1 is
///   first lowered below the shortest rho1 as appendix B does.
/// @throws std::invalid_argument on invalid settings or initial geometry, too few poses, a
///   non-finite pose, or a pose still unreachable at the start (naming the pose and the numbers).
KinematicCalibrationResult calibrateKinematics(const std::vector<MeasuredPose>& poses,
                                               const JointGeometry& initial,
                                               const KinematicCalibrationSettings& settings);

/// The measured poses of a mechanism with the given geometry at the given angles (exact lengths
/// rho_im = rho_i(gamma) - rho_i0, no noise). For tests and for planning a pose set.
std::vector<MeasuredPose> exactPoses(const JointGeometry& truth, const std::vector<double>& angles);

/// M angles evenly spread over [low, high] rad (M >= 1; low == high allowed only for M == 1).
std::vector<double> spreadPoseAngles(int count, double low, double high);

}  // namespace rigbench
