#pragma once
/// @file diagnosisEngine.h
/// The sim-to-real gap diagnosis (issue 11, docs/diagnosis.md): replays recorded runs through the
/// simulator, fits the catalogue's candidates (nominal refit, each effect, pairs) by output-error
/// simulation within their bounds on the diagnosis runs, ranks them on held-out runs (given, or
/// leave-one-run-out) with a criterion that charges for parameters, and gives a verdict: none,
/// nominal, effect, pair or unexplained. Setup code: allocates, throws, runs worker threads.

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sim/diagnosis/effectsCatalogue.h"
#include "sim/diagnosis/recordedRun.h"
#include "sim/diagnosis/runReplay.h"
#include "sim/jointConfig.h"

namespace rigbench::diagnosis {

struct DiagnosisOptions {
  std::vector<std::string> effects;  ///< catalogue effects to consider; empty: all
  int jobs = 2;                      ///< worker threads fitting candidates in parallel, >= 1
  double fitSecondsPerRun = 3.0;     ///< each diagnosis run is fitted on its first seconds (0: all)
  double skipSeconds = 0.05;         ///< start-up transient left out of every comparison
  double windowSeconds = 0.25;       ///< re-initialised replay window (0.05..5 s)
  double leadInSeconds = 0.3;        ///< re-initialised replay lead-in before each window
  int budgetBase = 8;                ///< evaluations per fit: budgetBase + budgetPerParameter k
  int budgetPerParameter = 8;
  int pairsFromTopSingles = 3;  ///< pairs are fitted among this many best singles
  int heldOutCandidates = 4;    ///< leave-one-run-out refits for this many best candidates
  /// `none` when the nominal residual energy (mean square over the floor, 1 = at the floor) stays
  /// below this on the diagnosis and the held-out runs.
  double noneThreshold = 3.0;
  /// A candidate must remove at least this fraction of the held-out gap above the floor, else
  /// `unexplained`.
  double explainedFraction = 0.5;
  /// A candidate judged against its own replay spread must remove at least this fraction of the
  /// held-out gap against the nominal floors too (its replays closer to the runs, not only more
  /// scattered); else its explained fraction is that one. True soft mounts of the blind suite:
  /// 0.30-0.88; a scattering mount under a gravity torque it does not make: 0.00.
  double predictedFraction = 0.15;
  /// An effect is named only when its held-out energy is below the nominal refit's by this
  /// fraction of the refit's remaining gap.
  double effectMargin = 0.25;
  /// Residual energy (floors^2) a candidate must remove from the nominal model's, on the held-out
  /// runs and on the diagnosis runs alike, for its gap to count as found although the nominal
  /// residual stays below noneThreshold (a floor estimated too high, or a gap on a few runs
  /// only); and the smallest held-out gap above the floor that the explained fraction is judged
  /// on (below it, the diagnosis runs' gap is, provided the held-out runs are not made worse).
  double significantGain = 0.5;
  /// LVDT white-noise level over the simulated one above which lvdt_noise is supported.
  double noiseExcessRatio = 1.6;
  std::uint64_t floorSeed = 977;                     ///< second noise seed of the floor replay
  const std::atomic<bool>* cancel = nullptr;         ///< set: stop cleanly (throws)
  std::function<void(const std::string&)> progress;  ///< lines for stderr
};

/// Thrown when options.cancel was set.
struct DiagnosisCancelled : std::runtime_error {
  DiagnosisCancelled() : std::runtime_error("diagnosis cancelled") {}
};

/// One ranked candidate.
struct CandidateResult {
  std::string name;                     ///< "nominal", "backlash", "backlash+resonance", "none"
  std::vector<std::string> components;  ///< catalogue entries combined ("nominal", effects)
  std::vector<std::string> effects;     ///< the effects among them
  std::map<std::string, double> parameters;   ///< "<effect>.<key>", "nominal.<name>"
  std::map<std::string, double> uncertainty;  ///< one standard deviation, same keys
  std::string uncertaintyMethod;              ///< "leave-one-run-out spread" or "curvature"
  std::vector<double> unit;                   ///< fitted point in the unit box
  int parameterCount = 0;
  int evaluations = 0;
  double fitEnergy = 0.0;      ///< residual energy over the floor on the diagnosis runs
  double heldOutEnergy = 0.0;  ///< on the held-out runs (or left-out runs)
  double heldOutNrmse = 0.0;   ///< mean over held-out runs and channels
  /// The held-out residual energy against the nominal model's floors, with no credit for the
  /// spread the candidate's own replays show (heldOutEnergy's charge): what it predicts.
  double heldOutNominalFloorsEnergy = 0.0;
  double criterion = 0.0;      ///< N_eff ln(heldOutEnergy) + k ln(N_eff); lower is better
  double explained = 0.0;      ///< fraction of the held-out gap above the floor removed
  int rank = 0;
};

/// Before/after figures of one channel of one run.
struct ChannelScore {
  std::string run;
  std::string channel;
  bool heldOut = false;
  double floor = 0.0;                      ///< residual floor (channel unit)
  double nrmseBefore = 0.0;                ///< nominal
  double nrmseAfter = 0.0;                 ///< augmented (held-out prediction for held-out runs)
  double fitBefore = 0.0, fitAfter = 0.0;  ///< fit %
  double energyBefore = 0.0, energyAfter = 0.0;  ///< mean square residual over floor^2
};

/// The replays of one run kept for the report.
struct RunReplays {
  const RecordedRun* run = nullptr;
  bool heldOut = false;
  ChannelMap nominal;      ///< free-running replay, nominal model
  ChannelMap nominalTwin;  ///< the same with another noise seed (the replay floor)
  ChannelMap augmented;    ///< free-running replay, the verdict's model
  /// The same with the floor replay's noise seed: with `augmented`, the floor of the verdict's
  /// model (nominalTwin's difference to `augmented` would hold the whole effect).
  ChannelMap augmentedTwin;
  ChannelMap nominalReinit;              ///< re-initialised replay, nominal
  ChannelMap augmentedReinit;            ///< re-initialised replay, verdict's model
  std::map<std::string, double> floors;  ///< per channel
};

struct Verdict {
  std::string kind = "none";  ///< none | nominal | effect | pair | unexplained
  std::vector<std::string> effects;
  std::map<std::string, double> parameters;
  std::map<std::string, double> uncertainty;
  double confidence = 0.0;
  std::string reason;  ///< one sentence for the report
};

struct DiagnosisResult {
  Verdict verdict;
  std::string heldOutMode;  ///< "given" | "leave-one-run-out"
  double heldOutNrmseBefore = 0.0, heldOutNrmseAfter = 0.0, heldOutShrink = 0.0;
  double nominalFitEnergy = 0.0, nominalHeldOutEnergy = 0.0;
  double lvdtNoiseRatio = 1.0;  ///< measured / simulated LVDT white-noise level
  double effectiveSamples = 0.0;
  std::vector<CandidateResult> candidates;  ///< ranked (rank 1 first)
  std::vector<ChannelScore> scores;
  std::vector<RunReplays> replays;  ///< diagnosis runs first, then held-out
  std::vector<std::string> channels;
  sim::JointSimulatorConfig augmented;  ///< nominal with the verdict applied (nominal force loop)
  double seconds = 0.0;                 ///< wall time
  double simulationSeconds = 0.0;       ///< CPU time inside the simulator (all threads)
  double cpuSeconds = 0.0;              ///< CPU time of the whole process
  double simulatedSeconds = 0.0;        ///< simulated time
  long long simulations = 0;
};

/// Runs the diagnosis. `heldOut` may be empty (leave-one-run-out over `diagnosis`, which then
/// needs at least 2 runs).
/// @throws std::invalid_argument for no diagnosis runs, one run without held-out runs, an unknown
///   effect in options.effects; DiagnosisCancelled when options.cancel was set.
DiagnosisResult diagnose(const std::vector<RecordedRun>& diagnosis,
                         const std::vector<RecordedRun>& heldOut,
                         const sim::JointSimulatorConfig& nominal,
                         const EffectsCatalogue& catalogue, const DiagnosisOptions& options);

/// Residual energies (1 = at the floor, docs/diagnosis.md section 2) of one model on runs, mean
/// over the runs, whole runs.
struct ModelResidualEnergy {
  double nominal = 0.0;               ///< the nominal model against its floors
  double againstNominalFloors = 0.0;  ///< `model` against the nominal floors
  /// `model` against its own floors (its replay against its twin, never below the nominal
  /// floors) with the charge ln(s_m^2 / s_0^2) per channel: what the fits and the verdict use.
  double againstOwnFloors = 0.0;
};

/// The residual energy the diagnosis gives `model` (a configuration like `nominal`, e.g. with an
/// effect switched on) on `runs`, the floors made from `nominal` as diagnose() makes them.
/// @throws std::invalid_argument for no runs or a run the simulator refuses.
ModelResidualEnergy modelResidualEnergy(const std::vector<RecordedRun>& runs,
                                        const sim::JointSimulatorConfig& nominal,
                                        const sim::JointSimulatorConfig& model,
                                        const DiagnosisOptions& options = {});

/// The channels compared, with their weights in the residual energy.
const std::vector<std::pair<std::string, double>>& comparedChannels();

}  // namespace rigbench::diagnosis
