#include "core/calibration/posePlan.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

bool PoseProcedureSettings::isValid(std::string* error) const {
  Validator v("PoseProcedureSettings");
  v.require(poses >= 6, "poses", static_cast<double>(poses),
            "must be >= 6 (more poses than the free kinematic parameters)");
  v.require(std::isfinite(lowAngle) && lowAngle > 0.0, "lowAngle", lowAngle,
            "must be finite and > 0 rad (the loop-closure equation needs gamma > 0)");
  v.require(std::isfinite(highAngle) && highAngle > lowAngle && highAngle < kPi, "highAngle",
            highAngle, "must be finite, > lowAngle and < pi rad");
  v.finite("startAngle", startAngle);
  v.positive("moveTime", moveTime).positive("sampleRateHz", sampleRateHz);
  v.positive("blendAcceleration", blendAcceleration).nonNegative("windowMargin", windowMargin);
  v.require(samplesPerPose >= 1, "samplesPerPose", static_cast<double>(samplesPerPose),
            "must be >= 1");
  const double window = samplesPerPose / sampleRateHz;
  std::ostringstream rule;
  rule << "must be finite and at least twice the averaging window plus windowMargin ("
       << 2.0 * window + windowMargin << " s: " << samplesPerPose << " samples at " << sampleRateHz
       << " Hz, half of the dwell left for settling)";
  v.require(std::isfinite(dwellTime) && dwellTime >= 2.0 * window + windowMargin, "dwellTime",
            dwellTime, rule.str());
  return v.report(error);
}

PosePlan planPoses(const PoseProcedureSettings& settings) {
  std::string error;
  if (!settings.isValid(&error)) throw std::invalid_argument(error);
  PosePlan plan;
  plan.acceleration = settings.blendAcceleration;
  plan.viaTimes.push_back(0.0);
  plan.viaAngles.push_back(settings.startAngle);
  double t = 0.0;
  const double window = settings.samplesPerPose / settings.sampleRateHz;
  for (int k = 0; k < settings.poses; ++k) {
    const double gamma =
        settings.lowAngle + (settings.highAngle - settings.lowAngle) * k / (settings.poses - 1);
    plan.angles.push_back(gamma);
    // A move of d rad needs at least 2 sqrt(d / a) with blends of a (LSPB); 2.5 leaves a line.
    // The first move, from wherever the arm rests, is also kept below 0.1 rad/s.
    const double d = std::abs(gamma - plan.viaAngles.back());
    double move = std::max(settings.moveTime, 2.5 * std::sqrt(d / settings.blendAcceleration));
    if (k == 0) move = std::max(move, d / 0.1);
    t += move;
    plan.viaTimes.push_back(t);
    plan.viaAngles.push_back(gamma);
    t += settings.dwellTime;
    plan.viaTimes.push_back(t);
    plan.viaAngles.push_back(gamma);
    plan.windowEnd.push_back(t - settings.windowMargin);
    plan.windowStart.push_back(t - settings.windowMargin - window);
  }
  plan.duration = t;
  return plan;
}

DwellAverages averageDwells(const PosePlan& plan, const std::vector<double>& time,
                            const std::vector<double>& rho1m, const std::vector<double>& rho2m,
                            int samplesPerPose) {
  if (time.size() != rho1m.size() || time.size() != rho2m.size()) {
    throw std::invalid_argument("averageDwells: " + std::to_string(time.size()) + " times, " +
                                std::to_string(rho1m.size()) + " rho1m and " +
                                std::to_string(rho2m.size()) +
                                " rho2m samples: need one of each per time");
  }
  if (samplesPerPose < 1) throw std::invalid_argument("averageDwells: samplesPerPose must be >= 1");
  DwellAverages out;
  const auto n = static_cast<std::size_t>(samplesPerPose);
  for (std::size_t k = 0; k < plan.angles.size(); ++k) {
    // Samples with windowStart <= t < windowEnd; take the last n of them.
    const auto first = std::lower_bound(time.begin(), time.end(), plan.windowStart[k]);
    const auto last = std::lower_bound(time.begin(), time.end(), plan.windowEnd[k]);
    const auto available = static_cast<std::size_t>(last - first);
    if (available < n) {
      std::ostringstream message;
      message << "pose " << k + 1 << " (" << plan.angles[k] << " rad): its averaging window ["
              << plan.windowStart[k] << ", " << plan.windowEnd[k] << ") s holds " << available
              << " samples, " << samplesPerPose << " needed (did the run end early?)";
      throw std::invalid_argument(message.str());
    }
    const auto end = static_cast<std::size_t>(last - time.begin());
    const std::size_t begin = end - n;
    double sum1 = 0.0;
    double sum2 = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
      if (!std::isfinite(rho1m[i]) || !std::isfinite(rho2m[i])) {
        std::ostringstream message;
        message << "pose " << k + 1 << ": sample at t = " << time[i]
                << " s is not finite (rho1m = " << rho1m[i] << ", rho2m = " << rho2m[i] << " m)";
        throw std::invalid_argument(message.str());
      }
      sum1 += rho1m[i];
      sum2 += rho2m[i];
    }
    const MeasuredPose mean{sum1 / static_cast<double>(n), sum2 / static_cast<double>(n)};
    double var1 = 0.0;
    double var2 = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
      var1 += (rho1m[i] - mean.rho1m) * (rho1m[i] - mean.rho1m);
      var2 += (rho2m[i] - mean.rho2m) * (rho2m[i] - mean.rho2m);
    }
    const double dof = n > 1 ? static_cast<double>(n - 1) : 1.0;
    out.poses.push_back(mean);
    out.spread1.push_back(std::sqrt(var1 / dof));
    out.spread2.push_back(std::sqrt(var2 / dof));
  }
  return out;
}

}  // namespace rigbench
