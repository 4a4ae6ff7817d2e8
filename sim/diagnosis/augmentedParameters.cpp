#include "sim/diagnosis/augmentedParameters.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

namespace rigbench::diagnosis {

namespace {

toml::table& tableAt(toml::table& root, std::initializer_list<const char*> path,
                     const std::string& file) {
  toml::table* t = &root;
  for (const char* key : path) {
    toml::node* next = t->get(key);
    if (next == nullptr) {
      t->insert(key, toml::table{});
      next = t->get(key);
    }
    if (!next->is_table()) {
      throw std::invalid_argument(file + ": '" + key + "' is not a table");
    }
    t = next->as_table();
  }
  return *t;
}

}  // namespace

void writeAugmentedParameterFile(const NominalParameterFile& nominal,
                                 const std::vector<std::string>& effects,
                                 const std::map<std::string, double>& parameters,
                                 sim::ForceLoop runLoop, const std::vector<std::string>& header,
                                 const std::string& outPath) {
  const std::string& nominalPath = nominal.path;
  toml::table root;
  try {
    root = toml::parse(nominal.text, nominalPath);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << nominalPath << ":" << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(where.str());
  }
  for (const auto& effect : effects) {
    tableAt(root, {"effects", effect.c_str()}, nominalPath).insert_or_assign("enabled", true);
  }
  for (const auto& [name, value] : parameters) {
    const auto dot = name.find('.');
    if (dot == std::string::npos) {
      throw std::invalid_argument("augmented parameters: '" + name + "' is not <effect>.<key>");
    }
    const std::string group = name.substr(0, dot);
    const std::string key = name.substr(dot + 1);
    if (group == "nominal") {
      if (key == "inertia") {
        tableAt(root, {"joint"}, nominalPath).insert_or_assign("inertia", value);
      } else if (key == "valveGain") {
        tableAt(root, {"actuator", "valve"}, nominalPath).insert_or_assign("gain", value);
      } else if (key == "forceLoopGain") {
        tableAt(root, {"actuator", "controller"}, nominalPath)
            .insert_or_assign(runLoop == sim::ForceLoop::LeadLag ? "leadLagGain" : "kf", value);
      } else if (key == "dampingScale") {
        toml::table& damping = tableAt(root, {"actuator", "damping"}, nominalPath);
        toml::array* amplitudes = damping["amplitudes"].as_array();
        if (amplitudes == nullptr) {
          throw std::invalid_argument(nominalPath +
                                      ": key 'actuator.damping.amplitudes' is missing");
        }
        toml::array scaled;
        for (const auto& a : *amplitudes) scaled.push_back(a.value<double>().value_or(0.0) * value);
        damping.insert_or_assign("amplitudes", std::move(scaled));
      } else {
        throw std::invalid_argument("augmented parameters: unknown nominal parameter '" + key +
                                    "'");
      }
      continue;
    }
    toml::table& section = tableAt(root, {"effects", group.c_str()}, nominalPath);
    const auto bracket = key.find('[');
    if (bracket == std::string::npos) {
      section.insert_or_assign(key, value);
      continue;
    }
    const std::string base = key.substr(0, bracket);
    const std::size_t index = std::stoul(key.substr(bracket + 1));
    toml::array* array = section[base].as_array();
    if (array == nullptr) {
      section.insert_or_assign(base, toml::array{0.0, 0.0});
      array = section[base].as_array();
    }
    toml::array updated;
    for (std::size_t k = 0; k < std::max(array->size(), index + 1); ++k) {
      const double old = k < array->size() ? (*array)[k].value<double>().value_or(0.0) : 0.0;
      updated.push_back(k == index ? value : old);
    }
    section.insert_or_assign(base, std::move(updated));
  }
  std::ofstream out(outPath);
  if (!out) throw std::runtime_error("cannot write " + outPath);
  for (const auto& line : header) out << "# " << line << "\n";
  out << root << "\n";
  if (!out) throw std::runtime_error("cannot write " + outPath);
}

}  // namespace rigbench::diagnosis
