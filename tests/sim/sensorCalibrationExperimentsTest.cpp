#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/sensorCalibrationExperiments.h"

namespace rigbench::sim {
namespace {

// A rig whose LVDT reads 3 % high with a 1.2 mm offset, whose load cell reads 4.2 N at zero
// load, with noisy sensors (the thesis: LVDT signals are noisy) and a trim 0.01 A off.
struct MiscalibratedRig {
  ActuatorConfig config = loadActuatorConfig(defaultRigFile());
  SensorErrors errors{1.03, 0.0012, 4.2};
  double trueTrim = 0.0;
  MiscalibratedRig() {
    config.sensors.lvdtNoise = 1.0e-5;
    config.sensors.forceNoise = 0.5;
    trueTrim = restCurrentOffset(config);
    config.controller.currentOffset = trueTrim + 0.01;
  }
};

TEST(CalibrateSensors, RecoversKnownOffsetsGainsStiffnessAndTrimWithinTheirUncertainties) {
  const MiscalibratedRig rig;
  const SensorCalibrationResult r = calibrateSensors(rig.config, rig.errors);
  EXPECT_NEAR(r.lvdt.gain.value, 1.03, 3.0 * r.lvdt.gain.uncertainty);
  EXPECT_LT(r.lvdt.gain.uncertainty, 1e-3);
  EXPECT_NEAR(r.lvdt.offset.value, 0.0012, 3.0 * r.lvdt.offset.uncertainty);
  // Retracted stop at length 0: u(offset) is that reading's, sqrt(sigma^2 / N + q^2 / 12) with
  // sigma = 1.03e-5 m, N = 100 and q = 1.03 x 1.78e-5 m: 5.4e-6 m (the quantiser dominates).
  const double q = 1.03 * 1.78e-5;
  EXPECT_NEAR(r.lvdt.offset.uncertainty, std::sqrt(std::pow(1.03e-5, 2) / 100.0 + q * q / 12.0),
              0.3e-6);
  EXPECT_NEAR(r.forceOffset.value, 4.2, 3.0 * r.forceOffset.uncertainty);
  EXPECT_LT(r.forceOffset.uncertainty, 0.2);
  const double ks = rig.config.mechanics.sensorStiffness;
  EXPECT_NEAR(r.stiffness.stiffness.value, ks, 3.0 * r.stiffness.stiffness.uncertainty);
  EXPECT_LT(r.stiffness.stiffness.uncertainty, 0.05 * ks);
  EXPECT_NEAR(r.valveTrim.currentOffset.value, rig.trueTrim,
              3.0 * r.valveTrim.currentOffset.uncertainty);
  // The driver's 0.488 mA step bounds it: u >= 0.488 mA / sqrt(12) = 0.14 mA.
  EXPECT_GE(r.valveTrim.currentOffset.uncertainty, 0.488e-3 / std::sqrt(12.0));
  EXPECT_LT(r.valveTrim.currentOffset.uncertainty, 0.2e-3);
  // A14: below 1 N at zero command after the trim; the trim 0.01 A off does worse.
  EXPECT_LT(r.residualAfterN, 1.0);
  EXPECT_GT(r.residualBeforeN, r.residualAfterN);
}

TEST(CalibrateSensors, RefusesAStrokeWithoutLengthNamingTheField) {
  const MiscalibratedRig rig;
  SensorCalibrationOptions o;
  o.extendedLength = o.retractedLength;
  try {
    calibrateSensors(rig.config, rig.errors, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("extendedLength"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench::sim
