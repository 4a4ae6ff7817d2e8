#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/diagnosis/effectsCatalogue.h"

#include "diagnosis/diagnosisTestRuns.h"

namespace rigbench::diagnosis {
namespace {

using ::testing::HasSubstr;

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(EffectsCatalogue, TheShippedCatalogueHasEverySimulatorEffectAndTheNominalRefit) {
  const EffectsCatalogue c =
      loadEffectsCatalogue(defaultEffectsCataloguePath(), testing::nominalConfig());
  for (const auto& name : simulatorEffectNames()) {
    EXPECT_NE(c.find(name), nullptr) << name;
  }
  ASSERT_EQ(c.nominal.fitted.size(), 4u);
  for (const auto& p : c.nominal.fitted) {
    EXPECT_DOUBLE_EQ(p.low, 0.8) << p.key;  // +-20 % tolerances
    EXPECT_DOUBLE_EQ(p.high, 1.2) << p.key;
  }
  EXPECT_EQ(c.find("lvdt_noise")->method, FitMethod::NoiseLevel);
  const CandidateSpec* backlash = c.find("backlash");
  ASSERT_EQ(backlash->fitted.size(), 1u);
  EXPECT_EQ(backlash->fitted[0].key, "width");
  EXPECT_TRUE(backlash->fitted[0].logScale);
  EXPECT_DOUBLE_EQ(backlash->held.at("hubInertia"), 0.02);
}

TEST(EffectsCatalogue, RefusesAnUnknownParameterNamingTheKeyAndTheFile) {
  const std::string path = writeTemp("badCatalogue.toml", R"(schema = "rigbench-effects-catalogue/1"
[nominal.parameters.inertia]
tolerance = 0.2
[effects.backlash]
fitted.widht = { low = 0.001, high = 0.01, scale = "log" }
)");
  try {
    (void)loadEffectsCatalogue(path, testing::nominalConfig());
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("effects.backlash.fitted.widht"));
  }
}

TEST(EffectsCatalogue, RefusesInvertedBoundsAndAnEffectTheSimulatorLacks) {
  const std::string inverted =
      writeTemp("invertedCatalogue.toml", R"(schema = "rigbench-effects-catalogue/1"
[nominal.parameters.inertia]
tolerance = 0.2
[effects.transport_delay]
fitted.delay = { low = 0.01, high = 0.001 }
)");
  EXPECT_THROW((void)loadEffectsCatalogue(inverted, testing::nominalConfig()),
               std::invalid_argument);
  const std::string unknown =
      writeTemp("unknownCatalogue.toml", R"(schema = "rigbench-effects-catalogue/1"
[nominal.parameters.inertia]
tolerance = 0.2
[effects.gremlins]
fitted.count = { low = 1, high = 2 }
)");
  try {
    (void)loadEffectsCatalogue(unknown, testing::nominalConfig());
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("effects.gremlins"));
  }
}

TEST(EffectsCatalogue, ApplyingAnEffectSwitchesItOnWithHeldAndFittedValues) {
  const EffectsCatalogue c =
      loadEffectsCatalogue(defaultEffectsCataloguePath(), testing::nominalConfig());
  sim::JointSimulatorConfig config = testing::nominalConfig();
  const std::map<std::string, double> wanted = {{"lvdtOffset[0]", 1e-4},
                                                {"lvdtOffset[1]", -2e-4},
                                                {"forceOffset[0]", 3.0},
                                                {"forceOffset[1]", -4.0}};
  std::vector<double> values;
  for (const auto& p : c.find("sensor_errors")->fitted) values.push_back(wanted.at(p.key));
  applyEffect(*c.find("sensor_errors"), values, &config);
  EXPECT_TRUE(config.effects.sensorErrors.enabled);
  EXPECT_DOUBLE_EQ(config.effects.sensorErrors.lvdtOffset[1], -2e-4);
  EXPECT_DOUBLE_EQ(config.effects.sensorErrors.forceOffset[0], 3.0);
  EXPECT_DOUBLE_EQ(config.effects.sensorErrors.lvdtGain[0], 1.0);
  sim::JointSimulatorConfig refit = testing::nominalConfig();
  const std::map<std::string, double> factors = {
      {"inertia", 1.1}, {"dampingScale", 0.9}, {"valveGain", 1.0}, {"forceLoopGain", 1.2}};
  std::vector<double> f;
  for (const auto& p : c.nominal.fitted) f.push_back(factors.at(p.key));
  applyNominal(c.nominal, f, testing::nominalConfig(), &refit);
  EXPECT_DOUBLE_EQ(refit.inertia, 0.71 * 1.1);
  EXPECT_DOUBLE_EQ(refit.actuator.damping.amplitudes[0], 520.0 * 0.9);
  EXPECT_DOUBLE_EQ(refit.actuator.controller.leadLagGain, 7.5 * 1.2);  // lead-lag runs
}

}  // namespace
}  // namespace rigbench::diagnosis
