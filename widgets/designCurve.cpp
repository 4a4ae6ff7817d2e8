#include "widgets/designCurve.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench::widgets {

bool FrequencySpan::isValid(std::string* error) const {
  Validator v("FrequencySpan");
  v.positive("minRadPerS", minRadPerS)
      .positive("maxRadPerS", maxRadPerS)
      .require(minRadPerS < maxRadPerS, "maxRadPerS", maxRadPerS, "must be > minRadPerS")
      .inRange("pointsPerDecade", pointsPerDecade, 2, 10000);
  return v.report(error);
}

std::vector<double> viewFrequencies(const FrequencySpan& span, const lti::TransferFunction& loop) {
  std::string error;
  if (!span.isValid(&error)) {
    throw std::invalid_argument(error);
  }
  double high = span.maxRadPerS;
  const bool capped = loop.isDiscrete() && std::acos(-1.0) / loop.sampleTime() < high;
  if (capped) {
    high = std::acos(-1.0) / loop.sampleTime();
  }
  std::vector<double> w;
  if (!(high > span.minRadPerS)) {
    return w;
  }
  const double decades = std::log10(high / span.minRadPerS);
  const int n = std::max(2, static_cast<int>(std::ceil(decades * span.pointsPerDecade)) + 1);
  w.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    w.push_back(span.minRadPerS * std::pow(10.0, decades * i / (n - 1)));
  }
  w.back() = high;  // exact end point (pi/T for a capped discrete loop)
  return w;
}

}  // namespace rigbench::widgets
