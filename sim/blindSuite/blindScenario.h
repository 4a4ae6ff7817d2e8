#pragma once
/// @file blindScenario.h
/// One blind-suite scenario: a hidden truth (no effect, one catalogue effect at a magnitude class,
/// or an effect outside the catalogue), slightly-off nominal parameters in some scenarios, the
/// rig's noise varied a little, and 6 diagnosis plus 4 held-out runs over different excitations
/// (the held-out set has an excitation type the diagnosis runs lack). Everything is drawn from
/// one seed. Setup code: allocates, may throw.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/control/jointControlLaw.h"
#include "core/trajectory/feasibility.h"
#include "hw/trajectorySpec.h"
#include "sim/blindSuite/blindBounds.h"
#include "sim/blindSuite/blindRig.h"
#include "sim/jointConfig.h"

namespace rigbench::diagnosis {

enum class BlindTruthKind { None, Effect, OutOfCatalogue };
enum class BlindMagnitude { Small, Medium, Large };
/// "none", "effect", "out_of_catalogue".
const char* toString(BlindTruthKind kind);
/// "small", "medium", "large".
const char* toString(BlindMagnitude magnitude);
/// @throws std::invalid_argument naming the text.
BlindMagnitude blindMagnitudeFromString(const std::string& text);

/// The excitation types: standard, steps, sinusoid, chirp, prbs, slow_reversals.
const std::vector<std::string>& blindExcitationTypes();

/// Runs per scenario.
inline constexpr int kBlindDiagnosisRuns = 6;
inline constexpr int kBlindHeldOutRuns = 4;

/// What a scenario is to be; the rest is drawn from the seed.
struct BlindScenarioRequest {
  BlindTruthKind kind = BlindTruthKind::None;
  std::string effect;  ///< catalogue or out-of-catalogue name; empty for None
  BlindMagnitude magnitude = BlindMagnitude::Medium;
  /// Which mechanism makes a catalogue effect that both can make (transport_delay, sensor_errors,
  /// lvdt_noise): -1 drawn, 0 the simulator's, 1 the blind rig's chain (blindRig.h).
  int alternative = -1;
  /// -1 drawn (40 %), 0 exact nominal parameters, 1 slightly off (+-5 %).
  int nominalOff = -1;
  /// Controller: empty = drawn (pd 70 %, pid 15 %, hinf 15 %), else "pd", "pid" or "hinf".
  std::string controller;
};

/// One run of a scenario.
struct BlindRun {
  std::string name;  ///< "d1".."d6" (diagnosis), "h1".."h4" (held out)
  bool heldOut = false;
  std::string excitation;  ///< one of blindExcitationTypes()
  hw::TrajectorySpec trajectory;
  double duration = 0.0;  ///< s, 3 to 5
  std::uint64_t noiseSeed = 1;
  int redrawn = 0;  ///< times the excitation was drawn again because the simulation diverged
};

struct BlindScenario {
  std::string id;
  std::uint64_t seed = 0;
  BlindTruthKind kind = BlindTruthKind::None;
  std::string effect;
  BlindMagnitude magnitude = BlindMagnitude::Medium;
  std::string mechanism;  ///< "simulator", "alternative" (blind rig chain) or "" (none)
  /// "<effect>.<key>" -> number or [a, b], the drawn values in rig.toml units.
  nlohmann::json parameters = nlohmann::json::object();
  /// Keys of `parameters` a diagnosis is expected to identify (the parameter error is over these).
  std::vector<std::string> scoredParameters;
  /// name -> {"nominal", "actual", "factor"} for each nominal parameter the rig has off.
  nlohmann::json nominalOffsets = nlohmann::json::object();
  std::string controller;             ///< "pd", "pid", "hinf"
  sim::JointSimulatorConfig nominal;  ///< the engineer's model (the rig file)
  sim::JointSimulatorConfig plant;    ///< the rig: off nominal values and simulator effects
  BlindRigChain chain;                ///< the rig's chain with the scenario's chain effects
  BlindRigChain baseChain;     ///< the same noise without effects (for the detectability figure)
  JointControlLawConfig law;   ///< from the nominal model
  std::vector<BlindRun> runs;  ///< 6 diagnosis, then 4 held out
  std::string heldOutOnlyExcitation;  ///< the held-out type no diagnosis run has
  ActuatorLimits limits;              ///< the rig file's, every excitation is checked against
};

/// Draws a scenario.
/// @param nominal the rig file's model; @param limits its [actuator_limits] (every trajectory is
///   checked with checkFeasibility()).
/// @throws std::invalid_argument for an unknown effect name or a kind/effect mismatch.
BlindScenario drawBlindScenario(const BlindScenarioRequest& request, std::uint64_t seed,
                                const std::string& id, const sim::JointSimulatorConfig& nominal,
                                const ActuatorLimits& limits, const BlindBounds& bounds);

/// `run` again with another excitation of the same type, drawn from `seed` (feasible; name,
/// role and noise seed kept). @throws std::invalid_argument when no feasible one is found.
BlindRun redrawBlindRun(const BlindScenario& scenario, const BlindRun& run, std::uint64_t seed);

/// The scenarios of a suite of `count`: every fifth has no effect, one in five an effect outside
/// the catalogue (medium or large), the rest a catalogue effect, cycling through the catalogue and
/// the magnitude classes; the order is shuffled by `seed`.
std::vector<BlindScenarioRequest> planBlindSuite(int count, std::uint64_t seed);

}  // namespace rigbench::diagnosis
