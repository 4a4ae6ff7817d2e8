#include "core/filters/allPoleLowPass2.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

bool AllPoleLowPass2Config::isValid(std::string* error) const {
  Validator v("AllPoleLowPass2Config");
  v.require(pole >= 0.0 && pole < 1.0, "pole", pole,
            "must lie in [0, 1) (a stable real pole with unity DC gain)");
  return v.report(error);
}

BiquadCoefficients allPoleLowPass2Coefficients(double pole) {
  BiquadCoefficients k;
  k.b0 = (1.0 - pole) * (1.0 - pole);
  k.a1 = -2.0 * pole;
  k.a2 = pole * pole;
  return k;
}

double allPoleLowPass2CutoffRadPerSample(double pole) {
  if (!(pole > 0.0 && pole < 1.0)) {
    std::ostringstream msg;
    msg << "allPoleLowPass2CutoffRadPerSample: pole = " << pole << ": must lie in (0, 1)";
    throw std::invalid_argument(msg.str());
  }
  // |1 - p e^-jw|^2 = 1 - 2 p cos w + p^2 = sqrt(2) (1 - p)^2 at the -3 dB point.
  const double c =
      (1.0 + pole * pole - std::sqrt(2.0) * (1.0 - pole) * (1.0 - pole)) / (2.0 * pole);
  return std::acos(c);
}

namespace {
const AllPoleLowPass2Config& validated(const AllPoleLowPass2Config& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  return config;
}
}  // namespace

AllPoleLowPass2::AllPoleLowPass2(const AllPoleLowPass2Config& config)
    : config_(validated(config)), biquad_(allPoleLowPass2Coefficients(config.pole)) {}

}  // namespace rigbench
