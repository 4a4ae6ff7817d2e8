#include "core/calibration/kinematicCalibration.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <Eigen/SVD>
#include <ceres/ceres.h>

#include "core/common/validation.h"
#include "core/kinematics/jointKinematics.h"

namespace rigbench {

namespace {

// F_B at one pose with the analytic derivatives of loopClosure.cpp.
class LoopClosureCost final : public ceres::SizedCostFunction<1, kKinematicParameterCount> {
 public:
  LoopClosureCost(MeasuredPose pose, double weight) : pose_(pose), weight_(weight) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const KinematicParameterVector> p(parameters[0]);
    LoopClosureEvaluation e;
    // An unreachable rho1 makes Ceres reject the step rather than follow a complex root.
    if (!evaluateLoopClosure(p, pose_, &e)) return false;
    residuals[0] = weight_ * e.residual;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      for (int i = 0; i < kKinematicParameterCount; ++i) jacobians[0][i] = weight_ * e.partials(i);
    }
    return true;
  }

 private:
  MeasuredPose pose_;
  double weight_;
};

bool isLength(KinematicParameter p) { return p != KinematicParameter::Psi; }

std::string formatNumber(double v) {
  std::ostringstream out;
  out << std::setprecision(3) << v;
  return out.str();
}

}  // namespace

bool KinematicCalibrationSettings::isValid(std::string* error) const {
  Validator v("KinematicCalibrationSettings");
  v.positive("lengthNoiseStd", lengthNoiseStd);
  v.require(std::isfinite(residualRatioLimit) && residualRatioLimit >= 1.0, "residualRatioLimit",
            residualRatioLimit, "must be finite and >= 1");
  v.positive("lengthStdLimit", lengthStdLimit).positive("angleStdLimit", angleStdLimit);
  v.require(maxIterations >= 1, "maxIterations", static_cast<double>(maxIterations),
            "must be >= 1");
  std::string names;
  bool anyLength = false;
  std::array<int, kKinematicParameterCount> seen{};
  bool duplicate = false;
  for (KinematicParameter p : fixed) {
    const int i = static_cast<int>(p);
    if (i < 0 || i >= kKinematicParameterCount) continue;
    if (!names.empty()) names += ",";
    names += kinematicParameterName(p);
    anyLength = anyLength || isLength(p);
    duplicate = duplicate || seen[static_cast<std::size_t>(i)]++ > 0;
  }
  v.require(anyLength, "fixed", names.empty() ? std::string("(none)") : names,
            "must hold at least one length (k1, k2, r, rho10 or rho20): F_B barely changes when "
            "the whole mechanism is scaled, so one length sets the scale");
  v.require(!duplicate, "fixed", names, "must not name a parameter twice");
  v.require(fixed.size() < static_cast<std::size_t>(kKinematicParameterCount), "fixed", names,
            "must leave at least one parameter free");
  return v.report(error);
}

bool KinematicCalibrationSettings::isFixed(KinematicParameter p) const {
  return std::find(fixed.begin(), fixed.end(), p) != fixed.end();
}

std::vector<double> spreadPoseAngles(int count, double low, double high) {
  if (count < 1 || !std::isfinite(low) || !std::isfinite(high) || high < low ||
      (count > 1 && high == low)) {
    throw std::invalid_argument("spreadPoseAngles: count = " + std::to_string(count) + ", range [" +
                                formatNumber(low) + ", " + formatNumber(high) +
                                "] rad: need count >= 1 and low < high (low == high only for one)");
  }
  std::vector<double> angles(static_cast<std::size_t>(count), low);
  for (int i = 1; i < count; ++i) {
    angles[static_cast<std::size_t>(i)] = low + (high - low) * i / (count - 1);
  }
  return angles;
}

std::vector<MeasuredPose> exactPoses(const JointGeometry& truth,
                                     const std::vector<double>& angles) {
  std::vector<MeasuredPose> poses;
  poses.reserve(angles.size());
  for (double gamma : angles) {
    const Eigen::Vector2d rho = inverseKinematics(truth, gamma);
    poses.push_back({rho(0) - truth.rho10, rho(1) - truth.rho20});
  }
  return poses;
}

KinematicCalibrationResult calibrateKinematics(const std::vector<MeasuredPose>& poses,
                                               const JointGeometry& initial,
                                               const KinematicCalibrationSettings& settings) {
  std::string error;
  if (!settings.isValid(&error)) throw std::invalid_argument(error);
  if (!initial.isValid(&error)) {
    throw std::invalid_argument("calibrateKinematics: first estimate: " + error);
  }
  KinematicCalibrationResult result;
  result.initial = initial;
  int freeCount = 0;
  for (int i = 0; i < kKinematicParameterCount; ++i) {
    result.fixed[static_cast<std::size_t>(i)] =
        settings.isFixed(static_cast<KinematicParameter>(i));
    if (!result.fixed[static_cast<std::size_t>(i)]) ++freeCount;
  }
  const int m = static_cast<int>(poses.size());
  if (m <= freeCount) {
    throw std::invalid_argument("calibrateKinematics: " + std::to_string(m) + " poses for " +
                                std::to_string(freeCount) +
                                " free parameters: need more poses than free parameters");
  }
  for (int i = 0; i < m; ++i) {
    const MeasuredPose& q = poses[static_cast<std::size_t>(i)];
    if (!std::isfinite(q.rho1m) || !std::isfinite(q.rho2m)) {
      throw std::invalid_argument(
          "calibrateKinematics: pose " + std::to_string(i + 1) +
          " has a non-finite measured length (rho1m = " + formatNumber(q.rho1m) +
          ", rho2m = " + formatNumber(q.rho2m) + " m)");
    }
  }

  // Appendix B: keep every square root of eq. 3.14 real by starting k1 below the shortest rho1.
  KinematicParameterVector p = toParameterVector(initial);
  double shortestRho1 = std::numeric_limits<double>::infinity();
  for (const MeasuredPose& q : poses) shortestRho1 = std::min(shortestRho1, p(3) + q.rho1m);
  constexpr double kReachMargin = 1e-5;  // m below the shortest rho1
  if (!result.fixed[0] && p(0) > shortestRho1 - kReachMargin) p(0) = shortestRho1 - kReachMargin;
  result.start = toJointGeometry(p);
  for (int i = 0; i < m; ++i) {
    LoopClosureEvaluation e;
    if (!evaluateLoopClosure(p, poses[static_cast<std::size_t>(i)], &e)) {
      const double rho1 = p(3) + poses[static_cast<std::size_t>(i)].rho1m;
      throw std::invalid_argument("calibrateKinematics: pose " + std::to_string(i + 1) +
                                  " is unreachable with the first "
                                  "estimate: rho1 = " +
                                  formatNumber(rho1) + " m lies outside (k1, k1 + 2 r) = (" +
                                  formatNumber(p(0)) + ", " + formatNumber(p(0) + 2.0 * p(2)) +
                                  ") m; improve the first estimate of rho10 or k1");
    }
  }

  // Levenberg-Marquardt (Ceres) with the fixed parameters held by a subset manifold. With
  // LengthNoise weighting each F_B is divided by |dF_B/drho_m| (its sensitivity to the length
  // noise), so every pose counts as one length measurement: the maximum-likelihood weighting for
  // equal noise on both lengths, which halves the spread of k1 and rho10 against the thesis'
  // unweighted F_B. The weights depend on the parameters; they are held during a solve and
  // recomputed at its end (a few passes).
  std::vector<int> held;
  for (int i = 0; i < kKinematicParameterCount; ++i) {
    if (result.fixed[static_cast<std::size_t>(i)]) held.push_back(i);
  }
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = settings.maxIterations;
  // Exact data make F_B vanish to rounding: stop on the relative cost change and the step only.
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-30;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  const bool weighted = settings.weighting == LoopClosureWeighting::LengthNoise;
  const int passes = weighted ? 3 : 1;
  result.iterations = 0;
  for (int pass = 0; pass < passes; ++pass) {
    ceres::Problem problem;
    for (const MeasuredPose& q : poses) {
      LoopClosureEvaluation e;
      const double weight =
          weighted && evaluateLoopClosure(p, q, &e) ? 1.0 / e.lengthPartials.norm() : 1.0;
      problem.AddResidualBlock(new LoopClosureCost(q, weight), nullptr, p.data());
    }
    if (!held.empty()) {
      problem.SetManifold(p.data(), new ceres::SubsetManifold(kKinematicParameterCount, held));
    }
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    result.converged = summary.termination_type == ceres::CONVERGENCE;
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    result.solverReport = summary.BriefReport();
    if (!result.converged) break;
  }
  result.fitted = toJointGeometry(p);

  // Residuals, Jacobian of the free parameters, equivalent-length residuals.
  Eigen::MatrixXd jacobian(m, freeCount);
  Eigen::VectorXd gradientNorm(m);
  result.residuals.assign(static_cast<std::size_t>(m), std::numeric_limits<double>::quiet_NaN());
  result.lengthResiduals = result.residuals;
  bool allReachable = true;
  double sumSquares = 0.0;
  for (int i = 0; i < m; ++i) {
    LoopClosureEvaluation e;
    if (!evaluateLoopClosure(p, poses[static_cast<std::size_t>(i)], &e)) {
      allReachable = false;
      jacobian.row(i).setZero();
      gradientNorm(i) = 1.0;  // row is zero; keeps the weighting finite
      continue;
    }
    int column = 0;
    for (int j = 0; j < kKinematicParameterCount; ++j) {
      if (!result.fixed[static_cast<std::size_t>(j)]) jacobian(i, column++) = e.partials(j);
    }
    gradientNorm(i) = e.lengthPartials.norm();
    result.residuals[static_cast<std::size_t>(i)] = e.residual;
    const double equivalent = e.residual / gradientNorm(i);
    result.lengthResiduals[static_cast<std::size_t>(i)] = equivalent;
    sumSquares += equivalent * equivalent;
  }
  result.residualRms = std::sqrt(sumSquares / m);
  // A least-squares fit absorbs freeCount of the M noise degrees of freedom.
  result.expectedResidualRms =
      settings.lengthNoiseStd * std::sqrt(static_cast<double>(m - freeCount) / m);

  // Covariance: the sandwich (Jw^T Jw)^-1 Jw^T S Jw (Jw^T Jw)^-1 with Jw = diag(w) J the weighted
  // Jacobian and S = diag(sigma^2 w^2 |dF/drho_m|^2) the weighted residuals' variance under
  // isotropic length noise (S = sigma^2 I for LengthNoise weighting). Computed on the
  // column-scaled Jacobian (the units mix m and rad).
  Eigen::VectorXd weights = Eigen::VectorXd::Ones(m);
  if (weighted) weights = gradientNorm.cwiseInverse();
  const Eigen::MatrixXd weightedJacobian = weights.asDiagonal() * jacobian;
  const Eigen::VectorXd residualScale = weights.cwiseProduct(gradientNorm);
  Eigen::VectorXd scale = weightedJacobian.colwise().norm().transpose();
  for (int j = 0; j < freeCount; ++j) {
    if (!(scale(j) > 0.0)) scale(j) = 1.0;
  }
  const Eigen::MatrixXd scaled = weightedJacobian * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const double smallest = sv(freeCount - 1);
  result.conditionNumber =
      smallest > 0.0 ? sv(0) / smallest : std::numeric_limits<double>::infinity();
  Eigen::MatrixXd unitCovariance =
      Eigen::MatrixXd::Constant(freeCount, freeCount, std::numeric_limits<double>::infinity());
  if (smallest > sv(0) * 1e-15) {
    const Eigen::MatrixXd pinv =
        svd.matrixV() * sv.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
    const Eigen::MatrixXd spread = pinv * residualScale.asDiagonal();
    // Per unit length variance; unscaled back to parameter units.
    unitCovariance = scale.cwiseInverse().asDiagonal() * (spread * spread.transpose()) *
                     scale.cwiseInverse().asDiagonal();
  }
  const double posteriorVariance = sumSquares / (m - freeCount);
  const double priorVariance = settings.lengthNoiseStd * settings.lengthNoiseStd;
  {
    int a = 0;
    for (int j = 0; j < kKinematicParameterCount; ++j) {
      if (result.fixed[static_cast<std::size_t>(j)]) continue;
      int b = 0;
      for (int k = 0; k < kKinematicParameterCount; ++k) {
        if (result.fixed[static_cast<std::size_t>(k)]) continue;
        result.covariance(j, k) = posteriorVariance * unitCovariance(a, b);
        ++b;
      }
      result.standardDeviation(j) = std::sqrt(posteriorVariance * unitCovariance(a, a));
      result.predictedStandardDeviation(j) = std::sqrt(priorVariance * unitCovariance(a, a));
      result.weakestDirection(j) = svd.matrixV()(a, freeCount - 1);
      ++a;
    }
  }
  // Sign convention for the weakest direction: its largest component positive.
  Eigen::Index largest = 0;
  result.weakestDirection.cwiseAbs().maxCoeff(&largest);
  if (result.weakestDirection(largest) < 0.0) result.weakestDirection = -result.weakestDirection;

  for (int j = 0; j < kKinematicParameterCount; ++j) {
    if (result.fixed[static_cast<std::size_t>(j)]) continue;
    const auto param = static_cast<KinematicParameter>(j);
    const double limit = isLength(param) ? settings.lengthStdLimit : settings.angleStdLimit;
    if (!(result.predictedStandardDeviation(j) <= limit)) result.poorlyDetermined.push_back(param);
  }

  // Verdict.
  if (!result.converged) {
    result.refusals.push_back("the fit did not converge after " +
                              std::to_string(result.iterations) +
                              " iterations (solver: " + result.solverReport + ")");
  }
  if (!allReachable) {
    result.refusals.push_back(
        "the fitted parameters leave a pose unreachable (rho1 outside (k1, k1 + 2 r))");
  }
  const double ratio = result.residualRms / result.expectedResidualRms;
  if (!(ratio <= settings.residualRatioLimit)) {
    result.refusals.push_back(
        "the residual RMS " + formatNumber(result.residualRms) + " m (as an actuator length) is " +
        formatNumber(ratio) + " times the " + formatNumber(result.expectedResidualRms) +
        " m the stated sensor noise explains (limit " + formatNumber(settings.residualRatioLimit) +
        "): the poses do not fit the joint's geometry (sensor fault, arm moving during a dwell, "
        "or a wrong fixed parameter)");
  }
  if (settings.refusePoorlyDetermined) {
    for (KinematicParameter q : result.poorlyDetermined) {
      const int j = static_cast<int>(q);
      const bool length = isLength(q);
      result.refusals.push_back(
          std::string(kinematicParameterName(q)) +
          " is poorly determined: its standard deviation "
          "from the stated noise is " +
          formatNumber(result.predictedStandardDeviation(j)) + " " + kinematicParameterUnit(q) +
          ", above the limit " +
          formatNumber(length ? settings.lengthStdLimit : settings.angleStdLimit) + " " +
          kinematicParameterUnit(q) + " (condition number " + formatNumber(result.conditionNumber) +
          "); fix another measured parameter (the thesis fixes r and k2)");
    }
  }
  std::string geometryError;
  if (!result.fitted.isValid(&geometryError)) {
    result.refusals.push_back("the fitted geometry is not valid: " + geometryError);
  }
  result.accepted = result.refusals.empty();
  return result;
}

std::string KinematicCalibrationResult::summary() const {
  std::ostringstream out;
  const KinematicParameterVector before = toParameterVector(initial);
  const KinematicParameterVector after = toParameterVector(fitted);
  out << "parameter      fitted          std dev      change vs first estimate\n";
  for (int j = 0; j < kKinematicParameterCount; ++j) {
    const auto q = static_cast<KinematicParameter>(j);
    out << std::left << std::setw(6) << kinematicParameterName(q) << std::right;
    out << std::setw(16) << std::setprecision(9) << after(j) << " " << std::setw(3)
        << kinematicParameterUnit(q);
    if (fixed[static_cast<std::size_t>(j)]) {
      out << "  (fixed)\n";
      continue;
    }
    out << std::setw(12) << std::setprecision(3) << standardDeviation(j) << std::setw(14)
        << std::setprecision(3) << after(j) - before(j) << "\n";
  }
  out << "poses " << residuals.size() << ", residual RMS " << std::setprecision(3) << residualRms
      << " m (noise explains " << expectedResidualRms << " m), condition number " << conditionNumber
      << ", " << iterations << " iterations, " << (converged ? "converged" : "NOT converged")
      << "\n";
  if (!poorlyDetermined.empty()) {
    out << "poorly determined:";
    for (KinematicParameter q : poorlyDetermined) out << " " << kinematicParameterName(q);
    out << "\n";
  }
  if (accepted) {
    out << "verdict: accepted\n";
  } else {
    out << "verdict: REFUSED\n";
    for (const std::string& reason : refusals) out << "  - " << reason << "\n";
  }
  return out.str();
}

}  // namespace rigbench
