// The sensor calibration applied to the readings: the LVDT model of the calibration (reading =
// gain * length + offset, identification::lvdtFromStrokeEnds) inverted, the load-cell offset
// removed, NaN kept, the commands and the lock passed through, bad values refused by name.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/calibration/sensorCorrection.h"

namespace rigbench {
namespace {

// A backend that reads back a fixed frame and remembers the last command and lock.
class FixedRig final : public RigInterface {
 public:
  SensorFrame frame;
  CommandFrame last;
  PistonLock lock;
  Status read(SensorFrame* out) noexcept override {
    *out = frame;
    return Status::Ok;
  }
  Status write(const CommandFrame& command) noexcept override {
    last = command;
    return Status::Ok;
  }
  Status arm() override { return Status::Ok; }
  Status disarm() noexcept override { return Status::Ok; }
  void safeState() noexcept override {}
  double valveCurrentLimit() const noexcept override { return 0.25; }
  Status lockPistons(const PistonLock& l, std::string*) override {
    lock = l;
    return Status::Ok;
  }
  PistonLock pistonLock() const noexcept override { return lock; }
  const char* name() const override { return "fixed"; }
  bool lockstep() const override { return true; }
};

// The errors of the sensor-calibration test (docs/calibration.md): gain 1.03 and 0.98, offsets
// 1.2 mm and -0.7 mm, load cells 4.2 N and -3.1 N.
SensorCorrection thesisLikeErrors() {
  SensorCorrection c;
  c.lvdtGain = {1.03, 0.98};
  c.lvdtOffset = {0.0012, -0.0007};
  c.forceOffset = {4.2, -3.1};
  return c;
}

TEST(SensorCorrection, InvertsTheCalibratedLvdtModelAndRemovesTheLoadCellOffset) {
  const SensorCorrection c = thesisLikeErrors();
  const double length[2] = {0.025, 0.0131};
  const double force[2] = {-250.0, 480.0};
  SensorFrame f;
  for (std::size_t i = 0; i < 2; ++i) {
    f.lvdt[i] = c.lvdtGain[i] * length[i] + c.lvdtOffset[i];
    f.lvdtVelocity[i] = c.lvdtGain[i] * 0.01;
    f.force[i] = force[i] + c.forceOffset[i];
  }
  c.apply(&f);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(f.lvdt[i], length[i], 1e-15);
    EXPECT_NEAR(f.lvdtVelocity[i], 0.01, 1e-15);
    EXPECT_NEAR(f.force[i], force[i], 1e-12);
  }
  // Not measured stays not measured.
  SensorFrame g;
  g.lvdtVelocity = {kNotMeasured, kNotMeasured};
  c.apply(&g);
  EXPECT_TRUE(std::isnan(g.lvdtVelocity[0]));
  EXPECT_TRUE(std::isnan(g.lvdtVelocity[1]));
  EXPECT_TRUE(SensorCorrection{}.identity());
  EXPECT_FALSE(c.identity());
}

TEST(SensorCorrection, TheCorrectedRigCorrectsReadingsAndPassesEverythingElseThrough) {
  FixedRig rig;
  rig.frame.sequence = 7;
  rig.frame.lvdt = {1.03 * 0.02 + 0.0012, 0.98 * 0.03 - 0.0007};
  rig.frame.force = {4.2, -3.1};  // at zero load
  CorrectedRig corrected(rig, thesisLikeErrors());
  SensorFrame out;
  ASSERT_EQ(corrected.read(&out), Status::Ok);
  EXPECT_EQ(out.sequence, 7u);
  EXPECT_NEAR(out.lvdt[0], 0.02, 1e-15);
  EXPECT_NEAR(out.lvdt[1], 0.03, 1e-15);
  EXPECT_NEAR(out.force[0], 0.0, 1e-12);
  EXPECT_NEAR(out.force[1], 0.0, 1e-12);
  CommandFrame command;
  command.force = {120.0, -80.0};
  ASSERT_EQ(corrected.write(command), Status::Ok);
  EXPECT_EQ(rig.last.force[0], 120.0);  // commands are not corrected
  EXPECT_EQ(corrected.lockPistons(PistonLock{{true, true}}, nullptr), Status::Ok);
  EXPECT_TRUE(corrected.pistonLock().locked[1]);
  EXPECT_EQ(corrected.valveCurrentLimit(), 0.25);
  EXPECT_STREQ(corrected.name(), "fixed");
  EXPECT_TRUE(corrected.lockstep());
}

TEST(SensorCorrection, ValuesOutsideTheirRangesAreRefusedNamingTheField) {
  SensorCorrection c;
  c.lvdtGain[1] = 0.02;  // a frozen LVDT's "gain"
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("SensorCorrection.lvdtGain[1] = 0.02"), std::string::npos) << error;
  c = SensorCorrection{};
  c.forceOffset[0] = std::nan("");
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("forceOffset[0]"), std::string::npos) << error;
  FixedRig rig;
  EXPECT_THROW(CorrectedRig(rig, c), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench
