// The blind suite's scorer (sim/blindSuite/blindScorer.h) on hand-made truth/diagnosis pairs
// with known answers.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "sim/blindSuite/blindScorer.h"

namespace rigbench::diagnosis {
namespace {

using nlohmann::json;

json truthOf(const std::string& id, const std::string& kind, const std::string& effect,
             const std::string& magnitude, json parameters = json::object(),
             json scored = json::array()) {
  return {{"schema", "rigbench-blind-truth/1"},
          {"scenario", id},
          {"truth",
           {{"kind", kind},
            {"effects", effect.empty() ? json::array() : json::array({effect})},
            {"mechanism", kind == "none" ? json(nullptr) : json("simulator")},
            {"magnitude", magnitude.empty() ? json(nullptr) : json(magnitude)},
            {"parameters", parameters},
            {"scoredParameters", scored}}}};
}

json diagnosisOf(const std::string& kind, json effects = json::array(),
                 json parameters = json::object(), double before = 0.3, double after = 0.12) {
  return {{"schema", "rigbench-diagnosis/1"},
          {"verdict",
           {{"kind", kind}, {"effects", effects}, {"parameters", parameters}, {"confidence", 0.8}}},
          {"heldOut",
           {{"mode", "given"},
            {"nrmseBefore", before},
            {"nrmseAfter", after},
            {"shrink", 1.0 - after / before}}}};
}

TEST(BlindSuiteScorer, NoEffectAnsweredNoneOrNominalIsCorrectAndNamesNoEffect) {
  const json truth = truthOf("s0", "none", "", "");
  for (const char* kind : {"none", "nominal"}) {
    const json d = diagnosisOf(kind);
    const BlindScenarioScore s = scoreBlindScenario(truth, &d);
    EXPECT_TRUE(s.diagnosed);
    EXPECT_TRUE(s.correct) << kind;
    EXPECT_FALSE(s.namedAnEffect) << kind;
  }
  const json unexplained = diagnosisOf("unexplained");
  const BlindScenarioScore u = scoreBlindScenario(truth, &unexplained);
  EXPECT_FALSE(u.correct);
  EXPECT_FALSE(u.namedAnEffect);
}

TEST(BlindSuiteScorer, NamingAnEffectOnANoEffectScenarioIsAFalseAttribution) {
  const json truth = truthOf("s0", "none", "", "");
  const json d = diagnosisOf("effect", {"backlash"}, {{"backlash.width", 0.001}});
  const BlindScenarioScore s = scoreBlindScenario(truth, &d);
  EXPECT_FALSE(s.correct);
  EXPECT_TRUE(s.namedAnEffect);
  const BlindSuiteScore r = aggregateBlindScores({s});
  EXPECT_EQ(r.falseAttribution.hits, 1);
  EXPECT_EQ(r.falseAttribution.total, 1);
  EXPECT_FALSE(r.falseAttributionMet());
}

TEST(BlindSuiteScorer, TheRightEffectIsCorrectWithItsRelativeParameterError) {
  const json truth =
      truthOf("s1", "effect", "backlash", "medium",
              {{"backlash.width", 0.004}, {"backlash.hubInertia", 0.02}}, {"backlash.width"});
  const json d = diagnosisOf("effect", {"backlash"},
                             {{"backlash.width", 0.0044}, {"backlash.hubInertia", 0.5}});
  const BlindScenarioScore s = scoreBlindScenario(truth, &d, 12.5);
  EXPECT_TRUE(s.correct);
  ASSERT_TRUE(s.parameterError.has_value());
  EXPECT_NEAR(*s.parameterError, 0.1, 1e-12);  // |0.0044 - 0.004| / 0.004; hubInertia not scored
  ASSERT_TRUE(s.shrink.has_value());
  EXPECT_NEAR(*s.shrink, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(*s.seconds, 12.5);
}

TEST(BlindSuiteScorer, GainsAndArraysAreScoredOnTheirDeviationPerElement) {
  const json truth = truthOf(
      "s2", "effect", "sensor_errors", "large",
      {{"sensor_errors.lvdtGain", {1.04, 1.0}}, {"sensor_errors.lvdtOffset", {2e-4, -1e-4}}},
      {"sensor_errors.lvdtGain", "sensor_errors.lvdtOffset"});
  const json d = diagnosisOf(
      "effect", {"sensor_errors"},
      {{"sensor_errors.lvdtGain", {1.03, 1.0}}, {"sensor_errors.lvdtOffset", {2e-4, -1.5e-4}}});
  const BlindScenarioScore s = scoreBlindScenario(truth, &d);
  ASSERT_TRUE(s.correct);
  // lvdtGain[0]: |1.03 - 1.04| / 0.04 = 0.25; lvdtGain[1] is ideal (not drawn): skipped;
  // lvdtOffset[0]: 0; lvdtOffset[1]: 0.5e-4 / 1e-4 = 0.5. Median of {0.25, 0, 0.5} = 0.25.
  ASSERT_EQ(s.parameterErrors.size(), 3u);
  EXPECT_NEAR(*s.parameterError, 0.25, 1e-9);
}

TEST(BlindSuiteScorer, AWrongEffectOrAPairLedByAnotherIsNotCorrect) {
  const json truth = truthOf("s3", "effect", "resonance", "large",
                             {{"resonance.frequencyHz", 30.0}}, {"resonance.frequencyHz"});
  const json wrong = diagnosisOf("effect", {"backlash"});
  EXPECT_FALSE(scoreBlindScenario(truth, &wrong).correct);
  const json pairOther = diagnosisOf("pair", {"backlash", "resonance"});
  EXPECT_FALSE(scoreBlindScenario(truth, &pairOther).correct);
  const json pairFirst = diagnosisOf("pair", {"resonance", "backlash"});
  EXPECT_TRUE(scoreBlindScenario(truth, &pairFirst).correct);
  const json none = diagnosisOf("none");
  EXPECT_FALSE(scoreBlindScenario(truth, &none).correct);
}

TEST(BlindSuiteScorer, OutOfCatalogueIsCorrectOnlyWhenUnexplained) {
  const json truth = truthOf("s4", "out_of_catalogue", "valve_dead_band", "large");
  const json u = diagnosisOf("unexplained");
  const json e = diagnosisOf("effect", {"piston_friction"});
  EXPECT_TRUE(scoreBlindScenario(truth, &u).correct);
  EXPECT_FALSE(scoreBlindScenario(truth, &e).correct);
}

TEST(BlindSuiteScorer, TheNoiseLevelMatchesWithinThirtyPercent) {
  const json truth = truthOf("s5", "effect", "lvdt_noise", "medium", {{"lvdt_noise.noise", 2e-5}},
                             {"lvdt_noise.noise"});
  const json close = diagnosisOf("effect", {"lvdt_noise"}, {{"lvdt_noise.noise", 2.5e-5}});
  const json far = diagnosisOf("effect", {"lvdt_noise"}, {{"lvdt_noise.noise", 3e-5}});
  EXPECT_TRUE(*scoreBlindScenario(truth, &close).noiseLevelMatches);
  EXPECT_FALSE(*scoreBlindScenario(truth, &far).noiseLevelMatches);
}

TEST(BlindSuiteScorer, AMissingOrMalformedDiagnosisIsNotCorrectAndSaysWhy) {
  const json truth = truthOf("s6", "effect", "backlash", "large");
  const BlindScenarioScore missing =
      scoreBlindScenario(truth, nullptr, std::nullopt, "d.json: missing");
  EXPECT_FALSE(missing.diagnosed);
  EXPECT_FALSE(missing.correct);
  EXPECT_EQ(missing.problem, "d.json: missing");
  json wrongSchema = diagnosisOf("effect", {"backlash"});
  wrongSchema["schema"] = "something-else/2";
  const BlindScenarioScore a = scoreBlindScenario(truth, &wrongSchema);
  EXPECT_FALSE(a.diagnosed);
  EXPECT_NE(a.problem.find("schema"), std::string::npos);
  json badKind = diagnosisOf("maybe");
  const BlindScenarioScore b = scoreBlindScenario(truth, &badKind);
  EXPECT_FALSE(b.diagnosed);
  EXPECT_NE(b.problem.find("verdict.kind 'maybe'"), std::string::npos);
  json noEffects = diagnosisOf("effect");
  EXPECT_NE(scoreBlindScenario(truth, &noEffects).problem.find("verdict.effects is empty"),
            std::string::npos);
}

TEST(BlindSuiteScorer, AMalformedTruthIsRefusedNamingTheScenario) {
  json truth = truthOf("s7", "effect", "backlash", "large");
  truth["truth"]["kind"] = "sometimes";
  try {
    scoreBlindScenario(truth, nullptr);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("s7"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("sometimes"), std::string::npos);
  }
}

/// Ten medium/large effects of which nine are right, twenty no-effect scenarios with one false
/// attribution, five out-of-catalogue with four unexplained, shrinks {0.2, 0.6, 0.7, ...}.
TEST(BlindSuiteScorer, TheSuiteFiguresAndTargetsComeOutOfKnownCounts) {
  std::vector<BlindScenarioScore> all;
  const double shrinks[] = {0.2, 0.6, 0.7, 0.8, 0.55, 0.65, 0.9, 0.1, 0.75, 0.3};
  for (int i = 0; i < 10; ++i) {
    const json truth =
        truthOf("e" + std::to_string(i), "effect", "transport_delay", i % 2 ? "medium" : "large",
                {{"transport_delay.delay", 0.004}}, {"transport_delay.delay"});
    const json d = diagnosisOf("effect", {i == 0 ? "backlash" : "transport_delay"},
                               {{"transport_delay.delay", 0.004 * (1.0 + 0.01 * i)}}, 0.5,
                               0.5 * (1.0 - shrinks[i]));
    all.push_back(scoreBlindScenario(truth, &d, 10.0 + i));
  }
  for (int i = 0; i < 20; ++i) {
    const json truth = truthOf("n" + std::to_string(i), "none", "", "");
    const json d = i == 0 ? diagnosisOf("effect", {"resonance"}) : diagnosisOf("none");
    all.push_back(scoreBlindScenario(truth, &d, 5.0));
  }
  for (int i = 0; i < 5; ++i) {
    const json truth =
        truthOf("o" + std::to_string(i), "out_of_catalogue", "gravity_torque", "large");
    const json d = diagnosisOf(i == 0 ? "nominal" : "unexplained");
    all.push_back(scoreBlindScenario(truth, &d, 20.0));
  }
  all.push_back(scoreBlindScenario(truthOf("x", "effect", "backlash", "small"), nullptr));

  const BlindSuiteScore r = aggregateBlindScores(all);
  EXPECT_EQ(r.diagnosed, 35);
  EXPECT_EQ(r.top1MediumLarge.hits, 9);
  EXPECT_EQ(r.top1MediumLarge.total, 10);
  EXPECT_DOUBLE_EQ(r.top1MediumLarge.value(), 0.9);
  EXPECT_TRUE(r.top1Met());
  EXPECT_EQ(r.top1Small.total, 1);
  EXPECT_EQ(r.top1Small.hits, 0);
  EXPECT_DOUBLE_EQ(r.falseAttribution.value(), 0.05);
  EXPECT_TRUE(r.falseAttributionMet());
  EXPECT_DOUBLE_EQ(r.unexplained.value(), 0.8);
  EXPECT_TRUE(r.unexplainedMet());
  // All ten shrinks (the wrong attribution's too): sorted 0.1 0.2 0.3 0.55 0.6 | 0.65 0.7 ...
  EXPECT_EQ(r.shrinkCount, 10);
  EXPECT_NEAR(*r.medianShrink, 0.625, 1e-12);
  EXPECT_TRUE(r.shrinkMet());
  // Parameter errors of the nine correct: 0.01 i for i = 1..9, median 0.05.
  EXPECT_EQ(r.parameterErrorCount, 9);
  EXPECT_NEAR(*r.medianParameterError, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(*r.maxSeconds, 20.0);
  EXPECT_DOUBLE_EQ(*r.medianSeconds, 5.0);
  EXPECT_TRUE(r.allMet());
  const std::string text = formatBlindSuiteScore(r);
  EXPECT_NE(text.find("90.0 % (9/10)"), std::string::npos) << text;
  EXPECT_NE(text.find("no diagnosis"), std::string::npos);
  EXPECT_EQ(toJson(r)["top1MediumLarge"]["hits"], 9);
}

/// The headline shrink is the diagnosis's heldOut.shrink (over the localised channels); the
/// all-channel figure is kept beside it and never replaces the headline.
TEST(BlindSuiteScorer, TheHeadlineShrinkIsTheLocalisedOneWithTheAllChannelMedianBesideIt) {
  std::vector<BlindScenarioScore> all;
  const double localised[] = {0.7, 0.6, 0.8};
  const double everyChannel[] = {0.4, 0.3, 0.5};
  for (int i = 0; i < 3; ++i) {
    const json truth = truthOf("e" + std::to_string(i), "effect", "transport_delay", "large",
                               {{"transport_delay.delay", 0.004}}, {"transport_delay.delay"});
    json d = diagnosisOf("effect", {"transport_delay"}, {{"transport_delay.delay", 0.004}}, 0.5,
                         0.5 * (1.0 - everyChannel[i]));
    d["heldOut"]["shrinkAllChannels"] = everyChannel[i];
    d["heldOut"]["shrink"] = localised[i];
    all.push_back(scoreBlindScenario(truth, &d));
  }
  // An older diagnosis.json without shrinkAllChannels: 1 - after / before (0.5 -> 0.4).
  const json truth = truthOf("old", "effect", "transport_delay", "medium",
                             {{"transport_delay.delay", 0.004}}, {"transport_delay.delay"});
  json d = diagnosisOf("effect", {"transport_delay"}, {{"transport_delay.delay", 0.004}}, 0.5, 0.4);
  d["heldOut"]["shrink"] = 0.9;
  const BlindScenarioScore old = scoreBlindScenario(truth, &d);
  EXPECT_NEAR(*old.shrinkAllChannels, 0.2, 1e-12);
  EXPECT_NEAR(*old.shrink, 0.9, 1e-12);
  all.push_back(old);
  const BlindSuiteScore r = aggregateBlindScores(all);
  EXPECT_EQ(r.shrinkCount, 4);
  EXPECT_NEAR(*r.medianShrink, 0.75, 1e-12);             // 0.6 0.7 | 0.8 0.9
  EXPECT_NEAR(*r.medianShrinkAllChannels, 0.35, 1e-12);  // 0.2 0.3 | 0.4 0.5
  EXPECT_TRUE(r.shrinkMet());
  const std::string text = formatBlindSuiteScore(r);
  EXPECT_NE(text.find("every channel (medium/large):  35.0 %"), std::string::npos) << text;
}

TEST(BlindSuiteScorer, AnEmptySuiteMeetsNoTarget) {
  const BlindSuiteScore r = aggregateBlindScores({});
  EXPECT_TRUE(std::isnan(r.top1MediumLarge.value()));
  EXPECT_FALSE(r.top1Met());
  EXPECT_FALSE(r.falseAttributionMet());
  EXPECT_FALSE(r.unexplainedMet());
  EXPECT_FALSE(r.shrinkMet());
}

TEST(BlindSuiteScorer, ARateWithNoScenarioInItsSubsetIsNotApplicableRatherThanMissed) {
  // Seed 2's subset had effects and no-effect scenarios but no out-of-catalogue one: the
  // unexplained rate is 0 of 0, which is neither met nor missed.
  std::vector<BlindScenarioScore> all;
  const json truth = truthOf("e0", "effect", "transport_delay", "large",
                             {{"transport_delay.delay", 0.004}}, {"transport_delay.delay"});
  const json d =
      diagnosisOf("effect", {"transport_delay"}, {{"transport_delay.delay", 0.004}}, 0.5, 0.1);
  all.push_back(scoreBlindScenario(truth, &d));
  const json none = diagnosisOf("none");
  all.push_back(scoreBlindScenario(truthOf("n0", "none", "", ""), &none));
  const BlindSuiteScore r = aggregateBlindScores(all);
  EXPECT_EQ(r.unexplained.total, 0);
  EXPECT_EQ(r.unexplainedStatus(), TargetStatus::NotApplicable);
  EXPECT_FALSE(r.unexplainedMet());
  EXPECT_EQ(r.top1Status(), TargetStatus::Met);
  EXPECT_EQ(r.falseAttributionStatus(), TargetStatus::Met);
  EXPECT_EQ(r.shrinkStatus(), TargetStatus::Met);  // 1 - 0.1 / 0.5 = 0.8
  // Not applicable does not fail the suite (--require-targets).
  EXPECT_TRUE(r.allMet());
  const std::string text = formatBlindSuiteScore(r);
  const std::size_t line = text.find("unexplained, out-of-catalogue effects:");
  ASSERT_NE(line, std::string::npos) << text;
  const std::string unexplainedLine = text.substr(line, text.find('\n', line) - line);
  EXPECT_NE(unexplainedLine.find("n/a"), std::string::npos) << unexplainedLine;
  EXPECT_EQ(unexplainedLine.find("NOT met"), std::string::npos) << unexplainedLine;
  EXPECT_EQ(text.find("NOT met"), std::string::npos) << text;
  const json j = toJson(r);
  EXPECT_TRUE(j.at("targetsMet").at("unexplained").is_null());
  EXPECT_EQ(j.at("targetsMet").at("top1"), true);

  // With nothing but no-effect scenarios, every denominator but one is 0: only the false
  // attribution rate is judged, and a missed one still fails the suite.
  const json wrong = diagnosisOf("effect", {"backlash"});
  const BlindSuiteScore n =
      aggregateBlindScores({scoreBlindScenario(truthOf("n1", "none", "", ""), &wrong)});
  EXPECT_EQ(n.top1Status(), TargetStatus::NotApplicable);
  EXPECT_EQ(n.shrinkStatus(), TargetStatus::NotApplicable);
  EXPECT_EQ(n.falseAttributionStatus(), TargetStatus::NotMet);
  EXPECT_FALSE(n.allMet());
  const std::string nText = formatBlindSuiteScore(n);
  const std::size_t shrinkLine = nText.find("median held-out NRMSE shrink, localised channels (");
  ASSERT_NE(shrinkLine, std::string::npos) << nText;
  EXPECT_NE(nText.substr(shrinkLine, nText.find('\n', shrinkLine) - shrinkLine).find("%: n/a"),
            std::string::npos)
      << nText;
}

TEST(BlindSuiteScorer, AnEmptySuiteIsNotAllMet) { EXPECT_FALSE(aggregateBlindScores({}).allMet()); }

TEST(BlindSuiteScorer, FilesAreReadAndAMissingDiagnosisFileIsNamed) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rigbench-blind-scorer-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string truthFile = (dir / "truth.json").string();
  std::ofstream(truthFile) << truthOf("s9", "none", "", "").dump();
  const std::string diagnosisFile = (dir / "diagnosis.json").string();
  const BlindScenarioScore missing = scoreBlindScenarioFiles(truthFile, diagnosisFile);
  EXPECT_NE(missing.problem.find(diagnosisFile), std::string::npos);
  std::ofstream(diagnosisFile) << diagnosisOf("none").dump();
  EXPECT_TRUE(scoreBlindScenarioFiles(truthFile, diagnosisFile).correct);
  std::ofstream(diagnosisFile) << "{ not json";
  EXPECT_NE(scoreBlindScenarioFiles(truthFile, diagnosisFile).problem.find("not valid JSON"),
            std::string::npos);
  EXPECT_THROW(scoreBlindScenarioFiles((dir / "nope.json").string(), diagnosisFile),
               std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rigbench::diagnosis
