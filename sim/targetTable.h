#pragma once
/// @file targetTable.h
/// The reproduction targets as data: one checked-in table (resources/targets.toml) holds, for
/// every target ID of targets.md (A1-A18, J1-J11), what it measures, the thesis's value and the
/// checks of its band. The experiments (actuatorExperiments.h, jointExperiments.h) only measure;
/// whether a target passes is derived from the table's bands alone (judge), so the code that
/// measures cannot also decide that it passed.
///
/// A target's checks each bound one named measure: "value" (TargetResult::value, the number shown
/// in the report) or one of TargetResult::measures. Each check gives its bounds as any of
/// atLeast / atMost (closed) and above / below (open); rule "all" (default) passes when every
/// check holds, "any" when at least one does. A measure the experiment did not report fails its
/// check. None of this is real-time code; loading throws on a malformed table.

#include <cstddef>
#include <string>
#include <vector>

namespace rigbench::sim {

struct TargetResult;

/// One bound measure of a target.
struct TargetCheck {
  std::string measure;    ///< "value" or the name of one of TargetResult::measures
  double low = 0.0;       ///< lower bound (-infinity when none)
  double high = 0.0;      ///< upper bound (+infinity when none)
  bool lowOpen = false;   ///< true: measure > low; false: measure >= low
  bool highOpen = false;  ///< true: measure < high; false: measure <= high

  bool holds(double x) const;
  /// e.g. "overshoot < 0.5", "value in [810, 990]".
  std::string describe() const;
};

/// One row of the table.
struct TargetSpec {
  std::string id;      ///< e.g. "A4"
  std::string what;    ///< what `value` is, with its unit
  std::string thesis;  ///< what the thesis reports, in its words
  bool anyOf = false;  ///< rule "any" instead of "all"
  std::vector<TargetCheck> checks;
  /// The check on "value" (first one), or nullptr: the report's band.
  const TargetCheck* valueCheck() const;
};

class TargetTable {
 public:
  /// Reads a table file.
  /// @throws std::runtime_error naming the file, the line and the key of the first fault.
  static TargetTable load(const std::string& path);
  /// The checked-in table, resources/targets.toml, read once (thread-safe).
  /// @throws std::runtime_error as load().
  static const TargetTable& standard();

  const std::vector<TargetSpec>& targets() const { return targets_; }
  /// The row of `id`. @throws std::out_of_range naming the ID and the file.
  const TargetSpec& at(const std::string& id) const;

  /// Fills `result`'s what, low and high from its row and sets pass from the row's checks on
  /// result->value and result->measures; a failed check is appended to the note ("fails: ...").
  /// @throws std::out_of_range when result->id has no row.
  void judge(TargetResult* result) const;

 private:
  std::string path_;
  std::vector<TargetSpec> targets_;
};

/// Path of the checked-in table (resources/targets.toml of the source tree).
std::string defaultTargetsFile();

}  // namespace rigbench::sim
