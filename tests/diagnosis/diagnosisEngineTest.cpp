#include <filesystem>

#include <gtest/gtest.h>

#include "sim/diagnosis/augmentedParameters.h"
#include "sim/diagnosis/diagnosisEngine.h"
#include "sim/diagnosis/nominalParameterFile.h"

#include "diagnosis/diagnosisTestRuns.h"

namespace rigbench::diagnosis {
namespace {

using testing::nominalConfig;
using testing::testRun;

struct Scenario {
  std::vector<RecordedRun> on, held;
};

// 3 diagnosis runs and 1 held-out run of 1.2 s (a held-out excitation the diagnosis lacks), all
// with their own noise seeds.
Scenario scenario(const sim::JointSimulatorConfig& truth) {
  Scenario s;
  s.on.push_back(testRun(truth, "standard", 1.2, 11));
  s.on.push_back(testRun(truth, "step", 1.2, 12));
  s.on.push_back(testRun(truth, "sine", 1.2, 13));
  s.held.push_back(testRun(truth, "chirp", 1.2, 14));
  return s;
}

DiagnosisResult run(const Scenario& s, const std::vector<std::string>& effects) {
  const EffectsCatalogue catalogue =
      loadEffectsCatalogue(defaultEffectsCataloguePath(), nominalConfig());
  DiagnosisOptions o;
  o.effects = effects;
  o.jobs = 2;
  o.fitSecondsPerRun = 1.2;
  return diagnose(s.on, s.held, nominalConfig(), catalogue, o);
}

TEST(DiagnosisEngine, RunsMadeByTheNominalSimulatorGetTheVerdictNone) {
  const DiagnosisResult r = run(scenario(nominalConfig()), {"transport_delay"});
  EXPECT_EQ(r.verdict.kind, "none");
  EXPECT_TRUE(r.verdict.effects.empty());
  // Another noise realisation only: the residual energy is at the floor (1).
  EXPECT_LT(r.nominalHeldOutEnergy, 2.0);
  EXPECT_EQ(r.heldOutMode, "given");
  EXPECT_GT(r.verdict.confidence, 0.5);
}

TEST(DiagnosisEngine, RecoversAKnownTransportDelayWithinTwoPlantSteps) {
  sim::JointSimulatorConfig truth = nominalConfig();
  truth.effects.transportDelay.enabled = true;
  truth.effects.transportDelay.delay = 0.003;
  const DiagnosisResult r = run(scenario(truth), {"transport_delay", "backlash"});
  ASSERT_EQ(r.verdict.kind, "effect");
  ASSERT_EQ(r.verdict.effects, std::vector<std::string>{"transport_delay"});
  // The delay is whole 0.2 ms plant steps: within two steps of the truth.
  EXPECT_NEAR(r.verdict.parameters.at("transport_delay.delay"), 0.003, 4e-4);
  EXPECT_GT(r.heldOutShrink, 0.5);
  EXPECT_EQ(r.candidates.front().name, "transport_delay");
}

TEST(DiagnosisEngine, RecoversAKnownBacklashWidthWithinFifteenPercent) {
  sim::JointSimulatorConfig truth = nominalConfig();
  truth.effects.backlash.enabled = true;
  truth.effects.backlash.width = 0.005;
  const DiagnosisResult r = run(scenario(truth), {"transport_delay", "backlash"});
  ASSERT_EQ(r.verdict.kind, "effect");
  ASSERT_EQ(r.verdict.effects, std::vector<std::string>{"backlash"});
  EXPECT_NEAR(r.verdict.parameters.at("backlash.width"), 0.005, 0.15 * 0.005);
  EXPECT_GT(r.verdict.uncertainty.count("backlash.width"), 0u);

  // The augmented parameter file loads as the simulator's configuration with the effect on.
  const std::string path =
      (std::filesystem::temp_directory_path() / "diagnosisEngineAugmented.toml").string();
  writeAugmentedParameterFile(loadNominalParameterFile(""), r.verdict.effects, r.verdict.parameters,
                              sim::ForceLoop::LeadLag, {"test"}, path);
  const sim::JointSimulatorConfig augmented = sim::loadJointSimulatorConfig(path);
  EXPECT_TRUE(augmented.effects.backlash.enabled);
  EXPECT_DOUBLE_EQ(augmented.effects.backlash.width, r.verdict.parameters.at("backlash.width"));
  EXPECT_FALSE(augmented.effects.transportDelay.enabled);
  EXPECT_DOUBLE_EQ(augmented.inertia, 0.71);
}

TEST(DiagnosisEngine, WithoutHeldOutRunsItHoldsOutByRunAndSaysSo) {
  sim::JointSimulatorConfig truth = nominalConfig();
  truth.effects.backlash.enabled = true;
  truth.effects.backlash.width = 0.005;
  Scenario s = scenario(truth);
  s.held.clear();
  const EffectsCatalogue catalogue =
      loadEffectsCatalogue(defaultEffectsCataloguePath(), nominalConfig());
  DiagnosisOptions o;
  o.effects = {"backlash"};
  o.fitSecondsPerRun = 1.2;
  const DiagnosisResult r = diagnose(s.on, {}, nominalConfig(), catalogue, o);
  EXPECT_EQ(r.heldOutMode, "leave-one-run-out");
  ASSERT_EQ(r.verdict.effects, std::vector<std::string>{"backlash"});
  EXPECT_NEAR(r.verdict.parameters.at("backlash.width"), 0.005, 0.15 * 0.005);
  // The uncertainty is the spread of the fold fits (each run predicted by a fit without it).
  EXPECT_EQ(r.candidates.front().uncertaintyMethod, "leave-one-run-out spread (jackknife)");
  EXPECT_GT(r.heldOutShrink, 0.5);
}

TEST(DiagnosisEngine, AHigherLvdtNoiseIsNamedWithItsLevelMatched) {
  // 3e-5 m against the model's 2e-6 m: the noise cannot be fitted by output error (one random
  // realisation against another); its level is matched, within 15 %.
  sim::JointSimulatorConfig truth = nominalConfig();
  truth.effects.lvdtNoise.enabled = true;
  truth.effects.lvdtNoise.noise = 3e-5;
  const DiagnosisResult r = run(scenario(truth), {"lvdt_noise"});
  ASSERT_EQ(r.verdict.kind, "effect");
  ASSERT_EQ(r.verdict.effects, std::vector<std::string>{"lvdt_noise"});
  EXPECT_NEAR(r.verdict.parameters.at("lvdt_noise.noise"), 3e-5, 0.15 * 3e-5);
  EXPECT_GT(r.lvdtNoiseRatio, 3.0);
}

TEST(DiagnosisEngine, RefusesNoRunsAndASingleRunWithoutHeldOutRuns) {
  const EffectsCatalogue catalogue =
      loadEffectsCatalogue(defaultEffectsCataloguePath(), nominalConfig());
  EXPECT_THROW((void)diagnose({}, {}, nominalConfig(), catalogue, {}), std::invalid_argument);
  const std::vector<RecordedRun> one{testRun(nominalConfig(), "sine", 0.8, 1)};
  EXPECT_THROW((void)diagnose(one, {}, nominalConfig(), catalogue, {}), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::diagnosis
