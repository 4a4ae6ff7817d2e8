#pragma once
// What the session tests of the calibration procedures share: a run database in the temporary
// folder (removed with its side files), the base experiment on the simulated rig (PD, lockstep)
// and a parameter file whose simulated sensors carry known errors.
#include <array>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "hw/experiment.h"
#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"

namespace rigbench::app::sessionTest {

/// A path in the temporary folder named after `name` and this process, removed (with the
/// database's -wal, -shm and recording lock, and `path + ".toml"`) before and after.
class TemporaryDatabase {
 public:
  explicit TemporaryDatabase(const std::string& name)
      : path_((std::filesystem::temp_directory_path() /
               ("rigbench-" + name + "-" + std::to_string(::getpid()) + ".db"))
                  .string()) {
    remove();
  }
  ~TemporaryDatabase() { remove(); }
  TemporaryDatabase(const TemporaryDatabase&) = delete;
  TemporaryDatabase& operator=(const TemporaryDatabase&) = delete;
  const std::string& path() const { return path_; }
  /// A parameter file beside the database.
  std::string rigFile() const { return path_ + ".toml"; }

 private:
  void remove() const {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-recording.lock", ".toml"}) {
      std::filesystem::remove(path_ + suffix, ec);
    }
  }
  std::string path_;
};

/// The experiment every procedure starts from on the simulated rig `believed`: the PD law of the
/// thesis with the file's geometry, the file's control rate, lockstep as fast as possible, no
/// real-time priority or locked memory (a test process).
inline hw::Experiment simulatedBaseExperiment(const sim::JointSimulatorConfig& believed) {
  hw::Experiment e;
  e.backend = "sim";
  e.law = sim::standardControlLaw(believed, ControllerKind::Pd);
  e.loop.rateHz = 1.0 / believed.controlPeriod;
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  return e;
}

/// The true errors of the simulated sensors ([effects.sensor_errors] of the parameter file).
struct SensorErrors {
  std::array<double, 2> lvdtOffset{0.0, 0.0};   ///< [m]
  std::array<double, 2> lvdtGain{1.0, 1.0};     ///< reading per true m
  std::array<double, 2> forceOffset{0.0, 0.0};  ///< [N]
};

/// resources/rig.toml written to `path` with `errors` switched on and the valve trim `trimError`
/// A away from the valve's null (the file's trim is restCurrentOffset() of the file, A14).
inline void writeRigFileWithSensorErrors(const std::string& path, const SensorErrors& errors,
                                         double trimError) {
  std::ifstream in(sim::defaultRigFile());
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const double trim = sim::restCurrentOffset(sim::loadActuatorConfig(sim::defaultRigFile()));
  std::ostringstream line;
  line.precision(17);
  line << "currentOffset = " << trim + trimError;
  s = std::regex_replace(s, std::regex("currentOffset = [-0-9.e]+"), line.str());
  std::ostringstream section;
  section.precision(17);
  section << "[effects.sensor_errors]\nenabled = true\nlvdtOffset = [" << errors.lvdtOffset[0]
          << ", " << errors.lvdtOffset[1] << "]\nlvdtGain = [" << errors.lvdtGain[0] << ", "
          << errors.lvdtGain[1] << "]\nforceOffset = [" << errors.forceOffset[0] << ", "
          << errors.forceOffset[1] << "]\n";
  const std::string before = s;
  s = std::regex_replace(
      s,
      std::regex(R"(\[effects\.sensor_errors\]\nenabled = false\nlvdtOffset = [^\n]*\n)"
                 R"(lvdtGain = [^\n]*\nforceOffset = [^\n]*\n)"),
      section.str());
  ASSERT_NE(s, before) << "resources/rig.toml has no [effects.sensor_errors] section to edit";
  std::ofstream out(path);
  out << s;
  ASSERT_TRUE(out.good()) << path;
}

}  // namespace rigbench::app::sessionTest
