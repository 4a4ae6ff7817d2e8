#include <gtest/gtest.h>

#include "core/lti/stateSpace.h"

#include "jointLoops.h"

namespace rigbench::lti {
namespace {

TEST(StateSpace, RealisationReproducesTheTransferFunction) {
  const TransferFunction h({2.0, 3.0, 4.0}, {5.0, 1.0, 2.0});  // biproper: D = 2
  const StateSpace ss = toStateSpace(h);
  ASSERT_EQ(ss.a.rows(), 2);
  EXPECT_DOUBLE_EQ(ss.d, 2.0);
  for (const std::complex<double> s :
       {std::complex<double>(0.1, 2.0), std::complex<double>(-3.0, 0.5)}) {
    const Eigen::MatrixXcd m =
        s * Eigen::MatrixXcd::Identity(2, 2) - ss.a.cast<std::complex<double>>();
    const std::complex<double> g =
        (ss.c.cast<std::complex<double>>() * m.inverse() * ss.b.cast<std::complex<double>>())(0) +
        ss.d;
    EXPECT_NEAR(std::abs(g - h.evaluate(s)), 0.0, 1e-13);
  }
}

TEST(StateSpace, StaticGainHasNoStates) {
  const StateSpace ss = toStateSpace(TransferFunction::gain(3.0));
  EXPECT_EQ(ss.a.rows(), 0);
  EXPECT_EQ(ss.d, 3.0);
}

}  // namespace
}  // namespace rigbench::lti
