// Issue 12: the rig-link corpus (tests/data/link/bad/). Datagrams the decoder must refuse are
// refused with their reason; well-formed datagrams that carry hostile values (a forged sequence
// number, a command of 1e6 N or NaN) decode, and are answered by the workbench (networkedRigTest:
// a forged sequence is dropped as malformed) and the card (rigEmulatorTest: commands clamped).

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hw/udpProtocol.h"

namespace rigbench::hw {
namespace {

const std::string kBad = RIGBENCH_TEST_DATA_DIR "/link/bad/";

std::vector<std::uint8_t> readBytes(const std::string& name) {
  std::ifstream in(kBad + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RigLinkBadInput, EveryDatagramOfTheCorpusDecodesOrIsRefusedWithItsReason) {
  struct Case {
    const char* file;
    udp::PacketError error;  // None: a well-formed datagram
  };
  const Case cases[] = {
      {"commandFrameBadCrc.bin", udp::PacketError::WrongChecksum},
      {"commandFrameTruncated.bin", udp::PacketError::WrongSize},
      {"commandFrameVersion1.bin", udp::PacketError::WrongVersion},  // an old peer's frame
      {"commandFrameUnknownMode.bin", udp::PacketError::WrongSize},
      {"commandFrameSizeFieldLies.bin", udp::PacketError::WrongSize},
      {"unknownType.bin", udp::PacketError::UnknownType},
      {"empty.bin", udp::PacketError::WrongSize},
      {"commandFrameMegaNewton.bin", udp::PacketError::None},
      {"commandFrameNan.bin", udp::PacketError::None},
      {"commandFrameInfinite.bin", udp::PacketError::None},
      {"sensorFrameForgedSequence.bin", udp::PacketError::None},
      {"sensorFrameLargestSequence.bin", udp::PacketError::None},
  };
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kBad)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, std::size(cases)) << "every corpus file has its case here";
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::vector<std::uint8_t> bytes = readBytes(c.file);
    udp::Packet packet;
    udp::PacketError error = udp::PacketError::None;
    const Status status = udp::decode(bytes.data(), bytes.size(), &packet, &error);
    EXPECT_EQ(error, c.error);
    EXPECT_EQ(status == Status::Ok, c.error == udp::PacketError::None);
  }
}

TEST(RigLinkBadInput, TheHostileValuesAreCarriedAsSent) {
  udp::Packet p;
  std::vector<std::uint8_t> bytes = readBytes("commandFrameMegaNewton.bin");
  ASSERT_EQ(udp::decode(bytes.data(), bytes.size(), &p), Status::Ok);
  EXPECT_EQ(p.type, udp::PacketType::CommandFrame);
  EXPECT_EQ(p.force[0], 1e6);
  bytes = readBytes("sensorFrameForgedSequence.bin");
  ASSERT_EQ(udp::decode(bytes.data(), bytes.size(), &p), Status::Ok);
  EXPECT_EQ(p.sequence, std::uint64_t{1} << 63);
}

}  // namespace
}  // namespace rigbench::hw
