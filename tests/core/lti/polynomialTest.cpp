#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/lti/polynomial.h"

namespace rigbench::lti {
namespace {

TEST(Polynomial, CoefficientsAreAscendingAndLeadingZerosAreTrimmed) {
  const Polynomial p({1.0, 2.0, 3.0, 0.0, 0.0});  // 1 + 2x + 3x^2
  EXPECT_EQ(p.degree(), 2);
  EXPECT_EQ(p.coefficients(), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_DOUBLE_EQ(p.evaluate(2.0), 1.0 + 4.0 + 12.0);
  EXPECT_EQ(p.leadingCoefficient(), 3.0);
  EXPECT_EQ(p.coefficient(7), 0.0);
}

TEST(Polynomial, ZeroPolynomialHasDegreeZeroAndIsZero) {
  EXPECT_TRUE(Polynomial().isZero());
  EXPECT_TRUE(Polynomial(std::vector<double>{}).isZero());
  EXPECT_TRUE(Polynomial({0.0, 0.0}).isZero());
  EXPECT_EQ(Polynomial({0.0, 0.0}).degree(), 0);
  EXPECT_FALSE(Polynomial({0.0, 1.0}).isZero());
  EXPECT_THROW(Polynomial().roots(), std::invalid_argument);
}

TEST(Polynomial, EvaluatesAtComplexPoints) {
  const Polynomial p({1.0, 0.0, 1.0});  // 1 + x^2 vanishes at +-j
  EXPECT_NEAR(std::abs(p.evaluate(std::complex<double>(0.0, 1.0))), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(p.evaluate(std::complex<double>(1.0, 1.0)) - std::complex<double>(1.0, 2.0)),
              0.0, 1e-15);
}

TEST(Polynomial, FromRootsAndRootsRoundTrip) {
  const std::vector<std::complex<double>> roots{{-1.0, 2.0}, {-1.0, -2.0}, {3.0, 0.0}};
  const Polynomial p = Polynomial::fromRoots(roots, 2.0);
  // 2 (s^2 + 2s + 5)(s - 3) = 2 (s^3 - s^2 - s - 15)
  EXPECT_EQ(p.coefficients(), (std::vector<double>{-30.0, -2.0, -2.0, 2.0}));
  auto found = p.roots();
  ASSERT_EQ(found.size(), 3u);
  for (const auto& r : roots) {
    const auto nearest = std::min_element(found.begin(), found.end(), [&](auto a, auto b) {
      return std::abs(a - r) < std::abs(b - r);
    });
    EXPECT_NEAR(std::abs(*nearest - r), 0.0, 1e-12);
  }
}

TEST(Polynomial, RootsAtTheOriginAreExact) {
  const auto r = Polynomial({0.0, 0.0, 0.0, 0.71}).roots();
  ASSERT_EQ(r.size(), 3u);
  for (const auto& x : r) EXPECT_EQ(x, std::complex<double>(0.0, 0.0));
  const auto mixed = Polynomial({0.0, -2.0, 1.0}).roots();  // s (s - 2)
  ASSERT_EQ(mixed.size(), 2u);
  EXPECT_EQ(mixed[0], std::complex<double>(0.0, 0.0));
  EXPECT_NEAR(std::abs(mixed[1] - 2.0), 0.0, 1e-15);
}

TEST(Polynomial, FromRootsRejectsUnpairedComplexRoots) {
  EXPECT_THROW(Polynomial::fromRoots({{1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(Polynomial::fromRoots({{std::nan(""), 0.0}}), std::invalid_argument);
}

TEST(Polynomial, ArithmeticMatchesHandExpansion) {
  const Polynomial a({1.0, 1.0});   // 1 + x
  const Polynomial b({-1.0, 1.0});  // -1 + x
  EXPECT_EQ((a * b).coefficients(), (std::vector<double>{-1.0, 0.0, 1.0}));
  EXPECT_EQ((a + b).coefficients(), (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ((a - b).coefficients(), (std::vector<double>{2.0}));
  EXPECT_EQ((a - a).degree(), 0);
  EXPECT_TRUE((a - a).isZero());
  EXPECT_EQ(a.scaled(3.0), Polynomial({3.0, 3.0}));
  EXPECT_EQ(Polynomial({5.0, 3.0, 2.0}).derivative(), Polynomial({3.0, 4.0}));
  EXPECT_TRUE(Polynomial({5.0}).derivative().isZero());
}

TEST(Polynomial, ReportsNonFiniteCoefficients) {
  EXPECT_FALSE(Polynomial({1.0, std::nan("")}).isFinite());
  EXPECT_THROW(Polynomial({1.0, std::nan("")}).roots(), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::lti
