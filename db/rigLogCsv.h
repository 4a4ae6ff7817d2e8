#pragma once
/// @file rigLogCsv.h
/// Reading and writing rig-log CSV version 1 (../shared/formats/rig-log-csv.md), independent of
/// the database: a file becomes a RigLog value and a RigLog value becomes a file.

#include <cstddef>
#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/progress.h"

namespace rigbench::db {

/// The "format" metadata value of version 1.
inline constexpr const char* kRigLogFormat = "rig-log-csv/1";

/// Columns every rig-log file must have.
const std::vector<std::string>& rigLogRequiredColumns();
/// SI unit of a column the format defines ("s", "N", "m", "rad", ...); empty for other columns.
std::string rigLogColumnUnit(const std::string& column);

/// How far the time stamps are from the nominal rate (not an error, reported on import).
struct RigLogTiming {
  std::size_t intervals = 0;        ///< number of intervals between consecutive rows
  std::size_t offNominal = 0;       ///< intervals more than 1 % away from 1 / sample_rate_hz
  double worstRelativeError = 0.0;  ///< max |dt - dt_nominal| / dt_nominal over all intervals
  std::size_t worstLine = 0;        ///< line of the row that ends the worst interval (0: none)
};

/// The content of one rig-log file.
struct RigLog {
  /// Metadata by key. A value that started with '{', '[', a digit or a sign and parses as JSON is
  /// that JSON value; any other value is a JSON string. Includes "format" and "sample_rate_hz".
  std::map<std::string, nlohmann::json> metadata;
  std::vector<std::string> columnNames;      ///< in file order
  std::vector<std::vector<double>> columns;  ///< columns[c][row]; NaN for an empty field
  RigLogTiming timing;                       ///< filled by parseRigLog()
  /// What the reader accepted but a person should know, one sentence each, starting with the
  /// line ("line 7: ..."): a last line without its line end (its last field may be cut).
  std::vector<std::string> warnings;

  std::size_t rowCount() const { return columns.empty() ? 0 : columns[0].size(); }
  /// The values of a column, or nullptr when there is none of that name.
  const std::vector<double>* column(const std::string& name) const;
  /// metadata["sample_rate_hz"] as a number. @throws std::invalid_argument when absent or not > 0.
  double sampleRateHz() const;
};

/// The rule a refused file broke.
enum class RigLogRule {
  EmptyFile,              ///< no line at all
  MissingFormatLine,      ///< the first line is not "# format: ..."
  UnsupportedFormat,      ///< format is not rig-log-csv/1
  BadMetadata,            ///< a "#" line that is not "# key: value", a duplicate key, bad JSON
  MissingSampleRate,      ///< sample_rate_hz absent or not a number > 0
  MissingHeader,          ///< no header line after the metadata
  BadHeader,              ///< an empty or duplicate column name
  MissingRequiredColumn,  ///< a required column is absent from the header
  WrongFieldCount,        ///< a row with more or fewer fields than the header
  TruncatedLastLine,      ///< the last line has too few fields and no line end
  NonNumericField,        ///< a field that is not a finite decimal number (nor empty)
  EmptyTime,              ///< a row without time
  TimeNotIncreasing,      ///< t not strictly greater than in the row before
  InvalidUtf8,            ///< bytes that are not UTF-8 (the column is the byte of the line)
  TooLarge,               ///< a metadata value longer or more deeply nested than the limits
};

/// Limits on what one metadata value may hold, so that no file can exhaust the reader's stack
/// or memory (a JSON value nested 80,000 levels deep, a line of gigabytes).
inline constexpr std::size_t kRigLogMaxMetadataBytes = std::size_t{64} * 1024;  ///< bytes of one value
inline constexpr int kRigLogMaxJsonDepth = 32;  ///< nesting of '{' and '[' in one value
/// Short text of a rule, e.g. "time not strictly increasing".
const char* toString(RigLogRule rule);

/// A refused rig-log file: what() reads "<source>:<line>: column <n> (<name>): <rule>: <detail>"
/// (the column part only when the problem is in one column).
class RigLogError : public std::runtime_error {
 public:
  RigLogError(const std::string& source, std::size_t line, std::size_t column,
              std::string columnName, RigLogRule rule, const std::string& detail);
  std::size_t line() const { return line_; }      ///< 1-based line of the file
  std::size_t column() const { return column_; }  ///< 1-based field number, 0 if none
  const std::string& columnName() const { return columnName_; }
  RigLogRule rule() const { return rule_; }

 private:
  std::size_t line_;
  std::size_t column_;
  std::string columnName_;
  RigLogRule rule_;
};

/// Parses a rig-log CSV v1 text. Blank lines are ignored; "\r\n" line ends are accepted; fields
/// may carry surrounding spaces; a leading '+' is allowed.
/// @param sourceName used in error messages (the file name).
/// @throws RigLogError naming line, column and rule for any file that breaks the format.
RigLog parseRigLog(std::istream& in, const std::string& sourceName = "<input>");
/// parseRigLog of a text in memory (the same rules and errors).
RigLog parseRigLogText(std::string_view text, const std::string& sourceName = "<input>");
/// Reads and parses a file. @throws std::runtime_error when it cannot be opened; RigLogError.
RigLog readRigLogFile(const std::string& path);

/// Writes a RigLog as rig-log CSV v1: "format" first (always kRigLogFormat), then
/// sample_rate_hz, then the other metadata in key order; strings raw (line ends replaced by
/// spaces), other values as compact JSON; numbers in shortest round-trip form; NaN and
/// infinities as empty fields.
/// @throws std::invalid_argument when the columns differ in length or a column name is empty,
///   repeated or holds ',' or a line end, or a string value would read back as JSON.
/// `progress` (may be empty) sees the fraction of rows written; returning false stops the write
/// with Cancelled.
void writeRigLog(const RigLog& log, std::ostream& out, const Progress& progress = {});
/// Writes to a file. @throws std::runtime_error when the file cannot be written; Cancelled.
void writeRigLogFile(const RigLog& log, const std::string& path, const Progress& progress = {});

}  // namespace rigbench::db
