#include "core/control/velocityEstimator.h"

#include <cmath>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

bool VelocityEstimatorConfig::isValid(std::string* error) const {
  return Validator("VelocityEstimatorConfig")
      .positive("sampleTime", sampleTime)
      .require(lowPassPole > 0.0 && lowPassPole < 1.0, "lowPassPole", lowPassPole,
               "must lie in (0, 1)")
      .positive("loadCellStiffness[0]", loadCellStiffness(0))
      .positive("loadCellStiffness[1]", loadCellStiffness(1))
      .report(error);
}

namespace {
VelocityEstimatorConfig validated(const VelocityEstimatorConfig& c) {
  std::string error;
  if (!c.isValid(&error)) throw std::invalid_argument(error);
  return c;
}
}  // namespace

VelocityEstimator::VelocityEstimator(const VelocityEstimatorConfig& config)
    : config_(validated(config)),
      lvdtDerivative_{FirDifferentiator({config.sampleTime}),
                      FirDifferentiator({config.sampleTime})},
      deflectionDerivative_{FirDifferentiator({config.sampleTime}),
                            FirDifferentiator({config.sampleTime})},
      lowPass_{AllPoleLowPass2({config.lowPassPole}), AllPoleLowPass2({config.lowPassPole})} {}

Status VelocityEstimator::update(const std::array<double, 2>& lvdt,
                                 const std::array<double, 2>& lvdtVelocity,
                                 const std::array<double, 2>& force,
                                 Eigen::Vector2d* rhoDot) noexcept {
  if (rhoDot == nullptr) return Status::InvalidInput;
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(lvdt[i]) || !std::isfinite(force[i])) return Status::InvalidInput;
  }
  for (int i = 0; i < 2; ++i) {
    // The digital LVDT derivative runs even when the analog one is used, so that switching
    // between them never meets a cold filter.
    const double digital = lvdtDerivative_[i].step(lvdt[i]);
    const double lvdtRate = std::isfinite(lvdtVelocity[i]) ? lvdtVelocity[i] : digital;
    // rho = rho0 + LVDT - F / k_s (see measuredLengths), so the deflection rate is subtracted.
    const double deflectionRate =
        deflectionDerivative_[i].step(force[i] / config_.loadCellStiffness(i));
    (*rhoDot)(i) = lowPass_[i].step(lvdtRate - deflectionRate);
  }
  return Status::Ok;
}

void VelocityEstimator::reset(const std::array<double, 2>& lvdt,
                              const std::array<double, 2>& force) noexcept {
  for (int i = 0; i < 2; ++i) {
    lvdtDerivative_[i].reset(lvdt[i]);
    deflectionDerivative_[i].reset(force[i] / config_.loadCellStiffness(i));
    lowPass_[i].reset();
  }
}

}  // namespace rigbench
