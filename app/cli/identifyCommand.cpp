#include "app/cli/identifyCommand.h"

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/cli/textFormat.h"
#include "app/session/calibrationProcedures.h"
#include "app/session/rigBackends.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"
#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/identificationExperiments.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/jointSimulator.h"
#include "sim/sensorCalibrationExperiments.h"

namespace rigbench::cli {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct IdentifyOptions {
  std::string what;
  std::string outDir;
  std::string parameterFile;
  // sensors: the simulated rig's errors
  double lvdtGain = 1.03;
  double lvdtOffset = 0.0012;
  double forceOffset = 4.2;
  double trimError = 0.01;
  // Recorded runs on a rig backend (app/session/calibrationProcedures.h): with --db, or always
  // for force-loop.
  std::string db;
  std::string backend = "sim";
  std::string rigAddress = "127.0.0.1:47800";
  std::string rig;  // rig name in the database; default: the backend's name
  bool save = false;
  double offset = 0.3;         // rad, operating angle of the joint and force-loop runs
  double durationS = 0.0;      // s, excitation of a recorded run; 0: the procedure's default
  int actuator = 1;            // actuator: which one is excited (1 or 2)
  bool fixtureFitted = false;  // actuator: the operator fitted the locked-piston fixture
};

// Welch segments for an excitation of `seconds` at `rateHz`: the procedure's default when it
// fits at least 4.5 times, else the largest power of two that does (at least 64).
std::size_t segmentFor(double seconds, double rateHz, std::size_t preferred) {
  const double samples = seconds * rateHz;
  std::size_t segment = preferred;
  while (segment > 64 && static_cast<double>(segment) * 4.5 > samples) segment /= 2;
  return segment;
}

double db(std::complex<double> h) { return 20.0 * std::log10(std::abs(h)); }
double deg(std::complex<double> h) { return std::arg(h) * 180.0 / kPi; }

// JSON has no infinity or NaN: those become null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json complexList(const std::vector<std::complex<double>>& z) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& v : z) list.push_back({v.real(), v.imag()});
  return list;
}

nlohmann::json estimate(const identification::Estimate& e, const char* unit) {
  return {{"value", e.value}, {"uncertainty", e.uncertainty}, {"unit", unit}};
}

std::ofstream openFile(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out.precision(10);
  return out;
}

void writeResponseCsv(const diagnosis::FrequencyResponseEstimate& e,
                      const std::filesystem::path& path, double minCoherence) {
  std::ofstream out = openFile(path);
  out << "frequency_hz,gain_db,phase_deg,coherence\n";
  for (std::size_t k : identification::coherentBins(e, 0.0)) {
    if (e.coherence[k] < minCoherence && minCoherence > 0.0) continue;
    out << e.frequencyHz[k] << "," << db(e.response[k]) << "," << deg(e.response[k]) << ","
        << e.coherence[k] << "\n";
  }
}

nlohmann::json marginsJson(const identification::MeasuredMargins& m) {
  return {{"gain_crossover_hz", number(m.gainCrossoverHz)},
          {"phase_margin_deg", number(m.phaseMarginDeg)},
          {"phase_crossover_hz", number(m.phaseCrossoverHz)},
          {"gain_margin_db", number(m.gainMarginDb)}};
}

int identifyActuator(const IdentifyOptions& o, const sim::ActuatorConfig& config) {
  const sim::ActuatorIdentification a = sim::identifyLockedActuator(config);
  sim::ForceLoopIdentificationOptions f120;
  f120.peakAmplitudeN = 120.0;
  const sim::ForceLoopIdentification loop120 = sim::identifyForceLoop(config, f120);
  sim::ForceLoopIdentificationOptions f20;
  f20.peakAmplitudeN = 20.0;
  f20.attenuationDb = 6.0;
  const sim::ForceLoopIdentification loop20 = sim::identifyForceLoop(config, f20);

  const identification::ArxFit& fit = a.selection.chosen;
  const identification::ArxModel& m = fit.model;
  nlohmann::json arx = {
      {"structure", "A(q) y = B(q) u + e; A = 1 + a1 q^-1 + ...; B = b0 q^-nk + ..."},
      {"input", "valve current about the trim [A]"},
      {"output", "measured force F_s [N]"},
      {"sample_time_s", m.sampleTime},
      {"na", m.orders.na},
      {"nb", m.orders.nb},
      {"nk", m.orders.nk},
      {"a", m.a},
      {"b", m.b},
      {"parameter_std_dev", fit.parameterStdDev},
      {"static_gain_n_per_a", m.staticGain()},
      {"fit_percent_estimation", fit.fitPercent},
      {"fit_percent_validation", a.selection.validationFitPercent},
      {"fit_definition", "simulation fit 100 (1 - ||y - y_sim|| / ||y - mean y||)"},
      {"final_prediction_error", fit.finalPredictionError},
      {"poles", complexList(m.poles())},
      {"zeros", complexList(m.zeros())}};
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& c : a.selection.candidates) {
    candidates.push_back({{"na", c.orders.na},
                          {"nb", c.orders.nb},
                          {"nk", c.orders.nk},
                          {"fit_percent_validation", c.validationFitPercent},
                          {"final_prediction_error", c.finalPredictionError},
                          {"aic", c.aic}});
  }
  arx["candidates"] = candidates;

  nlohmann::json summary = {
      {"arx_orders", {m.orders.na, m.orders.nb, m.orders.nk}},
      {"arx_fit_percent_validation", a.selection.validationFitPercent},
      {"phase_at_95hz_deg",
       {{"identified", a.identifiedPhaseAt95HzDeg},
        {"linear_blocks", a.linearBlocksPhaseAt95HzDeg},
        {"thesis_eq_2_14", a.thesisArxPhaseAt95HzDeg}}},
      {"worst_magnitude_deviation_to_185hz_db", a.worstMagnitudeDeviationDb},
      {"A3_open_loop_bandwidth_hz", {{"arx", number(a.openLoopBandwidthHz)}, {"target", {15, 25}}}},
      {"A4_bandwidth_3db_120n_hz",
       {{"measured", number(loop120.bandwidthHz)}, {"target", {80, 130}}}},
      {"A5_bandwidth_6db_20n_hz",
       {{"measured", number(loop20.bandwidthHz)}, {"target", {150, 240}}}},
      {"force_loop_margins_120n", marginsJson(loop120.loop.margins)},
      {"force_loop_margins_20n", marginsJson(loop20.loop.margins)}};

  std::cout << "identify actuator: ARX(na " << m.orders.na << ", nb " << m.orders.nb << ", nk "
            << m.orders.nk << "), simulation fit " << formatNumber(fit.fitPercent, 4)
            << " % (estimation), " << formatNumber(a.selection.validationFitPercent, 4)
            << " % (held out)\n"
            << "  phase at 95 Hz rel. DC: identified "
            << formatNumber(a.identifiedPhaseAt95HzDeg, 4) << " deg, linear blocks "
            << formatNumber(a.linearBlocksPhaseAt95HzDeg, 4) << " deg, eq. 2.14 "
            << formatNumber(a.thesisArxPhaseAt95HzDeg, 4) << " deg\n"
            << "  A3 open-loop -3 dB (ARX): " << formatNumber(a.openLoopBandwidthHz, 4)
            << " Hz (target 15-25)\n"
            << "  A4 proportional loop -3 dB, 120 N multisine: "
            << formatNumber(loop120.bandwidthHz, 4) << " Hz (target 80-130); phase margin "
            << formatNumber(loop120.loop.margins.phaseMarginDeg, 3) << " deg at "
            << formatNumber(loop120.loop.margins.gainCrossoverHz, 4) << " Hz, gain margin "
            << formatNumber(loop120.loop.margins.gainMarginDb, 3) << " dB\n"
            << "  A5 proportional loop -6 dB, 20 N multisine: "
            << formatNumber(loop20.bandwidthHz, 4) << " Hz (target 150-240)\n";
  if (o.outDir.empty()) return 0;
  const std::filesystem::path dir(o.outDir);
  std::filesystem::create_directories(dir);
  openFile(dir / "actuator_arx.json") << arx.dump(2) << "\n";
  openFile(dir / "actuator_summary.json") << summary.dump(2) << "\n";
  {
    std::ofstream csv = openFile(dir / "actuator_response.csv");
    csv << "frequency_hz,identified_db,identified_deg,linear_blocks_db,linear_blocks_deg,"
           "thesis_arx_db,thesis_arx_deg\n";
    for (const auto& p : a.comparison) {
      csv << p.frequencyHz << "," << db(p.identified) << "," << deg(p.identified) << ","
          << db(p.linearBlocks) << "," << deg(p.linearBlocks) << "," << db(p.thesisArx) << ","
          << deg(p.thesisArx) << "\n";
    }
  }
  writeResponseCsv(a.measured, dir / "actuator_h1.csv", 0.0);
  writeResponseCsv(loop120.measured, dir / "forceloop_response.csv", 0.0);
  std::cout << "  written to " << dir.string() << "\n";
  return 0;
}

int identifyJointCmd(const IdentifyOptions& o, const sim::JointSimulatorConfig& config) {
  const sim::JointIdentification j = sim::identifyJoint(config);
  nlohmann::json summary = {
      {"kp", j.kp},
      {"kd", j.kd},
      {"J11_worst_deviation_to_4hz_db", {{"measured", j.worstDeviationUpTo4HzDb}, {"target", 2.0}}},
      {"bandwidth_hz",
       {{"measured", number(j.bandwidthHz)}, {"design", number(j.designBandwidthHz)}}},
      {"measured_margins", marginsJson(j.loop.margins)},
      {"design_margins",
       {{"gain_crossover_hz", number(j.designGainCrossoverHz)},
        {"phase_margin_deg", number(j.designPhaseMarginDeg)}}}};
  std::cout << "identify joint: PD Kp " << formatNumber(j.kp, 4) << ", Kd " << formatNumber(j.kd, 4)
            << "\n  J11 worst |measured - ideal| up to 4 Hz: "
            << formatNumber(j.worstDeviationUpTo4HzDb, 3) << " dB (target <= 2)\n"
            << "  -3 dB bandwidth: measured " << formatNumber(j.bandwidthHz, 4) << " Hz, design "
            << formatNumber(j.designBandwidthHz, 4) << " Hz\n"
            << "  phase margin: measured " << formatNumber(j.loop.margins.phaseMarginDeg, 3)
            << " deg at " << formatNumber(j.loop.margins.gainCrossoverHz, 4) << " Hz, design "
            << formatNumber(j.designPhaseMarginDeg, 3) << " deg at "
            << formatNumber(j.designGainCrossoverHz, 4) << " Hz\n";
  if (o.outDir.empty()) return 0;
  const std::filesystem::path dir(o.outDir);
  std::filesystem::create_directories(dir);
  openFile(dir / "joint_summary.json") << summary.dump(2) << "\n";
  std::ofstream csv = openFile(dir / "joint_response.csv");
  csv << "frequency_hz,gain_db,phase_deg,coherence,ideal_db,ideal_deg\n";
  for (std::size_t k : identification::coherentBins(j.measured, 0.0)) {
    const double f = j.measured.frequencyHz[k];
    const std::complex<double> s(0.0, 2.0 * kPi * f);
    const std::complex<double> ideal = (j.kp + j.kd * s) / (s * s + j.kd * s + j.kp);
    csv << f << "," << db(j.measured.response[k]) << "," << deg(j.measured.response[k]) << ","
        << j.measured.coherence[k] << "," << db(ideal) << "," << deg(ideal) << "\n";
  }
  std::cout << "  written to " << dir.string() << "\n";
  return 0;
}

int identifySensors(const IdentifyOptions& o, sim::ActuatorConfig config) {
  const double trueTrim = sim::restCurrentOffset(config);
  config.controller.currentOffset = trueTrim + o.trimError;
  if (config.sensors.lvdtNoise == 0.0) config.sensors.lvdtNoise = 1.0e-5;
  if (config.sensors.forceNoise == 0.0) config.sensors.forceNoise = 0.5;
  const sim::SensorErrors errors{o.lvdtGain, o.lvdtOffset, o.forceOffset};
  const sim::SensorCalibrationResult r = sim::calibrateSensors(config, errors);
  nlohmann::json out = {
      {"lvdt_gain", estimate(r.lvdt.gain, "1")},
      {"lvdt_offset", estimate(r.lvdt.offset, "m")},
      {"load_cell_offset", estimate(r.forceOffset, "N")},
      {"load_cell_stiffness", estimate(r.stiffness.stiffness, "N/m")},
      {"valve_current_trim", estimate(r.valveTrim.currentOffset, "A")},
      {"valve_trim_before_a", r.trimInUseA},
      {"A14_residual_n",
       {{"before", r.residualBeforeN}, {"after", r.residualAfterN}, {"target", 1.0}}},
      {"truth",
       {{"lvdt_gain", o.lvdtGain},
        {"lvdt_offset", o.lvdtOffset},
        {"load_cell_offset", o.forceOffset},
        {"load_cell_stiffness", config.mechanics.sensorStiffness},
        {"valve_current_trim", trueTrim}}}};
  auto line = [](const char* what, const identification::Estimate& e, double truth,
                 const char* unit) {
    std::cout << "  " << what << ": " << formatNumber(e.value, 6) << " +- "
              << formatNumber(e.uncertainty, 2) << " " << unit << " (truth "
              << formatNumber(truth, 6) << ")\n";
  };
  std::cout << "identify sensors (simulated rig with known errors):\n";
  line("LVDT gain", r.lvdt.gain, o.lvdtGain, "");
  line("LVDT offset", r.lvdt.offset, o.lvdtOffset, "m");
  line("load-cell offset", r.forceOffset, o.forceOffset, "N");
  line("load-cell stiffness k_s", r.stiffness.stiffness, config.mechanics.sensorStiffness, "N/m");
  line("valve current trim", r.valveTrim.currentOffset, trueTrim, "A");
  std::cout << "  A14 residual at 0 N: " << formatNumber(r.residualBeforeN, 3) << " N with trim "
            << formatNumber(r.trimInUseA, 6) << " A, " << formatNumber(r.residualAfterN, 3)
            << " N after (target < 1 N)\n";
  if (o.outDir.empty()) return 0;
  const std::filesystem::path dir(o.outDir);
  std::filesystem::create_directories(dir);
  openFile(dir / "sensors.json") << out.dump(2) << "\n";
  std::cout << "  written to " << dir.string() << "\n";
  return 0;
}

// -- recorded runs on a rig backend -------------------------------------------------------------

std::string databaseFile(const std::string& requested) {
  const std::string path = requested.empty() ? db::defaultDatabasePath() : requested;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  return path;
}

// The experiment a procedure starts from: PD without feedforward (J11's conditions), at the
// parameter file's loop rate, on the backend.
hw::Experiment baseExperiment(const IdentifyOptions& o, const sim::JointSimulatorConfig& model) {
  hw::Experiment base;
  base.backend = o.backend;
  base.law = sim::standardControlLaw(model, ControllerKind::Pd, 0.71, false);
  base.loop.rateHz = 1.0 / model.controlPeriod;
  base.loop.asFastAsPossible = o.backend == "sim";
  return base;
}

std::unique_ptr<RigInterface> backendFor(const IdentifyOptions& o,
                                         const std::shared_ptr<const app::RigModel>& rigModel) {
  app::BackendOptions b;
  b.rig = rigModel;
  b.rigAddress = o.rigAddress;
  b.initialAngle = o.offset;
  return app::makeBackend(o.backend, b);
}

app::ProcedureOptions procedureOptions(const IdentifyOptions& o, const std::string& path,
                                       const std::string& notes) {
  app::ProcedureOptions p;
  p.session.databasePath = path;
  p.session.notes = notes;
  db::RunDatabase database(path);
  p.session.rigId = database.findOrAddRig(o.rig.empty() ? o.backend : o.rig);
  return p;
}

void saveIfAsked(const IdentifyOptions& o, const std::string& path, db::Calibration c) {
  if (!o.save) {
    std::cout << "  not saved (--save stores it as a calibration)\n";
    return;
  }
  db::RunDatabase database(path);
  db::CalibrationStore store(database);
  c.name += " " + db::nowIso8601().substr(0, 19);
  const db::ParameterSetId id = store.add(c);
  std::cout << "  saved as calibration " << id << " for rig '" << c.rig << "'\n";
}

int identifyJointRecorded(const IdentifyOptions& o,
                          const std::shared_ptr<const app::RigModel>& rigModel) {
  const sim::JointSimulatorConfig& model = *rigModel->simulator;
  const std::string path = databaseFile(o.db);
  app::JointIdentificationRunOptions options;
  options.offsetRad = o.offset;
  if (o.durationS > 0.0) {
    options.chirpDurationS = o.durationS;
    options.segmentSamples =
        segmentFor(o.durationS, 1.0 / model.controlPeriod, options.segmentSamples);
  }
  options.run = procedureOptions(o, path, "joint identification (chirp)");
  std::unique_ptr<RigInterface> rig = backendFor(o, rigModel);
  const hw::Experiment base = baseExperiment(o, model);
  const app::JointIdentificationRun j = app::runJointIdentification(base, *rig, options);
  std::cout << "identify joint: PD Kp " << formatNumber(base.law.pd.gains.kp, 4) << ", Kd "
            << formatNumber(base.law.pd.gains.kd, 4) << " on " << rig->name() << ", run "
            << j.session.run << " (chirp " << formatNumber(options.f0Hz, 3) << "-"
            << formatNumber(options.f1Hz, 3) << " Hz)\n  J11 worst |measured - ideal| up to 4 Hz: "
            << formatNumber(j.worstDeviationUpTo4HzDb, 3) << " dB (target <= 2)\n"
            << "  -3 dB bandwidth: measured "
            << (std::isfinite(j.bandwidthHz)
                    ? formatNumber(j.bandwidthHz, 4) + " Hz"
                    : "above " + formatNumber(options.f1Hz, 3) + " Hz (the chirp's end)")
            << ", design " << formatNumber(j.designBandwidthHz, 4) << " Hz\n"
            << "  phase margin: measured " << formatNumber(j.loop.margins.phaseMarginDeg, 3)
            << " deg at " << formatNumber(j.loop.margins.gainCrossoverHz, 4) << " Hz, design "
            << formatNumber(j.designPhaseMarginDeg, 3) << " deg at "
            << formatNumber(j.designGainCrossoverHz, 4) << " Hz\n";
  if (!o.outDir.empty()) {
    const std::filesystem::path dir(o.outDir);
    std::filesystem::create_directories(dir);
    writeResponseCsv(j.measured, dir / "joint_response.csv", 0.0);
    std::cout << "  written to " << dir.string() << "\n";
  }
  saveIfAsked(o, path, app::toCalibration(j, options, o.rig.empty() ? o.backend : o.rig));
  return 0;
}

int identifyForceLoopRecorded(const IdentifyOptions& o,
                              const std::shared_ptr<const app::RigModel>& rigModel) {
  const sim::JointSimulatorConfig& model = *rigModel->simulator;
  const std::string path = databaseFile(o.db);
  app::ForceLoopIdentificationRunOptions options;
  options.offsetRad = o.offset;
  if (o.durationS > 0.0) {
    options.durationS = o.durationS;
    options.segmentSamples =
        segmentFor(o.durationS, 1.0 / model.controlPeriod, options.segmentSamples);
  }
  options.run = procedureOptions(o, path, "force-loop identification (PRBS on the angle)");
  std::unique_ptr<RigInterface> rig = backendFor(o, rigModel);
  const app::ForceLoopIdentificationRun f =
      app::runForceLoopIdentification(baseExperiment(o, model), *rig, options);
  std::cout << "identify force-loop: in situ F_s / F_des on " << rig->name() << ", run "
            << f.session.run << "\n";
  for (int i = 0; i < 2; ++i) {
    std::cout << "  actuator " << i + 1 << ": " << f.coherentBins[i] << " coherent bins up to "
              << formatNumber(options.maxHz, 3) << " Hz;";
    // The response at a few frequencies, from the coherent bin nearest each.
    for (double at : {50.0, 100.0, 150.0, 200.0}) {
      std::size_t best = f.measured[i].frequencyHz.size();
      for (std::size_t k : identification::coherentBins(f.measured[i], options.minCoherence)) {
        if (best == f.measured[i].frequencyHz.size() ||
            std::abs(f.measured[i].frequencyHz[k] - at) <
                std::abs(f.measured[i].frequencyHz[best] - at)) {
          best = k;
        }
      }
      if (best == f.measured[i].frequencyHz.size()) continue;
      std::cout << " " << formatNumber(f.measured[i].frequencyHz[best], 4) << " Hz "
                << formatNumber(db(f.measured[i].response[best]), 3) << " dB "
                << formatNumber(deg(f.measured[i].response[best]), 3) << " deg;";
    }
    std::cout << "\n";
  }
  std::cout << "  (in situ: the arm moves with the forces, so this is not the locked piston's "
               "loop and no margins are read off it)\n";
  if (!o.outDir.empty()) {
    const std::filesystem::path dir(o.outDir);
    std::filesystem::create_directories(dir);
    writeResponseCsv(f.measured[0], dir / "forceloop1_response.csv", 0.0);
    writeResponseCsv(f.measured[1], dir / "forceloop2_response.csv", 0.0);
    std::cout << "  written to " << dir.string() << "\n";
  }
  saveIfAsked(o, path, app::toCalibration(f, options, o.rig.empty() ? o.backend : o.rig));
  return 0;
}

int identifyActuatorRecorded(const IdentifyOptions& o,
                             const std::shared_ptr<const app::RigModel>& rigModel) {
  const sim::JointSimulatorConfig& model = *rigModel->simulator;
  const std::string path = databaseFile(o.db);
  app::ActuatorIdentificationRunOptions options;
  options.run = procedureOptions(o, path, "locked-actuator identification (PRBS)");
  options.actuator = o.actuator - 1;
  options.fixtureConfirmed = o.fixtureFitted;
  // A backend other than the simulator does not say its trim: the parameter file's.
  if (o.backend != "sim") {
    options.trimA = sim::jointActuatorConfig(model, options.actuator).controller.currentOffset;
  }
  std::unique_ptr<RigInterface> rig = backendFor(o, rigModel);
  const app::ActuatorIdentificationRun a =
      app::runActuatorIdentification(baseExperiment(o, model), *rig, options);
  const identification::ArxFit& fit = a.selection.chosen;
  std::cout << "identify actuator: ARX(na " << fit.model.orders.na << ", nb " << fit.model.orders.nb
            << ", nk " << fit.model.orders.nk << "), simulation fit "
            << formatNumber(fit.fitPercent, 4) << " % (estimation), "
            << formatNumber(a.selection.validationFitPercent, 4) << " % (held out) on "
            << rig->name() << ", recorded run " << a.run
            << "\n  A3 open-loop -3 dB (ARX): " << formatNumber(a.openLoopBandwidthHz, 4)
            << " Hz (target 15-25)\n";
  saveIfAsked(o, path, app::toCalibration(a, options, o.rig.empty() ? o.backend : o.rig));
  return 0;
}

int runIdentify(const IdentifyOptions& o) {
  try {
    // The rig file read once (app::rigFilePath: --params, else RIGBENCH_PARAMETERS, else
    // resources/rig.toml): the model believed and the simulated rig are that one value.
    const std::shared_ptr<const app::RigModel> rigModel = app::loadRigModel(o.parameterFile);
    if (o.what == "force-loop") return identifyForceLoopRecorded(o, rigModel);
    if (!o.db.empty() && o.what == "joint") return identifyJointRecorded(o, rigModel);
    if (!o.db.empty() && o.what == "actuator") return identifyActuatorRecorded(o, rigModel);
    if (o.what == "actuator") return identifyActuator(o, rigModel->simulator->actuator);
    if (o.what == "joint") return identifyJointCmd(o, *rigModel->simulator);
    return identifySensors(o, rigModel->simulator->actuator);
  } catch (const app::ProcedureCancelled& e) {
    std::cerr << "rigbench-cli identify " << o.what << ": " << e.what() << "\n";
    return 5;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rigbench-cli identify " << o.what << ": " << e.what() << "\n";
    return 2;
  } catch (const std::runtime_error& e) {
    // The run did not complete or could not be fitted (its reason), or the backend lacks what the
    // procedure needs.
    std::cerr << "rigbench-cli identify " << o.what << ": " << e.what() << "\n";
    return o.db.empty() && o.what != "force-loop" ? 2 : 5;
  } catch (const std::exception& e) {
    std::cerr << "rigbench-cli identify " << o.what << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void addIdentifyCommand(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Identify the simulated rig: actuator (ARX, force loop), joint (PD response) or sensors "
      "(calibration and valve trim); with --db as recorded runs on a rig backend (joint, "
      "actuator: piston locked, valve current commanded directly; force-loop always)");
  cmd->add_option("what", o->what, "actuator | joint | force-loop | sensors")
      ->required()
      ->check(CLI::IsMember({"actuator", "joint", "force-loop", "sensors"}));
  cmd->add_option("--out", o->outDir, "Output folder (created) for the CSV and JSON files");
  cmd->add_option(
      "--params", o->parameterFile,
      "Rig parameter file (TOML; default RIGBENCH_PARAMETERS, else resources/rig.toml)");
  cmd->add_option("--lvdt-gain", o->lvdtGain, "sensors: the simulated LVDT's gain error")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--lvdt-offset", o->lvdtOffset, "sensors: the simulated LVDT's offset [m]");
  cmd->add_option("--force-offset", o->forceOffset, "sensors: the load cell's offset [N]");
  cmd->add_option("--trim-error", o->trimError, "sensors: error of the trim in use [A]");
  cmd->add_option("--db", o->db,
                  "Run database: run the procedure as a recorded run on --backend (default for "
                  "force-loop: " +
                      db::defaultDatabasePath(false) + ")");
  cmd->add_option("--backend", o->backend, "Rig backend of a recorded run: sim, emulator, comedi");
  cmd->add_option("--rig-address", o->rigAddress, "HOST:PORT of the rig emulator");
  cmd->add_option("--rig", o->rig, "Rig name in the database (default: the backend's name)");
  cmd->add_option("--offset", o->offset, "Operating angle of the joint and force-loop runs [rad]");
  cmd->add_option("--duration", o->durationS,
                  "Excitation of a recorded joint or force-loop run [s] (default 40 / 20)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--actuator", o->actuator, "actuator: the actuator excited (1 or 2)")
      ->check(CLI::Range(1, 2));
  cmd->add_flag("--fixture-fitted", o->fixtureFitted,
                "actuator: the locked-piston fixture is fitted (a backend that cannot lock)");
  cmd->add_flag("--save", o->save, "Store the identified model as a calibration in the database");
  cmd->callback([o]() { throw CLI::RuntimeError(runIdentify(*o)); });
}

}  // namespace rigbench::cli
