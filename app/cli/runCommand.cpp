#include "app/cli/runCommand.h"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/cli/optionChecks.h"
#include "app/cli/textFormat.h"
#include "app/session/calibrationInUse.h"
#include "app/session/experimentSession.h"
#include "app/session/rigBackends.h"
#include "db/runDatabase.h"
#include "hw/experiment.h"
#include "hw/networkedRig.h"
#include "hw/trajectorySpec.h"

namespace rigbench::cli {

namespace {

struct RunOptions {
  std::string config;
  std::string backend = "sim";
  bool backendGiven = false;  ///< --backend on the command line (else the file's backend, or sim)
  std::string rigAddress = "127.0.0.1:47800";
  std::string daqMap;
  std::string parameterFile;
  std::string controller;
  std::string allocation;
  std::string trajectory;
  double duration = 0.0;
  double rateHz = 0.0;
  double preloadN = -1.0;
  double faN = -1.0;
  double inertiaEstimate = 0.0;
  double initialAngle = 0.0;
  bool initialAngleGiven = false;  // else the trajectory's start
  bool noFeedforward = false;
  bool realtime = false;
  bool noRecord = false;
  bool overrideDesignCheck = false;
  bool moveToStart = false;
  std::string db;
  std::string notes;
  std::vector<std::string> tags;
  std::string writeConfig;
};

app::ExperimentSession* gSession = nullptr;

extern "C" void onInterrupt(int) {
  // One atomic store: async-signal-safe.
  if (gSession != nullptr) gSession->abort();
}

std::string readFile(const std::string& path) {
  // A device (/dev/zero) or a huge file is refused before it is read.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument("--config " + path + ": not a regular file");
  }
  if (std::filesystem::file_size(path, ec) > hw::kMaxExperimentJsonBytes) {
    throw std::invalid_argument("--config " + path + ": larger than the " +
                                std::to_string(hw::kMaxExperimentJsonBytes) +
                                " bytes an experiment file may have");
  }
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read the experiment file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The experiment of the options on the rig `rig`: the controller starts from the rig's numbers
/// (app::applyRigModel()); what the --config file gives, then every flag, overrides them.
hw::Experiment buildExperiment(const RunOptions& o, const app::RigModel& rig) {
  hw::Experiment e;
  app::applyRigModel(rig, &e);
  if (!o.config.empty()) e = hw::experimentFromJson(readFile(o.config), e);
  // The file's backend is honoured; --backend, like every flag, overrides the file.
  if (o.config.empty() || o.backendGiven) e.backend = o.backend;
  if (!o.controller.empty()) {
    if (o.controller == "pd") {
      e.law.controller = ControllerKind::Pd;
    } else if (o.controller == "pid") {
      e.law.controller = ControllerKind::RobustPid;
    } else if (o.controller == "hinf") {
      e.law.controller = ControllerKind::HInfLead;
    } else {
      throw std::invalid_argument("--controller = '" + o.controller + "': use pd, pid or hinf");
    }
  }
  if (!o.allocation.empty()) {
    if (o.allocation == "min_2norm") {
      e.law.allocation = AllocationKind::MinimumTwoNorm;
    } else if (o.allocation == "min_infnorm") {
      e.law.allocation = AllocationKind::MinimumInfinityNorm;
    } else {
      throw std::invalid_argument("--allocation = '" + o.allocation +
                                  "': use min_2norm or min_infnorm");
    }
  }
  if (o.duration > 0.0) e.loop.duration = o.duration;
  if (o.rateHz > 0.0) {
    e.loop.rateHz = o.rateHz;
    e.law.pid.sampleTime = e.law.hinf.sampleTime = e.law.velocity.sampleTime = 1.0 / o.rateHz;
  }
  if (o.preloadN >= 0.0) e.law.preloadN = o.preloadN;
  if (o.faN >= 0.0) e.law.variableBandwidthFaN = o.faN;
  if (o.inertiaEstimate > 0.0) {
    e.law.pd.inertiaEstimate = e.law.pid.inertiaEstimate = e.law.hinf.inertiaEstimate =
        o.inertiaEstimate;
  }
  if (o.noFeedforward)
    e.law.pd.feedforward = e.law.pid.feedforward = e.law.hinf.feedforward = false;
  if (!o.trajectory.empty() && !hw::trajectoryKindFromString(o.trajectory, &e.trajectory.kind)) {
    throw std::invalid_argument("--trajectory = '" + o.trajectory +
                                "': use standard, via_points, step, sinusoid, chirp or prbs");
  }
  if (o.overrideDesignCheck) e.overrideDesignCheck = true;
  if (o.moveToStart) e.loop.moveToStart = true;
  // The sim backend runs in lockstep: as fast as possible unless the wall clock is asked for.
  // Every other backend (a rig on its own clock) runs on the wall clock.
  e.loop.asFastAsPossible = !o.realtime && e.backend == "sim";
  return e;
}

void printResult(const app::SessionResult& r, std::ostream& out) {
  const hw::ExperimentResult& x = r.result;
  out << "outcome      " << hw::toString(x.outcome);
  if (x.trip.tripped()) out << ": " << hw::describe(x.trip);
  out << "\nticks        " << x.ticks << " (" << formatNumber(x.runTime, 6) << " s at "
      << formatNumber(x.rateHz, 6) << " Hz" << (x.asFastAsPossible ? ", as fast as possible" : "")
      << ")\n";
  if (x.jitter.samples > 0) {
    out << "jitter       p50 " << formatNumber(x.jitter.p50 * 1e6, 4) << " us, p99 "
        << formatNumber(x.jitter.p99 * 1e6, 4) << " us, p99.9 "
        << formatNumber(x.jitter.p999 * 1e6, 4) << " us, max "
        << formatNumber(x.jitter.max * 1e6, 4) << " us (" << x.jitter.samples << " wake-ups)\n";
  } else {
    out << "jitter       not measured (lockstep run without the wall clock)\n";
  }
  out << "overruns     " << x.overruns << " (" << x.skippedPeriods << " periods skipped)\n";
  // One count of what the recording misses (as stored), then each telemetry ring's own.
  out << "drops        " << r.recordingDrops << " frames missing from the recording (telemetry";
  for (const auto& d : x.drops) out << " " << d.name << " " << d.drops << ";";
  out << " recorder ring " << r.recorderDrops << ")\n";
  out << "stale ticks  " << x.staleFrames
      << " (no fresh sensor frame: nothing commanded, recorded as gaps)\n";
  if (!x.warning.empty()) out << "warning      " << x.warning << "\n";
  if (r.run != 0) {
    out << "recorded     run " << r.run << " ("
        << (x.outcome == hw::RunOutcome::Refused ? "refused, with the reason"
                                                 : std::to_string(r.framesRecorded) + " frames")
        << ")\n";
  }
}

/// The link's counters after a run on a networked rig (nothing for other backends).
void printLink(const RigInterface& rig, std::ostream& out) {
  const auto* net = dynamic_cast<const hw::NetworkedRig*>(&rig);
  if (net == nullptr) return;
  if (!net->armError().empty()) out << "rig          " << net->armError() << "\n";
  const hw::LinkStatistics l = net->statistics();
  out << "link         " << l.framesReceived << " frames received, " << l.lost << " lost, "
      << l.late << " late, " << l.duplicate << " duplicate, " << l.outOfOrder << " out-of-order, "
      << l.malformed << " malformed; " << l.commandsSent << " commands sent, " << l.sendFailures
      << " send failures\n";
  out << "link timing  max transit " << formatNumber(l.maxTransit * 1e3, 4)
      << " ms, handshake round trip " << formatNumber(l.handshakeRoundTrip * 1e3, 4)
      << " ms, clock offset " << formatNumber(l.clockOffset, 6) << " s\n";
  if (l.safeStateUnixTime > 0.0) {
    // Unix times with microseconds, so a test can compare them with a kill's time stamp.
    std::ostringstream times;
    times.setf(std::ios::fixed);
    times.precision(6);
    times << "link times   last frame at unix " << l.lastFrameUnixTime << " s, safe state at unix "
          << l.safeStateUnixTime << " s\n";
    out << times.str();
  }
}

int runRun(const RunOptions& o) {
  try {
    // The rig file, read once: the controller's numbers and the simulated plant both come from
    // this value (no other read of the file on the run path).
    const std::shared_ptr<const app::RigModel> rigModel = app::loadRigModel(o.parameterFile);
    hw::Experiment experiment = buildExperiment(o, *rigModel);
    std::string error;
    if (!experiment.isValid(&error)) throw std::invalid_argument(error);
    app::SessionOptions options;
    if (!o.noRecord) options.databasePath = o.db.empty() ? db::defaultDatabasePath() : o.db;
    // The controller runs with the kinematic calibration in use on this rig (the backend's name,
    // as `calibrate kinematics` stores it); the parameter file stays the simulated plant's truth.
    if (const auto calibration = app::applyCalibrationInUse(&experiment, &options)) {
      std::cerr << "run: controller geometry from calibration " << calibration->id << " ('"
                << calibration->name << "') in use on rig '" << calibration->rig << "'\n";
    }
    app::BackendOptions backendOptions;
    backendOptions.rig = rigModel;
    backendOptions.initialAngle =
        o.initialAngleGiven ? o.initialAngle
                            : hw::makeTrajectory(experiment.trajectory)->sample(0.0).position;
    backendOptions.forceLoop = experiment.forceLoop;
    backendOptions.rigAddress = o.rigAddress;
    backendOptions.daqMapFile = o.daqMap;
    // The sensor calibrations in use: readings corrected, k_s and the valve trim applied.
    const auto sensors = app::applySensorCalibrationsInUse(&experiment, &options, &backendOptions);
    if (sensors) {
      for (const db::Calibration& c : sensors->calibrations) {
        std::cerr << "run: sensors from calibration " << c.id << " ('" << c.name << "', "
                  << db::useKind(c) << ") in use on rig '" << c.rig << "'\n";
      }
      if (!sensors->note.empty()) std::cerr << "run: " << sensors->note << "\n";
    }
    if (!o.writeConfig.empty()) {
      std::ofstream file(o.writeConfig);
      file << hw::toJson(experiment) << "\n";
      if (!file) throw std::runtime_error("cannot write " + o.writeConfig);
    }
    std::unique_ptr<RigInterface> rig =
        app::withSensorCorrection(app::makeBackend(experiment.backend, backendOptions), sensors);

    options.rig = rigModel;  // the move is checked against the rig's actuators at arm
    options.notes = o.notes;
    options.tags = o.tags;
    options.progress = [&](double runTime, std::uint64_t ticks) {
      std::cerr << "\rrun: " << formatNumber(runTime, 4) << " / "
                << formatNumber(experiment.loop.duration, 4) << " s, " << ticks << " ticks"
                << std::flush;
    };
    if (!options.databasePath.empty()) {
      const auto parent = std::filesystem::path(options.databasePath).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent);
    }
    std::cerr << "run: '" << experiment.name << "', " << toString(experiment.law.controller)
              << " on " << rig->name() << " for " << formatNumber(experiment.loop.duration)
              << " s (Ctrl-C aborts)\n";
    app::ExperimentSession session(experiment, *rig, options);
    gSession = &session;
    std::signal(SIGINT, onInterrupt);
    const app::SessionResult result = session.run();
    std::signal(SIGINT, SIG_DFL);
    gSession = nullptr;
    std::cerr << "\n";
    printResult(result, std::cout);
    printLink(app::unwrappedBackend(*rig), std::cout);
    switch (result.result.outcome) {
      case hw::RunOutcome::Completed:
        return 0;
      case hw::RunOutcome::Aborted:
        return 5;
      case hw::RunOutcome::Tripped:
        return 6;
      case hw::RunOutcome::Refused:
        return 7;
    }
    return 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rigbench-cli run: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rigbench-cli run: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace

void addRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run an experiment on a rig backend and record it");
  cmd->add_option("--config", o->config, "Experiment configuration (JSON, rigbench-experiment/1)")
      ->check(CLI::ExistingFile);
  std::string backends;
  for (const app::BackendChoice& b : app::availableBackends()) {
    backends += (backends.empty() ? "" : ", ") + b.name;
  }
  cmd->add_option("--backend", o->backend,
                  "Backend: " + backends +
                      " (emulator: a running rig-emulator at --rig-address, on the wall clock)")
      ->capture_default_str();
  cmd->add_option("--rig-address", o->rigAddress, "HOST:PORT of the rig-emulator")
      ->capture_default_str();
  cmd->add_option("--daq-map", o->daqMap,
                  "Channel and scale map of the DAQ card for --backend comedi (TOML; default "
                  "resources/comedi.toml)");
  cmd->add_option(
      "--params", o->parameterFile,
      "Rig parameter file (TOML; default RIGBENCH_PARAMETERS, else resources/rig.toml), "
      "read once: the simulated plant and the controller's geometry, force clip, load "
      "cells and design-check inertia");
  cmd->add_option("--controller", o->controller, "pd, pid or hinf");
  cmd->add_option("--allocation", o->allocation, "min_2norm or min_infnorm");
  cmd->add_option("--trajectory", o->trajectory,
                  "standard, via_points, step, sinusoid, chirp, prbs");
  cmd->add_option("--duration", o->duration, "Run time [s]")
      ->check(finiteNumber(NumberRule::Positive));
  cmd->add_option("--rate", o->rateHz, "Control rate [Hz], up to 5000")
      ->check(finiteNumber(NumberRule::Positive));
  cmd->add_option("--preload", o->preloadN, "Pre-load along the null space [N]")
      ->check(finiteNumber(NumberRule::NonNegative));
  cmd->add_option("--fa", o->faN, "Variable-bandwidth lower force bound F_a [N] (0: off)")
      ->check(finiteNumber(NumberRule::NonNegative));
  cmd->add_option("--inertia-estimate", o->inertiaEstimate, "I^ of the controllers [kg m^2]")
      ->check(finiteNumber(NumberRule::Positive));
  cmd->add_option_function<double>(
         "--initial-angle",
         [o](const double& angle) {
           o->initialAngle = angle;
           o->initialAngleGiven = true;
         },
         "Simulated arm's angle at rest at the start [rad] (default: the trajectory's start)")
      ->check(finiteNumber(NumberRule::Any));
  cmd->add_flag("--no-feedforward", o->noFeedforward, "Do not feed gamma_des'' forward");
  cmd->add_flag("--realtime", o->realtime,
                "Run on the wall clock (else lockstep, as fast as possible)");
  cmd->add_flag("--override-design-check", o->overrideDesignCheck,
                "Run a design that fails the sampled-loop check (unstable at the loop rate, or a "
                "crossover beyond 0.2 pi/T); the override is recorded with the run");
  cmd->add_flag("--move-to-start", o->moveToStart,
                "An arm away from the trajectory's start (beyond loop.startTolerance, 0.01 rad) is "
                "moved there first at up to loop.moveToStartVelocity (0.1 rad/s), extending the "
                "run, instead of being refused");
  cmd->add_option("--db", o->db, "Run database (default: " + db::defaultDatabasePath(false) + ")")
      ->check(nonEmptyPath());
  cmd->add_flag("--no-record", o->noRecord, "Do not record the run");
  cmd->add_option("--notes", o->notes, "Notes stored with the run");
  cmd->add_option("--tag", o->tags, "Tag stored with the run (repeatable)");
  cmd->add_option("--write-config", o->writeConfig, "Write the effective configuration (JSON)");
  cmd->callback([o, cmd]() {
    o->backendGiven = cmd->count("--backend") > 0;
    throw CLI::RuntimeError(runRun(*o));
  });
}

}  // namespace rigbench::cli
