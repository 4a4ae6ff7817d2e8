#include "app/cli/reproduceFit.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

#include <toml++/toml.h>

#include "app/cli/textFormat.h"
#include "sim/actuatorConfig.h"
#include "sim/diagnosis/boundedSimplex.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"

namespace rigbench::cli {

namespace {

using JointTarget = sim::JointExperiment (*)(const sim::JointSimulatorConfig&);

const std::map<std::string, JointTarget>& jointTargets() {
  static const std::map<std::string, JointTarget> targets = {
      {"J1", sim::targetJ1}, {"J2", sim::targetJ2},   {"J3", sim::targetJ3},  {"J4", sim::targetJ4},
      {"J5", sim::targetJ5}, {"J6", sim::targetJ6},   {"J7", sim::targetJ7},  {"J8", sim::targetJ8},
      {"J9", sim::targetJ9}, {"J10", sim::targetJ10}, {"J11", sim::targetJ11}};
  return targets;
}

bool isActuatorTarget(const std::string& id) {
  if (id.size() < 2 || id[0] != 'A') return false;
  try {
    const int n = std::stoi(id.substr(1));
    return n >= 1 && n <= 18 && id == "A" + std::to_string(n);
  } catch (const std::exception&) {
    return false;
  }
}

// Width used to normalise distances: a band whose upper edge is a large sentinel (J3, J6, J7,
// J8: "> 0", "> 30 %", ">= 2") is one-sided, measured in units of its lower edge (or 1).
double bandWidth(const sim::TargetResult& r) {
  if (r.high <= r.low) return std::max(std::abs(r.low), 1.0);  // a point band (A6, A9: 0)
  const double lowScale = std::max(std::abs(r.low), 1.0);
  if (r.high - r.low > 10.0 * lowScale) return lowScale;
  return std::max(r.high - r.low, 1e-12);
}

bool oneSided(const sim::TargetResult& r) {
  return r.high - r.low > 10.0 * std::max(std::abs(r.low), 1.0);
}

toml::table parseFile(const std::string& file) {
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument("rig file " + file + ": " + std::string(e.description()) +
                                " at line " + std::to_string(e.source().begin.line));
  }
}

void setNumber(toml::table& root, const std::string& key, double value) {
  toml::node_view<toml::node> node = root.at_path(key);
  if (auto* d = node.as_floating_point()) {
    *d = value;
  } else if (auto* i = node.as_integer()) {
    *i = static_cast<std::int64_t>(std::lround(value));
  } else {
    throw std::invalid_argument("--fit: key " + key +
                                " is not a number in the parameter file (add it there first)");
  }
}

double getNumber(const toml::table& root, const std::string& key) {
  const auto value = root.at_path(key).value<double>();
  if (!value) {
    throw std::invalid_argument("--fit: key " + key +
                                " is not a number in the parameter file (add it there first)");
  }
  return *value;
}

void writeFile(const toml::table& root, const std::string& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file);
  out << root << "\n";
}

}  // namespace

FitParameter parseFitParameter(const std::string& text) {
  const auto eq = text.find('=');
  const auto colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos || eq == 0) {
    throw std::invalid_argument("--fit " + text + ": expected key=low:high");
  }
  FitParameter p;
  p.key = text.substr(0, eq);
  try {
    p.low = std::stod(text.substr(eq + 1, colon - eq - 1));
    p.high = std::stod(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("--fit " + text + ": low and high must be numbers");
  }
  if (!std::isfinite(p.low) || !std::isfinite(p.high) || !(p.low < p.high)) {
    throw std::invalid_argument("--fit " + text + ": needs finite low < high");
  }
  return p;
}

double bandDistance(const sim::TargetResult& r) {
  if (!std::isfinite(r.value)) return 1.0;
  const double outside = std::max({0.0, r.low - r.value, r.value - r.high});
  if (outside > 0.0) return outside / bandWidth(r);
  // Inside the band but failing a second condition (J8's rise, J10's overshoot, J2's equality).
  return r.pass ? 0.0 : 0.5;
}

std::vector<sim::TargetResult> runTargets(const std::string& file,
                                          const std::vector<std::string>& targets) {
  bool needActuator = false;
  bool needJoint = false;
  for (const auto& id : targets) {
    if (isActuatorTarget(id)) {
      needActuator = true;
    } else if (jointTargets().count(id) != 0) {
      needJoint = true;
    } else {
      throw std::invalid_argument("--fit-targets: unknown target " + id + " (A1-A18, J1-J11)");
    }
  }
  std::map<std::string, sim::TargetResult> byId;
  if (needActuator) {
    for (auto& r : sim::runActuatorTargets(sim::loadActuatorConfig(file))) byId[r.id] = r;
  }
  if (needJoint) {
    const sim::JointSimulatorConfig joint = sim::loadJointSimulatorConfig(file);
    for (const auto& id : targets) {
      const auto it = jointTargets().find(id);
      if (it != jointTargets().end() && byId.count(id) == 0) byId[id] = it->second(joint).target;
    }
  }
  std::vector<sim::TargetResult> out;
  out.reserve(targets.size());
  for (const auto& id : targets) out.push_back(byId.at(id));
  return out;
}

TargetFitResult fitToTargets(const std::string& baseFile,
                             const std::vector<FitParameter>& parameters,
                             const std::vector<std::string>& targets, int budget,
                             const std::string& fittedFile, bool retrim) {
  if (parameters.empty()) throw std::invalid_argument("--fit-targets needs at least one --fit");
  if (targets.empty()) throw std::invalid_argument("--fit-targets: no target given");
  if (budget < 2) throw std::invalid_argument("--fit-budget must be >= 2");
  for (const auto& id : targets) {
    if (!isActuatorTarget(id) && jointTargets().count(id) == 0) {
      throw std::invalid_argument("--fit-targets: unknown target " + id + " (A1-A18, J1-J11)");
    }
  }
  toml::table root = parseFile(baseFile);
  std::vector<double> start;
  for (const auto& p : parameters) {
    const double v = std::clamp(getNumber(root, p.key), p.low, p.high);
    start.push_back((v - p.low) / (p.high - p.low));
  }
  const auto toValues = [&parameters](const std::vector<double>& u) {
    std::vector<double> v;
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      v.push_back(parameters[i].low + u[i] * (parameters[i].high - parameters[i].low));
    }
    return v;
  };
  const std::string scratch = fittedFile + ".evaluating.toml";
  // The rest trim of the file as it stands (written to `file` first: the loader validates it).
  const auto applyTrim = [&root, retrim](const std::string& file) {
    if (!retrim) return;
    writeFile(root, file);
    const double trim = sim::restCurrentOffset(sim::loadActuatorConfig(file));
    setNumber(root, "actuator.controller.currentOffset", std::round(trim * 1e5) / 1e5);
  };
  int evaluation = 0;
  const auto cost = [&](const std::vector<double>& u) {
    const std::vector<double> values = toValues(u);
    for (std::size_t i = 0; i < parameters.size(); ++i)
      setNumber(root, parameters[i].key, values[i]);
    double sum = 0.0;
    std::string line;
    try {
      applyTrim(scratch);
      writeFile(root, scratch);
      if (retrim)
        line += " trim=" + formatNumber(getNumber(root, "actuator.controller.currentOffset"), 5);
      for (const auto& r : runTargets(scratch, targets)) {
        const double d = bandDistance(r);
        double centre = 0.0;
        if (!oneSided(r) && std::isfinite(r.value)) {
          centre = (r.value - 0.5 * (r.low + r.high)) / bandWidth(r);
        }
        sum += d * d + 1e-3 * centre * centre;
        line += " " + r.id + "=" + formatNumber(r.value, 4) + (r.pass ? "" : "*");
      }
    } catch (const std::invalid_argument& e) {
      sum = 1e6;  // an invalid parameter combination: the worst cost, the search moves on
      line = std::string(" invalid: ") + e.what();
    }
    ++evaluation;
    std::cerr << "fit " << evaluation << ":";
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      std::cerr << " " << parameters[i].key << "=" << formatNumber(values[i], 5);
    }
    std::cerr << " cost " << formatNumber(sum, 4) << " |" << line << std::endl;
    return sum;
  };
  diagnosis::SimplexOptions options;
  options.maxEvaluations = budget;
  options.gridPoints = std::min(7, std::max(3, budget / 2));
  const diagnosis::SimplexResult best = diagnosis::minimiseInUnitBox(cost, start, options);
  TargetFitResult result;
  result.values = toValues(best.x);
  result.cost = best.cost;
  result.evaluations = best.evaluations;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    setNumber(root, parameters[i].key, result.values[i]);
  }
  applyTrim(fittedFile);
  writeFile(root, fittedFile);
  std::remove(scratch.c_str());
  return result;
}

}  // namespace rigbench::cli
