#include "sim/forceCharacteristic.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench::sim {

ForceCharacteristic::ForceCharacteristic(const ForceCharacteristicConfig& config,
                                         double supplyPressure)
    : config_(config) {
  Validator v("ForceCharacteristic");
  v.positive("pushArea", config.pushArea)
      .positive("pullArea", config.pullArea)
      .positive("underlap", config.underlap)
      .positive("supplyPressure", supplyPressure)
      .require(config.stallPressureRatio > 0.0 && config.stallPressureRatio <= 1.0,
               "stallPressureRatio", config.stallPressureRatio, "must lie in (0, 1]");
  v.throwIfInvalid();
  stallPressure_ = config.stallPressureRatio * supplyPressure;
}

void ForceCharacteristic::chamberPressures(double valvePosition, double* p1, double* p2) const {
  const double u = config_.underlap;
  const double x = valvePosition - config_.centre;
  const double opening = std::clamp(u + x, 0.0, 2.0 * u);  // a1 = a4
  const double closing = std::clamp(u - x, 0.0, 2.0 * u);  // a2 = a3
  const double o2 = opening * opening;
  const double c2 = closing * closing;
  // o2 + c2 >= 2 u^2 > 0 for every x: at least one of them is >= u.
  *p1 = o2 / (o2 + c2);
  *p2 = c2 / (c2 + o2);
}

double ForceCharacteristic::force(double valvePosition) const {
  double p1 = 0.0;
  double p2 = 0.0;
  chamberPressures(valvePosition, &p1, &p2);
  return stallPressure_ * (config_.pushArea * p1 - config_.pullArea * p2);
}

double ForceCharacteristic::force(double valvePosition, double supplyPressure) const {
  double p1 = 0.0;
  double p2 = 0.0;
  chamberPressures(valvePosition, &p1, &p2);
  return config_.stallPressureRatio * supplyPressure *
         (config_.pushArea * p1 - config_.pullArea * p2);
}

double ForceCharacteristic::maxPush() const { return stallPressure_ * config_.pushArea; }
double ForceCharacteristic::maxPull() const { return -stallPressure_ * config_.pullArea; }

double ForceCharacteristic::nullPosition() const {
  double low = config_.centre - config_.underlap;   // force = maxPull < 0
  double high = config_.centre + config_.underlap;  // force = maxPush > 0
  for (int i = 0; i < 200 && high - low > 1e-15; ++i) {
    const double mid = 0.5 * (low + high);
    (force(mid) > 0.0 ? high : low) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace rigbench::sim
