#pragma once
/// @file loopbackUdp.h
/// What the tests that play a rig over UDP share: a socket bound to 127.0.0.1 on a free port and
/// the monotonic clock the rig link's time stamps use.

#include <cstdint>
#include <stdexcept>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

namespace rigbench::test {

/// [ns] CLOCK_MONOTONIC, the clock of udp::Packet::timeNs.
inline std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

/// A UDP socket bound to 127.0.0.1 on a port the kernel picks, written to `port`.
/// @throws std::runtime_error when it cannot be bound.
inline int bindLoopbackUdp(int* port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot bind a UDP socket on 127.0.0.1");
  }
  socklen_t n = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  *port = ntohs(a.sin_port);
  return fd;
}

}  // namespace rigbench::test
