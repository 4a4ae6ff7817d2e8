#include "db/matExport.h"

#include <cctype>
#include <cstdio>
#include <memory>
#include <set>
#include <stdexcept>
#include <vector>

#include <matio.h>
#include <nlohmann/json.hpp>

namespace rigbench::db {

std::string matFieldName(const std::string& name) {
  std::string out;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    out += (std::isalnum(u) || c == '_') && u < 128 ? c : '_';
  }
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out[0]))) out = "x" + out;
  return out.substr(0, 63);
}

namespace {

struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarFree>;

Var checked(matvar_t* v, const char* what) {
  if (v == nullptr) throw std::runtime_error(std::string("MAT export: cannot create ") + what);
  return Var(v);
}

Var doubles(const std::vector<double>& values, bool column) {
  size_t dims[2] = {column ? values.size() : 1, column ? 1 : values.size()};
  return checked(Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                               const_cast<double*>(values.data()), 0),
                 "a double array");
}

Var scalar(double value) { return doubles({value}, true); }

Var logical(bool value) {
  size_t dims[2] = {1, 1};
  unsigned char v = value ? 1 : 0;
  return checked(Mat_VarCreate(nullptr, MAT_C_UINT8, MAT_T_UINT8, 2, dims, &v, MAT_F_LOGICAL),
                 "a logical");
}

/// UTF-8 text as a MATLAB char row: bytes when ASCII, else UTF-16 code units.
Var text(const std::string& s) {
  bool ascii = true;
  for (char c : s) ascii = ascii && static_cast<unsigned char>(c) < 128;
  if (ascii) {
    size_t dims[2] = {1, s.size()};
    return checked(
        Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(s.data()), 0),
        "a string");
  }
  std::vector<std::uint16_t> units;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::uint32_t cp = 0xFFFD;
    std::size_t len = 1;
    if (b < 0x80) {
      cp = b;
    } else if ((b >> 5) == 0x6 && i + 1 < s.size()) {
      cp = ((b & 0x1Fu) << 6) | (static_cast<unsigned char>(s[i + 1]) & 0x3Fu);
      len = 2;
    } else if ((b >> 4) == 0xE && i + 2 < s.size()) {
      cp = ((b & 0x0Fu) << 12) | ((static_cast<unsigned char>(s[i + 1]) & 0x3Fu) << 6) |
           (static_cast<unsigned char>(s[i + 2]) & 0x3Fu);
      len = 3;
    } else if ((b >> 3) == 0x1E && i + 3 < s.size()) {
      cp = ((b & 0x07u) << 18) | ((static_cast<unsigned char>(s[i + 1]) & 0x3Fu) << 12) |
           ((static_cast<unsigned char>(s[i + 2]) & 0x3Fu) << 6) |
           (static_cast<unsigned char>(s[i + 3]) & 0x3Fu);
      len = 4;
    }
    if (cp >= 0x10000) {
      cp -= 0x10000;
      units.push_back(static_cast<std::uint16_t>(0xD800 + (cp >> 10)));
      units.push_back(static_cast<std::uint16_t>(0xDC00 + (cp & 0x3FF)));
    } else {
      units.push_back(static_cast<std::uint16_t>(cp));
    }
    i += len;
  }
  size_t dims[2] = {1, units.size()};
  return checked(Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT16, 2, dims, units.data(), 0),
                 "a string");
}

/// A 1x1 struct built field by field (names made unique MATLAB identifiers).
class Struct {
 public:
  void add(const std::string& name, Var value) {
    std::string field = matFieldName(name);
    for (int k = 2; names_.count(field); ++k) {
      field = matFieldName(name).substr(0, 58) + "_" + std::to_string(k);
    }
    names_.insert(field);
    fields_.emplace_back(field, std::move(value));
  }
  Var build(const char* variableName) {
    std::vector<const char*> names;
    for (const auto& f : fields_) names.push_back(f.first.c_str());
    size_t dims[2] = {1, 1};
    Var s =
        checked(Mat_VarCreateStruct(variableName, 2, dims, names.empty() ? nullptr : names.data(),
                                    static_cast<unsigned>(names.size())),
                "a struct");
    for (auto& f : fields_) {
      // The struct takes ownership of the field's variable.
      if (Mat_VarSetStructFieldByName(s.get(), f.first.c_str(), 0, f.second.get()) != nullptr) {
        throw std::runtime_error("MAT export: cannot set field " + f.first);
      }
      static_cast<void>(f.second.release());  // now owned by the struct
    }
    fields_.clear();
    return s;
  }

 private:
  std::set<std::string> names_;
  std::vector<std::pair<std::string, Var>> fields_;
};

Var cellOf(std::vector<Var> items) {
  size_t dims[2] = {items.size(), 1};
  Var cell = checked(Mat_VarCreate(nullptr, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0), "a cell");
  for (std::size_t i = 0; i < items.size(); ++i) {
    Mat_VarSetCell(cell.get(), static_cast<int>(i), items[i].release());
  }
  return cell;
}

Var fromJson(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      Struct s;
      for (const auto& [key, value] : j.items()) s.add(key, fromJson(value));
      return s.build(nullptr);
    }
    case nlohmann::json::value_t::array: {
      bool numeric = true;
      for (const auto& item : j) numeric = numeric && item.is_number();
      if (numeric && !j.empty()) {
        std::vector<double> values;
        for (const auto& item : j) values.push_back(item.get<double>());
        return doubles(values, false);
      }
      std::vector<Var> items;
      for (const auto& item : j) items.push_back(fromJson(item));
      return cellOf(std::move(items));
    }
    case nlohmann::json::value_t::string:
      return text(j.get<std::string>());
    case nlohmann::json::value_t::boolean:
      return logical(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return scalar(j.get<double>());
    default:
      return doubles({}, true);  // null
  }
}

struct MatFile {
  mat_t* mat = nullptr;
  ~MatFile() {
    if (mat != nullptr) Mat_Close(mat);
  }
};

}  // namespace

void exportRunMat(const RunDatabase& db, RunId runId, const std::string& path,
                  const MatExportOptions& options, const Progress& progress) {
  if (options.variableName.empty() || matFieldName(options.variableName) != options.variableName) {
    throw std::invalid_argument("MatExportOptions.variableName = '" + options.variableName +
                                "': must be a MATLAB identifier");
  }
  const RunInfo run = db.run(runId);
  const std::vector<ChannelSpec> channels = db.channels(runId);

  Struct top;
  top.add("time", doubles(db.readChannel(runId, "t"), true));
  Struct values;
  Struct units;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    reportProgress(progress, static_cast<double>(i) / static_cast<double>(channels.size()),
                   "MAT export");
    const ChannelSpec& c = channels[i];
    units.add(c.name, text(c.unit));
    if (c.name != "t") values.add(c.name, doubles(db.readChannel(runId, c.name), true));
  }
  reportProgress(progress, 1.0, "MAT export");
  top.add("channels", values.build(nullptr));
  top.add("units", units.build(nullptr));
  top.add("config_json", text(run.spec.configJson));
  // fromJson() recurses per level: a configuration nested too deep is exported as text only.
  const nlohmann::json config = storedJsonIsParsable(run.spec.configJson)
                                    ? nlohmann::json::parse(run.spec.configJson, nullptr, false)
                                    : nlohmann::json(nlohmann::json::value_t::discarded);
  top.add("config", config.is_discarded() ? doubles({}, true) : fromJson(config));

  Struct info;
  info.add("id", scalar(static_cast<double>(run.id)));
  info.add("rig", text(run.rigName));
  info.add("controller", text(run.spec.controller));
  info.add("backend", text(run.spec.backend));
  info.add("software_version", text(run.spec.softwareVersion));
  info.add("started_at", text(run.spec.startedAt));
  info.add("ended_at", text(run.endedAt));
  info.add("status", text(toString(run.status)));
  info.add("trip_reason", text(run.tripReason));
  info.add("notes", text(run.spec.notes));
  std::vector<Var> tags;
  for (const std::string& tag : run.spec.tags) tags.push_back(text(tag));
  info.add("tags", cellOf(std::move(tags)));
  info.add("sample_rate_hz", scalar(run.spec.sampleRateHz));
  info.add("statistics", fromJson(nlohmann::json::parse(run.statistics.toJson())));
  top.add("info", info.build(nullptr));

  std::vector<double> times;
  std::vector<Var> kinds;
  std::vector<Var> texts;
  for (const Event& e : db.events(runId)) {
    times.push_back(e.timeS);
    kinds.push_back(text(toString(e.kind)));
    texts.push_back(text(e.text));
  }
  Struct events;
  events.add("t", doubles(times, true));
  events.add("kind", cellOf(std::move(kinds)));
  events.add("text", cellOf(std::move(texts)));
  top.add("events", events.build(nullptr));

  Var variable = top.build(options.variableName.c_str());
  MatFile file;
  std::remove(path.c_str());
  file.mat = Mat_CreateVer(path.c_str(), nullptr, options.mat73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
  if (file.mat == nullptr) {
    throw std::runtime_error("MAT export: cannot create " + path +
                             (options.mat73 ? " (MAT 7.3 needs matio built with HDF5)" : ""));
  }
  if (Mat_VarWrite(file.mat, variable.get(), MAT_COMPRESSION_NONE) != 0) {
    throw std::runtime_error("MAT export: cannot write run " + std::to_string(runId) + " to " +
                             path);
  }
}

}  // namespace rigbench::db
