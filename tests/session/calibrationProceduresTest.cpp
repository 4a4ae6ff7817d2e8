// The session-level identification and sensor calibration procedures (issue 13) on the simulated
// rig, against known truths: the recorded joint response against the PD ideal (J11) and against
// the simulator's own multisine identification within coherence-based bounds, the in-situ force
// loop, the locked actuator's ARX, sensor errors set in the simulator recovered within their
// uncertainty; a cancelled run saves nothing, a frozen sensor is refused, and the backends that
// cannot command a valve current are refused by name.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "app/emulator/rigEmulator.h"
#include "app/session/calibrationProcedures.h"
#include "core/trajectory/sinusoid.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"
#include "hw/networkedRig.h"
#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/identificationExperiments.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/replay.h"
#include "sim/simulatedRig.h"

namespace rigbench::app {
namespace {

std::string temporaryDatabase(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("rigbench-" + name + "-" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(path);
  return path.string();
}

sim::JointSimulatorConfig rigModel() {
  return sim::loadJointSimulatorConfig(sim::defaultRigFile());
}

// The J11 conditions: PD, feedforward off, as sim::identifyJoint.
hw::Experiment baseExperiment(const sim::JointSimulatorConfig& config) {
  hw::Experiment e;
  e.backend = "sim";
  e.law = sim::standardControlLaw(config, ControllerKind::Pd, 0.71, false);
  e.loop.rateHz = 1.0 / config.controlPeriod;
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  return e;
}

// The simulated rig with LVDT 1 frozen at its first reading (a broken sensor wire).
class FrozenLvdtRig final : public RigInterface {
 public:
  explicit FrozenLvdtRig(sim::SimulatedRig& rig) : rig_(rig) {}
  Status read(SensorFrame* out) noexcept override {
    const Status s = rig_.read(out);
    if (s != Status::Ok) return s;
    if (!held_) {
      frozen_ = out->lvdt[0];
      held_ = true;
    }
    out->lvdt[0] = frozen_;
    out->lvdtVelocity[0] = 0.0;
    return s;
  }
  Status write(const CommandFrame& command) noexcept override { return rig_.write(command); }
  Status arm() override { return rig_.arm(); }
  Status disarm() noexcept override { return rig_.disarm(); }
  void safeState() noexcept override { rig_.safeState(); }
  const char* name() const override { return rig_.name(); }
  bool lockstep() const override { return rig_.lockstep(); }

 private:
  sim::SimulatedRig& rig_;
  bool held_ = false;
  double frozen_ = 0.0;
};

// The simulated rig that sets `cancel` at its `ticks`-th write (as an operator would, mid-run).
class CancelAfterTicks final : public RigInterface {
 public:
  CancelAfterTicks(sim::SimulatedRig& rig, std::uint64_t ticks, std::atomic<bool>* cancel)
      : rig_(rig), ticks_(ticks), cancel_(cancel) {}
  Status read(SensorFrame* out) noexcept override { return rig_.read(out); }
  Status write(const CommandFrame& command) noexcept override {
    if (++writes_ == ticks_) cancel_->store(true);
    return rig_.write(command);
  }
  Status arm() override { return rig_.arm(); }
  Status disarm() noexcept override { return rig_.disarm(); }
  void safeState() noexcept override { rig_.safeState(); }
  const char* name() const override { return rig_.name(); }
  bool lockstep() const override { return rig_.lockstep(); }
  double valveCurrentLimit() const noexcept override { return rig_.valveCurrentLimit(); }
  std::string valveCurrentMissing() const override { return rig_.valveCurrentMissing(); }
  Status lockPistons(const PistonLock& lock, std::string* error) override {
    return rig_.lockPistons(lock, error);
  }
  PistonLock pistonLock() const noexcept override { return rig_.pistonLock(); }

 private:
  sim::SimulatedRig& rig_;
  std::uint64_t ticks_;
  std::uint64_t writes_ = 0;
  std::atomic<bool>* cancel_;
};

// The simulated rig with load cell 1 stuck at its first reading (valve currents and the lock
// forwarded).
class FrozenLoadCellRig final : public RigInterface {
 public:
  explicit FrozenLoadCellRig(sim::SimulatedRig& rig) : rig_(rig) {}
  Status read(SensorFrame* out) noexcept override {
    const Status s = rig_.read(out);
    if (s != Status::Ok) return s;
    if (!held_) {
      frozen_ = out->force[0];
      held_ = true;
    }
    out->force[0] = frozen_;
    return s;
  }
  Status write(const CommandFrame& command) noexcept override { return rig_.write(command); }
  Status arm() override { return rig_.arm(); }
  Status disarm() noexcept override { return rig_.disarm(); }
  void safeState() noexcept override { rig_.safeState(); }
  const char* name() const override { return rig_.name(); }
  bool lockstep() const override { return rig_.lockstep(); }
  double valveCurrentLimit() const noexcept override { return rig_.valveCurrentLimit(); }
  Status lockPistons(const PistonLock& lock, std::string* error) override {
    return rig_.lockPistons(lock, error);
  }

 private:
  sim::SimulatedRig& rig_;
  bool held_ = false;
  double frozen_ = 0.0;
};

// A backend without the valve-current command (as the DAQ card).
class PlainRig final : public RigInterface {
 public:
  Status read(SensorFrame* out) noexcept override {
    *out = SensorFrame{};
    return Status::Ok;
  }
  Status write(const CommandFrame&) noexcept override { return Status::Ok; }
  Status arm() override { return Status::Ok; }
  Status disarm() noexcept override { return Status::Ok; }
  void safeState() noexcept override {}
  const char* name() const override { return "emulator"; }
};

std::size_t calibrationCount(const std::string& path) {
  db::RunDatabase database(path);
  db::CalibrationStore store(database);
  return store.list().size();
}

// The response at f of the simulated joint to a sine of `amplitude` about `offset` on the desired
// angle, simulated directly (no rig, session or database): the describing function at that
// amplitude, from the DFT at f over whole periods after two seconds of settling.
std::complex<double> sineResponse(const sim::JointSimulatorConfig& config, double offset,
                                  double amplitude, double f) {
  const JointControlLawConfig law =
      sim::standardControlLaw(config, ControllerKind::Pd, 0.71, false);
  const double rate = 1.0 / config.controlPeriod;
  const auto periods = static_cast<std::size_t>(std::max(4.0, std::ceil(4.0 * f)));
  const auto settle = static_cast<std::size_t>(2.0 * rate);
  const auto record = static_cast<std::size_t>(std::llround(periods * rate / f));
  const Sinusoid sine(offset, amplitude, f, 0.0, (settle + record) / rate + 1.0);
  const sim::RigLogSamples log = sim::runClosedLoop(config, law, sine, settle + record, offset);
  std::complex<double> in(0.0, 0.0);
  std::complex<double> out(0.0, 0.0);
  for (std::size_t k = settle; k < settle + record; ++k) {
    const std::complex<double> e = std::polar(1.0, -2.0 * 3.14159265358979323846 * f * k / rate);
    in += (log.gammaDes[k] - offset) * e;
    out += (log.gamma[k] - offset) * e;
  }
  return out / in;
}

TEST(CalibrationProcedures, JointChirpThroughTheRigMatchesTheSimulatorsSineResponse) {
  const sim::JointSimulatorConfig config = rigModel();
  JointIdentificationRunOptions options;
  options.run.session.databasePath = temporaryDatabase("joint-identification-sines");
  sim::SimulatedRig rig(config, options.offsetRad);
  const JointIdentificationRun run = runJointIdentification(baseExperiment(config), rig, options);
  // A slow chirp is a sine of its amplitude at each instant: the H1 estimate at a bin is the
  // sine response at that amplitude within the estimate's random error,
  // |dH| / |H| <= 3 sqrt((1 - g^2) / (2 n g^2)) over n Welch segments (Bendat and Piersol).
  const double n = static_cast<double>(run.measured.segments);
  for (std::size_t k = 0; k < run.measured.frequencyHz.size(); ++k) {
    const double f = run.measured.frequencyHz[k];
    if (!(f > 0.45 && f < 4.0) || k % 4 != 0) continue;
    const double g2 = run.measured.coherence[k];
    const std::complex<double> sine =
        sineResponse(config, options.offsetRad, options.amplitudeRad, f);
    const double relative = std::abs(run.measured.response[k] / sine);
    const double bound = 3.0 * std::sqrt((1.0 - g2) / (2.0 * n * g2));
    std::printf("  %.3f Hz: chirp %.2f dB, sine %.2f dB, coherence %.5f, bound %.4f, diff %.4f\n",
                f, 20.0 * std::log10(std::abs(run.measured.response[k])),
                20.0 * std::log10(std::abs(sine)), g2, bound, relative - 1.0);
    EXPECT_LE(std::abs(relative - 1.0), bound) << "at " << f << " Hz";
  }
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, JointResponseOfTheNominalRigIsRecordedStoredAndExported) {
  const sim::JointSimulatorConfig config = rigModel();
  JointIdentificationRunOptions options;
  options.run.session.databasePath = temporaryDatabase("joint-identification");
  std::atomic<double> fraction{0.0};
  int reports = 0;
  options.run.control.fraction = &fraction;
  options.run.control.progress = [&reports](const ProcedureProgress&) { ++reports; };
  sim::SimulatedRig rig(config, options.offsetRad);
  const JointIdentificationRun run = runJointIdentification(baseExperiment(config), rig, options);
  std::printf(
      "joint: %zu coherent bins, worst deviation up to 4 Hz %.2f dB, bandwidth %.2f Hz "
      "(design %.2f), crossover %.2f Hz, phase margin %.1f deg (design %.1f)\n",
      run.frequencyHz.size(), run.worstDeviationUpTo4HzDb, run.bandwidthHz, run.designBandwidthHz,
      run.loop.margins.gainCrossoverHz, run.loop.margins.phaseMarginDeg, run.designPhaseMarginDeg);
  EXPECT_DOUBLE_EQ(fraction.load(), 1.0);
  EXPECT_GE(reports, 3);  // checking, running (lockstep: the pump reports about every 0.1 s), done
  EXPECT_GE(run.frequencyHz.size(), 20u);
  // Where the loop gain is high (up to 1 Hz) the PD loop is the ideal to within 0.5 dB.
  for (std::size_t k = 0; k < run.frequencyHz.size(); ++k) {
    if (run.frequencyHz[k] <= 1.0) {
      EXPECT_LE(std::abs(run.deviationDb[k]), 0.5) << "at " << run.frequencyHz[k] << " Hz";
    }
  }

  // The run is a completed, recorded calibration run; storing the model and reading it back.
  db::RunDatabase database(options.run.session.databasePath);
  const db::RunInfo info = database.run(run.session.run);
  EXPECT_EQ(info.status, db::RunStatus::Completed);
  db::CalibrationStore store(database);
  const db::ParameterSetId id = store.add(toCalibration(run, options, "sim rig"));
  const db::Calibration stored = store.get(id);
  EXPECT_EQ(stored.procedure, "joint_identification");
  ASSERT_EQ(stored.sourceRuns.size(), 1u);
  EXPECT_EQ(stored.sourceRuns[0], run.session.run);
  const nlohmann::json modelJson = nlohmann::json::parse(stored.modelJson);
  EXPECT_GE(modelJson.at("response").size(), run.frequencyHz.size());
  ASSERT_NE(stored.find("phase_margin"), nullptr);
  EXPECT_DOUBLE_EQ(stored.find("phase_margin")->value, run.loop.margins.phaseMarginDeg);
  const nlohmann::json exported = nlohmann::json::parse(store.exportJson(id));
  EXPECT_EQ(exported.at("model").at("response").size(), modelJson.at("response").size());
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, ACancelledRunIsRecordedAsAbortedAndNothingIsFitted) {
  const sim::JointSimulatorConfig config = rigModel();
  JointIdentificationRunOptions options;
  options.run.session.databasePath = temporaryDatabase("cancelled-identification");
  std::atomic<bool> cancel{false};
  options.run.control.cancel = &cancel;
  // The operator presses cancel 5 s into the run (the rig's 5000th tick).
  sim::SimulatedRig simulated(config, options.offsetRad);
  CancelAfterTicks rig(simulated, 5000, &cancel);
  db::RunId aborted = 0;
  try {
    runJointIdentification(baseExperiment(config), rig, options);
    ADD_FAILURE() << "the cancelled procedure returned a result";
  } catch (const ProcedureCancelled& e) {
    aborted = e.run();
    EXPECT_NE(std::string(e.what()).find("nothing was fitted"), std::string::npos) << e.what();
  }
  ASSERT_NE(aborted, 0u);
  {
    db::RunDatabase database(options.run.session.databasePath);
    const db::RunInfo info = database.run(aborted);
    EXPECT_EQ(info.status, db::RunStatus::Aborted);
    // Aborted soon after the cancel: far fewer samples than the 40 s chirp.
    EXPECT_LT(database.readChannel(aborted, "t").size(), 20000u);
  }
  EXPECT_EQ(calibrationCount(options.run.session.databasePath), 0u);
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, AFrozenLvdtIsRefusedWithAClearMessage) {
  const sim::JointSimulatorConfig config = rigModel();
  JointIdentificationRunOptions options;
  options.chirpDurationS = 10.0;
  options.segmentSamples = 2048;
  options.run.session.databasePath = temporaryDatabase("frozen-identification");
  sim::SimulatedRig simulated(config, options.offsetRad);
  FrozenLvdtRig rig(simulated);
  try {
    runJointIdentification(baseExperiment(config), rig, options);
    ADD_FAILURE() << "a frozen LVDT gave a result";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    std::printf("frozen LVDT: %s\n", message.c_str());
    EXPECT_NE(message.find("frozen"), std::string::npos) << message;
    EXPECT_NE(message.find("nothing was fitted"), std::string::npos) << message;
  }
  EXPECT_EQ(calibrationCount(options.run.session.databasePath), 0u);
  std::filesystem::remove(options.run.session.databasePath);
}

// The in-situ force loop: F_s / F_des of each actuator with the arm moving under the PD law (not
// the locked piston: the procedure cannot lock the arm through the rig interface). What can be
// checked without a closed form: the PRBS excites the band coherently on both actuators, the run
// is recorded, and both responses are stored for export.
TEST(CalibrationProcedures, ForceLoopInSituIsCoherentRecordedAndStored) {
  const sim::JointSimulatorConfig config = rigModel();
  ForceLoopIdentificationRunOptions options;
  options.run.session.databasePath = temporaryDatabase("force-loop-identification");
  sim::SimulatedRig rig(config, options.offsetRad);
  const ForceLoopIdentificationRun run =
      runForceLoopIdentification(baseExperiment(config), rig, options);
  for (int i = 0; i < 2; ++i) {
    std::printf("force loop %d: %zu coherent bins of %zu up to %.0f Hz\n", i + 1,
                run.coherentBins[i], run.measured[i].frequencyHz.size(), options.maxHz);
    // Over half the band's bins reach coherence 0.9.
    EXPECT_GE(2 * run.coherentBins[i], run.measured[i].frequencyHz.size());
    EXPECT_LE(run.measured[i].frequencyHz.back(), options.maxHz);
  }
  db::RunDatabase database(options.run.session.databasePath);
  EXPECT_EQ(database.run(run.session.run).status, db::RunStatus::Completed);
  db::CalibrationStore store(database);
  const db::Calibration stored = store.get(store.add(toCalibration(run, options, "sim rig")));
  const nlohmann::json model = nlohmann::json::parse(stored.modelJson);
  EXPECT_FALSE(model.at("response").empty());
  EXPECT_FALSE(model.at("response_actuator2").empty());
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, LockedActuatorArxOnTheSimulatedRigFitsAndIsStoredWithItsCoefficients) {
  const sim::JointSimulatorConfig config = rigModel();
  ActuatorIdentificationRunOptions options;
  options.run.session.databasePath = temporaryDatabase("actuator-identification");
  sim::SimulatedRig rig(config, 0.3);
  const ActuatorIdentificationRun run =
      runActuatorIdentification(baseExperiment(config), rig, options);
  const identification::ArxOrders chosen = run.selection.chosen.model.orders;
  std::printf(
      "actuator: run %lld, ARX(%d, %d, %d), fit %.1f %% / held-out %.1f %%, static gain %.0f N/A, "
      "bandwidth %.1f Hz\n",
      static_cast<long long>(run.run), chosen.na, chosen.nb, chosen.nk,
      run.selection.chosen.fitPercent, run.selection.validationFitPercent,
      run.selection.chosen.model.staticGain(), run.openLoopBandwidthHz);
  // A recorded run through the rig interface, completed, its pistons released afterwards.
  EXPECT_GT(run.run, 0);
  EXPECT_FALSE(rig.locked());
  {
    db::RunDatabase database(options.run.session.databasePath);
    const db::RunInfo record = database.run(run.run);
    EXPECT_EQ(record.status, db::RunStatus::Completed);
    EXPECT_NE(record.spec.configJson.find("\"valve_current\""), std::string::npos);
  }
  EXPECT_DOUBLE_EQ(run.sampleTimeS, config.controlPeriod);
  // The static gain the simulator's own procedure finds on the actuator model directly, at the
  // plant's 5 kHz without rig, session or database (docs/identification.md: 1365 N/A for the
  // same 0.02 A PRBS); through the rig at 1 kHz within 5 %.
  EXPECT_NEAR(run.selection.chosen.model.staticGain(), 1365.0, 0.05 * 1365.0);
  // A simulation fit (not one-step prediction) on held-out data.
  EXPECT_GE(run.selection.validationFitPercent, 85.0);
  // At least second order with a delay (valve and fluid dynamics, the transport delay).
  EXPECT_GE(chosen.na, 2);
  EXPECT_GE(chosen.nk, 1);
  EXPECT_EQ(run.selection.candidates.size(), 80u);

  db::RunDatabase database(options.run.session.databasePath);
  db::CalibrationStore store(database);
  const db::Calibration stored = store.get(store.add(toCalibration(run, options, "sim rig")));
  const nlohmann::json arx = nlohmann::json::parse(stored.modelJson).at("arx");
  EXPECT_EQ(arx.at("na").get<int>(), chosen.na);
  EXPECT_EQ(arx.at("a").size(), static_cast<std::size_t>(chosen.na));
  EXPECT_EQ(arx.at("b").size(), static_cast<std::size_t>(chosen.nb));
  EXPECT_EQ(arx.at("poles").size(), static_cast<std::size_t>(chosen.na));
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, ALockedActuatorRunCancelledMidwayIsRecordedAbortedAndNothingIsFitted) {
  const sim::JointSimulatorConfig config = rigModel();
  std::atomic<bool> cancel{false};
  sim::SimulatedRig simulated(config, 0.3);
  CancelAfterTicks rig(simulated, 1000, &cancel);
  ActuatorIdentificationRunOptions options;
  options.run.session.databasePath = temporaryDatabase("actuator-cancel");
  options.run.control.cancel = &cancel;
  options.trimA = sim::jointActuatorConfig(config, 0).controller.currentOffset;
  try {
    runActuatorIdentification(baseExperiment(config), rig, options);
    ADD_FAILURE() << "a cancelled identification returned a result";
  } catch (const ProcedureCancelled& e) {
    ASSERT_GT(e.run(), 0);
    db::RunDatabase database(options.run.session.databasePath);
    EXPECT_EQ(database.run(e.run()).status, db::RunStatus::Aborted);
  }
  EXPECT_FALSE(simulated.locked());  // released however the procedure ended
  EXPECT_EQ(calibrationCount(options.run.session.databasePath), 0u);
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, AFrozenLoadCellStopsTheLockedActuatorRunWithAClearMessage) {
  const sim::JointSimulatorConfig config = rigModel();
  sim::SimulatedRig simulated(config, 0.3);
  FrozenLoadCellRig rig(simulated);
  ActuatorIdentificationRunOptions options;
  options.run.session.databasePath = temporaryDatabase("actuator-frozen");
  options.trimA = sim::jointActuatorConfig(config, 0).controller.currentOffset;
  try {
    runActuatorIdentification(baseExperiment(config), rig, options);
    ADD_FAILURE() << "a frozen load cell was fitted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sensor_frozen: load-cell force 1"), std::string::npos) << what;
    EXPECT_NE(what.find("a frozen sensor"), std::string::npos) << what;
    EXPECT_NE(what.find("nothing was fitted"), std::string::npos) << what;
  }
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, LockedActuatorArxRunsOnTheRigEmulatorThroughTheLink) {
  const sim::JointSimulatorConfig config = rigModel();
  emulator::EmulatorConfig card;
  card.rig = config;
  card.port = 0;
  card.initialAngle = 0.3;
  emulator::RigEmulator rigEmulator(card);
  std::atomic<bool> stop{false};
  std::thread cardThread([&] { rigEmulator.run(stop); });
  hw::NetworkedRigConfig link;
  link.port = rigEmulator.port();
  hw::NetworkedRig rig(link);
  hw::Experiment base = baseExperiment(config);
  base.backend = "emulator";
  base.loop.asFastAsPossible = false;  // the card's wall clock
  ActuatorIdentificationRunOptions options;
  options.durationS = 1.0;  // 1000 samples: a wall-clock run of 1.45 s
  options.trimA = sim::jointActuatorConfig(config, 0).controller.currentOffset;
  options.candidates = {{2, 2, 1}, {4, 4, 2}, {8, 2, 2}};
  options.run.session.databasePath = temporaryDatabase("actuator-emulator");
  ActuatorIdentificationRun run;
  try {
    run = runActuatorIdentification(base, rig, options);
  } catch (const std::runtime_error& e) {
    // Frames lost on the loaded machine's loopback refuse the record, saying so: not a wrong fit.
    const std::string what = e.what();
    EXPECT_NE(what.find("lost"), std::string::npos) << what;
    std::printf("actuator on the emulator refused: %s\n", what.c_str());
  }
  stop.store(true);
  cardThread.join();
  if (run.run != 0) {
    std::printf(
        "actuator on the emulator: run %lld, ARX(%d, %d, %d), held-out fit %.1f %%, "
        "static gain %.0f N/A\n",
        static_cast<long long>(run.run), run.selection.chosen.model.orders.na,
        run.selection.chosen.model.orders.nb, run.selection.chosen.model.orders.nk,
        run.selection.validationFitPercent, run.selection.chosen.model.staticGain());
    EXPECT_GE(run.selection.validationFitPercent, 80.0);
    EXPECT_NEAR(run.selection.chosen.model.staticGain(), 1365.0, 0.1 * 1365.0);
  }
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, SensorErrorsSetInTheSimulatorAreRecoveredWithinTheirUncertainty) {
  sim::JointSimulatorConfig config = rigModel();
  config.effects.sensorErrors.enabled = true;
  config.effects.sensorErrors.lvdtGain = {1.03, 0.98};
  config.effects.sensorErrors.lvdtOffset = {0.0012, -0.0007};
  config.effects.sensorErrors.forceOffset = {4.2, -3.1};
  const std::string path = temporaryDatabase("sensor-calibration");
  for (int actuator = 0; actuator < 2; ++actuator) {
    SensorCalibrationRunOptions options;
    options.actuator = actuator;
    options.run.session.databasePath = path;
    sim::SimulatedRig rig(config, 0.3);
    const SensorCalibrationRun run = runSensorCalibration(baseExperiment(config), rig, options);
    // The locked-piston test is a recorded run on the rig, tagged, with an event per force level.
    ASSERT_NE(run.run, 0);
    {
      db::RunDatabase database(path);
      const db::RunInfo info = database.run(run.run);
      EXPECT_EQ(info.status, db::RunStatus::Completed);
      EXPECT_NE(std::find(info.spec.tags.begin(), info.spec.tags.end(), "calibration"),
                info.spec.tags.end());
      std::size_t levels = 0;
      for (const db::Event& e : database.events(run.run)) {
        if (e.kind == db::EventKind::Annotation &&
            e.text.find("force level") != std::string::npos) {
          ++levels;
        }
      }
      EXPECT_EQ(levels, options.testForcesN.size());
    }
    // k_s within the locked-piston test's known bias (docs/calibration.md: 7.5 LVDT counts of
    // deflection at 500 N) of the parameter file's.
    EXPECT_NEAR(run.stiffness.stiffness.value, config.actuator.mechanics.sensorStiffness,
                0.05 * config.actuator.mechanics.sensorStiffness);
    const auto i = static_cast<std::size_t>(actuator);
    const auto& e = config.effects.sensorErrors;
    EXPECT_NEAR(run.lvdt.gain.value, e.lvdtGain[i], 3.0 * run.lvdt.gain.uncertainty);
    EXPECT_NEAR(run.lvdt.offset.value, e.lvdtOffset[i], 3.0 * run.lvdt.offset.uncertainty);
    EXPECT_NEAR(run.forceOffset.value, e.forceOffset[i], 3.0 * run.forceOffset.uncertainty);
    // The uncertainties are real ones, not zero.
    EXPECT_GT(run.lvdt.gain.uncertainty, 0.0);
    EXPECT_GT(run.forceOffset.uncertainty, 0.0);
    // A14 after the trim: < 1 N at rest with zero command.
    EXPECT_LT(std::abs(run.residualAfterN), 1.0);
    // The valve trim is recorded runs on the rig too (two passes), each step's force kept.
    EXPECT_EQ(run.trimRuns.size(), 2u);
    EXPECT_EQ(run.trimRun, run.trimRuns.back());
    EXPECT_EQ(run.trimSteps.size(), 2 * options.trimStepsA.size());
    const double truth = sim::restCurrentOffset(sim::jointActuatorConfig(config, actuator));
    EXPECT_NEAR(run.valveTrim.currentOffset.value, truth,
                3.0 * run.valveTrim.currentOffset.uncertainty + 0.488e-3);
    // Stored with every recorded run it came from: the k_s run and the two trim runs.
    const db::Calibration stored = toCalibration(run, options, "sim");
    ASSERT_EQ(stored.sourceRuns.size(), 3u);
    EXPECT_EQ(stored.sourceRuns[0], run.run);
    EXPECT_EQ(stored.sourceRuns[2], run.trimRun);
  }
  std::filesystem::remove(path);
}

// The simulated rig whose controller trims valve 1 `error` A away from the valve's null: the
// truth is the actuator model's rest-current root (sim::restCurrentOffset), computed apart from
// the procedure.
struct MistrimmedRig {
  sim::JointSimulatorConfig config = rigModel();
  double truth = 0.0;
  explicit MistrimmedRig(double error) {
    truth = sim::restCurrentOffset(sim::jointActuatorConfig(config, 0));
    config.actuator.controller.currentOffset = truth + error;
  }
};

TEST(CalibrationProcedures, TheRecordedValveTrimFindsTheValvesNullWhenTheTrimInUseIsOff) {
  const MistrimmedRig model(0.008);
  sim::SimulatedRig rig(model.config, 0.3);
  ValveTrimRunOptions options;
  options.run.session.databasePath = temporaryDatabase("valve-trim");
  const ValveTrimRun run = runValveTrim(baseExperiment(model.config), rig, options);
  EXPECT_NEAR(run.trimInUseA, model.truth + 0.008, 1e-12);
  // Within 3 u of the fit plus one driver step (0.488 mA: the commanded currents are good to
  // a step) of the model's null.
  EXPECT_NEAR(run.valveTrim.currentOffset.value, model.truth,
              3.0 * run.valveTrim.currentOffset.uncertainty + 0.488e-3);
  EXPECT_GT(run.valveTrim.currentOffset.uncertainty, 0.0);
  // A14: the trim in use 8 mA off leaves newtons at rest (the slope, about 1.4 kN/A near the
  // null, times 8 mA: about 11 N); at the first pass's root below 1 N.
  EXPECT_GT(run.residualBeforeN, 5.0);
  EXPECT_LT(run.residualAfterN, 1.0);
  ASSERT_EQ(run.runs.size(), 2u);
  ASSERT_EQ(run.steps.size(), 2 * options.stepsA.size());
  db::RunDatabase database(options.run.session.databasePath);
  for (db::RunId id : run.runs) {
    const db::RunInfo info = database.run(id);
    EXPECT_EQ(info.status, db::RunStatus::Completed);
    EXPECT_NE(std::find(info.spec.tags.begin(), info.spec.tags.end(), "calibration"),
              info.spec.tags.end());
    std::size_t steps = 0;
    for (const db::Event& e : database.events(id)) {
      if (e.kind == db::EventKind::Annotation && e.text.find("trim step") != std::string::npos) {
        ++steps;
      }
    }
    EXPECT_EQ(steps, options.stepsA.size());
  }
  EXPECT_FALSE(rig.locked());
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, AValveTrimCancelledMidwayIsRecordedAbortedAndNothingIsFitted) {
  const MistrimmedRig model(0.008);
  std::atomic<bool> cancel{false};
  sim::SimulatedRig simulated(model.config, 0.3);
  CancelAfterTicks rig(simulated, 500, &cancel);
  ValveTrimRunOptions options;
  options.run.session.databasePath = temporaryDatabase("valve-trim-cancel");
  options.run.control.cancel = &cancel;
  options.trimInUseA = {model.truth + 0.008,
                        sim::jointActuatorConfig(model.config, 1).controller.currentOffset};
  try {
    runValveTrim(baseExperiment(model.config), rig, options);
    ADD_FAILURE() << "a cancelled valve trim returned a result";
  } catch (const ProcedureCancelled& e) {
    ASSERT_GT(e.run(), 0);
    db::RunDatabase database(options.run.session.databasePath);
    EXPECT_EQ(database.run(e.run()).status, db::RunStatus::Aborted);
  }
  EXPECT_FALSE(simulated.locked());
  EXPECT_EQ(calibrationCount(options.run.session.databasePath), 0u);
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, AFrozenLoadCellIsRefusedByTheValveTrim) {
  const MistrimmedRig model(0.008);
  sim::SimulatedRig simulated(model.config, 0.3);
  FrozenLoadCellRig rig(simulated);
  ValveTrimRunOptions options;
  options.run.session.databasePath = temporaryDatabase("valve-trim-frozen");
  // Not the simulated rig itself: the trims in use are given, as on the other backends.
  options.trimInUseA = {model.truth + 0.008,
                        sim::jointActuatorConfig(model.config, 1).controller.currentOffset};
  try {
    runValveTrim(baseExperiment(model.config), rig, options);
    ADD_FAILURE() << "a frozen load cell was fitted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fs1"), std::string::npos) << what;
    EXPECT_NE(what.find("a frozen sensor"), std::string::npos) << what;
    EXPECT_NE(what.find("nothing was fitted"), std::string::npos) << what;
  }
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, AValveTrimWithoutTheTrimInUseOnAnotherBackendNamesIt) {
  const MistrimmedRig model(0.008);
  sim::SimulatedRig simulated(model.config, 0.3);
  FrozenLoadCellRig rig(simulated);
  ValveTrimRunOptions options;
  options.run.session.databasePath = temporaryDatabase("valve-trim-no-trim");
  try {
    runValveTrim(baseExperiment(model.config), rig, options);
    ADD_FAILURE() << "a valve trim ran without its trim in use";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trimInUseA[0]"), std::string::npos) << e.what();
  }
  std::filesystem::remove(options.run.session.databasePath);
}

TEST(CalibrationProcedures, BackendsWithoutAValveCurrentCommandAreRefusedByName) {
  const sim::JointSimulatorConfig config = rigModel();
  PlainRig rig;
  hw::Experiment base = baseExperiment(config);
  base.backend = "emulator";
  // (PlainRig calls itself "emulator" but cannot command valve currents, as the DAQ card.)
  try {
    runActuatorIdentification(base, rig, {});
    ADD_FAILURE() << "the emulator ran a locked-piston PRBS";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'emulator' backend"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("valve current"), std::string::npos) << e.what();
  }
  EXPECT_THROW(runSensorCalibration(base, rig, {}), std::runtime_error);
}

TEST(CalibrationProcedures, ACancelBeforeTheStartRunsNothing) {
  const sim::JointSimulatorConfig config = rigModel();
  std::atomic<bool> cancel{true};
  sim::SimulatedRig rig(config, 0.3);
  ActuatorIdentificationRunOptions actuator;
  actuator.run.control.cancel = &cancel;
  EXPECT_THROW(runActuatorIdentification(baseExperiment(config), rig, actuator),
               ProcedureCancelled);
  SensorCalibrationRunOptions sensors;
  sensors.run.control.cancel = &cancel;
  EXPECT_THROW(runSensorCalibration(baseExperiment(config), rig, sensors), ProcedureCancelled);
  JointIdentificationRunOptions joint;
  joint.run.session.databasePath = temporaryDatabase("cancel-before-start");
  joint.run.control.cancel = &cancel;
  try {
    runJointIdentification(baseExperiment(config), rig, joint);
    ADD_FAILURE() << "a procedure cancelled before its start ran";
  } catch (const ProcedureCancelled& e) {
    EXPECT_EQ(e.run(), 0u);  // no run was recorded
  }
  EXPECT_FALSE(std::filesystem::exists(joint.run.session.databasePath));
}

TEST(CalibrationProcedures, OptionsNameTheBadField) {
  JointIdentificationRunOptions joint;
  joint.f1Hz = 0.1;
  std::string error;
  EXPECT_FALSE(joint.isValid(&error));
  EXPECT_NE(error.find("f1Hz"), std::string::npos) << error;
  ForceLoopIdentificationRunOptions force;
  force.segmentSamples = 63;
  EXPECT_FALSE(force.isValid(&error));
  EXPECT_NE(error.find("segmentSamples"), std::string::npos) << error;
  // No database: the fit reads the recorded run back.
  const sim::JointSimulatorConfig config = rigModel();
  sim::SimulatedRig rig(config, 0.3);
  EXPECT_THROW(runJointIdentification(baseExperiment(config), rig, {}), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::app
