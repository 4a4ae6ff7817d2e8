// The diagnosis on a blind-suite scenario with an effect outside the catalogue whose gap is large:
// an unbalanced arm (a gravity torque of 4.4 N m, scenario s001 of the seed-3 suite, H-infinity
// lead). A very soft mount makes the replays scatter so widely that, judged against its own
// spread (docs/diagnosis.md section 2), it lowered the held-out energy from about 7800 to 190 and
// was named with 98 % of the gap "explained", although its replays came no closer to the
// measured runs than the nominal model's (held-out NRMSE 1.20 -> 3.68). A candidate must predict
// what it explains: against the nominal floors its replays must remove part of the gap too.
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

TEST(SpreadWithoutPrediction, AGravityTorqueOutsideTheCatalogueIsNotExplainedByAScatteringMount) {
  const std::string rigFile = sim::defaultRigFile();
  const sim::JointSimulatorConfig nominal = sim::loadJointSimulatorConfig(rigFile);
  // Scenario s001 of `diagnosisBlindSuiteBench -n 20 --seed 3`.
  const std::vector<BlindScenarioRequest> plan = planBlindSuite(20, 3);
  const BlindScenario s = drawBlindScenario(plan.at(1), blindSeed(3, 1), "s001", nominal,
                                            loadActuatorLimits(ParameterFile::load(rigFile)),
                                            BlindBounds::load(defaultCatalogueFile()));
  ASSERT_EQ(s.effect, "gravity_torque");
  // Three of its diagnosis runs and one held-out run keep the test short.
  std::vector<RecordedRun> on, held;
  for (const BlindRun& run : s.runs) {
    std::vector<RecordedRun>& set = run.heldOut ? held : on;
    if (set.size() >= (run.heldOut ? 1u : 3u)) continue;
    set.push_back(recordedRunFromRigLog(blindRigLog(s, run, simulateBlindRun(s, run)), run.name,
                                        nominal));
  }
  DiagnosisOptions o;
  o.effects = {"mount_compliance"};
  o.jobs = 2;
  const DiagnosisResult r =
      diagnose(on, held, nominal, loadEffectsCatalogue(defaultEffectsCataloguePath(), nominal), o);
  EXPECT_EQ(r.verdict.kind, "unexplained") << r.verdict.reason;
  EXPECT_TRUE(r.verdict.effects.empty());
  for (const CandidateResult& c : r.candidates) {
    if (c.name != "mount_compliance" && c.name != "nominal+mount_compliance") continue;
    // What the mount's replays predict: no closer to the measured runs than the nominal model.
    EXPECT_GT(c.heldOutNominalFloorsEnergy, 0.8 * r.nominalHeldOutEnergy) << c.name;
    EXPECT_LT(c.explained, 0.5) << c.name;
  }
}

}  // namespace
}  // namespace rigbench::diagnosis
