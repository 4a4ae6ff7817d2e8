// The latency histogram's percentiles against samples whose order statistics are known.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "hw/jitterStatistics.h"

namespace rigbench::hw {
namespace {

TEST(JitterHistogram, PercentilesOfAUniformRampAreItsOrderStatistics) {
  JitterHistogram h(1e-6, 5000);
  // 1000 latencies 0.5, 1.5, ..., 999.5 us: the k-th smallest lies in bin k - 1.
  for (int k = 0; k < 1000; ++k) h.record((k + 0.5) * 1e-6);
  const JitterStats s = h.stats();
  EXPECT_EQ(s.samples, 1000u);
  EXPECT_NEAR(s.p50, 500e-6, 1e-12);   // 500th sample, bin [499, 500) us
  EXPECT_NEAR(s.p99, 990e-6, 1e-12);   // 990th
  EXPECT_NEAR(s.p999, 999e-6, 1e-12);  // 999th
  EXPECT_DOUBLE_EQ(s.max, 999.5e-6);
  EXPECT_NEAR(s.mean, 500e-6, 1e-12);
  EXPECT_EQ(s.beyondRange, 0u);
}

TEST(JitterHistogram, PercentilesBeyondTheRangeReportTheMaximum) {
  JitterHistogram h(1e-6, 100);  // 100 us range
  for (int k = 0; k < 98; ++k) h.record(10e-6);
  h.record(3e-3);
  h.record(5e-3);
  const JitterStats s = h.stats();
  EXPECT_EQ(s.beyondRange, 2u);
  EXPECT_NEAR(s.p50, 11e-6, 1e-12);
  EXPECT_DOUBLE_EQ(s.p99, 5e-3);
  EXPECT_DOUBLE_EQ(s.max, 5e-3);
}

TEST(JitterHistogram, NegativeAndNanLatenciesCountAsZero) {
  JitterHistogram h;
  h.record(-1e-6);
  h.record(std::nan(""));
  const JitterStats s = h.stats();
  EXPECT_EQ(s.samples, 2u);
  EXPECT_DOUBLE_EQ(s.max, 0.0);
  EXPECT_DOUBLE_EQ(s.p50, 0.0);
}

TEST(JitterHistogram, ResetClearsEverything) {
  JitterHistogram h;
  h.record(1e-3);
  h.reset();
  const JitterStats s = h.stats();
  EXPECT_EQ(s.samples, 0u);
  EXPECT_DOUBLE_EQ(s.max, 0.0);
  EXPECT_DOUBLE_EQ(s.p999, 0.0);
}

TEST(JitterHistogram, BadBinsAreRejectedWithTheValue) {
  EXPECT_THROW(JitterHistogram(0.0, 10), std::invalid_argument);
  try {
    JitterHistogram(1e-6, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bins = 0"), std::string::npos);
  }
}

}  // namespace
}  // namespace rigbench::hw
