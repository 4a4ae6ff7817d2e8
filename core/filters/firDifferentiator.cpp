#include "core/filters/firDifferentiator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

bool FirDifferentiatorConfig::isValid(std::string* error) const {
  Validator v("FirDifferentiatorConfig");
  v.positive("sampleTime", sampleTime);
  return v.report(error);
}

FirDifferentiator::FirDifferentiator(const FirDifferentiatorConfig& config) : config_(config) {
  std::string error;
  if (!config_.isValid(&error)) throw std::invalid_argument(error);
  // Least-squares slope over 7 equally spaced samples: weights (t_i - mean t) / sum (t_i - mean)^2
  // with t_i = -i Ts, i = 0 (newest) .. 6: (3, 2, 1, 0, -1, -2, -3) / (28 Ts).
  const int half = delaySamples();
  double sumSquares = 0.0;
  for (int i = 0; i < kTaps; ++i) sumSquares += static_cast<double>((half - i) * (half - i));
  for (int i = 0; i < kTaps; ++i) {
    taps_[static_cast<std::size_t>(i)] =
        static_cast<double>(half - i) / (sumSquares * config_.sampleTime);
  }
}

double FirDifferentiator::step(double x) noexcept {
  double y = std::numeric_limits<double>::quiet_NaN();
  static_cast<void>(step(x, y));
  return y;
}

Status FirDifferentiator::step(double x, double& dxdt) noexcept {
  if (!std::isfinite(x)) return Status::InvalidInput;
  head_ = (head_ + 1) % kTaps;
  history_[static_cast<std::size_t>(head_)] = x;
  double sum = 0.0;
  for (int i = 0; i < kTaps; ++i) {
    const int index = (head_ - i + kTaps) % kTaps;
    sum += taps_[static_cast<std::size_t>(i)] * history_[static_cast<std::size_t>(index)];
  }
  dxdt = sum;
  return Status::Ok;
}

void FirDifferentiator::reset(double x) noexcept {
  history_.fill(x);
  head_ = 0;
}

}  // namespace rigbench
