#include "core/design/leadLagCircuit.h"

#include "core/common/validation.h"

namespace rigbench {

bool LeadLagCircuit::isValid(std::string* error) const {
  return Validator("LeadLagCircuit")
      .positive("r0", r0)
      .positive("r1", r1)
      .positive("r2", r2)
      .positive("r3", r3)
      .positive("c1", c1)
      .positive("c2", c2)
      .positive("kf", kf)
      .report(error);
}

LeadLagTimeConstants leadLagTimeConstants(const LeadLagCircuit& c) {
  std::string error;
  if (!c.isValid(&error)) throw std::invalid_argument(error);
  return LeadLagTimeConstants{c.kf * (c.r2 + c.r3) / (c.r0 + c.r1), c.r0 * c.c1,
                              c.r2 * c.r3 * c.c2 / (c.r2 + c.r3),
                              c.r0 * c.r1 * c.c1 / (c.r0 + c.r1), c.r3 * c.c2};
}

lti::TransferFunction leadLagCompensator(const LeadLagCircuit& circuit) {
  const LeadLagTimeConstants t = leadLagTimeConstants(circuit);
  using lti::Polynomial;
  return lti::TransferFunction(
      (Polynomial({1.0, t.leadZero}) * Polynomial({1.0, t.lagZero})).scaled(t.gain),
      Polynomial({1.0, t.leadPole}) * Polynomial({1.0, t.lagPole}));
}

}  // namespace rigbench
