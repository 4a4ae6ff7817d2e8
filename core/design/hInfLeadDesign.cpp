#include "core/design/hInfLeadDesign.h"

#include "core/common/validation.h"

namespace rigbench {

using lti::Polynomial;
using lti::TransferFunction;

bool HInfLeadSpec::isValid(std::string* error) const {
  return Validator("HInfLeadSpec").positive("omegaA", omegaA).report(error);
}

namespace {
void requireValid(const HInfLeadSpec& spec, double inertiaEstimate) {
  std::string error;
  if (!spec.isValid(&error)) throw std::invalid_argument(error);
  Validator("designHInfLead").positive("inertiaEstimate", inertiaEstimate).throwIfInvalid();
}
}  // namespace

HInfLeadDesign designHInfLead(const HInfLeadSpec& spec, double inertiaEstimate) {
  requireValid(spec, inertiaEstimate);
  const double wa = spec.omegaA;
  const double b = 3.0 * wa;
  // (s/wa + 1)^3, ascending coefficients.
  const Polynomial lead3({1.0, 3.0 / wa, 3.0 / (wa * wa), 1.0 / (wa * wa * wa)});
  const Polynomial weightingDen = Polynomial({0.0, 0.0, 1.0}) * Polynomial({1.0, 1.0 / b});
  const Polynomial sensitivityNum =
      Polynomial({0.0, 0.0, 3.0}) * Polynomial({1.0, 1.0 / (3.0 * wa)});
  return HInfLeadDesign{
      TransferFunction(lead3, weightingDen),
      TransferFunction(sensitivityNum, lead3.scaled(wa * wa)),
      TransferFunction(Polynomial({1.0, 3.0 / wa}), lead3),
      TransferFunction(Polynomial({1.0, 3.0 / wa}).scaled(inertiaEstimate * wa * wa),
                       Polynomial({3.0, 1.0 / wa}))};
}

FirstOrderSection hInfLeadTustin(const HInfLeadSpec& spec, double inertiaEstimate,
                                 double sampleTime) {
  requireValid(spec, inertiaEstimate);
  Validator("hInfLeadTustin").positive("sampleTime", sampleTime).throwIfInvalid();
  return hInfLeadTustinSection(spec.omegaA, inertiaEstimate, sampleTime);
}

FirstOrderSection hInfLeadTustinSection(double omegaA, double inertiaEstimate,
                                        double sampleTime) noexcept {
  const double x = omegaA * sampleTime;
  // eq. 5.64: C(z) = I^ wa^2 (6 + x)(1 + ((x - 6)/(x + 6)) z^-1) / ((2 + 3x)(1 + ((3x - 2)/(3x +
  // 2)) z^-1))
  const double gain = inertiaEstimate * omegaA * omegaA * (6.0 + x) / (2.0 + 3.0 * x);
  return FirstOrderSection{gain, gain * (x - 6.0) / (x + 6.0), (3.0 * x - 2.0) / (3.0 * x + 2.0)};
}

}  // namespace rigbench
