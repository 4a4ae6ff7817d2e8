#pragma once
/// @file blindBounds.h
/// The parameter bounds the blind suite draws its hidden effects within. They are the candidate
/// catalogue's (resources/effects-catalogue.toml, written by the diagnosis engine) when that file
/// exists; otherwise the table kept in blindBounds.cpp, the one place the integrator reconciles
/// with the catalogue. Setup code: allocates, may throw.

#include <string>
#include <vector>

namespace rigbench::diagnosis {

/// The switchable effects of the simulator, as rig.toml [effects.*] names them.
const std::vector<std::string>& catalogueEffectNames();
/// The effects the blind suite makes outside the catalogue (none of the candidates is one of them):
/// valve_dead_band, force_sensor_drift, force_gain_ripple, gravity_torque.
const std::vector<std::string>& outOfCatalogueEffectNames();

/// Closed range of one parameter "<effect>.<key>"; for an array parameter (sensor_errors) every
/// element lies in it.
struct BlindParameterBounds {
  std::string effect;  ///< catalogue or out-of-catalogue effect name
  std::string key;     ///< rig.toml key (catalogue) or the blind suite's own key
  double lower = 0.0;
  double upper = 0.0;
};

class BlindBounds {
 public:
  /// The table kept in blindBounds.cpp (catalogue and out-of-catalogue effects).
  static BlindBounds builtIn();
  /// The built-in table with every catalogue bound the file gives replacing the built-in one;
  /// a catalogue effect the file lists loses the built-in parameters the file does not list
  /// (the engine cannot fit them, so the suite holds them: at the file's `held` value, else at
  /// rig.toml's). Accepted forms, under [effects.<name>] or [<name>], in a `fitted` or
  /// `parameters` sub-table or directly: `key = [lower, upper]` or a table with low/high,
  /// lower/upper, min/max or bounds = [lower, upper]; array elements "key[i]" give the key the
  /// union of their ranges. `held.<key> = value` (the engine's resources/effects-catalogue.toml).
  /// @throws std::invalid_argument naming the file for a parse error or an inverted range.
  static BlindBounds fromCatalogueFile(const std::string& path);
  /// fromCatalogueFile(path) when the file exists, else builtIn().
  static BlindBounds load(const std::string& path);

  /// nullptr when the parameter has no bounds (not drawn; held at the rig.toml value).
  const BlindParameterBounds* find(const std::string& effect, const std::string& key) const;
  /// The value the catalogue holds a parameter at (not fitted), if it says; element 0 of an array.
  const double* held(const std::string& effect, const std::string& key) const;
  /// @throws std::invalid_argument "blind bounds: no bounds for <effect>.<key> (<source>)".
  const BlindParameterBounds& at(const std::string& effect, const std::string& key) const;
  bool contains(const std::string& effect, const std::string& key, double value) const;
  const std::vector<BlindParameterBounds>& all() const { return bounds_; }
  /// "built-in table" or the catalogue file's path.
  const std::string& source() const { return source_; }

 private:
  std::vector<BlindParameterBounds> bounds_;
  std::vector<std::pair<std::string, double>> held_;  // "<effect>.<key>" -> value
  std::string source_;
};

/// Path of resources/effects-catalogue.toml of this source tree.
std::string defaultCatalogueFile();

}  // namespace rigbench::diagnosis
