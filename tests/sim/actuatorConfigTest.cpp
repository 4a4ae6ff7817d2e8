#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "sim/actuatorConfig.h"

namespace rigbench::sim {
namespace {

using ::testing::HasSubstr;

std::string readRigFile() {
  std::ifstream in(defaultRigFile());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string writeTemporary(const std::string& text) {
  // One file per test and process: ctest runs these tests in parallel processes.
  const std::string path = ::testing::TempDir() + "rigbench_actuator_test_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           std::to_string(::getpid()) + ".toml";
  std::ofstream(path) << text;
  return path;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in rig.toml");
  return text.replace(at, from.size(), to);
}

std::string loadError(const std::string& text) {
  try {
    loadActuatorConfig(writeTemporary(text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ActuatorConfig, RigFileLoadsAndIsValid) {
  const ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  std::string error;
  EXPECT_TRUE(c.isValid(&error)) << error;
}

TEST(ActuatorConfig, RigFileCarriesThePublishedValues) {
  const ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  EXPECT_DOUBLE_EQ(c.samplePeriod, 2.0e-4);
  EXPECT_DOUBLE_EQ(c.supplyPressure, 3.45e6);
  EXPECT_DOUBLE_EQ(c.controller.ka, 0.0013);
  EXPECT_DOUBLE_EQ(c.controller.kf, 2.44);
  EXPECT_DOUBLE_EQ(c.controller.currentResolution, 0.488e-3);
  EXPECT_DOUBLE_EQ(c.valve.poles[0], 0.9762);
  EXPECT_DOUBLE_EQ(c.fluid.gain, -0.7);
  EXPECT_DOUBLE_EQ(c.friction.sigma, 1.0e4);  // 100 /(N cm)
  EXPECT_DOUBLE_EQ(c.friction.coulomb, 7.0);
  EXPECT_DOUBLE_EQ(c.mechanics.mass, 0.560);
  EXPECT_DOUBLE_EQ(c.mechanics.sensorStiffness, 3.7592e6);  // 37592 N/cm
  EXPECT_DOUBLE_EQ(c.mechanics.sensorDamping, 425.0);       // 4.25 N/(cm/s)
  EXPECT_DOUBLE_EQ(c.damping.linear, 4000.0);               // 40 N/(cm/s)
  EXPECT_DOUBLE_EQ(c.damping.velocityFilterHz, 40.0);
  // The damping knots are the valve positions of Fig. 2.9 (x 1e-3 cm).
  const double knotsCm[] = {0.0, 0.021, 0.28, 0.56, 0.93, 1.26, 1.48, 1.69, 1.89};
  ASSERT_EQ(c.damping.knotCount, 9u);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(c.damping.openings[i], knotsCm[i] * 1e-5, 1e-15);
}

TEST(ActuatorConfig, DefaultConstructedNeedsTheChosenTables) {
  // The defaults hold the published values only; hysteresis and damping knots must be loaded.
  std::string error;
  EXPECT_FALSE(ActuatorConfig{}.isValid(&error));
  EXPECT_THAT(error, HasSubstr("hysteresis.pointCount"));
  EXPECT_THAT(error, HasSubstr("damping.knotCount"));
}

TEST(ActuatorConfig, MessagesNameFieldValueAndRule) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.mechanics.mass = -1.0;
  c.controller.currentOffset = 2.0;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_THAT(error, HasSubstr("ActuatorConfig.mechanics.mass = -1: must be finite and > 0"));
  EXPECT_THAT(error, HasSubstr("controller.currentOffset = 2"));
}

TEST(ActuatorConfig, NonConvexHysteresisBranchIsRejected) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  // Make the last segment flatter than the one before it.
  c.hysteresis.positions[c.hysteresis.pointCount - 1] =
      c.hysteresis.positions[c.hysteresis.pointCount - 2] + 1e-9;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_THAT(error, HasSubstr("non-decreasing"));
}

TEST(ActuatorConfig, UnstableFluidPolesAreRejected) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.fluid.denominatorQuadratics[1] = {0.04, 1.2};
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_THAT(error, HasSubstr("fluid.denominatorQuadratics"));
}

TEST(ActuatorConfig, MissingKeyIsNamed) {
  const std::string text = replaced(readRigFile(), "coulomb = 7.0", "");
  EXPECT_THAT(loadError(text), HasSubstr("actuator.friction.coulomb"));
}

TEST(ActuatorConfig, WrongTypeIsNamed) {
  const std::string text = replaced(readRigFile(), "coulomb = 7.0", "coulomb = \"seven\"");
  EXPECT_THAT(loadError(text),
              HasSubstr("key 'actuator.friction.coulomb' = 'seven' (string): must be a number"));
}

TEST(ActuatorConfig, MismatchedKnotArraysAreRejected) {
  const std::string text = replaced(readRigFile(), "amplitudes = [", "amplitudes = [1.0, ");
  EXPECT_THAT(loadError(text), HasSubstr("as many entries as openings"));
}

TEST(ActuatorConfig, OutOfRangeValueInTheFileIsReportedWithTheFile) {
  const std::string text = replaced(readRigFile(), "mass = 0.560", "mass = 0.0");
  const std::string error = loadError(text);
  EXPECT_THAT(error, HasSubstr("mechanics.mass = 0"));
  EXPECT_THAT(error,
              HasSubstr("rigbench_actuator_test_OutOfRangeValueInTheFileIsReportedWithTheFile_"));
}

TEST(ActuatorConfig, UnparsableFileGivesTheLine) {
  EXPECT_THAT(loadError("[actuator\nx = 1\n"), HasSubstr("line 1"));
}

}  // namespace
}  // namespace rigbench::sim
