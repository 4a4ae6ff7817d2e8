#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/localisation.h"

namespace rigbench::diagnosis {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFs = 1000.0;
constexpr std::size_t kSamples = 5000;  // 5 s at 1 kHz, as a standard run

// Noise levels of the synthetic channels, each side (measured and simulated): the floor of a
// residual is sqrt(2) times these.
const std::map<std::string, double> kNoise = {
    {"gamma", 1e-4}, {"fs1", 0.5}, {"fs2", 0.5}, {"lvdt1", 2e-6}, {"lvdt2", 2e-6}};

// A run where the simulator is exact: both sides are the same smooth signals plus independent
// white noise; gamma = 0.5 sin(2 pi 0.5 t), forces and LVDTs follow it.
LocalisationInput exactReplay(unsigned seed) {
  LocalisationInput in;
  std::mt19937 rng(seed);
  in.t.resize(kSamples);
  in.gammaDes.resize(kSamples);
  for (std::size_t i = 0; i < kSamples; ++i) {
    in.t[i] = static_cast<double>(i) / kFs;
    in.gammaDes[i] = 0.5 * std::sin(2.0 * kPi * 0.5 * in.t[i]);
  }
  for (const auto& [name, sigma] : kNoise) {
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<double> clean(kSamples);
    for (std::size_t i = 0; i < kSamples; ++i) {
      const double g = in.gammaDes[i];
      clean[i] = name == "gamma"   ? g
                 : name == "fs1"   ? 200.0 + 300.0 * g
                 : name == "fs2"   ? 200.0 - 300.0 * g
                 : name == "lvdt1" ? 0.02 * g
                                   : -0.02 * g;
    }
    std::vector<double> measured = clean;
    std::vector<double> simulated = clean;
    for (std::size_t i = 0; i < kSamples; ++i) {
      measured[i] += noise(rng);
      simulated[i] += noise(rng);
    }
    in.measured[name] = measured;
    in.simulated[name] = simulated;
  }
  return in;
}

double floorOf(const std::string& channel) { return std::sqrt(2.0) * kNoise.at(channel); }

TEST(Localise, FindsNothingWhenTheSimulatorIsExactUpToNoise) {
  const LocalisationReport r = localise(exactReplay(1), LocalisationOptions{});
  EXPECT_NEAR(r.sampleRateHz, kFs, 1e-9);
  ASSERT_EQ(r.channels.size(), 5u);
  for (const ChannelResidualReport& c : r.channels) {
    EXPECT_NEAR(c.floorSigma, floorOf(c.channel), 0.1 * floorOf(c.channel)) << c.channel;
    EXPECT_NEAR(c.ratioToFloor, 1.0, 0.1) << c.channel;
    EXPECT_FALSE(c.significant) << c.channel;
    EXPECT_TRUE(c.windows.empty()) << c.channel;
    EXPECT_TRUE(c.bands.empty()) << c.channel;
    EXPECT_TRUE(c.whiteness.isWhite(0.001)) << c.channel;
    for (const OperatingRegionBin& b : c.regions) EXPECT_FALSE(b.aboveFloor) << c.channel;
  }
  EXPECT_TRUE(r.frequencyResponseCompared);
}

TEST(Localise, PlacesAResidualBurstBetweenTwoAndTwoAndAHalfSeconds) {
  LocalisationInput in = exactReplay(2);
  // A 30 Hz burst of amplitude 1 mrad on the measured angle, 5 floors of RMS, from 2.0 to 2.5 s.
  for (std::size_t i = 2000; i < 2500; ++i) {
    in.measured["gamma"][i] += 1e-3 * std::sin(2.0 * kPi * 30.0 * in.t[i]);
  }
  const LocalisationOptions options;
  const LocalisationReport r = localise(in, options);
  const ChannelResidualReport* gamma = r.channel("gamma");
  ASSERT_NE(gamma, nullptr);
  EXPECT_TRUE(gamma->significant);
  ASSERT_EQ(gamma->windows.size(), 1u);
  const TimeWindow& w = gamma->windows.front();
  // Window centres see the burst up to half a window before it starts and after it ends.
  EXPECT_NEAR(w.start, 2.0, 0.5 * options.windowSeconds);
  EXPECT_NEAR(w.end, 2.5, 0.5 * options.windowSeconds);
  // The burst's energy 500 (1e-3)^2 / 2 = 2.5e-4 is the excess; the run's total adds the floor's
  // 5000 (1.41e-4)^2 = 1e-4.
  EXPECT_NEAR(w.score, 2.5e-4 / (2.5e-4 + 1e-4), 0.05);
  EXPECT_GT(w.peakRatio, 4.0);
  for (const std::string name : {"fs1", "fs2", "lvdt1", "lvdt2"}) {
    EXPECT_TRUE(r.channel(name)->windows.empty()) << name;
    EXPECT_FALSE(r.channel(name)->significant) << name;
  }
}

TEST(Localise, FindsASeventyHertzResidualToneInABandThatContainsIt) {
  LocalisationInput in = exactReplay(3);
  for (std::size_t i = 0; i < kSamples; ++i) {
    in.measured["fs2"][i] += 2.0 * std::sin(2.0 * kPi * 70.0 * in.t[i]);
  }
  const LocalisationReport r = localise(in, LocalisationOptions{});
  const ChannelResidualReport* fs2 = r.channel("fs2");
  ASSERT_FALSE(fs2->bands.empty());
  const FrequencyBand& b = fs2->bands.front();
  EXPECT_LE(b.fLowHz, 70.0);
  EXPECT_GE(b.fHighHz, 70.0);
  EXPECT_LT(b.fHighHz - b.fLowHz, 10.0);
  EXPECT_NEAR(b.peakHz, 70.0, fs2->residualSpectrum.resolutionHz);
  // The tone holds 2^2 / 2 = 2 N^2 of the residual's 2 + 0.5 N^2 (floor sigma^2 = 2 0.5^2).
  EXPECT_NEAR(b.energyShare, 2.0 / 2.5, 0.05);
  EXPECT_EQ(fs2->bands.size(), 1u);
  EXPECT_NEAR(fs2->floorDensity, 2.0 * 0.5 / kFs, 0.2 * 2.0 * 0.5 / kFs);
  EXPECT_TRUE(r.channel("fs1")->bands.empty());
  EXPECT_FALSE(fs2->whiteness.isWhite());
}

TEST(Localise, ShowsAResidualOnlyAtPositiveVelocityInThePositiveVelocityBins) {
  LocalisationInput in = exactReplay(4);
  // gamma' = 0.5 pi cos(pi t) > 0 where cos(pi t) > 0; there the load cell reads 3 N more, as
  // an unmodelled friction would (a white extra noise would instead raise the measured floor).
  for (std::size_t i = 0; i < kSamples; ++i) {
    if (std::cos(kPi * in.t[i]) > 0.0) in.measured["fs1"][i] += 3.0;
  }
  const LocalisationReport r = localise(in, LocalisationOptions{});
  const ChannelResidualReport* fs1 = r.channel("fs1");
  EXPECT_NEAR(fs1->floorSigma, floorOf("fs1"), 0.1 * floorOf("fs1"));
  double positiveScore = 0.0;
  int velocityBins = 0;
  for (const OperatingRegionBin& b : fs1->regions) {
    if (b.variable != "velocity") continue;
    ++velocityBins;
    ASSERT_TRUE(b.enoughSamples) << b.low;
    if (b.low >= 0.0) {
      EXPECT_TRUE(b.aboveFloor) << b.low << ".." << b.high;
      EXPECT_NEAR(b.ratioToFloor, std::sqrt(9.0 + 0.5) / floorOf("fs1"), 0.5) << b.low;
      positiveScore += b.score;
    } else {
      EXPECT_FALSE(b.aboveFloor) << b.low << ".." << b.high;
      EXPECT_LT(b.score, 0.01) << b.low;
    }
  }
  EXPECT_EQ(velocityBins, 6);
  // Excess energy 2500 * 9 of a total 2500 * 9 + 5000 * 0.5.
  EXPECT_NEAR(positiveScore, 22500.0 / 25000.0, 0.03);
  // The angle bins see it everywhere (the arm passes every angle in both directions).
  for (const OperatingRegionBin& b : fs1->regions) {
    if (b.variable == "angle") {
      EXPECT_TRUE(b.aboveFloor) << b.low;
    }
  }
}

TEST(Localise, ReadsAnExtraWhiteNoiseOnTheMeasurementAsANoiseMismatchNotAGap) {
  // White noise added to the measured LVDT raises its floor with it: the residual stays at the
  // floor, and the mismatch of the two floors is what tells it.
  LocalisationInput in = exactReplay(11);
  std::mt19937 rng(110);
  std::normal_distribution<double> extra(0.0, 3e-5);
  for (double& x : in.measured["lvdt2"]) x += extra(rng);
  const LocalisationReport report = localise(in, LocalisationOptions{});
  const ChannelResidualReport* lvdt2 = report.channel("lvdt2");
  EXPECT_NEAR(lvdt2->measuredFloorSigma, std::hypot(3e-5, 2e-6), 3e-6);
  EXPECT_NEAR(lvdt2->simulatedFloorSigma, 2e-6, 2e-7);
  EXPECT_TRUE(lvdt2->measuredNoiseExceedsSimulated);
  EXPECT_FALSE(lvdt2->significant);
  EXPECT_FALSE(localise(exactReplay(11), LocalisationOptions{})
                   .channel("lvdt2")
                   ->measuredNoiseExceedsSimulated);
}

TEST(Localise, ShowsAResidualWhileBothValvesDrawHighFlowAndInContact) {
  LocalisationInput in = exactReplay(5);
  in.i1.resize(kSamples);
  in.i2.resize(kSamples);
  in.contact.assign(kSamples, 0.0);
  for (std::size_t i = 0; i < kSamples; ++i) {
    in.i1[i] = 0.01 * std::sin(2.0 * kPi * 0.5 * in.t[i]);
    in.i2[i] = -0.01 * std::sin(2.0 * kPi * 0.7 * in.t[i]);
    const bool both = std::abs(in.i1[i]) > 0.006 && std::abs(in.i2[i]) > 0.006;
    if (both) in.measured["lvdt2"][i] += 3e-5;  // 10 floors of offset while both draw high flow
    if (i >= 4000) {
      in.contact[i] = 1.0;
      in.measured["lvdt1"][i] += 2e-5;
    }
  }
  const LocalisationReport r = localise(in, LocalisationOptions{});
  int highFlowBins = 0;
  for (const OperatingRegionBin& b : r.channel("lvdt2")->regions) {
    if (b.variable != "high_flow") continue;
    ++highFlowBins;
    EXPECT_EQ(b.aboveFloor, b.low == 1.0) << b.low;
  }
  EXPECT_EQ(highFlowBins, 2);
  int contactBins = 0;
  for (const OperatingRegionBin& b : r.channel("lvdt1")->regions) {
    if (b.variable != "contact") continue;
    ++contactBins;
    EXPECT_EQ(b.samples, b.low == 1.0 ? 1000u : 4000u);
    EXPECT_EQ(b.aboveFloor, b.low == 1.0) << b.low;
  }
  EXPECT_EQ(contactBins, 2);
  // A window of time too: contact from 4.0 s to the end.
  ASSERT_FALSE(r.channel("lvdt1")->windows.empty());
  EXPECT_NEAR(r.channel("lvdt1")->windows.front().start, 4.0, 0.05);
}

TEST(Localise, ReportsButDoesNotScoreABinWithTooFewSamples) {
  LocalisationInput in = exactReplay(6);
  in.contact.assign(kSamples, 0.0);
  for (std::size_t i = 0; i < 50; ++i) {
    in.contact[i + 1000] = 1.0;
    in.measured["fs1"][i + 1000] += 20.0;
  }
  const LocalisationReport r = localise(in, LocalisationOptions{});
  for (const OperatingRegionBin& b : r.channel("fs1")->regions) {
    if (b.variable == "contact" && b.low == 1.0) {
      EXPECT_EQ(b.samples, 50u);
      EXPECT_FALSE(b.enoughSamples);
      EXPECT_FALSE(b.aboveFloor);
      EXPECT_EQ(b.score, 0.0);
    }
  }
}

TEST(Localise, FindsWhereTheMeasuredResponseFromReferenceToAngleDiffersFromTheSimulated) {
  // Reference: white noise; simulated angle a first-order lag of it; the measured angle adds a
  // resonant band-pass at 70 Hz (pole radius 0.98, bandwidth (1 - r) fs / pi = 6.4 Hz).
  LocalisationInput in = exactReplay(7);
  std::mt19937 rng(70);
  std::normal_distribution<double> u(0.0, 0.01);
  for (double& g : in.gammaDes) g = u(rng);
  const double w0 = 2.0 * kPi * 70.0 / kFs;
  const double r = 0.98;
  double y1 = 0.0;
  double u1 = 0.0;
  double b1 = 0.0;
  double b2 = 0.0;
  double u2 = 0.0;
  std::normal_distribution<double> noise(0.0, 1e-5);
  for (std::size_t i = 0; i < kSamples; ++i) {
    y1 = 0.9 * y1 + 0.5 * u1;  // the simulated plant, |H| = 1.2 at 70 Hz
    const double band = 2.0 * r * std::cos(w0) * b1 - r * r * b2 + 0.01 * (in.gammaDes[i] - u2);
    b2 = b1;
    b1 = band;
    u2 = u1;
    u1 = in.gammaDes[i];
    in.simulated["gamma"][i] = y1 + noise(rng);
    in.measured["gamma"][i] = y1 + band + noise(rng);
  }
  const LocalisationOptions options;
  const LocalisationReport report = localise(in, options);
  ASSERT_TRUE(report.frequencyResponseCompared);
  EXPECT_GT(report.coherentBins, 200u);
  ASSERT_FALSE(report.responseMismatches.empty());
  bool found = false;
  for (const FrequencyResponseMismatch& m : report.responseMismatches) {
    // Nothing is flagged far from the resonance.
    EXPECT_GT(m.fHighHz, 50.0);
    EXPECT_LT(m.fLowHz, 90.0);
    if (m.fLowHz <= 70.0 && m.fHighHz >= 70.0) {
      found = true;
      EXPECT_GT(std::abs(m.worstMagnitudeDb) + std::abs(m.worstPhaseDeg) / 10.0, 2.0);
      EXPECT_GT(m.meanCoherence, options.frfCoherence);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Localise, DoesNotCallTheRoundingOfAQuantisedMeasurementAGap) {
  // The rig's 12-bit LVDT reads the simulated piston exactly, rounded to its count: the residual
  // is the rounding error (at most q / 2), which is the floor, not a gap.
  LocalisationInput in = exactReplay(8);
  const double q = 1.78e-5;
  for (std::size_t i = 0; i < kSamples; ++i) {
    const double x = 0.02 * 0.5 * std::sin(2.0 * kPi * 0.05 * in.t[i]);  // slow: 0.2 count/ms
    in.simulated["lvdt1"][i] = x;
    in.measured["lvdt1"][i] = q * std::round(x / q);
  }
  const LocalisationReport report = localise(in, LocalisationOptions{});
  const ChannelResidualReport* lvdt1 = report.channel("lvdt1");
  EXPECT_GE(lvdt1->measuredFloorSigma, q / std::sqrt(12.0) - 1e-12);
  EXPECT_FALSE(lvdt1->significant) << lvdt1->ratioToFloor;
  EXPECT_TRUE(lvdt1->windows.empty());
}

// Coloured noise of standard deviation sigma: white noise through y[k] = 0.95 y[k-1] + w[k], as a
// closed loop turns sensor noise into slow force and angle wander.
std::vector<double> loopNoise(std::size_t n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> w(0.0, sigma * std::sqrt(1.0 - 0.95 * 0.95));
  std::vector<double> y;
  double previous = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    previous = 0.95 * previous + w(rng);
    y.push_back(previous);
  }
  return y;
}

TEST(Localise, WithASecondReplayTakesTheNoiseTheLoopPropagatesAsFloor) {
  // Measured, simulated and the second replay each carry their own realisation of 10 floors of
  // loop noise on fs1: the measurement floor alone calls that a gap, the replay floor does not.
  LocalisationInput in = exactReplay(12);
  const double sigma = 10.0 * kNoise.at("fs1");
  const std::vector<double> a = loopNoise(kSamples, sigma, 120);
  const std::vector<double> b = loopNoise(kSamples, sigma, 121);
  const std::vector<double> c = loopNoise(kSamples, sigma, 122);
  std::vector<double> again = in.simulated["fs1"];
  std::mt19937 rng(123);
  std::normal_distribution<double> noise(0.0, kNoise.at("fs1"));
  for (std::size_t i = 0; i < kSamples; ++i) {
    in.measured["fs1"][i] += a[i];
    in.simulated["fs1"][i] += b[i];
    again[i] = in.simulated["fs1"][i] - b[i] + c[i] + noise(rng);
  }
  const LocalisationReport without = localise(in, LocalisationOptions{});
  EXPECT_TRUE(without.channel("fs1")->significant);
  EXPECT_FALSE(without.channel("fs1")->bands.empty());

  in.simulatedAgain["fs1"] = again;
  const LocalisationReport with = localise(in, LocalisationOptions{});
  const ChannelResidualReport* fs1 = with.channel("fs1");
  // Both differences have variance 2 sigma^2 (+ 2 white floors^2): the floors agree.
  EXPECT_NEAR(fs1->replayFloorSigma, std::sqrt(2.0) * sigma, 0.2 * std::sqrt(2.0) * sigma);
  EXPECT_NEAR(fs1->ratioToFloor, 1.0, 0.2);
  EXPECT_FALSE(fs1->significant);
  EXPECT_TRUE(fs1->windows.empty());
  EXPECT_TRUE(fs1->bands.empty());
  for (const OperatingRegionBin& bin : fs1->regions) EXPECT_FALSE(bin.aboveFloor) << bin.variable;
  // The other channels have no second replay and keep their white floor.
  EXPECT_EQ(with.channel("fs2")->replayFloorSigma, 0.0);

  // A real gap on top is still found: a 30 Hz burst of 8 times the loop noise from 2.0 to 2.5 s
  // (RMS 5.7 sigma against the local floor sqrt(2) sigma, which scatters: the loop noise is slow).
  for (std::size_t i = 2000; i < 2500; ++i) {
    in.measured["fs1"][i] += 8.0 * sigma * std::sin(2.0 * kPi * 30.0 * in.t[i]);
  }
  const LocalisationReport gap = localise(in, LocalisationOptions{});
  ASSERT_EQ(gap.channel("fs1")->windows.size(), 1u);
  EXPECT_NEAR(gap.channel("fs1")->windows.front().start, 2.0, 0.05);
  EXPECT_NEAR(gap.channel("fs1")->windows.front().end, 2.5, 0.05);
}

TEST(Localise, RefusesBadInputNamingIt) {
  auto message = [](const LocalisationInput& in) {
    try {
      localise(in, LocalisationOptions{});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LocalisationInput noGamma = exactReplay(9);
  noGamma.simulated.erase("gamma");
  EXPECT_NE(message(noGamma).find("simulated channels have no \"gamma\""), std::string::npos);
  LocalisationInput shortFs1 = exactReplay(9);
  shortFs1.measured["fs1"].pop_back();
  EXPECT_NE(message(shortFs1).find("measured channel \"fs1\" has 4999 samples"), std::string::npos);
  LocalisationInput badTime = exactReplay(9);
  badTime.t[10] = badTime.t[9];
  EXPECT_NE(message(badTime).find("t[10]"), std::string::npos);
  LocalisationInput badCurrent = exactReplay(9);
  badCurrent.i1.assign(10, 0.0);
  EXPECT_NE(message(badCurrent).find("i1 has 10 samples"), std::string::npos);
}

TEST(LocalisationOptions, NamesTheFieldTheValueAndTheRule) {
  std::string error;
  EXPECT_TRUE(LocalisationOptions{}.isValid(&error)) << error;
  LocalisationOptions o;
  o.velocityBins = 5;
  o.windowFactor = 0.9;
  EXPECT_FALSE(o.isValid(&error));
  EXPECT_NE(error.find("velocityBins = 5: must be even"), std::string::npos) << error;
  EXPECT_NE(error.find("windowFactor = 0.9: must be finite and > 1"), std::string::npos) << error;
  EXPECT_THROW(localise(exactReplay(10), o), std::invalid_argument);
}

TEST(ResidualEnergyBetween, SumsTheSquaresInsideTheInterval) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3};
  const std::vector<double> e = {1.0, 2.0, std::nan(""), 3.0};
  EXPECT_DOUBLE_EQ(residualEnergyBetween(t, e, 0.05, 0.3), 4.0 + 9.0);
  EXPECT_THROW(residualEnergyBetween(t, {1.0}, 0.0, 1.0), std::invalid_argument);
}

TEST(BandPower, IntegratesTheDensityOverTheBand) {
  PowerSpectrum psd;
  psd.frequencyHz = {0.0, 1.0, 2.0, 3.0};
  psd.density = {5.0, 1.0, 2.0, 4.0};
  psd.resolutionHz = 1.0;
  EXPECT_DOUBLE_EQ(bandPower(psd, 0.5, 2.5), 3.0);
}

TEST(MovingRms, IsTheRmsOverACentredWindow) {
  const std::vector<double> e = {3.0, 3.0, 3.0, 0.0, 0.0, 4.0};
  const std::vector<double> rms = movingRms(e, 3);
  EXPECT_DOUBLE_EQ(rms[0], 3.0);                    // truncated: {3, 3}
  EXPECT_DOUBLE_EQ(rms[1], 3.0);                    // {3, 3, 3}
  EXPECT_DOUBLE_EQ(rms[2], std::sqrt(18.0 / 3.0));  // {3, 3, 0}
  EXPECT_DOUBLE_EQ(rms[4], std::sqrt(16.0 / 3.0));  // {0, 0, 4}
  EXPECT_DOUBLE_EQ(rms[5], std::sqrt(16.0 / 2.0));  // truncated: {0, 4}
  EXPECT_THROW(movingRms(e, 0), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::diagnosis
