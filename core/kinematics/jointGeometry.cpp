#include "core/kinematics/jointGeometry.h"

#include <cmath>

#include "core/common/validation.h"

namespace rigbench {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

bool JointGeometry::isValid(std::string* error) const {
  Validator v("JointGeometry");
  v.positive("k1", k1).positive("k2", k2).positive("r", r);
  v.positive("rho10", rho10).positive("rho20", rho20);
  v.require(std::isfinite(psi) && psi > 0.0 && psi < kPi, "psi", psi, "must lie in (0, pi) rad");
  // Each base pivot must lie outside the arm's circle, or the actuator could pass through the
  // axis; with k_i > 0 this holds, but say so explicitly for the reader of the message.
  v.require(!(lambda1() <= r), "lambda1", lambda1(), "must be > r (pivot 1 outside the arm)");
  v.require(!(lambda2() <= r), "lambda2", lambda2(), "must be > r (pivot 2 outside the arm)");
  return v.report(error);
}

JointGeometry JointGeometry::thesisTable31() {
  JointGeometry g;
  g.k1 = 0.2230;
  g.k2 = 0.2229;
  g.r = 0.06374;
  g.rho10 = 0.2209;
  g.rho20 = 0.2204;
  g.psi = 0.633;
  return g;
}

}  // namespace rigbench
