// tableExp, the hot path's inline exponential, against std::exp and exact values.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "sim/tableExp.h"
#include "sim/tableExpPair.h"

namespace rigbench::sim {
namespace {

constexpr double kUlp = std::numeric_limits<double>::epsilon();  // at 1; relative below

double relativeError(double x) { return std::abs(tableExp(x) - std::exp(x)) / std::exp(x); }

TEST(TableExp, AgreesWithStdExpWithinTwoUlpOverTheTanhRange) {
  // tanhByExp calls it with -2|x| in (-38, 0]: a dense sweep there.
  double worst = 0.0;
  for (double x = -38.0; x <= 0.0; x += 1e-5) worst = std::max(worst, relativeError(x));
  EXPECT_LT(worst, 2.0 * kUlp);
}

TEST(TableExp, AgreesWithStdExpWithinTwoUlpOverItsWholeDomain) {
  std::mt19937_64 generator(11);
  std::uniform_real_distribution<double> uniform(-708.0, 0.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) worst = std::max(worst, relativeError(uniform(generator)));
  EXPECT_LT(worst, 2.0 * kUlp);
}

TEST(TableExp, MatchesTheExactValuesWithinTwoUlp) {
  EXPECT_EQ(tableExp(0.0), 1.0);
  // e^x to 40 digits (mpmath), from the argument of the damping's tanh to the saturation at -38.
  const struct {
    double x;
    double exact;
  } cases[] = {{-0.5, 0.6065306597126334236037995349911804534419},
               {-1.0, 0.3678794411714423215955237701614608674458},
               {-10.0, 4.539992976248485153559151556055061023792e-5},
               {-38.0, 3.139132792048029628708964652231919649102e-17}};
  for (const auto& c : cases) EXPECT_NEAR(tableExp(c.x), c.exact, 2.0 * kUlp * c.exact) << c.x;
}

TEST(TableExp, PropagatesANaN) {
  EXPECT_TRUE(std::isnan(tableExp(std::numeric_limits<double>::quiet_NaN())));
}

#if defined(__SSE2__)
TEST(TableExp, PairGivesTheBitsOfTheScalarInEachLane) {
  // Actuator::stepPair's derivatives use the two-lane version: each lane must be tableExp's
  // number bit for bit, over the tanh range and the whole domain, lanes differing.
  std::mt19937_64 generator(5);
  std::uniform_real_distribution<double> uniform(-708.0, 0.0);
  int mismatches = 0;
  for (int i = 0; i < 400000; ++i) {
    const double x0 = i < 200000 ? -38.0 * i / 200000.0 : uniform(generator);
    const double x1 = uniform(generator);
    double out[2];
    _mm_storeu_pd(out, tableExpPair(_mm_set_pd(x1, x0)));
    const double expected[2] = {tableExp(x0), tableExp(x1)};
    if (std::memcmp(out, expected, sizeof out) != 0) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0);
}
#endif

}  // namespace
}  // namespace rigbench::sim
