#include "core/calibration/loopClosure.h"

#include <cmath>

namespace rigbench {

namespace {
constexpr std::array<const char*, kKinematicParameterCount> kNames = {"k1",    "k2",    "r",
                                                                      "rho10", "rho20", "psi"};
}  // namespace

const char* kinematicParameterName(KinematicParameter p) {
  return kNames[static_cast<std::size_t>(p)];
}

const char* kinematicParameterUnit(KinematicParameter p) {
  return p == KinematicParameter::Psi ? "rad" : "m";
}

bool parseKinematicParameter(const std::string& name, KinematicParameter* out) {
  for (int i = 0; i < kKinematicParameterCount; ++i) {
    if (name == kNames[static_cast<std::size_t>(i)]) {
      if (out != nullptr) *out = static_cast<KinematicParameter>(i);
      return true;
    }
  }
  return false;
}

KinematicParameterVector toParameterVector(const JointGeometry& g) {
  KinematicParameterVector p;
  p << g.k1, g.k2, g.r, g.rho10, g.rho20, g.psi;
  return p;
}

JointGeometry toJointGeometry(const KinematicParameterVector& p) {
  JointGeometry g;
  g.k1 = p(0);
  g.k2 = p(1);
  g.r = p(2);
  g.rho10 = p(3);
  g.rho20 = p(4);
  g.psi = p(5);
  return g;
}

bool evaluateLoopClosure(const KinematicParameterVector& parameters, const MeasuredPose& pose,
                         LoopClosureEvaluation* out) {
  const double k1 = parameters(0);
  const double k2 = parameters(1);
  const double r = parameters(2);
  const double rho1 = parameters(3) + pose.rho1m;
  const double rho2 = parameters(4) + pose.rho2m;
  const double psi = parameters(5);
  const double l1 = k1 + r;
  const double l2 = k2 + r;
  const double c = (l1 * l1 + r * r - rho1 * rho1) / (2.0 * l1 * r);
  const double oneMinusC2 = 1.0 - c * c;
  if (!(oneMinusC2 > 0.0) || out == nullptr) return false;
  const double s = std::sqrt(oneMinusC2);
  const double cp = std::cos(psi);
  const double sp = std::sin(psi);
  const double a = 2.0 * l2 * r;           // F_B = a (cp c + sp s) - l2^2 - r^2 + rho2^2
  const double bracket = cp * c + sp * s;  // cos(psi - gamma)
  // d s / d c = -c / s, so dF_B / dc = a (cos(psi) - sin(psi) c / s) (= a
  // sin(psi-gamma)/sin(gamma)).
  const double dFdc = a * (cp - sp * c / s);
  // c = l1 / (2 r) + r / (2 l1) - rho1^2 / (2 l1 r)
  const double dcdl1 = 1.0 / (2.0 * r) - (r * r - rho1 * rho1) / (2.0 * l1 * l1 * r);
  const double dcdrOnly = -l1 / (2.0 * r * r) + 1.0 / (2.0 * l1) + rho1 * rho1 / (2.0 * l1 * r * r);
  const double dcdrho1 = -rho1 / (l1 * r);

  out->residual = a * bracket - l2 * l2 - r * r + rho2 * rho2;
  out->partials(0) = dFdc * dcdl1;                  // k1 through l1
  out->partials(1) = 2.0 * r * bracket - 2.0 * l2;  // k2 through l2
  // r enters c directly and through l1, a = 2 l2 r directly and through l2, and -l2^2 - r^2.
  out->partials(2) = dFdc * (dcdl1 + dcdrOnly) + 2.0 * (l2 + r) * bracket - 2.0 * l2 - 2.0 * r;
  out->partials(3) = dFdc * dcdrho1;          // rho10 through rho1
  out->partials(4) = 2.0 * rho2;              // rho20 through rho2
  out->partials(5) = a * (-sp * c + cp * s);  // psi
  out->lengthPartials << out->partials(3), out->partials(4);
  return true;
}

}  // namespace rigbench
