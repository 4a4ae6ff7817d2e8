// Proves that NetworkedRig's real-time calls (read, write, safeState) allocate nothing, with
// frames, duplicates, gaps and garbage arriving and a heartbeat falling due.
#include <chrono>
#include <stdexcept>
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

#include "support/allocationCounter.h"
#include "support/loopbackUdp.h"

namespace rigbench::hw {
namespace {

using test::monotonicNs;

// A minimal rig: answers the handshake once, then sends frames on request.
class Peer {
 public:
  Peer() : fd_(test::bindLoopbackUdp(&port_)) {}
  ~Peer() { ::close(fd_); }
  int port() const { return port_; }
  void handshake() {
    for (int i = 0; i < 20; ++i) {
      pollfd fd{fd_, POLLIN, 0};
      if (::poll(&fd, 1, 1000) <= 0) return;
      std::uint8_t bytes[512];
      socklen_t n = sizeof to_;
      const ssize_t size =
          ::recvfrom(fd_, bytes, sizeof bytes, 0, reinterpret_cast<sockaddr*>(&to_), &n);
      udp::Packet p;
      if (size <= 0 || udp::decode(bytes, static_cast<std::size_t>(size), &p) != Status::Ok)
        continue;
      session_ = p.session;
      udp::Packet r;
      r.session = p.session;
      r.requestSequence = p.sequence;
      r.timeNs = monotonicNs();
      r.type = p.type == udp::PacketType::Hello ? udp::PacketType::Hello : udp::PacketType::ArmAck;
      r.armed = true;
      r.valveCurrentLimit = 0.5;  // the card can command valve currents
      send(r);
      if (p.type == udp::PacketType::ArmRequest) return;
    }
  }
  void send(const udp::Packet& p) {
    std::uint8_t bytes[udp::kMaxPacketSize];
    std::size_t size = 0;
    udp::encode(p, bytes, sizeof bytes, &size);
    ::sendto(fd_, bytes, size, 0, reinterpret_cast<const sockaddr*>(&to_), sizeof to_);
  }
  void frame(std::uint64_t sequence) {
    SensorFrame f;
    f.sequence = sequence;
    send(udp::sensorPacket(f, session_, monotonicNs(), 0, 0));
  }
  void garbage() {
    const std::uint8_t bytes[30] = {7};
    ::sendto(fd_, bytes, sizeof bytes, 0, reinterpret_cast<const sockaddr*>(&to_), sizeof to_);
  }

 private:
  int port_ = 0;  // before fd_: the constructor fills it while binding fd_
  int fd_ = -1;
  sockaddr_in to_{};
  std::uint32_t session_ = 0;
};

TEST(NetworkedRigAllocation, ReadWriteAndSafeStateAllocateNothing) {
  Peer peer;
  NetworkedRigConfig config;
  config.port = peer.port();
  config.heartbeatInterval = 0.005;  // so that heartbeats are sent inside the counted loop
  NetworkedRig rig(config);
  std::thread handshake([&] { peer.handshake(); });
  ASSERT_EQ(rig.arm(), Status::Ok) << rig.armError();
  handshake.join();

  SensorFrame frame;
  CommandFrame command;
  int reads = 0;
  test::AllocationCounter guard;
  for (std::uint64_t k = 1; k <= 200; ++k) {
    peer.frame(k % 7 == 0 ? k + 1 : k);  // gaps and, one later, a duplicate
    if (k % 50 == 0) peer.garbage();
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    if (rig.read(&frame) == Status::Ok) ++reads;
    command.force = {static_cast<double>(k), -static_cast<double>(k)};
    // Every third tick in valve-current mode (clamped to the card's 0.5 A on the way out).
    command.mode = k % 3 == 0 ? CommandMode::ValveCurrent : CommandMode::Force;
    command.valveCurrent = {1e-3 * static_cast<double>(k), -0.2};
    EXPECT_EQ(rig.write(command), Status::Ok);
  }
  rig.safeState();
  EXPECT_EQ(rig.write(command), Status::Ok);
  const LinkStatistics s = rig.statistics();
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_DOUBLE_EQ(rig.valveCurrentLimit(), 0.5);
  EXPECT_GT(reads, 150);
  EXPECT_GT(s.duplicate, 0u);
  EXPECT_EQ(s.malformed, 4u);
}

}  // namespace
}  // namespace rigbench::hw
