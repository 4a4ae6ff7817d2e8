#pragma once
/// @file parameterFile.h
/// Reading the rig's parameter file (resources/rig.toml, TOML). Setup code only: everything here
/// allocates and may throw; nothing is real-time safe.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/kinematics/jointGeometry.h"
#include "core/trajectory/feasibility.h"

namespace rigbench {

/// A parsed parameter file. Keys are dotted paths into the TOML tables ("geometry.k1").
/// Cheap to copy (the parsed document is shared, immutable).
class ParameterFile {
 public:
  /// Parses a TOML file (checkParameterFilePath() first).
  /// @throws std::invalid_argument "<path>: cannot open the parameter file", as
  ///   checkParameterFilePath(), or for a syntax error "<path>:<line>:<column>: <what is wrong>".
  static ParameterFile load(const std::string& path);
  /// Parses TOML text; `sourceName` stands for the path in messages.
  /// @throws std::invalid_argument as load().
  static ParameterFile parse(const std::string& text, const std::string& sourceName);

  /// Whether the key exists (any type).
  bool has(const std::string& dottedKey) const;

  /// A number (TOML float or integer).
  /// @throws std::invalid_argument "<path>: key 'geometry.k1' is missing" or
  ///   "<path>:<line>: key 'geometry.k1' must be a number, found string".
  double number(const std::string& dottedKey) const;
  /// A number, or `fallback` when the key is absent (still throws when present but ill-typed).
  double number(const std::string& dottedKey, double fallback) const;
  /// An array of numbers. @throws std::invalid_argument as number(), naming the element index.
  std::vector<double> numbers(const std::string& dottedKey) const;
  /// A string. @throws std::invalid_argument as number().
  std::string text(const std::string& dottedKey) const;
  /// A string, or `fallback` when absent.
  std::string text(const std::string& dottedKey, const std::string& fallback) const;

  /// The path (or source name) the file was read from.
  const std::string& path() const { return path_; }

 private:
  struct Document;
  ParameterFile(std::string path, std::shared_ptr<const Document> document);

  std::string path_;
  std::shared_ptr<const Document> document_;
};

/// The `schema` a rig parameter file must declare.
inline constexpr const char* kRigFileSchema = "rigbench-rig/1";
/// Largest parameter file read (bytes): the shipped rig.toml is about 12 kB.
inline constexpr std::uintmax_t kMaxParameterFileBytes = 1u << 20;

/// Checks that `path` names a readable regular file of at most kMaxParameterFileBytes, before
/// anything reads it (a directory, a device such as /dev/zero or a pipe is refused by name).
/// @throws std::invalid_argument "<path>: is a directory, not a parameter file",
///   "<path>: is not a regular file (a device, pipe or socket), not a parameter file",
///   "<path>: cannot open the parameter file" (absent) or "<path>: is N bytes, larger than the
///   1048576 bytes a parameter file may have".
void checkParameterFilePath(const std::string& path);

/// Reads the whole parameter file at `path` (checkParameterFilePath() first).
/// @throws std::invalid_argument as checkParameterFilePath(), or "<path>: cannot open the
///   parameter file".
std::string readParameterFileText(const std::string& path);

/// Checks that the file declares `schema = "rigbench-rig/1"` (kRigFileSchema).
/// @throws std::invalid_argument "<path>: key 'schema' is missing (a rig parameter file starts
///   with schema = "rigbench-rig/1")", or names the value found and the one expected.
void checkRigFileSchema(const ParameterFile& file);

/// The joint geometry from [geometry] (k1, k2, r, rho10, rho20, psi; m and rad).
/// @throws std::invalid_argument naming the file and key when missing, ill-typed or invalid
///   (JointGeometry::isValid()).
JointGeometry loadGeometry(const ParameterFile& file);
/// loadGeometry() of the file at `path`.
JointGeometry loadGeometry(const std::string& path);

/// Actuator limits from [actuator_limits]: stroke (m) centred on the LVDT zero (the LVDT null is
/// mid-travel) so lengths run rho_i0 -+ stroke / 2 (rho_i0 from [geometry]); max_velocity (m/s),
/// max_push_force and max_pull_force (N).
/// @throws std::invalid_argument naming the file and key when missing, ill-typed or invalid.
ActuatorLimits loadActuatorLimits(const ParameterFile& file);

/// The parameter file to use: $RIGBENCH_PARAMETERS if set and non-empty, else
/// $RIGBENCH_RESOURCE_DIR/rig.toml if that variable is set, else the source tree's
/// resources/rig.toml (compiled in).
std::string defaultParameterFilePath();

}  // namespace rigbench
