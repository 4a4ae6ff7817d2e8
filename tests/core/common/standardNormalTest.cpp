#include <algorithm>
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "core/common/standardNormal.h"

namespace rigbench {
namespace {

// Reference values computed independently of this code: a Python transcription of Matsumoto and
// Nishimura's mt19937-64.c (checked against the standard's 10000th output, 9981545732273789042)
// and the Box-Muller pairs of the definition in standardNormal.h, in double precision. The
// tolerance allows the last bits of log, sin and cos to differ between maths libraries.
constexpr double kUlps = 4e-16;

void expectSequence(std::uint64_t seed, const std::array<double, 6>& reference) {
  StandardNormal normal(seed);
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const double z = normal();
    EXPECT_NEAR(z, reference[i], kUlps * std::max(1.0, std::abs(reference[i])))
        << "seed " << seed << ", draw " << i + 1;
  }
}

TEST(StandardNormal, FirstDrawsOfSeedOneMatchTheIndependentReference) {
  expectSequence(1, {0.35099249780849107, 0.405290193321616, 1.0859449105047105,
                     0.14429265930606544, 0.789188776110496, -0.49143895425895007});
}

TEST(StandardNormal, FirstDrawsOfTheDefaultMersenneSeedMatchTheIndependentReference) {
  expectSequence(5489, {-0.005306343395330782, 1.7581858833771145, 1.4873239934136901,
                        -0.5179291279347079, -0.16309601038179491, 0.11098658787787424});
}

TEST(StandardNormal, EngineIsTheStandardsMersenneTwister) {
  std::mt19937_64 engine;  // [rand.predef]: the 10000th output of a default-constructed engine
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ULL);
}

TEST(StandardNormal, ReseedingRestartsTheSequenceMidPair) {
  StandardNormal normal(1);
  normal();  // leaves the second of the pair pending
  normal.seed(1);
  EXPECT_NEAR(normal(), 0.35099249780849107, kUlps);
}

TEST(StandardNormal, MomentsAreThoseOfAUnitNormal) {
  StandardNormal normal(3);
  constexpr int kN = 200000;
  double sum = 0.0;
  double sumSquares = 0.0;
  double sumFourth = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double z = normal();
    sum += z;
    sumSquares += z * z;
    sumFourth += z * z * z * z;
  }
  const double mean = sum / kN;
  const double variance = sumSquares / kN - mean * mean;
  // Five standard errors: 1/sqrt(N) for the mean, sqrt(2/N) for the variance, sqrt(96/N) for
  // the fourth moment (3).
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(kN));
  EXPECT_NEAR(variance, 1.0, 5.0 * std::sqrt(2.0 / kN));
  EXPECT_NEAR(sumFourth / kN, 3.0, 5.0 * std::sqrt(96.0 / kN));
}

}  // namespace
}  // namespace rigbench
