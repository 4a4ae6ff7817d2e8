#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/common/standardNormal.h"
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

// Blind scenario s005 of seed 2: a large mount compliance (push 6.2e5, pull 1.79e6 N/m) was
// answered `unexplained` because its own replays differ from one noise seed to the next far more
// than the nominal model's (the soft mount carries the noise round the loops: the load-cell
// floor 13 times the nominal one on a PRBS run), so even the true model left an energy of about
// 30 against the nominal floors. Against its own floors it is at the floor, charged for the
// spread it claims. Two 3 s runs of the H-infinity loop (the spread grows along a run).
TEST(DiagnosisEngine, ASoftMountAtItsTrueValuesIsJudgedAgainstTheSpreadItsOwnReplaysShow) {
  sim::JointSimulatorConfig truth = nominalConfig();
  auto& m = truth.effects.mountCompliance;
  m.enabled = true;
  m.pushStiffness = 6.18e5;
  m.pullStiffness = 1.79e6;
  m.hardeningForce = 300.0;
  // s005's controller: the H-infinity lead (the PD loop carries less of the noise round).
  auto hinfRun = [&](const std::string& kind, std::uint64_t seed) {
    sim::JointSimulatorConfig c = truth;
    c.sensors.seed = seed;
    JointControlLawConfig law = testing::pdLaw(c);
    law.controller = ControllerKind::HInfLead;
    const auto trajectory = excitationTrajectory(kind, 3.0, static_cast<unsigned>(seed));
    return recordedRunFromRigLog(
        simulatedRigLog(c, law, *trajectory, 3.0, trajectory->sample(0.0).position, kind),
        kind + ".csv", nominalConfig());
  };
  const std::vector<RecordedRun> runs{hinfRun("prbs", 21), hinfRun("chirp", 22)};
  const ModelResidualEnergy e = modelResidualEnergy(runs, nominalConfig(), truth);
  EXPECT_GT(e.nominal, 100.0);  // the gap the nominal model leaves
  // The old rule: the very model that made the runs above the `none` threshold (3).
  EXPECT_GT(e.againstNominalFloors, 3.0);
  // Against its own spread it is at the floor (2: 1.4 floors RMS; measured 1.86).
  EXPECT_LT(e.againstOwnFloors, 2.0);
  EXPECT_GT(e.againstOwnFloors, 0.5);

  // The nominal model has the nominal floors: charged nothing, judged exactly as before.
  const ModelResidualEnergy same = modelResidualEnergy(runs, nominalConfig(), nominalConfig());
  EXPECT_DOUBLE_EQ(same.againstOwnFloors, same.nominal);
  EXPECT_DOUBLE_EQ(same.againstNominalFloors, same.nominal);
}

// A random, band-limited disturbance on the measured channels, which no catalogue effect makes:
// a first-order low pass (corner `cornerHz`) of white noise, RMS `level` N on the load cells and
// the same in proportion on the angle (1e-4 rad per N) and the LVDTs (1e-6 m per N). A stand-in
// for what a rig can add that the simulator has no form for (a vibrating base, interference).
RecordedRun withDisturbance(RecordedRun r, double level, double cornerHz, std::uint64_t seed) {
  StandardNormal white(seed);
  const double a = std::exp(-2.0 * M_PI * cornerHz * r.samplePeriod);
  const double unitRms = std::sqrt((1.0 + a) / (1.0 - a));  // the low pass's RMS gain is its inverse
  for (const auto& [channel, perNewton] :
       std::vector<std::pair<std::string, double>>{{"fs1", 1.0}, {"fs2", 1.0}, {"gamma", 1e-4},
                                                   {"lvdt1", 1e-6}, {"lvdt2", 1e-6}}) {
    auto it = r.measured.find(channel);
    if (it == r.measured.end()) continue;
    double y = 0.0;
    for (double& v : it->second) {
      y = a * y + (1.0 - a) * unitRms * white();
      v += level * perNewton * y;
    }
  }
  return r;
}

// The spread charge (section 2 of docs/diagnosis.md) lets a candidate that makes its replays
// noisier, a soft mount or a lightly damped resonance, lower a residual it does not predict by
// claiming a spread as large as the residual; its charge ln(s_m^2 / s_0^2) is meant to stop that.
// Runs of the nominal rig under the H-infinity lead (the loop that carries the most noise round,
// blind s005) with an out-of-catalogue disturbance (5 N RMS below 8 Hz) get `unexplained`, not an
// effect. Measured: nominal held-out energy 3.82; mount_compliance and resonance raise it (7.7,
// 10.0). Without the charge they did too (measured with another noise draw, also at 40 N RMS:
// held out 16.5 -> 18.3 and 18.4): at their fitted points
// their replays spread hardly more than the nominal ones, so this guards the verdict, while the
// charge itself is exercised by the soft-mount test above.
TEST(DiagnosisEngine, AnUnpredictableDisturbanceIsNotExplainedByACandidateThatOnlyAddsSpread) {
  auto hinf = [](const std::string& kind, double seconds, std::uint64_t seed) {
    sim::JointSimulatorConfig c = nominalConfig();
    c.sensors.seed = seed;
    JointControlLawConfig law = testing::pdLaw(c);
    law.controller = ControllerKind::HInfLead;
    const auto trajectory = excitationTrajectory(kind, seconds, static_cast<unsigned>(seed));
    return recordedRunFromRigLog(
        simulatedRigLog(c, law, *trajectory, seconds, trajectory->sample(0.0).position, kind),
        kind + std::to_string(seed) + ".csv", nominalConfig());
  };
  Scenario s;
  s.on = {hinf("prbs", 2.0, 11), hinf("step", 2.0, 12), hinf("sine", 2.0, 13)};
  s.held = {hinf("chirp", 2.0, 14)};
  std::uint64_t seed = 1;
  for (RecordedRun& r : s.on) r = withDisturbance(r, 5.0, 8.0, seed++);
  for (RecordedRun& r : s.held) r = withDisturbance(r, 5.0, 8.0, seed++);
  const DiagnosisResult r = run(s, {"mount_compliance", "resonance"});
  // A gap above the `none` threshold (3) is there to be explained or not.
  EXPECT_GT(r.nominalHeldOutEnergy, 3.0);
  EXPECT_EQ(r.verdict.kind, "unexplained");
  EXPECT_TRUE(r.verdict.effects.empty());
  for (const CandidateResult& c : r.candidates) {
    if (!c.effects.empty()) {
      EXPECT_LT(c.explained, 0.5) << c.name;
    }
  }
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
