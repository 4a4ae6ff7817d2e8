#pragma once
/// @file networkedRig.h
/// The networked rig backend ("emulator"): a RigInterface over a non-blocking UDP socket that
/// speaks the rig link protocol (hw/udpProtocol.h, docs/protocol.md) with a rig controller card,
/// here the `rig-emulator`. Not lockstep: the rig runs on its own clock and streams a sensor frame
/// each of its periods; read() keeps the newest, write() sends one command frame.

#include <atomic>
#include <cstdint>
#include <string>

#include "core/control/rigInterface.h"
#include "hw/udpProtocol.h"

namespace rigbench::hw {

/// Where the rig is and the link's timing. SI units.
struct NetworkedRigConfig {
  std::string host = "127.0.0.1";  ///< numeric IPv4 address or host name of the rig
  int port = udp::kDefaultPort;    ///< UDP port, in [1, 65535]
  double armTimeout = 0.5;         ///< [s] > 0: arm() gives up when the handshake takes longer
  double retryInterval = 0.05;     ///< [s] > 0: arm() resends an unanswered request this often
  /// [s] > 0: read() returns Error when no fresh frame has arrived for longer. The supervisor's
  /// watchdog (SupervisorLimits::watchdogTimeout) is what trips the run.
  double linkTimeout = 0.05;
  double heartbeatInterval = 0.1;  ///< [s] > 0: a heartbeat is sent when nothing was sent longer
  /// [s] > 0: a sensor frame whose transit (arrival minus its time stamp, corrected by the clock
  /// offset measured in the handshake) exceeds this is counted late (it is still used).
  double lateThreshold = 0.002;
  double controlPeriod = 1e-3;  ///< [s] > 0: the workbench's period, announced in the Hello

  /// @return false, with every broken rule (field, value, rule) in `error`.
  bool isValid(std::string* error) const;
};

/// The handshake a backend needs before it may be armed: NetworkedRig::probe() for a networked
/// rig (the rig answered and its state is known), nothing for the others. Setup code.
/// @return Ok, or Error with the reason (naming the address) in `error`.
Status linkHandshake(RigInterface& rig, std::string* error, SensorFrame* state = nullptr);

/// Parses "HOST:PORT" (or "HOST", then the port is udp::kDefaultPort) into `config`.
/// @throws std::invalid_argument naming the address and the rule (empty host, port not a number
///   in [1, 65535]).
void parseRigAddress(const std::string& address, NetworkedRigConfig* config);

/// Largest forward jump of the sensor-frame sequence that is believed: 2^20 frames, 17 minutes
/// of silence at 1 kHz (the link timeout ends a run long before). A frame further ahead of the
/// newest one is forged or corrupt: it is counted `malformed` and dropped, so that it can neither
/// become the newest frame nor add 2^63 to `lost`.
inline constexpr std::uint64_t kMaxSensorSequenceJump = std::uint64_t{1} << 20;

/// What the link did since the last arm(). Counts of sensor frames unless stated.
struct LinkStatistics {
  std::uint64_t framesReceived = 0;  ///< sensor frames of this session, first copies (any order)
  std::uint64_t lost = 0;            ///< sequence numbers skipped and not received later (gaps)
  std::uint64_t late = 0;            ///< first copies whose transit exceeded lateThreshold
  std::uint64_t duplicate = 0;       ///< frames whose sequence had been received already
  std::uint64_t outOfOrder = 0;      ///< frames older than the newest received (first copy)
  /// datagrams decode() refused (size, magic, version, CRC), and sensor frames whose sequence
  /// jumps more than kMaxSensorSequenceJump ahead
  std::uint64_t malformed = 0;
  std::uint64_t foreign = 0;        ///< valid packets of another session or unexpected type
  std::uint64_t commandsSent = 0;   ///< command frames handed to the socket
  std::uint64_t sendFailures = 0;   ///< packets the socket refused (buffer full, unreachable)
  std::uint64_t linkTimeouts = 0;   ///< read() calls that returned Error for the link timeout
  double maxTransit = 0.0;          ///< [s] largest offset-corrected transit of a newest frame
  double clockOffset = 0.0;         ///< [s] rig clock minus workbench clock (handshake)
  double handshakeRoundTrip = 0.0;  ///< [s] round trip of the handshake exchange used
  /// [s] Unix time (CLOCK_REALTIME) of the newest fresh frame's arrival; 0 before one.
  double lastFrameUnixTime = 0.0;
  /// [s] Unix time of the first safeState() since arm(); 0 if none (a trip or an abort).
  double safeStateUnixTime = 0.0;
};

/// A rig over UDP.
///
/// Threading as RigInterface; statistics() may be called from any thread (atomic counters).
class NetworkedRig final : public RigInterface {
 public:
  /// Resolves the address and opens a non-blocking UDP socket "connected" to it (datagrams from
  /// other sources are discarded by the kernel). Sends nothing yet.
  /// @throws std::invalid_argument for an invalid configuration or an address that does not
  ///   resolve; std::runtime_error when the socket cannot be opened (with errno's text).
  explicit NetworkedRig(const NetworkedRigConfig& config);
  ~NetworkedRig() override;

  /// Drains the socket without blocking, keeps the newest sensor frame by sequence number
  /// (duplicates and older frames are counted and ignored) and sends a heartbeat when nothing
  /// was sent for heartbeatInterval.
  /// @return Ok with the newest frame (the previous one again when nothing newer arrived: the
  ///   supervisor sees it is not fresh); Error when not armed, when no frame has arrived yet,
  ///   when the rig refused (shutting down), or when no fresh frame arrived for linkTimeout.
  /// @note real-time safe: no allocation, no locks, only non-blocking socket calls; never throws.
  Status read(SensorFrame* out) noexcept override;

  /// Sends one command frame (non-blocking; a full socket buffer drops it, counted), with its
  /// mode, the valve currents clamped to +-valveCurrentLimit() (the card clamps again) and the
  /// requested piston lock.
  /// @return Ok; InvalidInput for a non-finite value of the mode, or ValveCurrent when the card
  ///   announced no valve-current limit (nothing sent); Error when not armed.
  /// @note real-time safe: no allocation, no locks, one non-blocking send; never throws.
  Status write(const CommandFrame& command) noexcept override;

  /// The handshake: Hello until the rig answers with a Hello of this session, then ArmRequest
  /// until an ArmAck with armed = true; each resent every retryInterval, all within armTimeout.
  /// Measures the clock offset and resets the statistics. Setup code: blocks up to armTimeout.
  /// @return Ok; Error with armError() e.g. "no rig-emulator answered at 127.0.0.1:47800
  ///   within 500 ms" or "rig-emulator at 127.0.0.1:47800 refused: busy (...)".
  Status arm() override;

  /// The link handshake before arming: Hello until the rig answers with a Hello of a new
  /// session, then waits for its first sensor frame (the rig's state: angle, forces), all within
  /// armTimeout; then ends the session with a Disarm so the run's arm() starts a fresh one.
  /// Nothing is energised. Setup code: blocks up to armTimeout. Not while armed.
  /// @param state receives the rig's first frame (may be nullptr).
  /// @return Ok; Error with armError(), e.g. "no rig-emulator answered at 127.0.0.1:47800 within
  ///   500 ms", "rig-emulator at ... refused: busy (...)" or "... answered but sent no sensor
  ///   frame within 500 ms".
  Status probe(SensorFrame* state);

  /// Sends a zero-force command and a Disarm (three copies: idempotent, not acknowledged; the
  /// rig's own command and session timeouts cover their loss). Never throws.
  Status disarm() noexcept override;

  /// Sends a zero-force command now; every later write() sends zero force until the next arm().
  /// @note real-time safe: no allocation, no locks, one non-blocking send; never throws.
  void safeState() noexcept override;

  const char* name() const override { return "emulator"; }
  /// The limit the card announced in its last Hello reply (probe() or arm()); 0 before one or
  /// when the card cannot command valve currents. @note real-time safe.
  double valveCurrentLimit() const noexcept override { return valveCurrentLimit_; }
  std::string valveCurrentMissing() const override;
  /// Remembers the lock: every later command frame asks the card for it (an emulated fixture).
  /// The card confirms it in its sensor frames (pistonLock() then reports it). Always Ok.
  Status lockPistons(const PistonLock& lock, std::string* error) override;
  /// The lock the card reports in its newest sensor frame.
  PistonLock pistonLock() const noexcept override { return reportedLock_; }
  bool lockstep() const override { return false; }

  /// The counters since the last arm() (any thread; each field is read atomically).
  LinkStatistics statistics() const noexcept;
  /// Why the last arm() failed (empty after a successful one). Setup thread.
  const std::string& armError() const { return armError_; }
  /// "HOST:PORT" as configured.
  std::string address() const;
  bool armed() const noexcept { return armed_.load(std::memory_order_acquire); }
  const NetworkedRigConfig& config() const { return config_; }

 private:
  bool sendPacket(udp::Packet& packet) noexcept;  // stamps session, time; counts failures
  // 1: a packet of this session; 0: nothing more to read; -1: skip it (counted).
  int receive(udp::Packet* packet, std::int64_t* arrivalNs) noexcept;
  void acceptSensorFrame(const udp::Packet& packet, std::int64_t arrivalNs) noexcept;
  void sendCommand(const std::array<double, 2>& force, std::uint32_t flags,
                   CommandMode mode = CommandMode::Force,
                   const std::array<double, 2>& current = {0.0, 0.0}) noexcept;
  std::uint32_t lockFlags() const noexcept;
  std::string versionNote() const;  // " (it speaks link protocol version N, ...)" or ""

  NetworkedRigConfig config_;
  int socket_ = -1;
  std::atomic<bool> armed_{false};
  bool safe_ = false;
  bool refused_ = false;  // the rig said it is shutting down
  std::uint32_t session_ = 0;
  std::uint64_t controlSequence_ = 0;
  std::uint64_t commandSequence_ = 0;
  std::int64_t clockOffsetNs_ = 0;    // rig clock - our CLOCK_REALTIME
  std::int64_t newestArrivalNs_ = 0;  // CLOCK_REALTIME arrival of newest_
  std::int64_t lastSendNs_ = 0;       // CLOCK_MONOTONIC of the last packet sent
  std::string armError_;
  double valveCurrentLimit_ = 0.0;  // [A] from the card's Hello reply
  bool helloAnswered_ = false;      // a Hello reply of this workbench's version arrived
  PistonLock requestedLock_;
  PistonLock reportedLock_;
  std::uint8_t peerVersion_ = 0;  // version byte of the last datagram of another version

  // Newest frame and the receive window: bit i of window_ set = sequence newest_ - i received.
  bool haveFrame_ = false;
  bool fresh_ = false;  // a newer frame arrived since the last read()
  SensorFrame newest_;
  std::uint64_t window_ = 0;
  std::int64_t lastFreshNs_ = 0;  // CLOCK_MONOTONIC of the last read() that found a newer frame

  struct Counters {
    std::atomic<std::uint64_t> framesReceived{0}, lost{0}, late{0}, duplicate{0}, outOfOrder{0},
        malformed{0}, foreign{0}, commandsSent{0}, sendFailures{0}, linkTimeouts{0};
    std::atomic<std::int64_t> maxTransitNs{0}, lastFrameUnixNs{0}, safeStateUnixNs{0},
        clockOffsetNs{0}, roundTripNs{0};
  };
  Counters counters_;
};

}  // namespace rigbench::hw
