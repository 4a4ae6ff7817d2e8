// The diagnosis on a blind-suite scenario whose effect stays below the `none` threshold of the
// nominal residual on every run set: a large supply-pressure drop, which the force loops make up
// for except at the high flows of the fast runs. Before the fix the verdict was `none` (the
// threshold alone decided), so an effect that a fitted candidate demonstrably predicts on runs
// it never saw was not reported.
#include <gtest/gtest.h>

#include "core/params/parameterFile.h"
#include "sim/blindSuite/blindBounds.h"
#include "sim/blindSuite/blindRandom.h"
#include "sim/blindSuite/blindScenario.h"
#include "sim/blindSuite/blindSuiteWriter.h"
#include "sim/diagnosis/diagnosisEngine.h"
#include "sim/diagnosis/effectsCatalogue.h"

namespace rigbench::diagnosis {
namespace {

struct Drawn {
  BlindScenario scenario;
  std::vector<RecordedRun> on, held;
};

/// Scenario 2 of a suite with seed 1 (`rigbench-blind-generate --seed 1 --nominal-off never
/// --only <x> <y> <request>`), its runs made by the blind rig.
Drawn drawn(const std::string& request) {
  const std::string rigFile = sim::defaultRigFile();
  const sim::JointSimulatorConfig nominal = sim::loadJointSimulatorConfig(rigFile);
  BlindScenarioRequest q = parseBlindScenarioRequest(request);
  q.nominalOff = 0;
  Drawn d{drawBlindScenario(q, blindSeed(1, 2), "s002", nominal,
                            loadActuatorLimits(ParameterFile::load(rigFile)),
                            BlindBounds::load(defaultCatalogueFile())),
          {},
          {}};
  for (const BlindRun& run : d.scenario.runs) {
    RecordedRun r = recordedRunFromRigLog(
        blindRigLog(d.scenario, run, simulateBlindRun(d.scenario, run)), run.name, nominal);
    (run.heldOut ? d.held : d.on).push_back(std::move(r));
  }
  return d;
}

DiagnosisResult diagnosed(const Drawn& d) {
  const sim::JointSimulatorConfig nominal = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  DiagnosisOptions o;
  // The effects that lower the force at speed as the pressure drop does, and the nominal refit
  // (always a candidate), whose damping and loop gain can imitate it.
  o.effects = {"supply_pressure_drop", "mount_compliance", "piston_friction"};
  o.jobs = 2;
  return diagnose(d.on, d.held, nominal,
                  loadEffectsCatalogue(defaultEffectsCataloguePath(), nominal), o);
}

TEST(GapBelowTheNoneThreshold, ALargeSupplyPressureDropIsNamedThoughTheNominalResidualIsBelowIt) {
  const Drawn d = drawn("supply_pressure_drop:large");
  const double truth = d.scenario.parameters.at("supply_pressure_drop.resistance").get<double>();
  const DiagnosisResult r = diagnosed(d);
  // The situation this test is about: the gap is below the threshold on both run sets.
  DiagnosisOptions defaults;
  ASSERT_LT(r.nominalFitEnergy, defaults.noneThreshold);
  ASSERT_LT(r.nominalHeldOutEnergy, defaults.noneThreshold);
  ASSERT_EQ(r.verdict.kind, "effect") << r.verdict.reason;
  ASSERT_EQ(r.verdict.effects, std::vector<std::string>{"supply_pressure_drop"});
  EXPECT_NEAR(r.verdict.parameters.at("supply_pressure_drop.resistance"), truth, 0.3 * truth);
  EXPECT_GT(r.heldOutShrink, 0.2);
}

TEST(GapBelowTheNoneThreshold, RunsWithoutAnEffectStayNone) {
  const DiagnosisResult r = diagnosed(drawn("none"));
  EXPECT_EQ(r.verdict.kind, "none") << r.verdict.reason;
  EXPECT_TRUE(r.verdict.effects.empty());
}

}  // namespace
}  // namespace rigbench::diagnosis
