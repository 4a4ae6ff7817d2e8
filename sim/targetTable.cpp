#include "sim/targetTable.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

#include "sim/actuatorExperiments.h"

namespace rigbench::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string number(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

// "targets.toml:12: " for a node with a source position.
std::string where(const std::string& path, const toml::node& node) {
  std::ostringstream out;
  out << path;
  if (node.source().begin.line > 0) out << ':' << node.source().begin.line;
  return out.str();
}

[[noreturn]] void fail(const std::string& at, const std::string& what) {
  throw std::runtime_error("target table " + at + ": " + what);
}

std::string text(const toml::table& t, const char* key, const std::string& at, bool required) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (required) fail(at, "key '" + std::string(key) + "' is missing");
    return {};
  }
  const auto* s = n->as_string();
  if (s == nullptr) fail(at, "key '" + std::string(key) + "' must be a string");
  return s->get();
}

TargetCheck readCheck(const toml::table& t, const std::string& at) {
  TargetCheck c;
  c.measure = text(t, "measure", at, true);
  c.low = -kInf;
  c.high = kInf;
  bool lowSet = false;
  bool highSet = false;
  for (const auto& [key, node] : t) {
    const std::string k(key.str());
    if (k == "measure") continue;
    const bool lower = k == "atLeast" || k == "above";
    const bool upper = k == "atMost" || k == "below";
    if (!lower && !upper) {
      fail(at, "check of '" + c.measure + "': unknown key '" + k +
                   "' (known: measure, atLeast, atMost, above, below)");
    }
    const std::optional<double> v = node.value<double>();
    if (!v || !node.is_number() || std::isnan(*v)) {
      fail(at, "check of '" + c.measure + "': '" + k + "' must be a number");
    }
    if ((lower && lowSet) || (upper && highSet)) {
      fail(at, "check of '" + c.measure + "': two " + (lower ? "lower" : "upper") + " bounds");
    }
    (lower ? c.low : c.high) = *v;
    (lower ? c.lowOpen : c.highOpen) = k == "above" || k == "below";
    (lower ? lowSet : highSet) = true;
  }
  if (!lowSet && !highSet) fail(at, "check of '" + c.measure + "' has no bound");
  if (c.low > c.high) {
    fail(at, "check of '" + c.measure + "': lower bound " + number(c.low) + " above upper bound " +
                 number(c.high));
  }
  return c;
}

}  // namespace

bool TargetCheck::holds(double x) const {
  if (std::isnan(x)) return false;
  const bool aboveLow = lowOpen ? x > low : x >= low;
  const bool belowHigh = highOpen ? x < high : x <= high;
  return aboveLow && belowHigh;
}

std::string TargetCheck::describe() const {
  const bool hasLow = low > -kInf;
  const bool hasHigh = high < kInf;
  if (hasLow && hasHigh) {
    if (low == high && !lowOpen && !highOpen) return measure + " = " + number(low);
    return measure + " in " + (lowOpen ? "(" : "[") + number(low) + ", " + number(high) +
           (highOpen ? ")" : "]");
  }
  if (hasLow) return measure + (lowOpen ? " > " : " >= ") + number(low);
  return measure + (highOpen ? " < " : " <= ") + number(high);
}

const TargetCheck* TargetSpec::valueCheck() const {
  for (const TargetCheck& c : checks) {
    if (c.measure == "value") return &c;
  }
  return nullptr;
}

TargetTable TargetTable::load(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream at;
    at << path << ':' << e.source().begin.line << ':' << e.source().begin.column;
    fail(at.str(), std::string(e.description()));
  }
  const toml::node* schema = root.get("schema");
  if (schema == nullptr || schema->value<std::int64_t>() != std::optional<std::int64_t>(1)) {
    fail(path, "key 'schema' must be 1 (the format this build reads)");
  }
  const toml::array* rows = root.get_as<toml::array>("target");
  if (rows == nullptr || rows->empty()) fail(path, "no [[target]] rows");
  TargetTable table;
  table.path_ = path;
  for (const toml::node& node : *rows) {
    const std::string at = where(path, node);
    const toml::table* row = node.as_table();
    if (row == nullptr) fail(at, "a [[target]] row must be a table");
    TargetSpec spec;
    spec.id = text(*row, "id", at, true);
    const std::string atId = at + " (" + spec.id + ")";
    for (const TargetSpec& other : table.targets_) {
      if (other.id == spec.id) fail(atId, "ID '" + spec.id + "' appears twice");
    }
    spec.what = text(*row, "what", atId, true);
    spec.thesis = text(*row, "thesis", atId, true);
    const std::string rule = text(*row, "rule", atId, false);
    if (!rule.empty() && rule != "all" && rule != "any") {
      fail(atId, "rule '" + rule + "' is not one of all, any");
    }
    spec.anyOf = rule == "any";
    for (const auto& [key, value] : *row) {
      const std::string k(key.str());
      if (k != "id" && k != "what" && k != "thesis" && k != "rule" && k != "checks") {
        fail(atId, "unknown key '" + k + "' (known: id, what, thesis, rule, checks)");
      }
      (void)value;
    }
    const toml::array* checks = row->get_as<toml::array>("checks");
    if (checks == nullptr || checks->empty()) fail(atId, "key 'checks' must list at least one");
    for (const toml::node& c : *checks) {
      const toml::table* ct = c.as_table();
      if (ct == nullptr) fail(atId, "every check must be a table { measure = ..., ... }");
      spec.checks.push_back(readCheck(*ct, atId));
    }
    table.targets_.push_back(std::move(spec));
  }
  return table;
}

const TargetTable& TargetTable::standard() {
  static const TargetTable table = load(defaultTargetsFile());
  return table;
}

const TargetSpec& TargetTable::at(const std::string& id) const {
  for (const TargetSpec& t : targets_) {
    if (t.id == id) return t;
  }
  throw std::out_of_range("target table " + path_ + ": no target '" + id + "'");
}

void TargetTable::judge(TargetResult* result) const {
  const TargetSpec& spec = at(result->id);
  result->what = spec.what;
  const TargetCheck* band = spec.valueCheck();
  result->low = band != nullptr ? band->low : -kInf;
  result->high = band != nullptr ? band->high : kInf;
  int held = 0;
  std::string failures;
  for (const TargetCheck& c : spec.checks) {
    bool found = c.measure == "value";
    double x = result->value;
    for (const TargetMeasure& m : result->measures) {
      if (m.name == c.measure) {
        found = true;
        x = m.value;
      }
    }
    if (found && c.holds(x)) {
      ++held;
      continue;
    }
    failures += (failures.empty() ? "" : ", ") + c.describe() +
                (found ? " (is " + number(x) + ")" : " (not measured)");
  }
  const int count = static_cast<int>(spec.checks.size());
  result->pass = spec.anyOf ? held > 0 : held == count;
  if (!result->pass) {
    result->note += (result->note.empty() ? "" : "; ") + std::string("fails: ") + failures;
  }
}

std::string defaultTargetsFile() { return std::string(RIGBENCH_RESOURCE_DIR) + "/targets.toml"; }

}  // namespace rigbench::sim
