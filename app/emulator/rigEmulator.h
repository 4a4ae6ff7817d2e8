#pragma once
/// @file rigEmulator.h
/// The rig's embedded controller card, emulated: the joint simulator run against its own
/// real-time clock (absolute deadlines on CLOCK_MONOTONIC), a sensor frame sent to the connected
/// workbench each period, the newest command frame applied, zero force as its own safe state.
/// Speaks the rig link protocol (hw/udpProtocol.h, docs/protocol.md); faults (loss, delay,
/// duplicates, reordering) can be injected into its sensor stream for tests. The library behind
/// the `rig-emulator` executable (app/emulator/main.cpp).

#include <atomic>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <netinet/in.h>

#include "hw/udpProtocol.h"
#include "sim/jointConfig.h"
#include "sim/jointSimulator.h"
#include "sim/simulatedRig.h"

namespace rigbench::emulator {

/// Faults injected into the sensor frames the emulator sends (not into control packets). Each
/// frame is decided independently with a generator seeded by `seed`.
struct FaultInjection {
  double drop = 0.0;              ///< probability in [0, 1] that a frame is not sent
  double delayMs = 0.0;           ///< [ms] in [0, 1000]: hold a frame this long before sending
  double delayProbability = 1.0;  ///< probability in [0, 1] that a frame is held delayMs
  double duplicate = 0.0;         ///< probability in [0, 1] that a frame is sent twice
  double reorder = 0.0;           ///< probability in [0, 1] that a frame is sent after the next one
  std::uint64_t seed = 1;
};

/// Everything the emulator runs with; the workbench sees none of it.
struct EmulatorConfig {
  sim::JointSimulatorConfig rig;  ///< the rig model; its controlPeriod is the emulator's period
  double initialAngle = 0.0;      ///< [rad] the arm at rest at start-up and at each session
  /// [A] > 0: the valve-current limit of CommandMode::ValveCurrent (absolute: the trim, about
  /// -0.17 A, included), announced in the Hello reply;
  /// every commanded current is clamped to +-this at the card (and to the valves' saturation).
  double maxValveCurrent = 0.5;
  /// [N] > 0 and < 0: the actuators' force limits ([actuator_limits] of the rig file). Every
  /// commanded force is clamped to [maxPullForce, maxPushForce] at the card, whatever the
  /// workbench sends (its own clip is not trusted).
  double maxPushForce = 900.0;
  double maxPullForce = -700.0;
  std::string bindAddress = "127.0.0.1";  ///< numeric IPv4 address to bind
  int port = hw::udp::kDefaultPort;       ///< UDP port in [0, 65535]; 0: the kernel picks one
  /// [s] > 0: zero force when no command frame arrived for this long while armed.
  double commandTimeout = 0.05;
  /// [s] > 0: the session ends (disarmed, streaming stops) when its workbench was silent this long.
  double sessionTimeout = 1.0;
  int priority = 0;  ///< SCHED_FIFO priority in [0, 99] for the loop; 0: normal scheduling
  FaultInjection faults;

  /// @return false, with every broken rule (field, value, rule) in `error`.
  bool isValid(std::string* error) const;
};

/// Switches on the unmodelled effects named in a comma-separated list ("backlash",
/// "supply_pressure_drop", "mount_compliance", "piston_friction", "sensor_errors",
/// "transport_delay", "resonance", "lvdt_noise", or "all"; "" or "none" changes nothing).
/// @throws std::invalid_argument naming an unknown effect and listing the known ones.
void enableEffects(const std::string& list, sim::UnmodelledEffectsConfig* effects);

/// What the emulator did (read from any thread while it runs).
struct EmulatorStatistics {
  std::uint64_t periods = 0;        ///< control periods simulated
  std::uint64_t overruns = 0;       ///< wake-ups a period or more late (missed periods simulated)
  std::uint64_t framesSent = 0;     ///< sensor datagrams sent (duplicates included)
  std::uint64_t framesDropped = 0;  ///< frames not sent by fault injection
  std::uint64_t framesDelayed = 0;  ///< frames held back by fault injection
  std::uint64_t framesDuplicated = 0;
  std::uint64_t framesReordered = 0;
  std::uint64_t commandsApplied = 0;  ///< command frames accepted (newer than the previous)
  std::uint64_t commandsStale = 0;    ///< command frames older than one already applied
  std::uint64_t commandsClamped = 0;  ///< applied command frames clamped to the force limits
                                      ///< (or, in valve-current mode, to the current limit)
  std::uint64_t lockChanges = 0;      ///< piston locks applied or released on request
  std::uint64_t commandTimeouts = 0;  ///< periods at zero force because commands stopped
  std::uint64_t malformed = 0;        ///< datagrams decode() refused
  std::uint64_t refused = 0;          ///< requests refused (busy, not connected, version)
  std::uint64_t sessions = 0;         ///< sessions accepted
};

class RigEmulator {
 public:
  /// Builds the simulator and binds the UDP socket (non-blocking).
  /// @throws std::invalid_argument for an invalid configuration (naming the field);
  ///   std::runtime_error when the address cannot be bound (with errno's text).
  explicit RigEmulator(const EmulatorConfig& config);
  ~RigEmulator();
  RigEmulator(const RigEmulator&) = delete;
  RigEmulator& operator=(const RigEmulator&) = delete;

  /// The port bound (the kernel's choice when the configuration said 0).
  int port() const { return port_; }
  /// "ADDRESS:PORT" bound.
  std::string address() const;

  /// Asks SCHED_FIFO at config.priority for the calling thread (nothing when it is 0) and a
  /// 1 ns timer slack. Call from the thread that will call run().
  /// @return a warning when SCHED_FIFO was refused (empty otherwise).
  std::string setUpScheduling();

  /// Runs the card until `stop` becomes true: each period (absolute deadlines) it handles the
  /// packets received, steps the simulator one control period with the command in force and
  /// sends the sensor frame to the session's workbench. On stop it tells the workbench it is
  /// shutting down. Blocks; call from one thread.
  void run(const std::atomic<bool>& stop);

  EmulatorStatistics statistics() const;

 private:
  struct Held {  // a sensor datagram waiting to be sent
    std::int64_t dueNs = 0;
    std::size_t size = 0;
    std::uint8_t bytes[hw::udp::kMaxPacketSize] = {};
  };

  void handlePackets(std::int64_t nowNs);
  void handle(const hw::udp::Packet& packet, const sockaddr_in& from, std::int64_t nowNs);
  void reply(hw::udp::Packet packet, const sockaddr_in& to);
  void simulatePeriod(std::int64_t nowNs);
  void sendFrame(std::int64_t nowNs);
  void sendDue(std::int64_t nowNs);
  void sendBytes(const std::uint8_t* bytes, std::size_t size);
  bool chance(double probability);

  EmulatorConfig config_;
  sim::SimulatedRig simulator_;  // the card's joint, with its emulated locked-piston fixture
  int socket_ = -1;
  int port_ = 0;
  std::int64_t periodNs_ = 0;
  std::mt19937_64 random_;

  // Session.
  bool connected_ = false;
  bool armed_ = false;
  std::uint32_t session_ = 0;
  sockaddr_in peer_{};  // the workbench
  std::int64_t lastHeardNs_ = 0;
  std::uint64_t controlSequence_ = 0;

  // Commands.
  bool haveCommand_ = false;
  std::uint64_t commandSequence_ = 0;
  std::array<double, 2> commandForce_{};
  CommandMode commandMode_ = CommandMode::Force;
  std::array<double, 2> commandCurrent_{};
  PistonLock wantedLock_;
  bool commandZeroForce_ = false;
  std::int64_t lastCommandNs_ = 0;
  bool zeroForceNow_ = true;

  // Sensor stream.
  std::uint64_t frameSequence_ = 0;
  std::vector<Held> held_;  // delayed frames (capacity reserved at construction)
  bool haveReordered_ = false;
  Held reordered_;

  struct Counters {
    std::atomic<std::uint64_t> periods{0}, overruns{0}, framesSent{0}, framesDropped{0},
        framesDelayed{0}, framesDuplicated{0}, framesReordered{0}, commandsApplied{0},
        commandsStale{0}, commandsClamped{0}, commandTimeouts{0}, malformed{0}, refused{0},
        sessions{0}, lockChanges{0};
  };
  Counters counters_;
};

}  // namespace rigbench::emulator
