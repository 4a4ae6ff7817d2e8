/// @file rigLinkPacketFuzz.cpp
/// Fuzz target of the rig-link datagram decoder (hw/udpProtocol.h, docs/protocol.md). Each input
/// is decoded twice: as it is (almost always refused by the CRC-32) and with its last four bytes
/// replaced by the CRC of the bytes before them, so that the fuzzer reaches the checks behind the
/// CRC. A datagram decode() accepts must encode to a datagram of the same size that decodes to
/// the same packet (reserved bytes are not kept); a refused one must name why.

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "hw/udpProtocol.h"

namespace {
using namespace rigbench;
using namespace rigbench::hw;

void check(const std::uint8_t* data, std::size_t size) {
  udp::Packet packet;
  udp::PacketError error = udp::PacketError::None;
  if (udp::decode(data, size, &packet, &error) != Status::Ok) {
    if (error == udp::PacketError::None) std::abort();  // refused without a reason
    return;
  }
  std::uint8_t bytes[udp::kMaxPacketSize];
  std::size_t written = 0;
  if (udp::encode(packet, bytes, sizeof bytes, &written) != Status::Ok) std::abort();
  if (written != size) std::abort();
  udp::Packet again;
  if (udp::decode(bytes, written, &again) != Status::Ok) std::abort();
  std::uint8_t twice[udp::kMaxPacketSize];
  std::size_t writtenTwice = 0;
  if (udp::encode(again, twice, sizeof twice, &writtenTwice) != Status::Ok) std::abort();
  if (writtenTwice != written || std::memcmp(bytes, twice, written) != 0) std::abort();
  if (packet.type == udp::PacketType::SensorFrame) {
    const SensorFrame frame = udp::toSensorFrame(packet);
    if (frame.sequence != packet.sequence) std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check(data, size);
  if (size >= 4 && size <= udp::kMaxPacketSize) {
    std::vector<std::uint8_t> fixed(data, data + size);
    const std::uint32_t crc = udp::crc32(fixed.data(), size - 4);
    for (std::size_t i = 0; i < 4; ++i) {
      fixed[size - 4 + i] = static_cast<std::uint8_t>((crc >> (8 * i)) & 0xFFu);
    }
    check(fixed.data(), size);
  }
  return 0;
}
