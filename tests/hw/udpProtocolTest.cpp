// The rig link protocol: every packet type survives encode/decode, every corruption is refused
// with its reason, and the layout is the documented one (docs/protocol.md).
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "hw/udpProtocol.h"

namespace rigbench::hw::udp {
namespace {

constexpr PacketType kAllTypes[] = {
    PacketType::Hello,  PacketType::Refuse,    PacketType::ArmRequest,  PacketType::ArmAck,
    PacketType::Disarm, PacketType::Heartbeat, PacketType::SensorFrame, PacketType::CommandFrame};

Packet samplePacket(PacketType type) {
  Packet p;
  p.type = type;
  p.session = 0xA1B2C3D4u;
  p.sequence = 0x0102030405060708ull;
  p.timeNs = -1234567890123ll;
  if (type == PacketType::SensorFrame) {
    p.sensorTime = 12.345;
    p.lvdt = {-0.0123, 0.0311};
    p.force = {-517.25, 1e-300};
    p.lvdtVelocity = {kNotMeasured, -0.25};
    p.valveCurrent = {0.5, kNotMeasured};
    p.lastCommandSequence = 987654321ull;
    p.flags = kSensorArmed | kSensorZeroForce;
  } else if (type == PacketType::CommandFrame) {
    p.force = {-250.5, 999.75};
    p.flags = kCommandZeroForce | kCommandLockPiston2;
    p.mode = CommandMode::ValveCurrent;
    p.valveCurrent = {-0.0625, 0.03125};
  } else {
    p.requestSequence = 77;
    p.periodNs = 1000000;
    p.reason = RefuseReason::Busy;
    p.armed = true;
    p.valveCurrentLimit = 0.25;
  }
  return p;
}

// Bitwise equality for doubles, so NaN round trips count.
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectEqual(const Packet& a, const Packet& b) {
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.session, b.session);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.timeNs, b.timeNs);
  EXPECT_EQ(a.requestSequence, b.requestSequence);
  EXPECT_EQ(a.periodNs, b.periodNs);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.armed, b.armed);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.valveCurrentLimit, b.valveCurrentLimit);
  EXPECT_TRUE(same(a.sensorTime, b.sensorTime));
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(same(a.lvdt[i], b.lvdt[i]));
    EXPECT_TRUE(same(a.force[i], b.force[i]));
    EXPECT_TRUE(same(a.lvdtVelocity[i], b.lvdtVelocity[i]));
    EXPECT_TRUE(same(a.valveCurrent[i], b.valveCurrent[i]));
  }
  EXPECT_EQ(a.lastCommandSequence, b.lastCommandSequence);
  EXPECT_EQ(a.flags, b.flags);
}

struct Encoded {
  std::uint8_t bytes[kMaxPacketSize];
  std::size_t size = 0;
};

Encoded encoded(const Packet& p) {
  Encoded e;
  EXPECT_EQ(encode(p, e.bytes, sizeof e.bytes, &e.size), Status::Ok);
  return e;
}

PacketError decodeError(const std::uint8_t* bytes, std::size_t size) {
  Packet out;
  PacketError error = PacketError::None;
  EXPECT_EQ(decode(bytes, size, &out, &error), Status::InvalidInput);
  return error;
}

TEST(UdpProtocol, Crc32MatchesTheStandardCheckValue) {
  // The CRC-32/IEEE check value of "123456789" is 0xCBF43926 (every CRC catalogue lists it).
  const char* text = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
}

TEST(UdpProtocol, EveryPacketTypeSurvivesARoundTrip) {
  for (PacketType type : kAllTypes) {
    SCOPED_TRACE(toString(type));
    const Packet original = samplePacket(type);
    const Encoded e = encoded(original);
    EXPECT_EQ(e.size, packetSize(type));
    Packet decoded;
    decoded.session = 1;  // must be overwritten
    PacketError error = PacketError::WrongMagic;
    ASSERT_EQ(decode(e.bytes, e.size, &decoded, &error), Status::Ok);
    EXPECT_EQ(error, PacketError::None);
    expectEqual(decoded, original);
  }
}

TEST(UdpProtocol, PacketsHaveTheDocumentedSizesAndLittleEndianHeader) {
  EXPECT_EQ(packetSize(PacketType::Hello), 48u);
  EXPECT_EQ(packetSize(PacketType::SensorFrame), 116u);
  EXPECT_EQ(packetSize(PacketType::CommandFrame), 72u);
  EXPECT_EQ(packetSize(static_cast<PacketType>(99)), 0u);
  const Encoded e = encoded(samplePacket(PacketType::CommandFrame));
  // "RBLK", version 2, type 8, size 72 (LE), session LE, sequence LE.
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(e.bytes), 4), "RBLK");
  EXPECT_EQ(e.bytes[4], 2);
  EXPECT_EQ(e.bytes[5], 8);
  EXPECT_EQ(e.bytes[6], 72);
  EXPECT_EQ(e.bytes[7], 0);
  EXPECT_EQ(e.bytes[8], 0xD4);
  EXPECT_EQ(e.bytes[11], 0xA1);
  EXPECT_EQ(e.bytes[12], 0x08);
  EXPECT_EQ(e.bytes[19], 0x01);
  // Force 1 at offset 28 as an IEEE 754 double, little-endian.
  double force = 0.0;
  std::uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) bits = (bits << 8) | e.bytes[28 + i];
  std::memcpy(&force, &bits, sizeof force);
  EXPECT_EQ(force, -250.5);
  // The trailer is the CRC-32 of everything before it.
  // Version 2: flags at 44, the mode byte at 48, valve current 1 at 52 (LE double).
  EXPECT_EQ(e.bytes[44], kCommandZeroForce | kCommandLockPiston2);
  EXPECT_EQ(e.bytes[48], 1);
  double current = 0.0;
  bits = 0;
  for (int i = 7; i >= 0; --i) bits = (bits << 8) | e.bytes[52 + i];
  std::memcpy(&current, &bits, sizeof current);
  EXPECT_EQ(current, -0.0625);
  const std::uint32_t crc = crc32(e.bytes, 68);
  EXPECT_EQ(e.bytes[68], crc & 0xFFu);
  EXPECT_EQ(e.bytes[71], crc >> 24);
}

TEST(UdpProtocol, ASensorFrameSurvivesThePacketConversion) {
  SensorFrame f;
  f.sequence = 42;
  f.time = 0.042;
  f.lvdt = {0.001, -0.002};
  f.force = {10.0, -20.0};
  f.lvdtVelocity = {0.1, kNotMeasured};
  const Packet p = sensorPacket(f, 7, 99, 41, kSensorArmed);
  const Encoded e = encoded(p);
  Packet back;
  ASSERT_EQ(decode(e.bytes, e.size, &back), Status::Ok);
  const SensorFrame g = toSensorFrame(back);
  EXPECT_EQ(g.sequence, 42u);
  EXPECT_EQ(g.time, 0.042);
  EXPECT_EQ(g.lvdt, f.lvdt);
  EXPECT_EQ(g.force, f.force);
  EXPECT_EQ(g.lvdtVelocity[0], 0.1);
  EXPECT_TRUE(std::isnan(g.lvdtVelocity[1]));
  EXPECT_TRUE(std::isnan(g.valveCurrent[0]));
  EXPECT_EQ(back.session, 7u);
  EXPECT_EQ(back.lastCommandSequence, 41u);
}

TEST(UdpProtocol, ATruncatedOrPaddedDatagramIsRefusedAsWrongSize) {
  const Encoded e = encoded(samplePacket(PacketType::SensorFrame));
  EXPECT_EQ(decodeError(e.bytes, 0), PacketError::WrongSize);
  EXPECT_EQ(decodeError(e.bytes, 10), PacketError::WrongSize);
  EXPECT_EQ(decodeError(e.bytes, e.size - 1), PacketError::WrongSize);
  std::uint8_t padded[kMaxPacketSize + 1] = {};
  std::memcpy(padded, e.bytes, e.size);
  EXPECT_EQ(decodeError(padded, e.size + 1), PacketError::WrongSize);
  // A size field that disagrees with the type.
  Encoded c = encoded(samplePacket(PacketType::Heartbeat));
  c.bytes[6] = 116;
  EXPECT_EQ(decodeError(c.bytes, c.size), PacketError::WrongSize);
  EXPECT_EQ(decodeError(nullptr, 48), PacketError::WrongSize);
}

TEST(UdpProtocol, AWrongMagicIsRefused) {
  Encoded e = encoded(samplePacket(PacketType::Hello));
  e.bytes[0] ^= 0x01;
  EXPECT_EQ(decodeError(e.bytes, e.size), PacketError::WrongMagic);
}

TEST(UdpProtocol, AnotherProtocolVersionIsRefused) {
  Encoded e = encoded(samplePacket(PacketType::Hello));
  e.bytes[4] = kVersion + 1;
  EXPECT_EQ(decodeError(e.bytes, e.size), PacketError::WrongVersion);
}

TEST(UdpProtocol, AVersionOneCommandFrameIsRefusedByVersionAndItsVersionIsReadable) {
  // A version-1 peer's 52-byte command frame: refused for its version before its size.
  Encoded e = encoded(samplePacket(PacketType::CommandFrame));
  e.bytes[4] = 1;
  EXPECT_EQ(decodeError(e.bytes, 52), PacketError::WrongVersion);
  EXPECT_EQ(peerVersion(e.bytes, 52), 1);
  EXPECT_EQ(peerVersion(e.bytes, 3), 0);
  e.bytes[0] ^= 0x01;
  EXPECT_EQ(peerVersion(e.bytes, 52), 0);  // no magic: no version to speak of
}

TEST(UdpProtocol, ACommandFrameWithAnUnknownModeIsRefused) {
  Encoded e = encoded(samplePacket(PacketType::CommandFrame));
  e.bytes[48] = 2;
  const std::uint32_t crc = crc32(e.bytes, 68);
  for (int i = 0; i < 4; ++i) e.bytes[68 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_EQ(decodeError(e.bytes, e.size), PacketError::WrongSize);
}

TEST(UdpProtocol, AHelloReplyCarriesTheValveCurrentLimitInMilliamps) {
  Packet p = samplePacket(PacketType::Hello);
  p.valveCurrentLimit = 0.1;
  Packet back;
  Encoded e = encoded(p);
  ASSERT_EQ(decode(e.bytes, e.size, &back), Status::Ok);
  EXPECT_DOUBLE_EQ(back.valveCurrentLimit, 0.1);
  EXPECT_EQ(e.bytes[28 + 14], 100);  // 100 mA, little-endian u16
  p.valveCurrentLimit = 0.0;         // cannot
  e = encoded(p);
  ASSERT_EQ(decode(e.bytes, e.size, &back), Status::Ok);
  EXPECT_EQ(back.valveCurrentLimit, 0.0);
}

TEST(UdpProtocol, AnUnknownTypeIsRefused) {
  Encoded e = encoded(samplePacket(PacketType::Hello));
  e.bytes[5] = 0;
  EXPECT_EQ(decodeError(e.bytes, e.size), PacketError::UnknownType);
  e.bytes[5] = 9;
  EXPECT_EQ(decodeError(e.bytes, e.size), PacketError::UnknownType);
}

TEST(UdpProtocol, EverySingleBitFlipInThePayloadOrTrailerIsCaughtByTheChecksum) {
  for (PacketType type : kAllTypes) {
    const Encoded good = encoded(samplePacket(type));
    // The header's checked fields (magic, version, type, size) fail earlier; every other bit
    // (session, sequence, time, payload, CRC) must fail the checksum.
    for (std::size_t byte = 8; byte < good.size; ++byte) {
      for (int bit = 0; bit < 8; ++bit) {
        Encoded bad = good;
        bad.bytes[byte] ^= static_cast<std::uint8_t>(1u << bit);
        ASSERT_EQ(decodeError(bad.bytes, bad.size), PacketError::WrongChecksum)
            << toString(type) << " byte " << byte << " bit " << bit;
      }
    }
  }
}

TEST(UdpProtocol, EncodeRefusesASmallBufferAndAnUnknownTypeWritingNothing) {
  std::uint8_t buffer[kMaxPacketSize];
  std::memset(buffer, 0xEE, sizeof buffer);
  std::size_t written = 123;
  PacketError error = PacketError::None;
  EXPECT_EQ(encode(samplePacket(PacketType::SensorFrame), buffer, 115, &written, &error),
            Status::InvalidInput);
  EXPECT_EQ(error, PacketError::BufferTooSmall);
  Packet unknown;
  unknown.type = static_cast<PacketType>(42);
  EXPECT_EQ(encode(unknown, buffer, sizeof buffer, &written, &error), Status::InvalidInput);
  EXPECT_EQ(error, PacketError::UnknownType);
  EXPECT_EQ(written, 123u);
  EXPECT_EQ(buffer[0], 0xEE);
}

TEST(UdpProtocol, NamesAreReadable) {
  EXPECT_STREQ(toString(PacketError::WrongChecksum), "wrong checksum");
  EXPECT_STREQ(toString(PacketType::SensorFrame), "sensor frame");
  EXPECT_STREQ(toString(RefuseReason::ShuttingDown), "shutting down");
}

}  // namespace
}  // namespace rigbench::hw::udp
