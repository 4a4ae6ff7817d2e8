#pragma once
/// @file blindSuiteWriter.h
/// Writing a blind suite to a directory:
///   DIR/suite.json                  scenario ids and their run files (no truth)
///   DIR/rig.toml                    the nominal model the diagnosis is given (--params)
///   DIR/runs/<id>/d1..d6.csv        diagnosis runs, rig-log CSV v1 (--on)
///   DIR/runs/<id>/h1..h4.csv        held-out runs (--held-out)
///   DIR/truth/<id>/truth.json       the hidden truth, read only by the scorer
/// The CSV files carry what a rig's logger knows (channels, controller, trajectory) and nothing of
/// the truth. Setup code: allocates, does file I/O, throws.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/rigLogCsv.h"
#include "sim/blindSuite/blindScenario.h"
#include "sim/replay.h"

namespace rigbench::diagnosis {

/// Version tags of the suite's files.
inline constexpr const char* kBlindSuiteSchema = "rigbench-blind-suite/1";
inline constexpr const char* kBlindTruthSchema = "rigbench-blind-truth/1";

struct BlindSuiteOptions {
  int scenarios = 30;
  std::uint64_t seed = 1;
  std::string rigFile;        ///< empty: resources/rig.toml
  std::string catalogueFile;  ///< empty: resources/effects-catalogue.toml (if it exists)
  /// Simulate each run also without the effect to put a detectability figure in truth.json
  /// (4 simulations per run instead of 1).
  bool detectability = true;
  /// When not empty, these scenarios instead of planBlindSuite(scenarios, seed).
  std::vector<BlindScenarioRequest> only;
};

/// The nominal model of a suite, from one read of the rig file: the simulator's configuration
/// (sim::parseJointSimulatorConfig(), the loader the simulator and the CLI use) and the actuator
/// limits every excitation is checked against, both from the same text, which is also what the
/// suite writes as DIR/rig.toml.
struct BlindNominalModel {
  std::string path;  ///< the file read
  std::string text;  ///< its text, as validated
  sim::JointSimulatorConfig config;
  ActuatorLimits limits;
};

/// Reads and validates the rig file at `path` once (empty: sim::defaultRigFile()).
/// @throws std::invalid_argument with the loaders' messages (naming the file and the key).
BlindNominalModel loadBlindNominalModel(const std::string& path);

/// A scenario's files, paths as written (DIR joined with the relative path).
struct BlindScenarioFiles {
  std::string id;
  std::vector<std::string> diagnosis;  ///< 6 CSV files
  std::vector<std::string> heldOut;    ///< 4 CSV files
  std::string truth;                   ///< truth.json
};

/// The rig log of one run: the channels the rig logs, the documented metadata keys (controller,
/// gains, allocation, preload_n, nonlinear_fa_n, feedforward, inertia_estimate, kinematics,
/// force_loop) and the experiment JSON's top-level keys (hw::toJson(Experiment): schema, name,
/// backend, forceLoop, duration, law, trajectory, loop, limits), as the workbench exports them.
db::RigLog blindRigLog(const BlindScenario& scenario, const BlindRun& run,
                       const sim::RigLogSamples& samples);

/// Simulates one run of a scenario on its rig (plant and chain, the run's noise seed).
sim::RigLogSamples simulateBlindRun(const BlindScenario& scenario, const BlindRun& run);

/// Ratio of the RMS gap to the RMS of noise alone, per channel (gamma, lvdt1, lvdt2, fs1, fs2),
/// of one run: "total" against the rig file's model, "effect" against the rig without the effect
/// (nominal offsets kept). Noise alone: the rig file's model with two noise seeds.
nlohmann::json blindDetectability(const BlindScenario& scenario, const BlindRun& run,
                                  const sim::RigLogSamples& measured);

/// The truth.json of a scenario (schema kBlindTruthSchema); `detectability` may be null.
nlohmann::json blindTruthJson(const BlindScenario& scenario, const nlohmann::json& detectability);

/// Simulates and writes one scenario below `dir` (runs/<id>/, truth/<id>/).
BlindScenarioFiles writeBlindScenario(const BlindScenario& scenario, const std::string& dir,
                                      bool detectability);

/// Draws, simulates and writes a whole suite (and DIR/suite.json, DIR/rig.toml). `progress`
/// (may be empty) is told each scenario as it is written.
/// @throws std::invalid_argument for bad options; std::runtime_error for I/O failures.
std::vector<BlindScenarioFiles> writeBlindSuite(
    const BlindSuiteOptions& options, const std::string& dir,
    const std::function<void(const BlindScenarioFiles&, int index, int count)>& progress = {});

/// Reads DIR/suite.json. @throws std::runtime_error naming the file and the problem.
std::vector<BlindScenarioFiles> readBlindSuite(const std::string& dir);

/// Parses a scenario request "none", "<effect>", "<effect>:<magnitude>" (medium by default),
/// optionally "@alt" or "@sim" at the end, e.g. "transport_delay:large@alt".
/// @throws std::invalid_argument naming the text.
BlindScenarioRequest parseBlindScenarioRequest(const std::string& text);

}  // namespace rigbench::diagnosis
