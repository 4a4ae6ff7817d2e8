#include "db/runTypes.h"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/common/jsonNesting.h"

namespace rigbench::db {

std::string nowIso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto millis =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(text + n, sizeof text - n, ".%03dZ", static_cast<int>(millis));
  return text;
}

namespace {
template <typename E, std::size_t N>
E fromString(const char* what, const std::string& text, const char* const (&names)[N]) {
  for (std::size_t i = 0; i < N; ++i) {
    if (text == names[i]) return static_cast<E>(i);
  }
  std::string rule;
  for (std::size_t i = 0; i < N; ++i) rule += (i == 0 ? "" : ", ") + std::string(names[i]);
  throw std::invalid_argument(std::string(what) + " = '" + text + "': must be one of " + rule);
}

const char* const kKindNames[] = {"model", "calibration"};
const char* const kStatusNames[] = {"recording", "completed",   "aborted",
                                    "tripped",   "interrupted", "refused"};
const char* const kEventNames[] = {"contact",          "trip",   "mode_switch", "annotation",
                                   "parameter_change", "refusal"};
}  // namespace

const char* toString(ParameterSetKind kind) { return kKindNames[static_cast<int>(kind)]; }
ParameterSetKind parameterSetKindFromString(const std::string& text) {
  return fromString<ParameterSetKind>("parameter set kind", text, kKindNames);
}
const char* toString(RunStatus status) { return kStatusNames[static_cast<int>(status)]; }
RunStatus runStatusFromString(const std::string& text) {
  return fromString<RunStatus>("run status", text, kStatusNames);
}
const char* toString(EventKind kind) { return kEventNames[static_cast<int>(kind)]; }
EventKind eventKindFromString(const std::string& text) {
  return fromString<EventKind>("event kind", text, kEventNames);
}

std::string RunStatistics::toJson() const {
  nlohmann::json j = {{"jitter_p50_s", jitterP50S},   {"jitter_p99_s", jitterP99S},
                      {"jitter_p999_s", jitterP999S}, {"jitter_max_s", jitterMaxS},
                      {"overruns", overruns},         {"drops", drops},
                      {"stale_ticks", staleTicks}};
  return j.dump();
}

RunStatistics RunStatistics::fromJson(const std::string& json) {
  RunStatistics s;
  if (json.empty()) return s;
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  if (!j.is_object()) {
    throw std::invalid_argument("run statistics = '" + json + "': must be a JSON object");
  }
  s.jitterP50S = j.value("jitter_p50_s", s.jitterP50S);
  s.jitterP99S = j.value("jitter_p99_s", s.jitterP99S);
  s.jitterP999S = j.value("jitter_p999_s", s.jitterP999S);
  s.jitterMaxS = j.value("jitter_max_s", s.jitterMaxS);
  s.overruns = j.value("overruns", s.overruns);
  s.drops = j.value("drops", s.drops);
  s.staleTicks = j.value("stale_ticks", s.staleTicks);
  return s;
}

bool storedJsonIsParsable(const std::string& text) noexcept {
  return firstDeeperThan(text, kMaxStoredJsonDepth) == std::string_view::npos;
}

std::string runInfoToJson(const RunInfo& run) {
  // Text that is not JSON, or nests too deep to parse safely, is shown as the text it is.
  nlohmann::json config = storedJsonIsParsable(run.spec.configJson)
                              ? nlohmann::json::parse(run.spec.configJson, nullptr, false)
                              : nlohmann::json(nlohmann::json::value_t::discarded);
  if (config.is_discarded()) config = run.spec.configJson;
  const nlohmann::json j = {
      {"id", run.id},
      {"rig", run.rigName},
      {"controller", run.spec.controller},
      {"backend", run.spec.backend},
      {"software_version", run.spec.softwareVersion},
      {"source_revision", run.spec.sourceRevision},
      {"calibration_id",
       run.spec.calibrationId ? nlohmann::json(*run.spec.calibrationId) : nlohmann::json(nullptr)},
      {"started_at", run.spec.startedAt},
      {"ended_at", run.endedAt},
      {"status", toString(run.status)},
      {"trip_reason", run.tripReason},
      {"sample_rate_hz", run.spec.sampleRateHz},
      {"sample_count", run.sampleCount},
      {"notes", run.spec.notes},
      {"tags", run.spec.tags},
      {"statistics", nlohmann::json::parse(run.statistics.toJson())},
      {"config", config}};
  return j.dump();
}

bool RunStatistics::operator==(const RunStatistics& o) const {
  return jitterP50S == o.jitterP50S && jitterP99S == o.jitterP99S && jitterP999S == o.jitterP999S &&
         jitterMaxS == o.jitterMaxS && overruns == o.overruns && drops == o.drops &&
         staleTicks == o.staleTicks;
}

/// ISO 8601 date or date and time: YYYY-MM-DD, optionally followed by THH:MM[:SS[.fraction]]
/// and Z or +-HH:MM (a space may stand for the T). Checks ranges, not the calendar's month
/// lengths.
bool isIso8601(const std::string& s) {
  auto digits = [&](std::size_t at, std::size_t n, int lo, int hi) {
    if (at + n > s.size()) return false;
    int v = 0;
    for (std::size_t i = at; i < at + n; ++i) {
      if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
      v = 10 * v + (s[i] - '0');
    }
    return v >= lo && v <= hi;
  };
  if (!(digits(0, 4, 0, 9999) && s.size() >= 10 && s[4] == '-' && digits(5, 2, 1, 12) &&
        s[7] == '-' && digits(8, 2, 1, 31)))
    return false;
  if (s.size() == 10) return true;
  if (!(s[10] == 'T' || s[10] == ' ') || !digits(11, 2, 0, 23) || s.size() < 16 || s[13] != ':' ||
      !digits(14, 2, 0, 59))
    return false;
  std::size_t at = 16;
  if (at < s.size() && s[at] == ':') {
    if (!digits(at + 1, 2, 0, 60)) return false;
    at += 3;
    if (at < s.size() && s[at] == '.') {
      const std::size_t start = ++at;
      while (at < s.size() && std::isdigit(static_cast<unsigned char>(s[at]))) ++at;
      if (at == start) return false;
    }
  }
  if (at == s.size()) return true;
  if (s[at] == 'Z') return at + 1 == s.size();
  if (s[at] == '+' || s[at] == '-') {
    return s.size() == at + 6 && digits(at + 1, 2, 0, 23) && s[at + 3] == ':' &&
           digits(at + 4, 2, 0, 59);
  }
  return false;
}

}  // namespace rigbench::db
