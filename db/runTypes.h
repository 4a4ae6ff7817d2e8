#pragma once
/// @file runTypes.h
/// Value types stored in and read from the run database: rigs, parameter sets, runs, channels,
/// events, statistics and search filters. All are plain values (copyable, comparable where useful).
/// Times of day are ISO 8601 text in UTC ("2026-12-13T21:40:00.000Z", see nowIso8601()); times
/// within a run are seconds since its start.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rigbench::db {

using RigId = std::int64_t;
using ParameterSetId = std::int64_t;
using RunId = std::int64_t;

/// Deepest nesting of '{' and '[' in JSON stored with a run (RunSpec::configJson,
/// Event::payloadJson): deeper text is refused when written (RunDatabase::createRun, addEvent),
/// and deeper text found in a database file written by something else is read as plain text,
/// never parsed (storedJsonIsParsable()): a parse, a dump or the MAT export recurses per level,
/// and 20,000 levels crashed `export --format mat`. An experiment nests at most 16 levels
/// (hw::kMaxExperimentJsonDepth), an imported rig log 33 (its metadata values, 32 each, in one
/// object).
inline constexpr int kMaxStoredJsonDepth = 64;
/// Whether stored JSON text may be parsed: it nests at most kMaxStoredJsonDepth levels (valid
/// JSON or not: the parser decides that).
bool storedJsonIsParsable(const std::string& text) noexcept;

/// The current UTC time as ISO 8601 with milliseconds, e.g. "2026-12-13T21:40:00.123Z". Strings
/// in this form sort in time order, which the date filters of RunFilter rely on.
std::string nowIso8601();
/// Whether `s` is an ISO 8601 date or date and time: YYYY-MM-DD, optionally followed by
/// THH:MM[:SS[.fraction]] and Z or +-HH:MM (a space may stand for the T). Checks ranges, not
/// the calendar's month lengths.
bool isIso8601(const std::string& s);

/// A physical rig.
struct Rig {
  RigId id = 0;
  std::string name;         ///< unique, free text, e.g. "joint prototype, actuators S/N 11 and 12"
  std::string description;  ///< free text
};

/// What a parameter set describes.
enum class ParameterSetKind { Model, Calibration };
/// "model" or "calibration".
const char* toString(ParameterSetKind kind);
/// Inverse of toString(ParameterSetKind). @throws std::invalid_argument for any other text.
ParameterSetKind parameterSetKindFromString(const std::string& text);

/// A set of model parameters or a kinematic calibration of one rig, with where it came from.
struct ParameterSet {
  ParameterSetId id = 0;
  RigId rigId = 0;
  ParameterSetKind kind = ParameterSetKind::Model;
  std::string name;        ///< e.g. "thesis table 3.1" or "calibration 2026-12-01"
  std::string content;     ///< the parameters, as JSON or TOML text (stored verbatim)
  std::string provenance;  ///< how they were obtained (file, identification run, author)
  std::string createdAt;   ///< ISO 8601; nowIso8601() when left empty on insert
};

/// How a run ended.
/// Refused: the start was refused before anything moved (the design check, the start position,
/// a latched trip, the rig's link handshake); the run holds no samples and a Refusal event with
/// the reason the operator was given.
enum class RunStatus { Recording, Completed, Aborted, Tripped, Interrupted, Refused };
/// "recording", "completed", "aborted", "tripped", "interrupted", "refused".
const char* toString(RunStatus status);
/// Inverse of toString(RunStatus). @throws std::invalid_argument for any other text.
RunStatus runStatusFromString(const std::string& text);

/// Timing and loss figures of a run (from the real-time loop and the recorder).
struct RunStatistics {
  double jitterP50S = 0.0;     ///< median period jitter, s
  double jitterP99S = 0.0;     ///< 99th percentile period jitter, s
  double jitterP999S = 0.0;    ///< 99.9th percentile period jitter, s
  double jitterMaxS = 0.0;     ///< largest period jitter, s
  std::uint64_t overruns = 0;  ///< control periods that missed their deadline
  std::uint64_t drops = 0;     ///< frames lost (telemetry ring full, or recorder ring full)
  /// Ticks without a fresh sensor frame: recorded with their time and NaN in every other channel.
  std::uint64_t staleTicks = 0;

  /// As a JSON object text with keys jitter_p50_s, jitter_p99_s, jitter_p999_s, jitter_max_s,
  /// overruns, drops, stale_ticks.
  std::string toJson() const;
  /// Inverse of toJson(); missing keys keep their defaults; empty text gives the defaults.
  /// @throws std::invalid_argument when the text is not a JSON object.
  static RunStatistics fromJson(const std::string& json);
  bool operator==(const RunStatistics& o) const;
};

/// What is known about a run when it starts.
struct RunSpec {
  std::optional<RigId> rigId;  ///< the rig, if known
  std::optional<ParameterSetId> modelParametersId;
  std::optional<ParameterSetId> calibrationId;
  std::string controller;         ///< "pd", "pid", "hinf", "force", "open_loop", ...
  /// The full experiment configuration, a JSON value nested at most kMaxStoredJsonDepth levels.
  std::string configJson = "{}";
  std::string backend;            ///< "sim", "hardware", "import", ...
  std::string softwareVersion;    ///< version of the program that made the run
  /// Source revision of that program (`git describe` at configure time, "unknown" outside a git
  /// checkout; empty for runs recorded before schema version 5).
  std::string sourceRevision;
  std::string startedAt;      ///< ISO 8601; nowIso8601() when empty
  double sampleRateHz = 0.0;  ///< nominal rate of the frames, Hz (> 0)
  std::string notes;
  std::vector<std::string> tags;
};

/// How a run ended, written by RunDatabase::finishRun().
struct RunOutcome {
  RunStatus status = RunStatus::Completed;  ///< anything but Recording
  std::string tripReason;                   ///< why a trip or abort happened (empty otherwise)
  RunStatistics statistics;
  std::string endedAt;  ///< ISO 8601; nowIso8601() when empty
};

/// One stored run.
struct RunInfo {
  RunId id = 0;
  RunSpec spec;
  std::string rigName;  ///< name of spec.rigId, empty without a rig
  RunStatus status = RunStatus::Recording;
  std::string tripReason;
  RunStatistics statistics;
  std::string endedAt;            ///< empty while recording or when interrupted
  std::uint64_t sampleCount = 0;  ///< samples of the time channel stored so far
};

/// One channel of a run. Channel 0 of every run is the time "t", in s.
struct ChannelSpec {
  std::string name;   ///< unique within the run, non-empty
  std::string unit;   ///< SI unit text, e.g. "m", "N", "rad/s" (may be empty)
  double rateHz = 0;  ///< sampling rate, Hz; 0 means "the run's rate"
  bool operator==(const ChannelSpec& o) const {
    return name == o.name && unit == o.unit && rateHz == o.rateHz;
  }
};

/// Kinds of events in a run.
/// Refusal: why a start was refused, in the words the operator saw (run status Refused).
enum class EventKind { Contact, Trip, ModeSwitch, Annotation, ParameterChange, Refusal };
/// "contact", "trip", "mode_switch", "annotation", "parameter_change", "refusal".
const char* toString(EventKind kind);
/// Inverse of toString(EventKind). @throws std::invalid_argument for any other text.
EventKind eventKindFromString(const std::string& text);

/// Something that happened at a time within a run.
struct Event {
  std::int64_t id = 0;  ///< set by the database
  double timeS = 0.0;   ///< s since the start of the run
  EventKind kind = EventKind::Annotation;
  std::string text;
  std::string payloadJson;  ///< JSON value (at most kMaxStoredJsonDepth levels), or empty for none
};

/// Filters for RunDatabase::findRuns(); every set field must match (AND). Text is always bound as
/// a parameter, never pasted into SQL.
struct RunFilter {
  std::optional<std::string> startedFrom;  ///< started_at >= this (ISO 8601 text comparison)
  std::optional<std::string> startedTo;    ///< started_at < this
  std::optional<RigId> rigId;
  std::optional<std::string> rigName;     ///< exact rig name
  std::optional<std::string> controller;  ///< exact controller name
  std::optional<RunStatus> status;
  std::vector<std::string> tags;            ///< the run carries every one of these tags
  std::optional<std::string> notesContain;  ///< substring of the notes, literal (no wildcards)
  std::size_t limit = 0;                    ///< at most this many runs (0: all), newest first
};

/// A run as one JSON object (for `show --json` and scripts): id, rig, controller, backend,
/// software_version, started_at, ended_at, status, trip_reason, sample_rate_hz, sample_count,
/// notes, tags, statistics (object), config (the configuration as JSON, or its text if invalid).
std::string runInfoToJson(const RunInfo& run);

/// Min/max overview of one channel: bucket i covers [bucketStartS[i], bucketStartS[i] + widthS).
/// Empty buckets (and buckets with only unrecorded samples) hold NaN in min and max.
struct DecimatedChannel {
  double widthS = 0.0;
  std::vector<double> bucketStartS;
  std::vector<double> min;
  std::vector<double> max;
  std::vector<std::uint64_t> count;  ///< samples (recorded or not) whose time falls in the bucket
};

}  // namespace rigbench::db
