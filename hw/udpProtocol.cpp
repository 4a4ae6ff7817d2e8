#include "hw/udpProtocol.h"

#include <cmath>
#include <cstring>

namespace rigbench::hw::udp {

namespace {

// Byte offsets (docs/protocol.md, "Packets").
constexpr std::size_t kOffMagic = 0, kOffVersion = 4, kOffType = 5, kOffSize = 6, kOffSession = 8,
                      kOffSequence = 12, kOffTime = 20;
constexpr std::size_t kControlSize = 48, kSensorSize = 116, kCommandSize = 72;

struct CrcTable {
  std::uint32_t entry[256];
};

constexpr CrcTable makeCrcTable() {
  CrcTable t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t.entry[i] = c;
  }
  return t;
}
constexpr CrcTable kCrcTable = makeCrcTable();

void put8(std::uint8_t* p, std::uint8_t v) { p[0] = v; }
void put16(std::uint8_t* p, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void putDouble(std::uint8_t* p, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  put64(p, bits);
}

std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t get64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
double getDouble(const std::uint8_t* p) {
  const std::uint64_t bits = get64(p);
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

bool knownType(std::uint8_t t) {
  return t >= static_cast<std::uint8_t>(PacketType::Hello) &&
         t <= static_cast<std::uint8_t>(PacketType::CommandFrame);
}

Status refuse(PacketError* error, PacketError why) {
  if (error != nullptr) *error = why;
  return Status::InvalidInput;
}

}  // namespace

const char* toString(PacketType type) noexcept {
  switch (type) {
    case PacketType::Hello:
      return "hello";
    case PacketType::Refuse:
      return "refuse";
    case PacketType::ArmRequest:
      return "arm request";
    case PacketType::ArmAck:
      return "arm ack";
    case PacketType::Disarm:
      return "disarm";
    case PacketType::Heartbeat:
      return "heartbeat";
    case PacketType::SensorFrame:
      return "sensor frame";
    case PacketType::CommandFrame:
      return "command frame";
  }
  return "unknown";
}

const char* toString(RefuseReason reason) noexcept {
  switch (reason) {
    case RefuseReason::None:
      return "none";
    case RefuseReason::VersionMismatch:
      return "protocol version mismatch";
    case RefuseReason::Busy:
      return "busy (another workbench holds the session)";
    case RefuseReason::NotConnected:
      return "not connected (no accepted hello)";
    case RefuseReason::ShuttingDown:
      return "shutting down";
  }
  return "unknown";
}

const char* toString(PacketError error) noexcept {
  switch (error) {
    case PacketError::None:
      return "none";
    case PacketError::WrongSize:
      return "wrong size";
    case PacketError::WrongMagic:
      return "wrong magic";
    case PacketError::WrongVersion:
      return "wrong protocol version";
    case PacketError::UnknownType:
      return "unknown packet type";
    case PacketError::WrongChecksum:
      return "wrong checksum";
    case PacketError::BufferTooSmall:
      return "buffer too small";
  }
  return "unknown";
}

std::size_t packetSize(PacketType type) noexcept {
  switch (type) {
    case PacketType::Hello:
    case PacketType::Refuse:
    case PacketType::ArmRequest:
    case PacketType::ArmAck:
    case PacketType::Disarm:
    case PacketType::Heartbeat:
      return kControlSize;
    case PacketType::SensorFrame:
      return kSensorSize;
    case PacketType::CommandFrame:
      return kCommandSize;
  }
  return 0;
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) noexcept {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable.entry[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

Status encode(const Packet& packet, std::uint8_t* buffer, std::size_t capacity,
              std::size_t* written, PacketError* error) noexcept {
  const std::size_t size = packetSize(packet.type);
  if (size == 0) return refuse(error, PacketError::UnknownType);
  if (buffer == nullptr || capacity < size) return refuse(error, PacketError::BufferTooSmall);
  std::memset(buffer, 0, size);
  std::uint8_t* b = buffer;
  put32(b + kOffMagic, kMagic);
  put8(b + kOffVersion, kVersion);
  put8(b + kOffType, static_cast<std::uint8_t>(packet.type));
  put16(b + kOffSize, static_cast<std::uint16_t>(size));
  put32(b + kOffSession, packet.session);
  put64(b + kOffSequence, packet.sequence);
  put64(b + kOffTime, static_cast<std::uint64_t>(packet.timeNs));
  std::uint8_t* p = b + kHeaderSize;
  if (packet.type == PacketType::SensorFrame) {
    putDouble(p + 0, packet.sensorTime);
    putDouble(p + 8, packet.lvdt[0]);
    putDouble(p + 16, packet.lvdt[1]);
    putDouble(p + 24, packet.force[0]);
    putDouble(p + 32, packet.force[1]);
    putDouble(p + 40, packet.lvdtVelocity[0]);
    putDouble(p + 48, packet.lvdtVelocity[1]);
    putDouble(p + 56, packet.valveCurrent[0]);
    putDouble(p + 64, packet.valveCurrent[1]);
    put64(p + 72, packet.lastCommandSequence);
    put32(p + 80, packet.flags);
  } else if (packet.type == PacketType::CommandFrame) {
    putDouble(p + 0, packet.force[0]);
    putDouble(p + 8, packet.force[1]);
    put32(p + 16, packet.flags);
    put8(p + 20, static_cast<std::uint8_t>(packet.mode));
    putDouble(p + 24, packet.valveCurrent[0]);
    putDouble(p + 32, packet.valveCurrent[1]);
  } else {
    put64(p + 0, packet.requestSequence);
    put32(p + 8, packet.periodNs);
    put8(p + 12, static_cast<std::uint8_t>(packet.reason));
    put8(p + 13, packet.armed ? 1 : 0);
    // mA in a u16: limits beyond 65.5 A or not finite are written as 0 (cannot).
    const double mA = packet.valveCurrentLimit * 1e3;
    put16(p + 14, mA > 0.0 && mA < 65535.5 ? static_cast<std::uint16_t>(std::lround(mA)) : 0);
  }
  put32(b + size - kChecksumSize, crc32(b, size - kChecksumSize));
  if (written != nullptr) *written = size;
  if (error != nullptr) *error = PacketError::None;
  return Status::Ok;
}

Status decode(const std::uint8_t* data, std::size_t size, Packet* out,
              PacketError* error) noexcept {
  if (data == nullptr || size < kHeaderSize + kChecksumSize) {
    return refuse(error, PacketError::WrongSize);
  }
  if (get32(data + kOffMagic) != kMagic) return refuse(error, PacketError::WrongMagic);
  if (data[kOffVersion] != kVersion) return refuse(error, PacketError::WrongVersion);
  if (!knownType(data[kOffType])) return refuse(error, PacketError::UnknownType);
  const auto type = static_cast<PacketType>(data[kOffType]);
  const std::size_t expected = packetSize(type);
  if (size != expected || get16(data + kOffSize) != expected) {
    return refuse(error, PacketError::WrongSize);
  }
  if (get32(data + size - kChecksumSize) != crc32(data, size - kChecksumSize)) {
    return refuse(error, PacketError::WrongChecksum);
  }
  if (out == nullptr) return refuse(error, PacketError::BufferTooSmall);
  Packet p;
  p.type = type;
  p.session = get32(data + kOffSession);
  p.sequence = get64(data + kOffSequence);
  p.timeNs = static_cast<std::int64_t>(get64(data + kOffTime));
  const std::uint8_t* q = data + kHeaderSize;
  if (type == PacketType::SensorFrame) {
    p.sensorTime = getDouble(q + 0);
    p.lvdt = {getDouble(q + 8), getDouble(q + 16)};
    p.force = {getDouble(q + 24), getDouble(q + 32)};
    p.lvdtVelocity = {getDouble(q + 40), getDouble(q + 48)};
    p.valveCurrent = {getDouble(q + 56), getDouble(q + 64)};
    p.lastCommandSequence = get64(q + 72);
    p.flags = get32(q + 80);
  } else if (type == PacketType::CommandFrame) {
    p.force = {getDouble(q + 0), getDouble(q + 8)};
    p.flags = get32(q + 16);
    if (q[20] > static_cast<std::uint8_t>(CommandMode::ValveCurrent)) {
      return refuse(error, PacketError::WrongSize);
    }
    p.mode = static_cast<CommandMode>(q[20]);
    p.valveCurrent = {getDouble(q + 24), getDouble(q + 32)};
  } else {
    p.requestSequence = get64(q + 0);
    p.periodNs = get32(q + 8);
    p.reason = static_cast<RefuseReason>(q[12]);
    p.armed = q[13] != 0;
    p.valveCurrentLimit = static_cast<double>(get16(q + 14)) * 1e-3;
  }
  *out = p;
  if (error != nullptr) *error = PacketError::None;
  return Status::Ok;
}

std::uint8_t peerVersion(const std::uint8_t* data, std::size_t size) noexcept {
  if (data == nullptr || size <= kOffVersion || get32(data + kOffMagic) != kMagic) return 0;
  return data[kOffVersion];
}

Packet sensorPacket(const SensorFrame& frame, std::uint32_t session, std::int64_t timeNs,
                    std::uint64_t lastCommandSequence, std::uint32_t flags) noexcept {
  Packet p;
  p.type = PacketType::SensorFrame;
  p.session = session;
  p.sequence = frame.sequence;
  p.timeNs = timeNs;
  p.sensorTime = frame.time;
  p.lvdt = frame.lvdt;
  p.force = frame.force;
  p.lvdtVelocity = frame.lvdtVelocity;
  p.valveCurrent = frame.valveCurrent;
  p.lastCommandSequence = lastCommandSequence;
  p.flags = flags;
  return p;
}

SensorFrame toSensorFrame(const Packet& packet) noexcept {
  SensorFrame f;
  f.sequence = packet.sequence;
  f.time = packet.sensorTime;
  f.lvdt = packet.lvdt;
  f.force = packet.force;
  f.lvdtVelocity = packet.lvdtVelocity;
  f.valveCurrent = packet.valveCurrent;
  return f;
}

}  // namespace rigbench::hw::udp
