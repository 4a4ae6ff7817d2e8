// rig-emulator: the rig's embedded controller card on the network (docs/protocol.md).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "app/emulator/rigEmulator.h"
#include "app/session/rigBackends.h"
#include "sim/jointConfig.h"

namespace {

std::atomic<bool> gStop{false};

extern "C" void onSignal(int) { gStop.store(true); }  // lock-free atomic: async-signal-safe

// The emulator's whole life; main() only keeps an exception from escaping it.
int runEmulator(int argc, char** argv) {
  using rigbench::emulator::EmulatorConfig;
  CLI::App app{
      "rig-emulator: plays the rig's embedded controller card. Runs the joint simulator against "
      "its own real-time clock (absolute deadlines), sends a sensor frame each period to the "
      "workbench that armed it and applies its newest command frame; zero force when disarmed "
      "or when commands stop for --command-timeout. Speaks the rig link protocol over UDP "
      "(docs/protocol.md). Prints 'rig-emulator listening on ADDRESS:PORT' once bound; stops "
      "cleanly on SIGINT or SIGTERM. Its model, effects, noise and faults are its own: the "
      "workbench sees none of them."};
  std::string params;  // empty: rigbench::app::rigFilePath(""), the one default-path rule
  std::string effects;
  double rateHz = 0.0;
  double lvdtNoise = -1.0;
  std::int64_t seed = -1;
  std::int64_t faultSeed = -1;
  EmulatorConfig config;
  app.add_option("--params", params,
                 "Rig model (TOML; default RIGBENCH_PARAMETERS, else resources/rig.toml)");
  app.add_option("--effects", effects,
                 "Unmodelled effects to switch on, comma-separated: backlash, "
                 "supply_pressure_drop, mount_compliance, piston_friction, sensor_errors, "
                 "transport_delay, resonance, lvdt_noise, all (default: as the model file says)");
  app.add_option("--seed", seed, "Seed of the sensor noise (default: the model file's)");
  app.add_option("--lvdt-noise", lvdtNoise, "LVDT noise standard deviation [m]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rate", rateHz,
                 "Control rate [Hz] (default: the model's controlPeriod, 1 kHz); the period must "
                 "be a whole multiple of the plant period")
      ->check(CLI::PositiveNumber);
  app.add_option("--initial-angle", config.initialAngle, "Arm angle at rest at start-up [rad]");
  app.add_option("--bind", config.bindAddress, "IPv4 address to bind")->capture_default_str();
  app.add_option("--port", config.port, "UDP port; 0: pick a free one (printed)")
      ->capture_default_str();
  app.add_option("--command-timeout", config.commandTimeout,
                 "Zero force when no command arrived for this long [s]")
      ->capture_default_str();
  app.add_option("--session-timeout", config.sessionTimeout,
                 "End the session when the workbench was silent this long [s]")
      ->capture_default_str();
  app.add_option("--priority", config.priority, "SCHED_FIFO priority of the loop; 0: normal")
      ->capture_default_str();
  auto* faults = app.add_option_group("Fault injection", "Faults in the sensor stream (tests)");
  faults->add_option("--drop", config.faults.drop, "Probability that a frame is not sent")
      ->check(CLI::Range(0.0, 1.0));
  faults->add_option("--delay-ms", config.faults.delayMs, "Hold frames this long [ms] (<= 1000)")
      ->check(CLI::Range(0.0, 1000.0));
  faults
      ->add_option("--delay-p", config.faults.delayProbability,
                   "Probability that a frame is held --delay-ms (default 1: every frame)")
      ->check(CLI::Range(0.0, 1.0));
  faults
      ->add_option("--duplicate", config.faults.duplicate, "Probability that a frame is sent twice")
      ->check(CLI::Range(0.0, 1.0));
  faults
      ->add_option("--reorder", config.faults.reorder,
                   "Probability that a frame is sent after the next one")
      ->check(CLI::Range(0.0, 1.0));
  faults->add_option("--fault-seed", faultSeed, "Seed of the fault injection (default 1)");
  app.add_option("--max-valve-current", config.maxValveCurrent,
                 "Valve-current limit [A] of the valve-current command mode (default 0.5)")
      ->check(CLI::Range(1e-3, 65.0));
  CLI11_PARSE(app, argc, argv);

  try {
    // The rig file read once: the simulated joint and the actuators' force limits of one text.
    const std::shared_ptr<const rigbench::app::RigModel> model =
        rigbench::app::loadRigModel(params);
    params = model->path;
    config.rig = *model->simulator;
    config.maxPushForce = model->limits.maxPushForce;
    config.maxPullForce = model->limits.maxPullForce;
    rigbench::emulator::enableEffects(effects, &config.rig.effects);
    if (seed >= 0) config.rig.sensors.seed = static_cast<std::uint64_t>(seed);
    if (lvdtNoise >= 0.0) config.rig.sensors.lvdtNoise = lvdtNoise;
    if (rateHz > 0.0) config.rig.controlPeriod = 1.0 / rateHz;
    if (faultSeed >= 0) config.faults.seed = static_cast<std::uint64_t>(faultSeed);
    rigbench::emulator::RigEmulator emulator(config);

    struct sigaction action {};
    action.sa_handler = onSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);

    const std::string warning = emulator.setUpScheduling();
    if (!warning.empty()) std::cerr << "rig-emulator: warning: " << warning << "\n";
    std::cout << "rig-emulator listening on " << emulator.address() << std::endl;
    std::cerr << "rig-emulator: period " << config.rig.controlPeriod * 1e3 << " ms, model "
              << params << (effects.empty() ? "" : ", effects " + effects) << "\n";
    emulator.run(gStop);
    const auto s = emulator.statistics();
    std::cerr << "rig-emulator: stopped after " << s.periods << " periods (" << s.overruns
              << " overruns); " << s.sessions << " sessions, " << s.framesSent << " frames sent, "
              << s.framesDropped << " dropped, " << s.framesDelayed << " delayed, "
              << s.framesDuplicated << " duplicated, " << s.framesReordered << " reordered; "
              << s.commandsApplied << " commands applied (" << s.commandsClamped
              << " clamped to the force limits), " << s.commandsStale << " stale, "
              << s.commandTimeouts << " periods at zero force for a command timeout; "
              << s.malformed << " malformed, " << s.refused << " refused\n";
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rig-emulator: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rig-emulator: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Building the option parser allocates (std::bad_alloc) before any handler of runEmulator's.
  try {
    return runEmulator(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rig-emulator: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "rig-emulator: unknown error\n");
  }
  return 3;
}
