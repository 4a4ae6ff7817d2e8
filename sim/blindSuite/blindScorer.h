#pragma once
/// @file blindScorer.h
/// Scoring the diagnosis on a blind suite: each scenario's hidden truth (truth.json, written by
/// blindSuiteWriter.h) against the diagnosis.json the engine wrote (DIAGNOSIS-CONTRACT.md,
/// contract 2: schema, verdict.kind/effects/parameters/confidence, heldOut.nrmseBefore/After/
/// shrink), then the suite's figures against the targets of issue 11. Setup code: allocates.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace rigbench::diagnosis {

/// Version tag the scorer requires of diagnosis.json.
inline constexpr const char* kDiagnosisSchema = "rigbench-diagnosis/1";

struct BlindScenarioScore {
  std::string id;
  std::string truthKind;    ///< none, effect, out_of_catalogue
  std::string truthEffect;  ///< empty for none
  std::string magnitude;    ///< small, medium, large; empty for none
  std::string mechanism;    ///< simulator, alternative; empty for none
  bool diagnosed = false;   ///< a valid diagnosis.json was read
  std::string problem;      ///< why not: missing file, bad JSON, a key missing or ill-typed
  std::string verdictKind;  ///< none, nominal, effect, pair, unexplained
  std::vector<std::string> verdictEffects;
  std::optional<double> confidence;
  bool correct = false;        ///< see scoreBlindScenario()
  bool namedAnEffect = false;  ///< the verdict names an effect (kind effect or pair)
  std::optional<double> nrmseBefore, nrmseAfter;  ///< held out, mean over every channel
  /// Held-out NRMSE shrink, the headline: heldOut.shrink, over the channels where the gap was
  /// localised (docs/diagnosis.md "Quantify"); else 1 - nrmseAfter / nrmseBefore.
  std::optional<double> shrink;
  /// heldOut.shrinkAllChannels: over every compared channel (else 1 - nrmseAfter / nrmseBefore).
  std::optional<double> shrinkAllChannels;
  /// Relative error of each scored parameter the verdict gives (correct attributions only):
  /// |fitted - true| / |true - ideal|, ideal 1 for gains, else 0; arrays per element "key[i]".
  std::vector<std::pair<std::string, double>> parameterErrors;
  std::vector<std::string> missingParameters;  ///< scored parameters the verdict lacks
  std::optional<double> parameterError;        ///< median of parameterErrors
  /// lvdt_noise named: the fitted lvdt_noise.noise within 30 % of the true level.
  std::optional<bool> noiseLevelMatches;
  std::optional<double> seconds;        ///< time the diagnosis took
  std::optional<double> detectability;  ///< truth.json detectability.medianEffect, if present
};

/// Scores one scenario.
/// Correct: truth none -> verdict none or nominal; a catalogue effect -> verdict effect or pair
/// naming it first; out of catalogue -> verdict unexplained. No diagnosis -> not correct.
/// @param diagnosis nullptr when there is none (`problem` says why).
/// @throws std::invalid_argument when the truth itself is malformed (naming the key).
BlindScenarioScore scoreBlindScenario(const nlohmann::json& truth, const nlohmann::json* diagnosis,
                                      std::optional<double> seconds = std::nullopt,
                                      const std::string& problem = "");

/// Reads both files (a missing or unreadable diagnosis.json is scored as no diagnosis, naming the
/// file). @throws std::runtime_error for a missing or unreadable truth.json.
BlindScenarioScore scoreBlindScenarioFiles(const std::string& truthFile,
                                           const std::string& diagnosisFile,
                                           std::optional<double> seconds = std::nullopt);

/// hits / total; value() NaN when total is 0.
struct BlindRate {
  int hits = 0;
  int total = 0;
  double value() const;
};

struct BlindTargets {
  double top1 = 0.90;              ///< top-1 attribution, medium and large magnitude, at least
  double falseAttribution = 0.05;  ///< on no-effect scenarios, at most
  double unexplained = 0.80;       ///< on out-of-catalogue scenarios, at least
  double shrink = 0.50;            ///< median held-out NRMSE shrink, at least
};

/// A target's state on a suite: NotApplicable when the subset it is measured on is empty (no
/// out-of-catalogue scenario for the `unexplained` rate, no medium/large effect for the shrink):
/// a rate of 0 of 0 is neither met nor missed. Printed "n/a", null in scores.json.
enum class TargetStatus { Met, NotMet, NotApplicable };

/// "met", "NOT met" or "n/a".
const char* toString(TargetStatus status);

struct BlindSuiteScore {
  std::vector<BlindScenarioScore> scenarios;
  int diagnosed = 0;
  BlindRate top1MediumLarge;   ///< catalogue effects at medium and large magnitude
  BlindRate top1Small;         ///< catalogue effects at small magnitude (not a target)
  BlindRate falseAttribution;  ///< no-effect scenarios on which an effect was named
  BlindRate noEffectCorrect;   ///< no-effect scenarios answered none or nominal
  BlindRate unexplained;       ///< out-of-catalogue scenarios answered unexplained
  BlindRate noiseLevel;        ///< lvdt_noise scenarios named with the right level
  /// Median held-out shrink over catalogue effects at medium/large magnitude except lvdt_noise.
  std::optional<double> medianShrink;
  int shrinkCount = 0;
  std::optional<double> medianShrinkAllEffects;  ///< the same over every magnitude
  /// The medium/large median of shrinkAllChannels (every channel, not only the localised ones).
  std::optional<double> medianShrinkAllChannels;
  std::optional<double> medianParameterError;  ///< over correct attributions
  int parameterErrorCount = 0;
  std::optional<double> medianSeconds, meanSeconds, maxSeconds;
  BlindTargets targets;

  TargetStatus top1Status() const;
  TargetStatus falseAttributionStatus() const;
  TargetStatus unexplainedStatus() const;
  TargetStatus shrinkStatus() const;
  /// The target is met (false when it is missed or not applicable).
  bool top1Met() const { return top1Status() == TargetStatus::Met; }
  bool falseAttributionMet() const { return falseAttributionStatus() == TargetStatus::Met; }
  bool unexplainedMet() const { return unexplainedStatus() == TargetStatus::Met; }
  bool shrinkMet() const { return shrinkStatus() == TargetStatus::Met; }
  /// No target is missed and at least one applies (what --require-targets checks): a subset
  /// without scenarios does not fail the suite.
  bool allMet() const;
};

BlindSuiteScore aggregateBlindScores(std::vector<BlindScenarioScore> scenarios,
                                     const BlindTargets& targets = {});

/// A plain-text table of the scenarios and the figures against the targets.
std::string formatBlindSuiteScore(const BlindSuiteScore& score);
nlohmann::json toJson(const BlindSuiteScore& score);

}  // namespace rigbench::diagnosis
