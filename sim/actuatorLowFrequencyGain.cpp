#include "sim/actuatorLowFrequencyGain.h"

#include <cmath>

namespace rigbench::sim {

LowFrequencyGain::LowFrequencyGain(double gainRatio, double cornerHz, double samplePeriod,
                                   double span)
    : span_(span) {
  if (gainRatio == 1.0 || !(cornerHz > 0.0) || !(samplePeriod > 0.0)) return;
  extraGain_ = gainRatio - 1.0;
  alpha_ = 1.0 - std::exp(-6.283185307179586 * cornerHz * samplePeriod);
}

}  // namespace rigbench::sim
