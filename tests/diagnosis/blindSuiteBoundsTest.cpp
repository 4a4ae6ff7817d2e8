// The blind suite's bounds (sim/blindSuite/blindBounds.h): the built-in table, and a catalogue
// file in the engine's form replacing it effect by effect.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "sim/actuatorConfig.h"
#include "sim/blindSuite/blindBounds.h"
#include "sim/blindSuite/blindScenario.h"
#include "sim/blindSuite/blindSuiteWriter.h"

namespace rigbench::diagnosis {
namespace {

std::string writeCatalogue(const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("rigbench-blind-catalogue-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(BlindBounds, TheBuiltInTableBoundsEveryEffectTheSuiteDraws) {
  const BlindBounds b = BlindBounds::builtIn();
  for (const std::string& e : catalogueEffectNames()) {
    bool any = false;
    for (const BlindParameterBounds& x : b.all()) any = any || x.effect == e;
    EXPECT_TRUE(any) << e;
  }
  EXPECT_DOUBLE_EQ(b.at("transport_delay", "delay").upper, 1e-2);
  EXPECT_TRUE(b.contains("backlash", "width", 0.004));
  EXPECT_FALSE(b.contains("backlash", "width", 0.02));
  EXPECT_THROW(b.at("backlash", "colour"), std::invalid_argument);
}

TEST(BlindBounds, ACatalogueInTheEnginesFormReplacesTheBoundsOfTheEffectsItLists) {
  const std::string path = writeCatalogue(R"(
schema = "rigbench-effects-catalogue/1"
[effects.backlash]
fit = "output_error"
fitted.width = { low = 0.001, high = 0.01, scale = "log" }
held.hubInertia = 0.03
[effects.sensor_errors]
fitted."lvdtOffset[0]" = { low = -3.0e-4, high = 3.0e-4, scale = "linear" }
fitted."lvdtOffset[1]" = { low = -2.0e-4, high = 4.0e-4, scale = "linear" }
held."lvdtGain[0]" = 1.0
)");
  const BlindBounds b = BlindBounds::fromCatalogueFile(path);
  EXPECT_EQ(b.source(), path);
  EXPECT_DOUBLE_EQ(b.at("backlash", "width").lower, 0.001);
  EXPECT_EQ(b.find("backlash", "hubInertia"), nullptr);  // held, not fitted
  ASSERT_NE(b.held("backlash", "hubInertia"), nullptr);
  EXPECT_DOUBLE_EQ(*b.held("backlash", "hubInertia"), 0.03);
  EXPECT_DOUBLE_EQ(b.at("sensor_errors", "lvdtOffset").lower, -3e-4);  // union of the elements
  EXPECT_DOUBLE_EQ(b.at("sensor_errors", "lvdtOffset").upper, 4e-4);
  EXPECT_EQ(b.find("sensor_errors", "lvdtGain"), nullptr);
  // Effects the file does not list keep the built-in table.
  EXPECT_DOUBLE_EQ(b.at("transport_delay", "delay").upper, 1e-2);
  EXPECT_NE(b.find("gravity_torque", "amplitude"), nullptr);

  // Drawn scenarios follow it: held values held, gains not drawn.
  const BlindScenarioRequest q = parseBlindScenarioRequest("backlash:large");
  const sim::JointSimulatorConfig nominal = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  ActuatorLimits limits;
  limits.maxVelocity = 0.035;
  limits.maxPushForce = 900.0;
  limits.maxPullForce = -700.0;
  limits.minLength = {0.2209 - 0.0365, 0.2204 - 0.0365};
  limits.maxLength = {0.2209 + 0.0365, 0.2204 + 0.0365};
  const BlindScenario s = drawBlindScenario(q, 3, "s", nominal, limits, b);
  EXPECT_DOUBLE_EQ(s.plant.effects.backlash.hubInertia, 0.03);
  EXPECT_GE(s.plant.effects.backlash.width, 0.001);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const BlindScenario e = drawBlindScenario(parseBlindScenarioRequest("sensor_errors:large@sim"),
                                              seed, "s", nominal, limits, b);
    EXPECT_EQ(e.plant.effects.sensorErrors.lvdtGain[0], 1.0);
    EXPECT_EQ(e.plant.effects.sensorErrors.forceGain[1], 1.0);
    EXPECT_NE(e.plant.effects.sensorErrors.lvdtOffset[0], 0.0);
  }
  std::filesystem::remove(path);
}

TEST(BlindBounds, AnInvertedRangeIsRefusedNamingTheFileAndParameter) {
  const std::string path =
      writeCatalogue("[effects.transport_delay]\nfitted.delay = { low = 0.01, high = 0.001 }\n");
  try {
    BlindBounds::fromCatalogueFile(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("transport_delay.delay"), std::string::npos);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rigbench::diagnosis
