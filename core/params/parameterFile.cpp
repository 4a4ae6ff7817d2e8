#include "core/params/parameterFile.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <toml++/toml.h>

namespace rigbench {

struct ParameterFile::Document {
  toml::table table;
};

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

std::string typeName(toml::node_type type) {
  std::ostringstream out;
  out << type;
  return out.str();
}

// "<path>:<line>" of a node, or just the path when the node has no source position.
std::string where(const std::string& path, const toml::node& node) {
  std::ostringstream out;
  out << path;
  if (node.source().begin.line > 0) out << ':' << node.source().begin.line;
  return out.str();
}

const toml::node& require(const std::string& path, const toml::table& table,
                          const std::string& key) {
  const toml::node* node = table.at_path(key).node();
  if (node == nullptr) fail(path + ": key '" + key + "' is missing");
  return *node;
}

double asNumber(const std::string& path, const toml::node& node, const std::string& key) {
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = node.as_floating_point()) return f->get();
  fail(where(path, node) + ": key '" + key + "' must be a number, found " + typeName(node.type()));
}

}  // namespace

ParameterFile::ParameterFile(std::string path, std::shared_ptr<const Document> document)
    : path_(std::move(path)), document_(std::move(document)) {}

void checkParameterFilePath(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) fail(path + ": cannot open the parameter file");
  if (ec) fail(path + ": cannot open the parameter file (" + ec.message() + ")");
  if (status.type() == fs::file_type::directory) {
    fail(path + ": is a directory, not a parameter file");
  }
  if (status.type() != fs::file_type::regular) {
    fail(path + ": is not a regular file (a device, pipe or socket), not a parameter file");
  }
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) fail(path + ": cannot open the parameter file (" + ec.message() + ")");
  if (bytes > kMaxParameterFileBytes) {
    fail(path + ": is " + std::to_string(bytes) + " bytes, larger than the " +
         std::to_string(kMaxParameterFileBytes) + " bytes a parameter file may have");
  }
}

std::string readParameterFileText(const std::string& path) {
  checkParameterFilePath(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path + ": cannot open the parameter file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void checkRigFileSchema(const ParameterFile& file) {
  if (!file.has("schema")) {
    fail(file.path() + ": key 'schema' is missing (a rig parameter file starts with schema = \"" +
         kRigFileSchema + "\")");
  }
  const std::string schema = file.text("schema");
  if (schema != kRigFileSchema) {
    fail(file.path() + ": key 'schema' = \"" + schema + "\": must be \"" + kRigFileSchema +
         "\" (this program reads that version of the rig parameter file)");
  }
}

ParameterFile ParameterFile::load(const std::string& path) {
  return parse(readParameterFileText(path), path);
}

ParameterFile ParameterFile::parse(const std::string& text, const std::string& sourceName) {
  auto document = std::make_shared<Document>();
  try {
    document->table = toml::parse(text, sourceName);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << sourceName << ':' << e.source().begin.line << ':' << e.source().begin.column << ": "
      << e.description();
    fail(m.str());
  }
  return ParameterFile(sourceName, std::move(document));
}

bool ParameterFile::has(const std::string& dottedKey) const {
  return static_cast<bool>(document_->table.at_path(dottedKey));
}

double ParameterFile::number(const std::string& dottedKey) const {
  return asNumber(path_, require(path_, document_->table, dottedKey), dottedKey);
}

double ParameterFile::number(const std::string& dottedKey, double fallback) const {
  return has(dottedKey) ? number(dottedKey) : fallback;
}

std::vector<double> ParameterFile::numbers(const std::string& dottedKey) const {
  const toml::node& node = require(path_, document_->table, dottedKey);
  const toml::array* array = node.as_array();
  if (array == nullptr) {
    fail(where(path_, node) + ": key '" + dottedKey + "' must be an array of numbers, found " +
         typeName(node.type()));
  }
  std::vector<double> values;
  values.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    values.push_back(asNumber(path_, *array->get(i), dottedKey + "[" + std::to_string(i) + "]"));
  }
  return values;
}

std::string ParameterFile::text(const std::string& dottedKey) const {
  const toml::node& node = require(path_, document_->table, dottedKey);
  if (const auto* s = node.as_string()) return s->get();
  fail(where(path_, node) + ": key '" + dottedKey + "' must be a string, found " +
       typeName(node.type()));
}

std::string ParameterFile::text(const std::string& dottedKey, const std::string& fallback) const {
  return has(dottedKey) ? text(dottedKey) : fallback;
}

JointGeometry loadGeometry(const ParameterFile& file) {
  JointGeometry g;
  g.k1 = file.number("geometry.k1");
  g.k2 = file.number("geometry.k2");
  g.r = file.number("geometry.r");
  g.rho10 = file.number("geometry.rho10");
  g.rho20 = file.number("geometry.rho20");
  g.psi = file.number("geometry.psi");
  std::string error;
  if (!g.isValid(&error)) fail(file.path() + ": [geometry]: " + error);
  return g;
}

JointGeometry loadGeometry(const std::string& path) {
  return loadGeometry(ParameterFile::load(path));
}

ActuatorLimits loadActuatorLimits(const ParameterFile& file) {
  const JointGeometry g = loadGeometry(file);
  const double stroke = file.number("actuator_limits.stroke");
  if (!(stroke > 0.0)) {
    std::ostringstream m;
    m << file.path() << ": key 'actuator_limits.stroke' = " << stroke << ": must be > 0";
    fail(m.str());
  }
  ActuatorLimits limits;
  limits.maxVelocity = file.number("actuator_limits.max_velocity");
  limits.maxPushForce = file.number("actuator_limits.max_push_force");
  limits.maxPullForce = file.number("actuator_limits.max_pull_force");
  // The LVDT null (zero reading) is the middle of its travel.
  limits.minLength = Eigen::Vector2d(g.rho10, g.rho20).array() - 0.5 * stroke;
  limits.maxLength = Eigen::Vector2d(g.rho10, g.rho20).array() + 0.5 * stroke;
  std::string error;
  if (!limits.isValid(&error)) fail(file.path() + ": [actuator_limits]: " + error);
  return limits;
}

std::string defaultParameterFilePath() {
  const char* file = std::getenv("RIGBENCH_PARAMETERS");
  if (file != nullptr && *file != '\0') return file;
  const char* dir = std::getenv("RIGBENCH_RESOURCE_DIR");
  if (dir != nullptr && *dir != '\0') return std::string(dir) + "/rig.toml";
  return std::string(RIGBENCH_RESOURCE_DIR) + "/rig.toml";
}

}  // namespace rigbench
