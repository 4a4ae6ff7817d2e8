// The Comedi backend against a scripted card (fakeDaqDevice.h): count <-> SI scales (hand-computed
// from the map and the converter range, and the thesis's 12-bit resolutions), clamping, the safe
// state, the arm line, read failures, and refused maps.
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hw/comediRig.h"
#include "hw/fakeDaqDevice.h"

namespace rigbench::hw {
namespace {

using test::FakeDaqDevice;
using ::testing::HasSubstr;

std::string refusal(const DaqChannelMap& map, FakeDaqDevice& card) {
  try {
    ComediRig rig(map, card);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ComediRig, OneCountIsTheThesisTwelveBitResolution) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  SensorFrame a, b;
  card.setInput(0, 2047);
  card.setInput(2, 2047);
  ASSERT_EQ(rig.read(&a), Status::Ok);
  card.setInput(0, 2048);
  card.setInput(2, 2048);
  ASSERT_EQ(rig.read(&b), Status::Ok);
  // model-sheet.md "Sensors": LVDT about 1.78e-5 m, force 0.37 N per count.
  EXPECT_NEAR(b.lvdt[0] - a.lvdt[0], 1.78e-5, 1e-12);
  EXPECT_NEAR(b.force[0] - a.force[0], 0.37, 1e-9);
}

TEST(ComediRig, CountsConvertToSiThroughTheConverterRange) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  card.setInput(0, 0);     // -10 V
  card.setInput(1, 4095);  // +10 V
  card.setInput(2, 0);
  card.setInput(3, 4095);
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_NEAR(f.lvdt[0], -10.0 * 3.64455e-3, 1e-15);
  EXPECT_NEAR(f.lvdt[1], 10.0 * 3.64455e-3, 1e-15);
  EXPECT_NEAR(f.force[0], -757.575, 1e-9);
  EXPECT_NEAR(f.force[1], 757.575, 1e-9);
  EXPECT_TRUE(std::isnan(f.lvdtVelocity[0]));
  EXPECT_TRUE(std::isnan(f.valveCurrent[0]));  // not connected in the nominal map
  EXPECT_TRUE(std::isnan(f.valveCurrent[1]));
}

TEST(ComediRig, OffsetAndAUnipolarRangeScaleAsHandComputed) {
  FakeDaqDevice card({1000, 0.0, 5.0});  // 5 mV per count
  DaqChannelMap map;
  map.lvdt[1] = {0, 1, 0, -0.002, 0.005};      // m = 0.005 - 0.002 V
  map.valveCurrent[0] = {0, 4, 0, 0.4, -1.0};  // A = -1 + 0.4 V
  map.forceCommand[0].offset = -250.0;         // zero force at 2.5 V: inside [0, 5] V
  map.forceCommand[1].offset = -250.0;
  ComediRig rig(map, card);
  card.setInput(1, 200);  // 1 V
  card.setInput(4, 750);  // 3.75 V
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_NEAR(f.lvdt[1], 0.003, 1e-15);
  EXPECT_NEAR(f.valveCurrent[0], 0.5, 1e-14);
  EXPECT_TRUE(std::isnan(f.valveCurrent[1]));
  // Outputs: volts = (N + 250) / 100, counts = volts / 5 mV.
  EXPECT_EQ(rig.zeroForceCounts(0), 500u);
  EXPECT_EQ(rig.forceToCounts(0, 150.0), 800u);
  EXPECT_EQ(rig.forceToCounts(1, -100.0), 300u);
}

TEST(ComediRig, ForceCommandsRoundTripWithinHalfACount) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  ASSERT_EQ(rig.arm(), Status::Ok);
  const double perCount = 100.0 * 20.0 / 4095.0;  // N per count
  for (double f : {-699.0, -123.456, -0.3, 0.0, 0.2, 17.0, 250.0, 899.9}) {
    CommandFrame c;
    c.force = {f, -0.5 * f};
    ASSERT_EQ(rig.write(c), Status::Ok);
    for (unsigned i = 0; i < 2; ++i) {
      const double sent = -1000.0 + perCount * card.output(i);
      EXPECT_LE(std::abs(sent - c.force[i]), 0.5 * perCount + 1e-9) << f;
    }
  }
  EXPECT_EQ(rig.clampedWrites(), 0u);
  // 250 N = 2.5 V = (12.5 / 20) * 4095 = 2559.375 counts.
  EXPECT_EQ(rig.forceToCounts(0, 250.0), 2559u);
}

TEST(ComediRig, CommandsBeyondTheLimitsAreClampedAndCounted) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  ASSERT_EQ(rig.arm(), Status::Ok);
  CommandFrame c;
  c.force = {5000.0, -5000.0};
  EXPECT_EQ(rig.write(c), Status::Ok);
  // 900 N = 9 V -> 19/20 * 4095 = 3890.25; -700 N = -7 V -> 3/20 * 4095 = 614.25.
  EXPECT_EQ(card.output(0), 3890u);
  EXPECT_EQ(card.output(1), 614u);
  EXPECT_EQ(rig.clampedWrites(), 1u);
}

TEST(ComediRig, AnOutputConverterNarrowerThanTheLimitsClampsToItsEnds) {
  FakeDaqDevice card({4095, -5.0, 5.0});  // +-500 N at 100 N/V
  ComediRig rig(DaqChannelMap{}, card);
  EXPECT_EQ(rig.forceToCounts(0, 800.0), 4095u);
  EXPECT_EQ(rig.forceToCounts(0, -650.0), 0u);
}

TEST(ComediRig, NonFiniteCommandsAreRefusedAndNothingIsWritten) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  ASSERT_EQ(rig.arm(), Status::Ok);
  const std::uint64_t before = card.analogWrites();
  CommandFrame c;
  c.force = {std::numeric_limits<double>::quiet_NaN(), 0.0};
  EXPECT_EQ(rig.write(c), Status::InvalidInput);
  c.force = {0.0, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(rig.write(c), Status::InvalidInput);
  EXPECT_EQ(card.analogWrites(), before);
}

TEST(ComediRig, CommandsAreRefusedUntilArmed) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  CommandFrame c;
  c.force = {10.0, 10.0};
  EXPECT_EQ(rig.write(c), Status::Error);
  ASSERT_EQ(rig.arm(), Status::Ok);
  EXPECT_EQ(rig.write(c), Status::Ok);
  EXPECT_EQ(rig.disarm(), Status::Ok);
  EXPECT_EQ(rig.write(c), Status::Error);
}

TEST(ComediRig, ArmWritesZeroForceThenRaisesTheArmLine) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  EXPECT_TRUE(card.lineIsOutput(0));
  EXPECT_FALSE(card.line(0));  // a new rig starts de-energised
  ASSERT_EQ(rig.arm(), Status::Ok);
  EXPECT_TRUE(card.line(0));
  EXPECT_EQ(card.output(0), rig.zeroForceCounts(0));
  EXPECT_EQ(card.output(1), rig.zeroForceCounts(1));
  EXPECT_TRUE(rig.armed());
}

TEST(ComediRig, SafeStateWritesZeroForceCountsAndDropsTheArmLine) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  ASSERT_EQ(rig.arm(), Status::Ok);
  CommandFrame c;
  c.force = {300.0, -200.0};
  ASSERT_EQ(rig.write(c), Status::Ok);
  ASSERT_NE(card.output(0), rig.zeroForceCounts(0));
  rig.safeState();
  // Zero force on +-10 V, 12 bit: 10 / 20 * 4095 = 2047.5 counts, rounded to 2048.
  EXPECT_EQ(rig.zeroForceCounts(0), 2048u);
  EXPECT_EQ(card.output(0), 2048u);
  EXPECT_EQ(card.output(1), 2048u);
  EXPECT_FALSE(card.line(0));
  EXPECT_TRUE(rig.inSafeState());
  // Until the next arm() the rig holds zero force, whatever is commanded.
  EXPECT_EQ(rig.write(c), Status::Ok);
  EXPECT_EQ(card.output(0), 2048u);
  rig.safeState();  // idempotent
  EXPECT_EQ(card.output(1), 2048u);
}

TEST(ComediRig, AnActiveLowArmLineIsDrivenLowToArm) {
  FakeDaqDevice card;
  DaqChannelMap map;
  map.arm = {2, 5, false};
  ComediRig rig(map, card);
  EXPECT_TRUE(card.line(5));
  ASSERT_EQ(rig.arm(), Status::Ok);
  EXPECT_FALSE(card.line(5));
  rig.safeState();
  EXPECT_TRUE(card.line(5));
}

TEST(ComediRig, AFailedConversionReturnsErrorAndLeavesTheFrame) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 1u);
  const SensorFrame before = f;
  card.failReads(true);
  EXPECT_EQ(rig.read(&f), Status::Error);
  EXPECT_EQ(f.sequence, before.sequence);
  EXPECT_EQ(f.lvdt[0], before.lvdt[0]);
  EXPECT_EQ(f.time, before.time);
  card.failReads(false);
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 2u);  // a failed read does not count
  EXPECT_GE(f.time, before.time);
  EXPECT_EQ(rig.read(nullptr), Status::InvalidInput);
}

TEST(ComediRig, ACardRefusingWritesMakesWriteAndArmFail) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  ASSERT_EQ(rig.arm(), Status::Ok);
  card.failWrites(true);
  CommandFrame c;
  EXPECT_EQ(rig.write(c), Status::Error);
  EXPECT_EQ(rig.arm(), Status::Error);
  EXPECT_TRUE(rig.inSafeState());
}

TEST(ComediRig, FramesAreTimedFromArmingOnTheMonotonicClock) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  ASSERT_EQ(rig.arm(), Status::Ok);
  SensorFrame a, b;
  ASSERT_EQ(rig.read(&a), Status::Ok);
  ASSERT_EQ(rig.read(&b), Status::Ok);
  EXPECT_GE(a.time, 0.0);
  EXPECT_LT(a.time, 1.0);
  EXPECT_GE(b.time, a.time);
  EXPECT_EQ(b.sequence, a.sequence + 1);
}

TEST(ComediRig, TheAnalogReferenceOfTheMapReachesTheCard) {
  FakeDaqDevice card;
  DaqChannelMap map;
  map.reference = AnalogReference::Differential;
  ComediRig rig(map, card);
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(card.lastReference(), AnalogReference::Differential);
}

TEST(ComediRig, IsAWallClockBackendNamedComedi) {
  FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  EXPECT_STREQ(rig.name(), "comedi");
  EXPECT_FALSE(rig.lockstep());
}

// ---- refused maps -----------------------------------------------------------------------------

TEST(ComediRigMap, AZeroGainIsRefusedNamingTheSignal) {
  FakeDaqDevice card;
  DaqChannelMap map;
  map.loadCell[1].gain = 0.0;
  EXPECT_THAT(refusal(map, card),
              HasSubstr("DaqChannelMap.loadCell2.gain = 0: must be finite and non-zero"));
  map.loadCell[1].gain = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(refusal(map, card), HasSubstr("loadCell2.gain = nan"));
}

TEST(ComediRigMap, AChannelTheCardDoesNotHaveIsRefused) {
  FakeDaqDevice card;
  DaqChannelMap map;
  map.lvdt[0].channel = 16;
  EXPECT_THAT(refusal(map, card),
              HasSubstr("DaqChannelMap.lvdt1.channel = 16: channel out of range: subdevice 0 has "
                        "16 channels (0..15)"));
  map = DaqChannelMap{};
  map.forceCommand[1].range = 3;
  EXPECT_THAT(refusal(map, card), HasSubstr("forceCommand2.range = 3: range out of range"));
  map = DaqChannelMap{};
  map.arm.channel = 8;
  EXPECT_THAT(refusal(map, card), HasSubstr("arm.channel = 8: channel out of range"));
}

TEST(ComediRigMap, AChannelUsedTwiceIsRefused) {
  FakeDaqDevice card;
  DaqChannelMap map;
  map.loadCell[0].channel = 0;  // lvdt1's channel
  EXPECT_THAT(refusal(map, card),
              HasSubstr("DaqChannelMap.loadCell1.channel = 0: duplicate channel: subdevice 0 "
                        "channel 0 is already lvdt1"));
  map = DaqChannelMap{};
  map.forceCommand[1].channel = 0;
  EXPECT_THAT(refusal(map, card), HasSubstr("forceCommand2.channel = 0: duplicate channel"));
}

TEST(ComediRigMap, SignalsOnTheWrongKindOfSubdeviceAreRefused) {
  FakeDaqDevice card;
  DaqChannelMap map;
  map.lvdt[1].subdevice = 1;
  map.lvdt[1].channel = 1;
  map.arm.subdevice = 3;
  const std::string message = refusal(map, card);
  EXPECT_THAT(message, HasSubstr("lvdt2.subdevice = 1: must be an analog input subdevice of "
                                 "/dev/fake-comedi (it is analog output)"));
  EXPECT_THAT(message, HasSubstr("arm.subdevice = 3: must be a digital output or digital I/O "
                                 "subdevice of /dev/fake-comedi (it is other)"));
  map = DaqChannelMap{};
  map.forceCommand[0].subdevice = 7;
  EXPECT_THAT(refusal(map, card), HasSubstr("forceCommand1.subdevice = 7: must be an analog "
                                            "output subdevice of /dev/fake-comedi (it is none)"));
}

TEST(ComediRigMap, RequiredSignalsMustBeConnected) {
  FakeDaqDevice card;
  DaqChannelMap map;
  map.forceCommand[0].subdevice = -1;
  map.valveCurrent[0].subdevice = -2;
  const std::string message = refusal(map, card);
  EXPECT_THAT(message, HasSubstr("forceCommand1.subdevice = -1: must be >= 0 (a required signal)"));
  EXPECT_THAT(message, HasSubstr("valveCurrent1.subdevice = -2: must be >= 0, or -1"));
}

TEST(ComediRigMap, ZeroForceMustBeCommandable) {
  FakeDaqDevice card;
  DaqChannelMap map;
  map.minForceCommand = 10.0;
  map.maxForceCommand = std::numeric_limits<double>::infinity();
  const std::string message = refusal(map, card);
  EXPECT_THAT(message, HasSubstr("minForceCommand = 10: must be finite and < 0"));
  EXPECT_THAT(message, HasSubstr("maxForceCommand = inf: must be finite and > 0"));
  map = DaqChannelMap{};
  map.forceCommand[0].offset = 2000.0;  // zero force at -20 V
  EXPECT_THAT(refusal(map, card),
              HasSubstr("forceCommand1.offset = 2000: zero force needs -20 V, outside the "
                        "converter range [-10, 10] V"));
}

TEST(ComediRigMap, AnEmptyDeviceNameIsRefused) {
  DaqChannelMap map;
  map.device.clear();
  std::string error;
  EXPECT_FALSE(map.isValid(&error));
  EXPECT_THAT(error, HasSubstr("DaqChannelMap.device = '': must name the device file"));
}

TEST(ComediRigMap, EveryBrokenRuleIsReportedAtOnce) {
  DaqChannelMap map;
  map.lvdt[0].gain = 0.0;
  map.loadCell[1].offset = std::numeric_limits<double>::infinity();
  std::string error;
  EXPECT_FALSE(map.isValid(&error));
  EXPECT_THAT(error, HasSubstr("lvdt1.gain = 0"));
  EXPECT_THAT(error, HasSubstr("; DaqChannelMap.loadCell2.offset = inf: must be finite"));
  EXPECT_TRUE(DaqChannelMap{}.isValid(&error));
  EXPECT_EQ(error, "");
}

// ---- the factory ------------------------------------------------------------------------------

TEST(ComediRigFactory, AnAbsentCardIsAClearError) {
  if (std::filesystem::exists("/dev/comedi0")) GTEST_SKIP() << "a card is present";
  try {
    makeComediRig(defaultDaqChannelMapFile());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    if (comediAvailable()) {
      EXPECT_STREQ(e.what(), "no DAQ card: cannot open /dev/comedi0 (No such file or directory)");
    } else {
      EXPECT_STREQ(e.what(), "comedi backend: built without comedilib");
    }
  }
}

TEST(ComediRigFactory, ABadMapFileIsRefusedBeforeTheCardIsOpened) {
  EXPECT_THROW(makeComediRig("/nonexistent/comedi.toml"), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::hw

namespace rigbench::hw {
namespace {

TEST(ComediRig, RefusesValveCurrentsAndPistonLocksNamingWhatIsMissing) {
  test::FakeDaqDevice card;
  ComediRig rig(DaqChannelMap{}, card);
  ASSERT_EQ(rig.arm(), Status::Ok);
  EXPECT_EQ(rig.valveCurrentLimit(), 0.0);
  EXPECT_NE(rig.valveCurrentMissing().find("no valve-current output channel"), std::string::npos);
  CommandFrame c;
  c.mode = CommandMode::ValveCurrent;
  c.valveCurrent = {0.01, 0.01};
  const std::uint64_t before = card.analogWrites();
  EXPECT_EQ(rig.write(c), Status::InvalidInput);
  EXPECT_EQ(card.analogWrites(), before);  // nothing reached the card
  std::string error;
  EXPECT_EQ(rig.lockPistons(PistonLock{{true, false}}, &error), Status::Error);
  EXPECT_EQ(error,
            "the 'comedi' backend cannot lock a piston: on the rig the locked-piston fixture is "
            "fitted by the operator (fit it and confirm that it is fitted)");
  EXPECT_EQ(rig.lockPistons(PistonLock{}, &error), Status::Ok);  // nothing to lock
}

}  // namespace
}  // namespace rigbench::hw
