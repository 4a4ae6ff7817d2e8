#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/spectralEstimates.h"

namespace rigbench::diagnosis {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> whiteNoise(std::size_t n, unsigned seed, double sigma) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> e(n);
  for (double& v : e) v = noise(rng);
  return e;
}

double variance(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  double s = 0.0;
  for (double v : x) s += (v - mean) * (v - mean);
  return s / static_cast<double>(x.size());
}

TEST(WelchPowerSpectrum, OfWhiteNoiseIsTwiceTheVarianceOverTheSampleRate) {
  const double sigma = 0.3;
  const double fs = 500.0;
  const std::vector<double> x = whiteNoise(1 << 16, 1, sigma);
  const PowerSpectrum s = welchPowerSpectrum(x, WelchOptions{fs, 256, 0.5});
  ASSERT_EQ(s.frequencyHz.size(), 129u);
  EXPECT_DOUBLE_EQ(s.resolutionHz, fs / 256.0);
  EXPECT_DOUBLE_EQ(s.frequencyHz[128], fs / 2.0);
  EXPECT_EQ(s.segments, (65536u - 256u) / 128u + 1u);
  // Every interior bin averages 511 segments (relative scatter about 1/sqrt(511 * 0.9) = 5 %),
  // their mean 127 bins more.
  double mean = 0.0;
  for (std::size_t k = 1; k < 128; ++k) {
    EXPECT_NEAR(s.density[k], 2.0 * sigma * sigma / fs, 0.25 * 2.0 * sigma * sigma / fs) << k;
    mean += s.density[k] / 127.0;
  }
  EXPECT_NEAR(mean, 2.0 * sigma * sigma / fs, 0.02 * 2.0 * sigma * sigma / fs);
}

TEST(WelchPowerSpectrum, SatisfiesParsevalExactlyForOneSegment) {
  // One segment: sum_k S[k] df = sum (w (x - mean))^2 / sum w^2 by Parseval's theorem of the DFT.
  const std::size_t m = 128;
  const std::vector<double> x = whiteNoise(m, 2, 1.7);
  double mean = 0.0;
  for (double v : x) mean += v / static_cast<double>(m);
  double windowed = 0.0;
  double windowPower = 0.0;
  for (std::size_t n = 0; n < m; ++n) {
    const double w = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(n) / m);
    windowed += w * w * (x[n] - mean) * (x[n] - mean);
    windowPower += w * w;
  }
  const PowerSpectrum s = welchPowerSpectrum(x, WelchOptions{100.0, m, 0.5});
  EXPECT_EQ(s.segments, 1u);
  double total = 0.0;
  for (double d : s.density) total += d * s.resolutionHz;
  EXPECT_NEAR(total, windowed / windowPower, 1e-12 * total);
}

TEST(WelchPowerSpectrum, ItsIntegralIsTheVarianceOfALongSignal) {
  const std::vector<double> x = whiteNoise(40000, 3, 2.0);
  const PowerSpectrum s = welchPowerSpectrum(x, WelchOptions{1000.0, 512, 0.5});
  double total = 0.0;
  for (double d : s.density) total += d * s.resolutionHz;
  EXPECT_NEAR(total, variance(x), 0.03 * variance(x));
}

TEST(WelchPowerSpectrum, PutsASinesPowerHalfTheSquaredAmplitudeAtItsFrequency) {
  const double fs = 1000.0;
  const double amplitude = 0.5;
  const double f0 = 70.0;
  std::vector<double> x(20000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = amplitude * std::sin(2.0 * kPi * f0 * static_cast<double>(i) / fs);
  }
  const PowerSpectrum s = welchPowerSpectrum(x, WelchOptions{fs, 1000, 0.5});
  std::size_t peak = 0;
  for (std::size_t k = 0; k < s.density.size(); ++k) {
    if (s.density[k] > s.density[peak]) peak = k;
  }
  EXPECT_DOUBLE_EQ(s.frequencyHz[peak], f0);
  double power = 0.0;  // Hann leaks into the two neighbours
  for (std::size_t k = peak - 2; k <= peak + 2; ++k) power += s.density[k] * s.resolutionHz;
  EXPECT_NEAR(power, amplitude * amplitude / 2.0, 1e-6);
}

TEST(WelchPowerSpectrum, LeavesOutSegmentsWithMissingSamples) {
  std::vector<double> x = whiteNoise(1024, 4, 1.0);
  x[10] = std::numeric_limits<double>::quiet_NaN();  // in segments starting at 0 only
  const PowerSpectrum s = welchPowerSpectrum(x, WelchOptions{1000.0, 256, 0.5});
  EXPECT_EQ(s.segments, 7u - 1u);
  for (double d : s.density) EXPECT_TRUE(std::isfinite(d));
}

TEST(WelchPowerSpectrum, RefusesBadOptionsAndSignalsShorterThanASegment) {
  const std::vector<double> x = whiteNoise(100, 5, 1.0);
  EXPECT_THROW(welchPowerSpectrum(x, WelchOptions{1000.0, 256, 0.5}), std::invalid_argument);
  std::string error;
  EXPECT_FALSE((WelchOptions{0.0, 64, 0.5}).isValid(&error));
  EXPECT_NE(error.find("sampleRateHz = 0"), std::string::npos) << error;
  EXPECT_FALSE((WelchOptions{1000.0, 63, 0.5}).isValid(&error));
  EXPECT_NE(error.find("segmentLength = 63"), std::string::npos) << error;
  EXPECT_FALSE((WelchOptions{1000.0, 64, 0.99}).isValid(&error));
  EXPECT_NE(error.find("overlap = 0.99"), std::string::npos) << error;
  EXPECT_THROW(welchCrossSpectrum(x, whiteNoise(99, 5, 1.0), WelchOptions{1000.0, 64, 0.5}),
               std::invalid_argument);
}

TEST(WelchCrossSpectrum, OfASignalWithAScaledCopyIsTheScaledPowerSpectrum) {
  const std::vector<double> x = whiteNoise(4096, 6, 1.0);
  std::vector<double> y = x;
  for (double& v : y) v *= -3.0;
  const WelchOptions options{1000.0, 256, 0.5};
  const PowerSpectrum sxx = welchPowerSpectrum(x, options);
  const CrossSpectrum sxy = welchCrossSpectrum(x, y, options);
  for (std::size_t k = 0; k < sxx.density.size(); ++k) {
    EXPECT_NEAR(sxy.density[k].real(), -3.0 * sxx.density[k], 1e-12 + 1e-9 * sxx.density[k]);
    EXPECT_NEAR(sxy.density[k].imag(), 0.0, 1e-12 + 1e-9 * sxx.density[k]);
  }
}

TEST(EstimateFrequencyResponse, RecoversAFirstOrderFilterWhereCoherenceIsHigh) {
  // y[k] = a y[k-1] + b u[k-1] + v[k]: H(e^jw) = b e^-jw / (1 - a e^-jw); u white, v small white.
  const double a = 0.9;
  const double b = 0.5;
  const double fs = 1000.0;
  const std::vector<double> u = whiteNoise(1 << 16, 7, 1.0);
  const std::vector<double> v = whiteNoise(u.size(), 8, 0.05);
  std::vector<double> y;
  double previousY = 0.0;
  double previousU = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    previousY = a * previousY + b * previousU;
    previousU = u[k];
    y.push_back(previousY + v[k]);
  }
  const FrequencyResponseEstimate h = estimateFrequencyResponse(u, y, WelchOptions{fs, 512, 0.5});
  int checked = 0;
  for (std::size_t k = 1; k + 1 < h.frequencyHz.size(); ++k) {
    if (h.coherence[k] <= 0.9) continue;
    const double w = 2.0 * kPi * h.frequencyHz[k] / fs;
    const std::complex<double> z1 = std::polar(1.0, -w);
    const std::complex<double> expected = b * z1 / (1.0 - a * z1);
    EXPECT_NEAR(std::abs(h.response[k]) / std::abs(expected), 1.0, 0.05) << h.frequencyHz[k];
    EXPECT_NEAR(std::arg(h.response[k] / expected) * 180.0 / kPi, 0.0, 3.0) << h.frequencyHz[k];
    EXPECT_LE(h.coherence[k], 1.0);
    ++checked;
  }
  // |H| falls from 5 at DC to 0.26 at Nyquist, against output noise of 0.05: coherent almost
  // everywhere.
  EXPECT_GT(checked, 200);
}

TEST(EstimateFrequencyResponse, IsExactForAPeriodicInputWithTheRectangularWindowOverWholePeriods) {
  // u: cosines on the neighbouring bins 3, 4 and 5 of a 64-sample period; y = 0.2 / (1 - 0.8 q^-1)
  // u in steady state. One period per segment, no window: each segment's DFT is exact, so is H1.
  const std::size_t period = 64;
  std::vector<double> u(40 * period);
  for (std::size_t n = 0; n < u.size(); ++n) {
    const double t = static_cast<double>(n % period) / static_cast<double>(period);
    u[n] = std::cos(2.0 * kPi * 3.0 * t) + 0.5 * std::cos(2.0 * kPi * 4.0 * t + 1.0) +
           0.3 * std::cos(2.0 * kPi * 5.0 * t + 2.0);
  }
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t n = 1; n < u.size(); ++n) y[n] = 0.8 * y[n - 1] + 0.2 * u[n];
  // Drop 20 periods of transient (0.8^1280 is nothing).
  const std::vector<double> us(u.begin() + 20 * period, u.end());
  const std::vector<double> ys(y.begin() + 20 * period, y.end());
  WelchOptions rect{1.0, period, 0.0};
  rect.window = SpectralWindow::Rectangular;
  const FrequencyResponseEstimate exact = estimateFrequencyResponse(us, ys, rect);
  const FrequencyResponseEstimate hann =
      estimateFrequencyResponse(us, ys, WelchOptions{1.0, period, 0.5});
  double hannWorst = 0.0;
  for (std::size_t k : {3u, 4u, 5u}) {
    const std::complex<double> zi =
        std::polar(1.0, -2.0 * kPi * static_cast<double>(k) / static_cast<double>(period));
    const std::complex<double> h = 0.2 / (1.0 - 0.8 * zi);
    EXPECT_NEAR(std::abs(exact.response[k] - h), 0.0, 1e-12) << k;
    EXPECT_NEAR(exact.coherence[k], 1.0, 1e-12) << k;
    hannWorst = std::max(hannWorst, std::abs(hann.response[k] - h));
  }
  // The Hann window mixes neighbouring bins into each estimate; the rectangular one does not.
  EXPECT_GT(hannWorst, 1e-6);
}

TEST(EstimateFrequencyResponse, CoherenceIsLowForAnUnrelatedOutput) {
  const std::vector<double> u = whiteNoise(1 << 15, 9, 1.0);
  const std::vector<double> y = whiteNoise(u.size(), 10, 1.0);
  const FrequencyResponseEstimate h =
      estimateFrequencyResponse(u, y, WelchOptions{1000.0, 256, 0.5});
  double mean = 0.0;
  for (double c : h.coherence) mean += c / static_cast<double>(h.coherence.size());
  // Expected coherence of independent signals is about 1 / (effective segments) ~ 1/230.
  EXPECT_LT(mean, 0.02);
}

TEST(WelchPowerSpectrum, GivesTheSameAnswerFromConcurrentThreads) {
  // FFTW's planner is not thread-safe; the estimates serialise it, so parallel fits may call them.
  const std::vector<double> x = whiteNoise(8192, 11, 1.0);
  const PowerSpectrum serial = welchPowerSpectrum(x, WelchOptions{1000.0, 512, 0.5});
  std::vector<PowerSpectrum> results(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < results.size(); ++i) {
    threads.emplace_back([&, i] {
      for (int repeat = 0; repeat < 20; ++repeat) {
        results[i] = welchPowerSpectrum(x, WelchOptions{1000.0, 512, 0.5});
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (const PowerSpectrum& r : results) EXPECT_EQ(r.density, serial.density);
}

TEST(DefaultSegmentLength, GivesAtLeastEightHalfOverlappingSegments) {
  EXPECT_EQ(defaultSegmentLength(5000), 1024u);
  EXPECT_EQ(defaultSegmentLength(100), 16u);
  EXPECT_EQ(defaultSegmentLength(1000000), 4096u);
  EXPECT_THROW(defaultSegmentLength(15), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::diagnosis
