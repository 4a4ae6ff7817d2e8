#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "widgets/livePlotBuffer.h"

namespace rigbench::widgets {
namespace {

using ::testing::HasSubstr;

hw::TelemetrySample sampleAt(double t) {
  hw::TelemetrySample s;
  s.time = t;
  s.desiredAngle = 2.0 * t;
  s.angle = t;
  s.forceCommand = {100.0, -100.0};
  s.sensedForce = {90.0, -95.0};
  s.contact = t > 0.5;
  return s;
}

TEST(LiveChannels, EveryChannelHasANameAUnitAndAQuantity) {
  const std::vector<LiveChannel> all = allLiveChannels();
  ASSERT_EQ(all.size(), kLiveChannelCount);
  EXPECT_GE(all.size(), 16U);
  for (LiveChannel c : all) {
    EXPECT_FALSE(channelName(c).empty());
    EXPECT_FALSE(channelUnit(c).empty());
    EXPECT_FALSE(channelQuantity(c).empty());
  }
  EXPECT_EQ(channelUnit(LiveChannel::Torque), "N m");
  EXPECT_EQ(channelUnit(LiveChannel::Length1), "m");
  EXPECT_EQ(channelUnit(LiveChannel::ValveCurrent2), "A");
  EXPECT_EQ(channelUnit(LiveChannel::ValveCurrentCommand1), "A");
  EXPECT_EQ(channelName(LiveChannel::ValveCurrentCommand2), "i2 cmd");
  hw::TelemetrySample commanded;
  commanded.valveCurrentCommand = {1e-3, -2e-3};
  EXPECT_EQ(channelValue(LiveChannel::ValveCurrentCommand1, commanded), 1e-3);
  EXPECT_EQ(channelValue(LiveChannel::ValveCurrentCommand2, commanded), -2e-3);
}

TEST(LiveChannels, DerivedChannelsAreDifferencesOfTheSample) {
  const hw::TelemetrySample s = sampleAt(0.75);
  EXPECT_DOUBLE_EQ(channelValue(LiveChannel::TrackingError, s), 1.5 - 0.75);
  EXPECT_DOUBLE_EQ(channelValue(LiveChannel::ForceError1, s), 10.0);
  EXPECT_DOUBLE_EQ(channelValue(LiveChannel::ForceError2, s), -5.0);
  EXPECT_DOUBLE_EQ(channelValue(LiveChannel::Contact, s), 1.0);
}

TEST(LiveChannelBuffer, KeepsTheNewestSamplesInOrderWhenItWraps) {
  LiveChannelBuffer buffer(4);
  for (int i = 0; i < 10; ++i) buffer.append(sampleAt(0.1 * i));
  ASSERT_EQ(buffer.size(), 4U);
  EXPECT_EQ(buffer.appendedTotal(), 10U);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(buffer.time(i), 0.1 * static_cast<double>(6 + i));
    EXPECT_DOUBLE_EQ(buffer.value(LiveChannel::Angle, i), 0.1 * static_cast<double>(6 + i));
  }
  EXPECT_EQ(buffer.lowerBound(0.75), 2U);
}

TEST(LiveChannelBuffer, ValueAtInterpolatesLinearlyAndIsNaNOutsideTheData) {
  LiveChannelBuffer buffer(100);
  for (int i = 0; i <= 10; ++i) buffer.append(sampleAt(0.1 * i));
  EXPECT_NEAR(buffer.valueAt(LiveChannel::DesiredAngle, 0.25), 0.5, 1e-12);
  EXPECT_NEAR(buffer.valueAt(LiveChannel::Angle, 1.0), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(buffer.valueAt(LiveChannel::Angle, 1.01)));
  EXPECT_TRUE(std::isnan(buffer.valueAt(LiveChannel::Angle, -0.01)));
}

TEST(LiveChannelBuffer, RefusesACapacityBelowTwo) {
  try {
    LiveChannelBuffer buffer(1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("capacity = 1"));
  }
}

TEST(MinMaxDecimator, KeepsEveryColumnsExtremesAndBoundsThePointCount) {
  // 2000 samples of a sine into 100 columns of 20 samples (binary-exact times and widths).
  MinMaxDecimator decimator(0.0, 10.0);
  std::vector<MinMaxDecimator::Point> out;
  std::vector<double> columnMin(100, 1e9);
  std::vector<double> columnMax(100, -1e9);
  for (int i = 0; i < 2000; ++i) {
    const double t = 0.5 * i;
    const double v = std::sin(2.0 * M_PI * 0.037 * t);
    decimator.add(t, v, out);
    const auto col = static_cast<std::size_t>(i / 20);
    columnMin[col] = std::min(columnMin[col], v);
    columnMax[col] = std::max(columnMax[col], v);
  }
  decimator.flush(out);
  EXPECT_LE(out.size(), 4U * 100U);
  std::vector<double> gotMin(100, 1e9);
  std::vector<double> gotMax(100, -1e9);
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (k > 0) {
      EXPECT_GE(out[k].t, out[k - 1].t) << "points in time order";
    }
    const auto col = static_cast<std::size_t>(std::floor(out[k].t / 10.0));
    gotMin[col] = std::min(gotMin[col], out[k].v);
    gotMax[col] = std::max(gotMax[col], out[k].v);
  }
  for (std::size_t c = 0; c < 100; ++c) {
    EXPECT_DOUBLE_EQ(gotMin[c], columnMin[c]) << "column " << c;
    EXPECT_DOUBLE_EQ(gotMax[c], columnMax[c]) << "column " << c;
  }
}

TEST(MinMaxDecimator, PassesSparseDataThroughAndSkipsNaN) {
  MinMaxDecimator decimator(0.0, 1.0);
  std::vector<MinMaxDecimator::Point> out;
  decimator.add(0.1, 1.0, out);
  decimator.add(0.2, std::numeric_limits<double>::quiet_NaN(), out);
  decimator.add(1.5, 2.0, out);
  decimator.add(2.5, 3.0, out);
  decimator.flush(out);
  ASSERT_EQ(out.size(), 3U);
  EXPECT_DOUBLE_EQ(out[1].t, 1.5);
  EXPECT_DOUBLE_EQ(out[2].v, 3.0);
}

TEST(MinMaxDecimator, RefusesANonPositiveColumnWidth) {
  EXPECT_THROW(MinMaxDecimator(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(MinMaxDecimator(std::nan(""), 1.0), std::invalid_argument);
}

TEST(InterpolateAt, IsLinearBetweenSamplesAndNaNOutside) {
  const std::vector<double> t{0.0, 1.0, 3.0};
  const std::vector<double> y{0.0, 10.0, 30.0};
  EXPECT_DOUBLE_EQ(interpolateAt(t, y, 2.0), 20.0);
  EXPECT_DOUBLE_EQ(interpolateAt(t, y, 0.0), 0.0);
  EXPECT_TRUE(std::isnan(interpolateAt(t, y, 3.5)));
  EXPECT_TRUE(std::isnan(interpolateAt({}, {}, 0.0)));
}

}  // namespace
}  // namespace rigbench::widgets
