#include "core/trajectory/standardTrajectory.h"

namespace rigbench {

LinearParabolicBlend standardTrajectory() {
  // The definition is documented in the header; keep the two in step.
  return LinearParabolicBlend({0.0, 1.0, 1.25, 2.25}, {0.0, 0.5, 0.5, 0.0}, 10.0);
}

}  // namespace rigbench
