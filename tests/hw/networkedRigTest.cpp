// NetworkedRig against a fake rig: a UDP socket in the test that answers the handshake and then
// sends hand-made sensor frames (sequence numbers, time stamps, corruption) over loopback.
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
#include <time.h>
#include <unistd.h>

#include "hw/networkedRig.h"
#include "hw/udpProtocol.h"

#include "support/loopbackUdp.h"

namespace rigbench::hw {
namespace {

using test::monotonicNs;

/// The rig side: a bound socket; answer() plays the handshake on a thread.
class FakeRig {
 public:
  FakeRig() : fd_(test::bindLoopbackUdp(&port_)) {}
  ~FakeRig() {
    if (thread_.joinable()) thread_.join();
    ::close(fd_);
  }
  int port() const { return port_; }

  /// Receives one packet (waits up to `timeoutMs`); false when none came.
  bool receive(udp::Packet* p, int timeoutMs = 1000) {
    pollfd fd{fd_, POLLIN, 0};
    if (::poll(&fd, 1, timeoutMs) <= 0) return false;
    std::uint8_t bytes[512];
    socklen_t n = sizeof workbench_;
    const ssize_t size =
        ::recvfrom(fd_, bytes, sizeof bytes, 0, reinterpret_cast<sockaddr*>(&workbench_), &n);
    return size > 0 && udp::decode(bytes, static_cast<std::size_t>(size), p) == Status::Ok;
  }
  void send(const udp::Packet& p) {
    std::uint8_t bytes[udp::kMaxPacketSize];
    std::size_t size = 0;
    ASSERT_EQ(udp::encode(p, bytes, sizeof bytes, &size), Status::Ok);
    sendRaw(bytes, size);
  }
  void sendRaw(const std::uint8_t* bytes, std::size_t size) {
    ::sendto(fd_, bytes, size, 0, reinterpret_cast<const sockaddr*>(&workbench_),
             sizeof workbench_);
  }

  /// Plays the rig's side of the handshake on a thread: Hello -> Hello, ArmRequest -> ArmAck,
  /// or the refusal `refuse` for the Hello.
  void answer(udp::RefuseReason refuse = udp::RefuseReason::None) {
    thread_ = std::thread([this, refuse] {
      udp::Packet p;
      while (receive(&p)) {
        udp::Packet reply;
        reply.session = session_ = p.session;
        reply.requestSequence = p.sequence;
        reply.timeNs = monotonicNs();
        if (p.type == udp::PacketType::Hello && refuse != udp::RefuseReason::None) {
          reply.type = udp::PacketType::Refuse;
          reply.reason = refuse;
          send(reply);
          return;
        }
        if (p.type == udp::PacketType::Hello) {
          reply.type = udp::PacketType::Hello;
          send(reply);
        } else if (p.type == udp::PacketType::ArmRequest) {
          reply.type = udp::PacketType::ArmAck;
          reply.armed = true;
          send(reply);
          return;
        }
      }
    });
  }
  void waitForHandshake() {
    if (thread_.joinable()) thread_.join();
  }

  /// A sensor frame of this session with `sequence`, stamped `ageMs` in the past.
  void frame(std::uint64_t sequence, double ageMs = 0.0) {
    SensorFrame f;
    f.sequence = sequence;
    f.time = 1e-3 * static_cast<double>(sequence);
    f.lvdt = {1e-3, -1e-3};
    send(udp::sensorPacket(f, session_, monotonicNs() - std::llround(ageMs * 1e6), 0, 0));
  }
  std::uint32_t session() const { return session_; }

 private:
  int port_ = 0;  // before fd_: the constructor fills it while binding fd_
  int fd_ = -1;
  sockaddr_in workbench_{};
  std::uint32_t session_ = 0;
  std::thread thread_;
};

NetworkedRigConfig configFor(int port) {
  NetworkedRigConfig c;
  c.port = port;
  c.linkTimeout = 0.1;
  return c;
}

// Loopback delivers within microseconds; this leaves room for a descheduled test thread.
void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(20)); }

class ArmedRig : public ::testing::Test {
 protected:
  void SetUp() override {
    fake.answer();
    ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
    fake.waitForHandshake();
  }
  FakeRig fake;
  NetworkedRig rig{configFor(fake.port())};
};

TEST_F(ArmedRig, TheNewestFrameWinsAndNothingIsCountedForAnOrderlyStream) {
  for (std::uint64_t s = 10; s <= 12; ++s) fake.frame(s);
  settle();
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 12u);
  EXPECT_DOUBLE_EQ(f.lvdt[0], 1e-3);
  const LinkStatistics s = rig.statistics();
  EXPECT_EQ(s.framesReceived, 3u);
  EXPECT_EQ(s.lost + s.late + s.duplicate + s.outOfOrder + s.malformed, 0u);
  EXPECT_TRUE(rig.armed());
  EXPECT_STREQ(rig.name(), "emulator");
  EXPECT_FALSE(rig.lockstep());
}

TEST_F(ArmedRig, DuplicatesAndOlderFramesAreIgnoredAndCounted) {
  fake.frame(10);
  fake.frame(12);
  fake.frame(12);  // duplicate
  fake.frame(11);  // out of order: fills the gap, so it is not lost
  settle();
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 12u);
  fake.frame(10);  // a duplicate of an older frame
  settle();
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 12u);  // still the newest: the supervisor sees it is not fresh
  const LinkStatistics s = rig.statistics();
  EXPECT_EQ(s.duplicate, 2u);
  EXPECT_EQ(s.outOfOrder, 1u);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_EQ(s.framesReceived, 3u);
}

TEST_F(ArmedRig, ASequenceGapIsCountedAsLost) {
  fake.frame(1);
  fake.frame(2);
  fake.frame(5);
  fake.frame(100);
  settle();
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 100u);
  EXPECT_EQ(rig.statistics().lost, 2u + 94u);
}

// Issue 12: forged sequence numbers made `lost` read 9223372036854774724. A frame further ahead
// than kMaxSensorSequenceJump is not believed (counted malformed, dropped); lost counts only
// believable gaps and never wraps.
TEST_F(ArmedRig, AForgedSequenceFarAheadIsDroppedAsMalformedAndLostStaysTheRealGap) {
  fake.frame(1000);
  fake.frame(std::uint64_t{1} << 63);             // forged
  fake.frame(~std::uint64_t{0});                  // forged, the largest sequence
  fake.frame(1000 + kMaxSensorSequenceJump + 1);  // one beyond the believable jump
  fake.frame(1003);                               // the real stream goes on: 2 lost
  settle();
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 1003u);
  const LinkStatistics s = rig.statistics();
  EXPECT_EQ(s.malformed, 3u);
  EXPECT_EQ(s.lost, 2u);
  EXPECT_EQ(s.framesReceived, 2u);
  EXPECT_EQ(s.outOfOrder, 0u);
  // The largest believable jump is still a gap.
  fake.frame(1003 + kMaxSensorSequenceJump);
  settle();
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 1003u + kMaxSensorSequenceJump);
  EXPECT_EQ(rig.statistics().lost, 2u + kMaxSensorSequenceJump - 1u);
}

TEST_F(ArmedRig, AFrameOlderThanTheLateThresholdIsCountedLateButStillUsed) {
  fake.frame(1, 0.0);
  fake.frame(2, 10.0);  // stamped 10 ms ago: transit 10 ms > 2 ms
  settle();
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 2u);
  const LinkStatistics s = rig.statistics();
  EXPECT_EQ(s.late, 1u);
  EXPECT_GT(s.maxTransit, 0.009);
  EXPECT_LT(s.handshakeRoundTrip, 0.5);
}

TEST_F(ArmedRig, MalformedDatagramsAndForeignSessionsAreCountedAndIgnored) {
  fake.frame(1);
  const std::uint8_t garbage[20] = {1, 2, 3};
  fake.sendRaw(garbage, sizeof garbage);
  SensorFrame other;
  other.sequence = 50;
  fake.send(udp::sensorPacket(other, fake.session() + 1, monotonicNs(), 0, 0));
  settle();
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 1u);
  const LinkStatistics s = rig.statistics();
  EXPECT_EQ(s.malformed, 1u);
  EXPECT_EQ(s.foreign, 1u);
}

TEST_F(ArmedRig, NoFreshFrameForLongerThanTheLinkTimeoutReturnsError) {
  fake.frame(1);
  settle();
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  // Within the 100 ms link timeout the previous frame comes back (not fresh: same sequence).
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  f.sequence = 999;
  EXPECT_EQ(rig.read(&f), Status::Error);
  EXPECT_EQ(f.sequence, 999u);  // untouched
  EXPECT_GE(rig.statistics().linkTimeouts, 1u);
  // A fresh frame brings the link back.
  fake.frame(2);
  settle();
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 2u);
}

TEST_F(ArmedRig, WriteSendsCommandFramesAndSafeStateAndDisarmSendZeroForce) {
  CommandFrame c;
  c.force = {120.0, -80.0};
  ASSERT_EQ(rig.write(c), Status::Ok);
  c.force = {121.0, -81.0};
  ASSERT_EQ(rig.write(c), Status::Ok);
  udp::Packet p1, p2;
  ASSERT_TRUE(fake.receive(&p1));
  ASSERT_TRUE(fake.receive(&p2));
  EXPECT_EQ(p1.type, udp::PacketType::CommandFrame);
  EXPECT_EQ(p1.session, fake.session());
  EXPECT_EQ(p1.force[0], 120.0);
  EXPECT_EQ(p2.force[1], -81.0);
  EXPECT_EQ(p2.sequence, p1.sequence + 1);
  EXPECT_EQ(p1.flags & udp::kCommandZeroForce, 0u);

  c.force = {std::nan(""), 0.0};
  EXPECT_EQ(rig.write(c), Status::InvalidInput);

  rig.safeState();
  udp::Packet safe;
  ASSERT_TRUE(fake.receive(&safe));
  EXPECT_NE(safe.flags & udp::kCommandZeroForce, 0u);
  EXPECT_EQ(safe.force[0], 0.0);
  EXPECT_GT(rig.statistics().safeStateUnixTime, 1.6e9);  // a Unix time, 2020 or later
  c.force = {50.0, 50.0};
  ASSERT_EQ(rig.write(c), Status::Ok);  // after the safe state: zero force until re-armed
  ASSERT_TRUE(fake.receive(&safe));
  EXPECT_EQ(safe.force[0], 0.0);

  EXPECT_EQ(rig.disarm(), Status::Ok);
  EXPECT_FALSE(rig.armed());
  udp::Packet p;
  bool sawDisarm = false;
  while (fake.receive(&p, 100)) sawDisarm = sawDisarm || p.type == udp::PacketType::Disarm;
  EXPECT_TRUE(sawDisarm);
  EXPECT_EQ(rig.write(c), Status::Error);
  SensorFrame f;
  EXPECT_EQ(rig.read(&f), Status::Error);
}

TEST(NetworkedRig, ArmWithoutAnAnsweringRigGivesAClearErrorAfterTheTimeout) {
  FakeRig silent;  // bound, never answers
  NetworkedRig rig(configFor(silent.port()));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(rig.arm(), Status::Error);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(rig.armError(), "no rig-emulator answered at 127.0.0.1:" +
                                std::to_string(silent.port()) + " within 500 ms");
  EXPECT_GE(elapsed, 0.5);
  EXPECT_LT(elapsed, 2.0);
  EXPECT_FALSE(rig.armed());
  udp::Packet hello;
  ASSERT_TRUE(silent.receive(&hello, 0));
  EXPECT_EQ(hello.type, udp::PacketType::Hello);
  EXPECT_NE(hello.session, 0u);
  EXPECT_EQ(hello.periodNs, 1000000u);
}

TEST(NetworkedRig, TheHandshakeBeforeArmingWithNoRigListeningNamesTheAddress) {
  FakeRig silent;  // bound, never answers
  NetworkedRig rig(configFor(silent.port()));
  std::string error;
  SensorFrame state;
  EXPECT_EQ(linkHandshake(rig, &error, &state), Status::Error);
  EXPECT_EQ(error, "no rig-emulator answered at 127.0.0.1:" + std::to_string(silent.port()) +
                       " within 500 ms");
  EXPECT_FALSE(rig.armed());
}

TEST(NetworkedRig, ARefusalIsReportedWithItsReason) {
  FakeRig busy;
  busy.answer(udp::RefuseReason::Busy);
  NetworkedRig rig(configFor(busy.port()));
  EXPECT_EQ(rig.arm(), Status::Error);
  EXPECT_NE(rig.armError().find("refused: busy"), std::string::npos) << rig.armError();
}

TEST(NetworkedRig, ABadAddressOrConfigurationIsRefusedNamingIt) {
  NetworkedRigConfig c;
  parseRigAddress("10.1.2.3:5000", &c);
  EXPECT_EQ(c.host, "10.1.2.3");
  EXPECT_EQ(c.port, 5000);
  parseRigAddress("localhost", &c);
  EXPECT_EQ(c.port, udp::kDefaultPort);
  for (const char* bad : {":47800", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:70000", "h:12x"}) {
    try {
      parseRigAddress(bad, &c);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  NetworkedRigConfig negative;
  negative.linkTimeout = -1.0;
  std::string error;
  EXPECT_FALSE(negative.isValid(&error));
  EXPECT_NE(error.find("linkTimeout = -1"), std::string::npos) << error;
  EXPECT_THROW(NetworkedRig{negative}, std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::hw
