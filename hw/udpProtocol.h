#pragma once
/// @file udpProtocol.h
/// The rig link protocol between the workbench (hw::NetworkedRig) and a rig controller card
/// (the `rig-emulator`): fixed-size little-endian UDP datagrams, one per packet, each with a
/// header (magic, version, type, size, session, sequence, sender time stamp) and a CRC-32
/// trailer. docs/protocol.md gives the byte layout, the state machine and the timing rules.
///
/// encode() and decode() are pure functions: no allocation, no I/O, never throw.

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/common/status.h"
#include "core/control/rigFrames.h"

namespace rigbench::hw::udp {

/// First four bytes of every packet: "RBLK" (0x4B4C4252 read as a little-endian u32).
inline constexpr std::uint32_t kMagic = 0x4B4C4252u;
/// Protocol version carried by every packet; a peer refuses any other. Version 2 added the
/// command mode (force | valve current), the valve currents and the piston-lock bits to the
/// command frame, the lock and mode bits to the sensor frame and the card's valve-current limit
/// to the Hello reply (docs/protocol.md "Version 2").
inline constexpr std::uint8_t kVersion = 2;
/// Header bytes before the payload, and the CRC-32 trailer.
inline constexpr std::size_t kHeaderSize = 28;
inline constexpr std::size_t kChecksumSize = 4;
/// Largest packet of this version (the sensor frame) [bytes].
/// (The command frame is 72 bytes in version 2, 52 in version 1.)
inline constexpr std::size_t kMaxPacketSize = 116;
/// Default UDP port of a rig-emulator.
inline constexpr int kDefaultPort = 47800;

/// What a packet carries. Workbench -> rig: Hello, ArmRequest, Disarm, Heartbeat, CommandFrame.
/// Rig -> workbench: Hello (the reply), Refuse, ArmAck, SensorFrame.
enum class PacketType : std::uint8_t {
  Hello = 1,         ///< opens a session (request), or accepts it (reply, with the rig's period)
  Refuse = 2,        ///< the rig refuses a request; `reason` says why
  ArmRequest = 3,    ///< asks the rig to energise
  ArmAck = 4,        ///< the rig's armed state after an ArmRequest
  Disarm = 5,        ///< de-energise (idempotent; sent without waiting for an answer)
  Heartbeat = 6,     ///< keeps a session alive when no command flows
  SensorFrame = 7,   ///< one sample of the rig's sensors (rig -> workbench, each period)
  CommandFrame = 8,  ///< force set-points or valve currents (workbench -> rig, each fresh tick)
};

/// Why a rig refused (Refuse packets).
enum class RefuseReason : std::uint8_t {
  None = 0,
  VersionMismatch = 1,  ///< the request's protocol version is not the rig's
  Busy = 2,             ///< another workbench holds the session
  NotConnected = 3,     ///< ArmRequest or command without an accepted Hello of this session
  ShuttingDown = 4,     ///< the rig is going away (sent once to the session's peer)
};

/// Why decode() refused a datagram.
enum class PacketError : std::uint8_t {
  None,
  WrongSize,      ///< shorter than a header, or not the size of its type / of its size field
  WrongMagic,     ///< the first four bytes are not kMagic
  WrongVersion,   ///< the version byte is not kVersion
  UnknownType,    ///< the type byte names no packet type
  WrongChecksum,  ///< the CRC-32 trailer does not match the bytes before it
  BufferTooSmall  ///< encode(): the output buffer cannot hold the packet
};

/// Short lower-case names for messages and logs (never allocate).
const char* toString(PacketType type) noexcept;
const char* toString(RefuseReason reason) noexcept;
const char* toString(PacketError error) noexcept;

/// Flags of a sensor frame.
inline constexpr std::uint32_t kSensorArmed = 1u << 0;          ///< the rig is armed
inline constexpr std::uint32_t kSensorZeroForce = 1u << 1;      ///< the rig holds zero force now
inline constexpr std::uint32_t kSensorPiston1Locked = 1u << 2;  ///< the card holds piston 1
inline constexpr std::uint32_t kSensorPiston2Locked = 1u << 3;  ///< the card holds piston 2
/// The card drives the valve currents directly now (CommandMode::ValveCurrent applied).
inline constexpr std::uint32_t kSensorValveCurrentMode = 1u << 4;
/// Flags of a command frame.
inline constexpr std::uint32_t kCommandZeroForce = 1u << 0;  ///< safe state: apply zero force
/// Lock piston 1 / 2 where it is (an emulated fixture; a real card refuses by not reporting it).
inline constexpr std::uint32_t kCommandLockPiston1 = 1u << 1;
inline constexpr std::uint32_t kCommandLockPiston2 = 1u << 2;

/// One packet, decoded. Fields a type does not carry are zero on decode and ignored on encode.
struct Packet {
  PacketType type = PacketType::Heartbeat;
  /// Chosen by the workbench in its Hello (non-zero); every later packet of both sides carries it.
  std::uint32_t session = 0;
  /// Sensor frames: the rig's frame counter (+1 per period, also for frames it did not send);
  /// command frames: the workbench's command counter; other types: the sender's control counter.
  std::uint64_t sequence = 0;
  /// [ns] the sender's clock (any epoch, monotonic) when the frame was sampled / the packet sent.
  std::int64_t timeNs = 0;

  // Control packets (Hello, Refuse, ArmRequest, ArmAck, Disarm, Heartbeat).
  std::uint64_t requestSequence = 0;         ///< Refuse, ArmAck, Hello reply: sequence answered
  std::uint32_t periodNs = 0;                ///< Hello: the sender's control period [ns]
  RefuseReason reason = RefuseReason::None;  ///< Refuse
  bool armed = false;                        ///< ArmAck: the rig is armed now
  /// Hello reply: [A] the card's valve-current limit in CommandMode::ValveCurrent (0: it cannot
  /// command valve currents); carried in mA (u16).
  double valveCurrentLimit = 0.0;

  // SensorFrame.
  double sensorTime = 0.0;                ///< [s] the rig's own time of the sample
  std::array<double, 2> lvdt{};           ///< [m]
  std::array<double, 2> force{};          ///< [N] load cells (SensorFrame), set-points (Command)
  CommandMode mode = CommandMode::Force;  ///< CommandFrame: what it drives
  std::array<double, 2> lvdtVelocity{};   ///< [m/s] (NaN: not measured)
  std::array<double, 2> valveCurrent{};   ///< [A] sensor: NaN when not measured; command: the
                                          ///< valve currents of CommandMode::ValveCurrent
  std::uint64_t lastCommandSequence = 0;  ///< newest command the rig had applied
  std::uint32_t flags = 0;                ///< kSensor* or kCommand* bits
};

/// Size in bytes of a packet of `type` (48 control, 116 sensor frame, 72 command frame); 0 for a
/// value outside the enumeration.
std::size_t packetSize(PacketType type) noexcept;

/// CRC-32 (IEEE 802.3: reflected, polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF).
std::uint32_t crc32(const std::uint8_t* data, std::size_t size) noexcept;

/// Writes `packet` into `buffer` (packetSize(packet.type) bytes, little-endian, with magic,
/// version, size and CRC-32).
/// @param written receives the size written (may be null).
/// @return Ok; InvalidInput with `error` = UnknownType or BufferTooSmall (nothing written).
/// @note real-time safe: no allocation, no locks, no I/O; never throws.
Status encode(const Packet& packet, std::uint8_t* buffer, std::size_t capacity,
              std::size_t* written, PacketError* error = nullptr) noexcept;

/// Reads one datagram. Checks, in this order: size >= header, magic, version, type, size of the
/// type (and the size field), CRC-32, and for a command frame a known mode byte (WrongSize
/// otherwise: no such frame exists).
/// @param out receives the packet; untouched unless Ok.
/// @param error receives the reason (None when Ok); may be null.
/// @return Ok, or InvalidInput for a bad datagram.
/// @note real-time safe: no allocation, no locks, no I/O; never throws.
Status decode(const std::uint8_t* data, std::size_t size, Packet* out,
              PacketError* error = nullptr) noexcept;

/// The version byte of a datagram that carries the magic (0 when it is too short or has none):
/// what an old peer speaks, for a message that says so. @note real-time safe.
std::uint8_t peerVersion(const std::uint8_t* data, std::size_t size) noexcept;

/// A sensor packet from a SensorFrame (sequence, time, every channel) and the rig's state.
/// @note real-time safe.
Packet sensorPacket(const SensorFrame& frame, std::uint32_t session, std::int64_t timeNs,
                    std::uint64_t lastCommandSequence, std::uint32_t flags) noexcept;

/// The SensorFrame a sensor packet carries (sequence = packet sequence, time = sensorTime).
/// @note real-time safe.
SensorFrame toSensorFrame(const Packet& packet) noexcept;

}  // namespace rigbench::hw::udp
