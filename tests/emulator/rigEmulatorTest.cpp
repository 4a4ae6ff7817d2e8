// The rig-emulator's card logic in-process: a RigEmulator on its own thread (port 0) and
// hw::NetworkedRig workbenches talking to it over loopback.
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "app/emulator/rigEmulator.h"
#include "hw/experiment.h"
#include "hw/networkedRig.h"
#include "sim/actuatorConfig.h"

namespace rigbench::emulator {
namespace {

EmulatorConfig defaultConfig() {
  EmulatorConfig c;
  c.rig = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  c.port = 0;
  return c;
}

/// An emulator running on a thread for the lifetime of the object.
class RunningEmulator {
 public:
  explicit RunningEmulator(const EmulatorConfig& config) : emulator_(config) {
    thread_ = std::thread([this] { emulator_.run(stop_); });
  }
  ~RunningEmulator() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  RigEmulator& emulator() { return emulator_; }
  hw::NetworkedRigConfig rigConfig() const {
    hw::NetworkedRigConfig c;
    c.port = emulator_.port();
    return c;
  }

 private:
  RigEmulator emulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Reads and writes `force` every millisecond for `seconds` (a crude 1 kHz loop).
int drive(hw::NetworkedRig& rig, double seconds, double force, bool write = true) {
  SensorFrame frame;
  std::uint64_t last = 0;
  int fresh = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (rig.read(&frame) == Status::Ok && frame.sequence != last) {
      last = frame.sequence;
      ++fresh;
      CommandFrame c;
      c.force = {force, force};
      if (write) rig.write(c);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return fresh;
}

TEST(RigEmulator, AWorkbenchArmsReceivesFramesAndItsCommandsAreApplied) {
  RunningEmulator card(defaultConfig());
  hw::NetworkedRig rig(card.rigConfig());
  ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
  const int fresh = drive(rig, 0.3, 10.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the last commands land
  const EmulatorStatistics e = card.emulator().statistics();
  const hw::LinkStatistics l = rig.statistics();
  // Of about 300 periods; the reading thread runs at normal priority on a shared, loaded VM.
  EXPECT_GT(fresh, 30);
  EXPECT_EQ(e.sessions, 1u);
  EXPECT_EQ(e.commandsApplied, l.commandsSent);
  EXPECT_EQ(e.commandsStale, 0u);
  EXPECT_EQ(l.lost, 0u);  // nothing injected: loopback loses nothing
  EXPECT_EQ(l.duplicate + l.outOfOrder + l.malformed, 0u);
  EXPECT_GE(e.framesSent, l.framesReceived);
}

TEST(RigEmulator, ASecondWorkbenchIsRefusedAsBusyWhileTheFirstHoldsTheSession) {
  RunningEmulator card(defaultConfig());
  hw::NetworkedRig first(card.rigConfig());
  ASSERT_EQ(first.arm(), Status::Ok) << first.armError();
  hw::NetworkedRig second(card.rigConfig());
  EXPECT_EQ(second.arm(), Status::Error);
  EXPECT_NE(second.armError().find("refused: busy"), std::string::npos) << second.armError();
  // Once the first disarms (the session ends), the second may arm.
  first.disarm();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(second.arm(), Status::Ok) << second.armError();
}

TEST(RigEmulator, CommandsThatStopArriveMeanZeroForceAfterTheCommandTimeout) {
  EmulatorConfig config = defaultConfig();
  config.commandTimeout = 0.02;
  RunningEmulator card(config);
  hw::NetworkedRig rig(card.rigConfig());
  ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
  drive(rig, 0.05, 5.0);
  const std::uint64_t before = card.emulator().statistics().commandTimeouts;
  drive(rig, 0.2, 5.0, false);  // reading only: heartbeats keep the session, no commands
  // About 180 of the 200 periods are past the 20 ms command timeout.
  EXPECT_GT(card.emulator().statistics().commandTimeouts, before + 100);
}

TEST(RigEmulator, InjectedDropsAreTheWorkbenchsLostFrames) {
  EmulatorConfig config = defaultConfig();
  config.faults.drop = 0.3;
  config.faults.seed = 11;
  RunningEmulator card(config);
  hw::NetworkedRig rig(card.rigConfig());
  ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
  drive(rig, 0.3, 0.0);
  card.stop();
  SensorFrame frame;
  rig.read(&frame);  // the last frames in flight
  const std::uint64_t dropped = card.emulator().statistics().framesDropped;
  const std::uint64_t lost = rig.statistics().lost;
  EXPECT_GT(dropped, 50u);  // about 0.3 x 300
  // Drops during the handshake and after the last frame received are not gaps the rig can see
  // (a few, more if the test thread is descheduled during the handshake).
  EXPECT_LE(lost, dropped);
  EXPECT_GE(lost + 30, dropped);
}

TEST(RigEmulator, AStoppingEmulatorTellsItsWorkbenchWhichThenReadsError) {
  RunningEmulator card(defaultConfig());
  hw::NetworkedRig rig(card.rigConfig());
  ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
  drive(rig, 0.02, 0.0);
  card.stop();
  SensorFrame frame;
  EXPECT_EQ(rig.read(&frame), Status::Error);  // the Refuse(shutting down), at once
}

TEST(RigEmulator, TheHandshakeBeforeArmingKnowsTheRigsStateAndLeavesTheRigFreeToArm) {
  EmulatorConfig config = defaultConfig();
  config.initialAngle = 0.3;
  RunningEmulator card(config);
  hw::NetworkedRig rig(card.rigConfig());
  SensorFrame state;
  std::string error;
  ASSERT_EQ(hw::linkHandshake(rig, &error, &state), Status::Ok) << error;
  EXPECT_GT(state.sequence, 0u);  // a sensor frame of the rig: its state is known
  EXPECT_TRUE(std::isfinite(state.lvdt[0]) && std::isfinite(state.lvdt[1]));
  EXPECT_FALSE(rig.armed());  // nothing energised
  // The handshake ended its session: the run's arm is not refused as busy.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(rig.arm(), Status::Ok) << rig.armError();
}

TEST(RigEmulator, AWallClockRunStartsWithinTheLinkGraceAndCompletes) {
  RunningEmulator card(defaultConfig());  // the arm at rest at 0 rad, the trajectory's start
  hw::NetworkedRig rig(card.rigConfig());
  hw::Experiment e;
  e.backend = "emulator";
  e.law.controller = ControllerKind::Pd;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  hw::Telemetry telemetry;
  const hw::ExperimentResult r = hw::runExperiment(e, rig, telemetry);
  EXPECT_EQ(r.outcome, hw::RunOutcome::Completed) << hw::describe(r.trip) << " " << r.warning;
  EXPECT_EQ(e.limits.linkStartupGrace, 0.25);
}

/// The first fresh sensor frame of an armed rig (waits up to 1 s).
SensorFrame firstFrame(hw::NetworkedRig& rig) {
  SensorFrame frame;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < end) {
    if (rig.read(&frame) == Status::Ok && frame.sequence != 0) return frame;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  throw std::runtime_error("no sensor frame within 1 s");
}

// Issue 12: one CommandFrame of 1e6 N left the emulator unusable (the arm coasted past the
// stroke and every later run tripped at tick 0). The card clamps every command to the
// actuators' limits, and each session starts with the arm at rest at the initial angle.
TEST(RigEmulator, AHugeCommandIsClampedAndTheNextSessionStartsAtRestWhereTheFirstDid) {
  RunningEmulator card(defaultConfig());
  SensorFrame before;
  {
    hw::NetworkedRig rig(card.rigConfig());
    ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
    before = firstFrame(rig);
    drive(rig, 0.3, 1e6);
    rig.disarm();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GT(card.emulator().statistics().commandsClamped, 10u);
  hw::NetworkedRig next(card.rigConfig());
  ASSERT_EQ(next.arm(), Status::Ok) << next.armError();
  const SensorFrame after = firstFrame(next);
  // At rest at the same angle: the same LVDT readings within a few quantisation steps (the
  // stroke is +-36.5 mm; 0.3 s at full push drives the arm to its end).
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(after.lvdt[i], before.lvdt[i], 2e-4) << "actuator " << i + 1;
    EXPECT_NEAR(after.force[i], before.force[i], 5.0) << "actuator " << i + 1;
  }
}

/// Reads and writes valve currents every millisecond for `seconds`; returns the newest frame.
SensorFrame driveCurrents(hw::NetworkedRig& rig, double seconds, double i1, double i2) {
  SensorFrame frame, newest;
  std::uint64_t last = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (rig.read(&frame) == Status::Ok && frame.sequence != last) {
      last = frame.sequence;
      newest = frame;
      CommandFrame c;
      c.mode = CommandMode::ValveCurrent;
      c.valveCurrent = {i1, i2};
      rig.write(c);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return newest;
}

TEST(RigEmulator, AnnouncesItsValveCurrentLimitLocksPistonsAndAppliesClampedValveCurrents) {
  EmulatorConfig config = defaultConfig();
  config.maxValveCurrent = 0.4;
  RunningEmulator card(config);
  hw::NetworkedRig rig(card.rigConfig());
  EXPECT_EQ(rig.valveCurrentLimit(), 0.0);  // unknown before the handshake
  EXPECT_NE(rig.valveCurrentMissing().find("has not answered yet"), std::string::npos);
  ASSERT_EQ(hw::linkHandshake(rig, nullptr), Status::Ok) << rig.armError();
  EXPECT_DOUBLE_EQ(rig.valveCurrentLimit(), 0.4);
  ASSERT_EQ(rig.lockPistons(PistonLock{{true, true}}, nullptr), Status::Ok);
  ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
  const double q = config.rig.actuator.controller.currentResolution;
  SensorFrame f = driveCurrents(rig, 0.3, -0.15, 0.25);
  EXPECT_TRUE(rig.pistonLock().locked[0]);  // confirmed by the card's frames
  EXPECT_TRUE(rig.pistonLock().locked[1]);
  EXPECT_NEAR(f.valveCurrent[0], -0.15, q / 2 + 1e-12);
  EXPECT_NEAR(f.valveCurrent[1], 0.25, q / 2 + 1e-12);
  // Beyond the card's limit: clamped at the workbench and again at the card.
  f = driveCurrents(rig, 0.2, -3.0, 3.0);
  EXPECT_NEAR(f.valveCurrent[0], -0.4, q);
  EXPECT_NEAR(f.valveCurrent[1], 0.4, q);
  rig.disarm();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(card.emulator().statistics().lockChanges, 1u);
}

TEST(RigEmulator, ValveCurrentsWithoutALockedPistonAreHeldAtZeroForce) {
  RunningEmulator card(defaultConfig());
  hw::NetworkedRig rig(card.rigConfig());
  ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
  const SensorFrame f = driveCurrents(rig, 0.3, 0.3, 0.3);
  // The joint takes force set-points only: the card's force loops hold zero force, near the
  // trim current (about -0.17 A), not the 0.3 A asked for.
  EXPECT_LT(std::abs(f.force[0]), 5.0);
  EXPECT_GT(std::abs(f.valveCurrent[0] - 0.3), 0.3);
  EXPECT_FALSE(rig.pistonLock().locked[0]);
}

TEST(RigEmulator, AnOldProtocolVersionIsNamedInTheHandshakeError) {
  // A version-1 card: answers every datagram with a version-1 refusal.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  std::atomic<bool> stop{false};
  std::thread old([&] {
    while (!stop.load()) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0) continue;
      std::uint8_t in[512];
      sockaddr_in from{};
      socklen_t fromLength = sizeof from;
      const ssize_t n =
          ::recvfrom(fd, in, sizeof in, 0, reinterpret_cast<sockaddr*>(&from), &fromLength);
      if (n < 8) continue;
      hw::udp::Packet refuse;
      refuse.type = hw::udp::PacketType::Refuse;
      refuse.reason = hw::udp::RefuseReason::VersionMismatch;
      std::uint8_t out[hw::udp::kMaxPacketSize];
      std::size_t size = 0;
      hw::udp::encode(refuse, out, sizeof out, &size);
      out[4] = 1;  // what a version-1 card sends
      ::sendto(fd, out, size, 0, reinterpret_cast<sockaddr*>(&from), fromLength);
    }
  });
  hw::NetworkedRigConfig c;
  c.port = ntohs(address.sin_port);
  c.armTimeout = 0.2;
  hw::NetworkedRig rig(c);
  std::string error;
  EXPECT_EQ(hw::linkHandshake(rig, &error), Status::Error);
  EXPECT_NE(error.find("speaks link protocol version 1, this workbench version 2"),
            std::string::npos)
      << error;
  EXPECT_EQ(rig.arm(), Status::Error);
  EXPECT_NE(rig.armError().find("version 1"), std::string::npos) << rig.armError();
  stop.store(true);
  old.join();
  ::close(fd);
}

TEST(RigEmulator, BadConfigurationAndUnknownEffectsAreRefusedNamingThem) {
  EmulatorConfig c = defaultConfig();
  c.bindAddress = "localhost";
  c.faults.drop = 1.5;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("bindAddress"), std::string::npos) << error;
  EXPECT_NE(error.find("faults.drop = 1.5"), std::string::npos) << error;
  EXPECT_THROW(RigEmulator{c}, std::invalid_argument);

  sim::UnmodelledEffectsConfig effects;
  enableEffects("backlash,lvdt_noise", &effects);
  EXPECT_TRUE(effects.backlash.enabled);
  EXPECT_TRUE(effects.lvdtNoise.enabled);
  EXPECT_FALSE(effects.resonance.enabled);
  try {
    enableEffects("backlash,wobble", &effects);
    ADD_FAILURE() << "an unknown effect was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'wobble'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("piston_friction"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench::emulator
