#include "core/lti/stateSpace.h"

namespace rigbench::lti {

StateSpace toStateSpace(const TransferFunction& tf) {
  const Polynomial& den = tf.denominator();
  const int n = den.degree();
  const double lead = den.leadingCoefficient();
  StateSpace ss;
  ss.d = tf.numerator().coefficient(n) / lead;
  ss.a = Eigen::MatrixXd::Zero(n, n);
  ss.b = Eigen::VectorXd::Zero(n);
  ss.c = Eigen::RowVectorXd::Zero(n);
  if (n == 0) return ss;
  // Controllable canonical form of num/den = d + (num - d den)/den, den made monic.
  for (int i = 0; i + 1 < n; ++i) ss.a(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    ss.a(n - 1, i) = -den.coefficient(i) / lead;
    ss.c(i) = tf.numerator().coefficient(i) / lead - ss.d * den.coefficient(i) / lead;
  }
  ss.b(n - 1) = 1.0;
  return ss;
}

}  // namespace rigbench::lti
