#include "sim/valveHysteresis.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rigbench::sim {

ValveHysteresis::ValveHysteresis(const HysteresisConfig& config) : config_(config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  const std::size_t n = config.pointCount;
  span_ = config.currents[n - 1];
  centre_ = 0.5 * (config.positions[0] + config.positions[n - 1]);
  // Segment j of the ascending branch starts at current i_j = -span + 2 r_j; its slope is the
  // sum of the weights of the operators already moving, so w_j = slope_j - slope_{j-1}.
  count_ = n - 1;
  double previousSlope = 0.0;
  for (std::size_t j = 0; j < count_; ++j) {
    const double slope = (config.positions[j + 1] - config.positions[j]) /
                         (config.currents[j + 1] - config.currents[j]);
    thresholds_[j] = 0.5 * (config.currents[j] + span_);
    weights_[j] = slope - previousSlope;
    previousSlope = slope;
  }
  reset();
}

void ValveHysteresis::reset() { plays_.fill(0.0); }

void ValveHysteresis::resetTo(double current) {
  reset();
  update(current);
}

double ValveHysteresis::update(double current) {
  const double u = std::clamp(current, -span_, span_);
  for (std::size_t j = 0; j < count_; ++j) {
    plays_[j] = std::clamp(plays_[j], u - thresholds_[j], u + thresholds_[j]);
  }
  return output();
}

double ValveHysteresis::output() const {
  double x = centre_;
  for (std::size_t j = 0; j < count_; ++j) x += weights_[j] * plays_[j];
  return x;
}

double ValveHysteresis::ascendingBranch(double current) const {
  const double u = std::clamp(current, -span_, span_);
  const std::size_t n = config_.pointCount;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    if (u <= config_.currents[j + 1]) {
      const double t = (u - config_.currents[j]) / (config_.currents[j + 1] - config_.currents[j]);
      return config_.positions[j] + t * (config_.positions[j + 1] - config_.positions[j]);
    }
  }
  return config_.positions[n - 1];
}

}  // namespace rigbench::sim
