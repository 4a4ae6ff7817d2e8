#pragma once
/// @file effectsCatalogue.h
/// The candidate explanations of a sim-to-real gap (resources/effects-catalogue.toml): every
/// switchable effect of the simulator with the bounds of the parameters the diagnosis fits and
/// the values it holds, and the nominal-refit competitor with its tolerances. Setup code.

#include <map>
#include <string>
#include <vector>

#include "sim/jointConfig.h"

namespace rigbench::diagnosis {

/// One fitted parameter: a key of rig.toml [effects.<effect>] ("width", "lvdtOffset[0]") or of
/// the nominal refit ("inertia", a factor), searched within [low, high].
struct FittedParameter {
  std::string key;
  double low = 0.0;
  double high = 1.0;
  bool logScale = false;  ///< searched on log(value); low > 0
};

enum class FitMethod { OutputError, NoiseLevel };

/// One catalogue entry.
struct CandidateSpec {
  std::string name;  ///< the simulator's effect name, or "nominal"
  std::string description;
  FitMethod method = FitMethod::OutputError;
  std::vector<FittedParameter> fitted;
  std::map<std::string, double> held;
};

struct EffectsCatalogue {
  std::string path;
  CandidateSpec nominal;  ///< name "nominal"; fitted factors around 1 (+- tolerance)
  std::vector<CandidateSpec> effects;

  /// The effect of that name, or nullptr.
  const CandidateSpec* find(const std::string& name) const;
};

/// The simulator's switchable effects, in rig.toml order.
const std::vector<std::string>& simulatorEffectNames();

/// The nominal-refit parameters the engine knows: inertia, dampingScale, valveGain,
/// forceLoopGain.
const std::vector<std::string>& nominalParameterNames();

/// Parses and validates a catalogue: schema, known effect and key names, low < high, log bounds
/// > 0, tolerances in (0, 1), and a simulator configuration valid at both corners of every box.
/// @throws std::invalid_argument "<path>: <key>: <problem>".
EffectsCatalogue loadEffectsCatalogue(const std::string& path,
                                      const sim::JointSimulatorConfig& nominal);

/// resources/effects-catalogue.toml of the source tree ($RIGBENCH_RESOURCE_DIR when set).
std::string defaultEffectsCataloguePath();

/// Switches effect `effect` on in `config` with its held values and `values` for its fitted
/// parameters (same order as spec.fitted).
/// @throws std::invalid_argument for an unknown effect or key.
void applyEffect(const CandidateSpec& spec, const std::vector<double>& values,
                 sim::JointSimulatorConfig* config);

/// Sets one parameter of an effect (as named in rig.toml, "lvdtOffset[1]") without switching it
/// on. @throws std::invalid_argument for an unknown effect or key.
void setEffectParameter(const std::string& effect, const std::string& key, double value,
                        sim::JointSimulatorConfig* config);
/// The current value of an effect parameter. @throws as setEffectParameter().
double effectParameter(const std::string& effect, const std::string& key,
                       const sim::JointSimulatorConfig& config);
/// Whether the effect is switched on in `config`.
bool effectEnabled(const std::string& effect, const sim::JointSimulatorConfig& config);

/// Applies nominal-refit factors (same order as spec.fitted) to `base` into `config`.
void applyNominal(const CandidateSpec& spec, const std::vector<double>& factors,
                  const sim::JointSimulatorConfig& base, sim::JointSimulatorConfig* config);

/// The nominal value a refit factor multiplies (inertia kg m^2, valve gain, force-loop gain; 1
/// for dampingScale).
double nominalBaseValue(const std::string& key, const sim::JointSimulatorConfig& base);

}  // namespace rigbench::diagnosis
