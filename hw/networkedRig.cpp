#include "hw/networkedRig.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "core/common/validation.h"

namespace rigbench::hw {

namespace {

constexpr std::int64_t kNsPerS = 1000000000;

std::int64_t clockNs(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}
std::int64_t monotonicNs() noexcept { return clockNs(CLOCK_MONOTONIC); }
std::int64_t realtimeNs() noexcept { return clockNs(CLOCK_REALTIME); }
std::int64_t toNs(double seconds) { return std::llround(seconds * 1e9); }

// Relaxed is enough: each counter has one writer (the control thread) and readers want a value,
// not an ordering.
// Saturating: a counter stops at its maximum rather than wrapping to a small number.
void bump(std::atomic<std::uint64_t>& c, std::uint64_t by = 1) noexcept {
  const std::uint64_t now = c.load(std::memory_order_relaxed);
  const std::uint64_t room = std::numeric_limits<std::uint64_t>::max() - now;
  c.store(now + std::min(by, room), std::memory_order_relaxed);
}

}  // namespace

bool NetworkedRigConfig::isValid(std::string* error) const {
  Validator v("NetworkedRigConfig");
  v.require(!host.empty(), "host", 0.0, "must not be empty")
      .require(port >= 1 && port <= 65535, "port", port, "must lie in [1, 65535]")
      .positive("armTimeout", armTimeout)
      .positive("retryInterval", retryInterval)
      .positive("linkTimeout", linkTimeout)
      .positive("heartbeatInterval", heartbeatInterval)
      .positive("lateThreshold", lateThreshold)
      .positive("controlPeriod", controlPeriod);
  return v.report(error);
}

void parseRigAddress(const std::string& address, NetworkedRigConfig* config) {
  const std::size_t colon = address.rfind(':');
  const std::string host = colon == std::string::npos ? address : address.substr(0, colon);
  if (host.empty()) {
    throw std::invalid_argument("rig address '" + address + "': the host is empty (use HOST:PORT)");
  }
  int port = udp::kDefaultPort;
  if (colon != std::string::npos) {
    const std::string text = address.substr(colon + 1);
    std::size_t used = 0;
    long value = -1;
    try {
      value = std::stol(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (text.empty() || used != text.size() || value < 1 || value > 65535) {
      throw std::invalid_argument("rig address '" + address + "': the port '" + text +
                                  "' must be a number in [1, 65535]");
    }
    port = static_cast<int>(value);
  }
  config->host = host;
  config->port = port;
}

NetworkedRig::NetworkedRig(const NetworkedRigConfig& config) : config_(config) {
  std::string error;
  if (!config_.isValid(&error)) throw std::invalid_argument(error);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(config_.port);
  const int rc = getaddrinfo(config_.host.c_str(), port.c_str(), &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw std::invalid_argument("NetworkedRigConfig.host = '" + config_.host +
                                "': does not resolve to an IPv4 address (" + gai_strerror(rc) +
                                ")");
  }
  sockaddr_in peer{};
  std::memcpy(&peer, found->ai_addr, sizeof peer);
  freeaddrinfo(found);

  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (socket_ < 0) {
    throw std::runtime_error(std::string("NetworkedRig: cannot open a UDP socket (") +
                             std::strerror(errno) + ")");
  }
  // Kernel arrival time stamps (CLOCK_REALTIME) make the transit independent of when read() runs.
  const int on = 1;
  setsockopt(socket_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  if (::connect(socket_, reinterpret_cast<const sockaddr*>(&peer), sizeof peer) != 0) {
    const int err = errno;
    ::close(socket_);
    throw std::runtime_error("NetworkedRig: cannot address " + address() + " (" +
                             std::strerror(err) + ")");
  }
}

NetworkedRig::~NetworkedRig() {
  if (armed()) disarm();
  if (socket_ >= 0) ::close(socket_);
}

std::string NetworkedRig::address() const {
  return config_.host + ":" + std::to_string(config_.port);
}

LinkStatistics NetworkedRig::statistics() const noexcept {
  const auto get = [](const std::atomic<std::uint64_t>& c) {
    return c.load(std::memory_order_relaxed);
  };
  const auto seconds = [](const std::atomic<std::int64_t>& ns) {
    return static_cast<double>(ns.load(std::memory_order_relaxed)) * 1e-9;
  };
  LinkStatistics s;
  s.framesReceived = get(counters_.framesReceived);
  s.lost = get(counters_.lost);
  s.late = get(counters_.late);
  s.duplicate = get(counters_.duplicate);
  s.outOfOrder = get(counters_.outOfOrder);
  s.malformed = get(counters_.malformed);
  s.foreign = get(counters_.foreign);
  s.commandsSent = get(counters_.commandsSent);
  s.sendFailures = get(counters_.sendFailures);
  s.linkTimeouts = get(counters_.linkTimeouts);
  s.maxTransit = seconds(counters_.maxTransitNs);
  s.clockOffset = seconds(counters_.clockOffsetNs);
  s.handshakeRoundTrip = seconds(counters_.roundTripNs);
  s.lastFrameUnixTime = seconds(counters_.lastFrameUnixNs);
  s.safeStateUnixTime = seconds(counters_.safeStateUnixNs);
  return s;
}

bool NetworkedRig::sendPacket(udp::Packet& packet) noexcept {
  packet.session = session_;
  packet.timeNs = realtimeNs();
  std::uint8_t buffer[udp::kMaxPacketSize];
  std::size_t size = 0;
  if (udp::encode(packet, buffer, sizeof buffer, &size) != Status::Ok) return false;
  const ssize_t sent = ::send(socket_, buffer, size, MSG_DONTWAIT | MSG_NOSIGNAL);
  lastSendNs_ = monotonicNs();
  if (sent != static_cast<ssize_t>(size)) {
    bump(counters_.sendFailures);
    return false;
  }
  return true;
}

int NetworkedRig::receive(udp::Packet* packet, std::int64_t* arrivalNs) noexcept {
  std::uint8_t buffer[512];
  // Control-message space for one timespec, aligned for cmsghdr.
  alignas(cmsghdr) std::uint8_t control[CMSG_SPACE(sizeof(timespec))];
  iovec iov{buffer, sizeof buffer};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(socket_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    // ECONNREFUSED (nobody listens at the rig's port) and other transient errors: the data
    // simply do not come; the link timeout and the watchdog deal with that.
    bump(counters_.sendFailures);
    return errno == EINTR || errno == ECONNREFUSED ? -1 : 0;
  }
  *arrivalNs = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      *arrivalNs = static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
    }
  }
  if (*arrivalNs == 0) *arrivalNs = realtimeNs();
  udp::PacketError error = udp::PacketError::None;
  if ((msg.msg_flags & MSG_TRUNC) != 0 ||
      udp::decode(buffer, static_cast<std::size_t>(n), packet, &error) != Status::Ok) {
    if (error == udp::PacketError::WrongVersion) {
      peerVersion_ = udp::peerVersion(buffer, static_cast<std::size_t>(n));
    }
    bump(counters_.malformed);
    return -1;
  }
  if (packet->session != session_) {
    bump(counters_.foreign);
    return -1;
  }
  return 1;
}

void NetworkedRig::acceptSensorFrame(const udp::Packet& packet, std::int64_t arrivalNs) noexcept {
  const std::uint64_t seq = packet.sequence;
  if (haveFrame_ && seq > newest_.sequence && seq - newest_.sequence > kMaxSensorSequenceJump) {
    bump(counters_.malformed);  // forged or corrupt: not believed
    return;
  }
  bool firstCopy = true;
  if (!haveFrame_ || seq > newest_.sequence) {
    if (haveFrame_) {
      const std::uint64_t shift = seq - newest_.sequence;
      bump(counters_.lost, shift - 1);
      window_ = shift >= 64 ? 1u : (window_ << shift) | 1u;
    } else {
      window_ = 1u;
    }
    newest_ = udp::toSensorFrame(packet);
    reportedLock_.locked = {(packet.flags & udp::kSensorPiston1Locked) != 0,
                            (packet.flags & udp::kSensorPiston2Locked) != 0};
    newestArrivalNs_ = arrivalNs;
    haveFrame_ = true;
    fresh_ = true;
  } else {
    const std::uint64_t age = newest_.sequence - seq;
    if (age < 64 && ((window_ >> age) & 1u) != 0) {
      bump(counters_.duplicate);
      firstCopy = false;
    } else {
      bump(counters_.outOfOrder);
      if (age < 64) {
        window_ |= std::uint64_t{1} << age;
        // It was counted lost when the gap opened; it has arrived after all.
        const std::uint64_t lost = counters_.lost.load(std::memory_order_relaxed);
        if (lost > 0) counters_.lost.store(lost - 1, std::memory_order_relaxed);
      }
    }
  }
  if (!firstCopy) return;
  bump(counters_.framesReceived);
  const std::int64_t transit = arrivalNs - (packet.timeNs - clockOffsetNs_);
  if (transit > toNs(config_.lateThreshold)) bump(counters_.late);
  if (transit > counters_.maxTransitNs.load(std::memory_order_relaxed)) {
    counters_.maxTransitNs.store(transit, std::memory_order_relaxed);
  }
}

Status NetworkedRig::read(SensorFrame* out) noexcept {
  if (out == nullptr) return Status::InvalidInput;
  if (!armed()) return Status::Error;
  udp::Packet packet;
  std::int64_t arrival = 0;
  // Bounded: a flood cannot keep the control thread here.
  for (int i = 0; i < 1024; ++i) {
    const int got = receive(&packet, &arrival);
    if (got == 0) break;
    if (got < 0) continue;
    if (packet.type == udp::PacketType::SensorFrame) {
      acceptSensorFrame(packet, arrival);
    } else if (packet.type == udp::PacketType::Refuse) {
      refused_ = true;  // shutting down, or it lost our session
    } else {
      bump(counters_.foreign);
    }
  }
  const std::int64_t now = monotonicNs();
  if (now - lastSendNs_ > toNs(config_.heartbeatInterval)) {
    udp::Packet beat;
    beat.type = udp::PacketType::Heartbeat;
    beat.sequence = ++controlSequence_;
    sendPacket(beat);
  }
  if (refused_) return Status::Error;
  if (fresh_) {
    fresh_ = false;
    lastFreshNs_ = now;
    counters_.lastFrameUnixNs.store(newestArrivalNs_, std::memory_order_relaxed);
    *out = newest_;
    return Status::Ok;
  }
  if (!haveFrame_ || now - lastFreshNs_ > toNs(config_.linkTimeout)) {
    bump(counters_.linkTimeouts);
    return Status::Error;
  }
  *out = newest_;
  return Status::Ok;
}

void NetworkedRig::sendCommand(const std::array<double, 2>& force, std::uint32_t flags,
                               CommandMode mode, const std::array<double, 2>& current) noexcept {
  udp::Packet p;
  p.type = udp::PacketType::CommandFrame;
  p.sequence = ++commandSequence_;
  p.force = force;
  p.flags = flags | lockFlags();
  p.mode = mode;
  p.valveCurrent = current;
  if (sendPacket(p)) bump(counters_.commandsSent);
}

std::uint32_t NetworkedRig::lockFlags() const noexcept {
  return (requestedLock_.locked[0] ? udp::kCommandLockPiston1 : 0u) |
         (requestedLock_.locked[1] ? udp::kCommandLockPiston2 : 0u);
}

Status NetworkedRig::lockPistons(const PistonLock& lock, std::string* error) {
  (void)error;
  requestedLock_ = lock;
  return Status::Ok;
}

std::string NetworkedRig::valveCurrentMissing() const {
  if (valveCurrentLimit_ > 0.0) return "";
  if (!helloAnswered_) {
    return "the 'emulator' backend at " + address() +
           " has not answered yet (its valve-current limit comes with the handshake)";
  }
  return "the rig at " + address() + " announced no valve-current output (limit 0 A)";
}

std::string NetworkedRig::versionNote() const {
  if (peerVersion_ == 0 || peerVersion_ == udp::kVersion) return "";
  return " (it speaks link protocol version " + std::to_string(peerVersion_) +
         ", this workbench version " + std::to_string(udp::kVersion) +
         ": update the rig-emulator or the workbench)";
}

Status NetworkedRig::write(const CommandFrame& command) noexcept {
  if (!armed()) return Status::Error;
  if (command.mode == CommandMode::ValveCurrent) {
    if (!std::isfinite(command.valveCurrent[0]) || !std::isfinite(command.valveCurrent[1]) ||
        !(valveCurrentLimit_ > 0.0)) {
      return Status::InvalidInput;
    }
  } else if (!std::isfinite(command.force[0]) || !std::isfinite(command.force[1])) {
    return Status::InvalidInput;
  }
  if (safe_) {
    sendCommand({0.0, 0.0}, udp::kCommandZeroForce);
  } else if (command.mode == CommandMode::ValveCurrent) {
    const double l = valveCurrentLimit_;
    sendCommand(
        {0.0, 0.0}, 0, CommandMode::ValveCurrent,
        {std::clamp(command.valveCurrent[0], -l, l), std::clamp(command.valveCurrent[1], -l, l)});
  } else {
    sendCommand(command.force, 0);
  }
  return Status::Ok;
}

void NetworkedRig::safeState() noexcept {
  if (!safe_ && armed()) {
    counters_.safeStateUnixNs.store(realtimeNs(), std::memory_order_relaxed);
  }
  safe_ = true;
  if (socket_ >= 0 && session_ != 0) sendCommand({0.0, 0.0}, udp::kCommandZeroForce);
}

Status NetworkedRig::disarm() noexcept {
  if (session_ != 0) {
    sendCommand({0.0, 0.0}, udp::kCommandZeroForce);
    for (int i = 0; i < 3; ++i) {
      udp::Packet p;
      p.type = udp::PacketType::Disarm;
      p.sequence = ++controlSequence_;
      sendPacket(p);
    }
  }
  armed_.store(false, std::memory_order_release);
  return Status::Ok;
}

Status NetworkedRig::arm() {
  if (armed()) disarm();
  armError_.clear();
  const long timeoutMs = std::lround(config_.armTimeout * 1e3);
  const std::string noAnswer =
      "no rig-emulator answered at " + address() + " within " + std::to_string(timeoutMs) + " ms";
  std::random_device entropy;
  do {
    session_ = static_cast<std::uint32_t>(entropy());
  } while (session_ == 0);

  // A fresh run: counters, window, flags.
  for (auto* c : {&counters_.framesReceived, &counters_.lost, &counters_.late, &counters_.duplicate,
                  &counters_.outOfOrder, &counters_.malformed, &counters_.foreign,
                  &counters_.commandsSent, &counters_.sendFailures, &counters_.linkTimeouts}) {
    c->store(0, std::memory_order_relaxed);
  }
  for (auto* c :
       {&counters_.maxTransitNs, &counters_.lastFrameUnixNs, &counters_.safeStateUnixNs}) {
    c->store(0, std::memory_order_relaxed);
  }
  haveFrame_ = fresh_ = safe_ = refused_ = false;
  window_ = 0;
  commandSequence_ = 0;

  const std::int64_t deadline = monotonicNs() + toNs(config_.armTimeout);
  const std::int64_t retry = toNs(config_.retryInterval);
  bool accepted = false;  // the rig answered our Hello
  std::int64_t lastRequest = 0, requestSentAt = 0;
  std::uint64_t requestSequence = 0;
  std::int64_t bestRoundTrip = -1;
  for (;;) {
    const std::int64_t now = monotonicNs();
    if (now >= deadline) {
      armError_ = noAnswer;
      if (accepted) armError_ += " to the arm request";
      armError_ += versionNote();
      return Status::Error;
    }
    if (requestSequence == 0 || now - lastRequest >= retry) {
      udp::Packet request;
      request.type = accepted ? udp::PacketType::ArmRequest : udp::PacketType::Hello;
      request.sequence = requestSequence = ++controlSequence_;
      request.periodNs = static_cast<std::uint32_t>(toNs(config_.controlPeriod));
      sendPacket(request);
      requestSentAt = realtimeNs();
      lastRequest = now;
    }
    const std::int64_t wait = std::min(deadline, lastRequest + retry) - now;
    pollfd fd{socket_, POLLIN, 0};
    ::poll(&fd, 1, static_cast<int>(std::max<std::int64_t>(1, wait / 1000000)));

    udp::Packet reply;
    std::int64_t arrival = 0;
    int got = 0;
    while ((got = receive(&reply, &arrival)) != 0) {
      if (got < 0) continue;
      if (reply.type == udp::PacketType::Refuse) {
        armError_ = "rig-emulator at " + address() + " refused: " + toString(reply.reason);
        return Status::Error;
      }
      const bool answersHello = !accepted && reply.type == udp::PacketType::Hello;
      const bool answersArm = accepted && reply.type == udp::PacketType::ArmAck;
      if (!answersHello && !answersArm) continue;  // e.g. sensor frames before arming
      if (reply.requestSequence == requestSequence) {
        // NTP's estimate: the rig stamped its reply half-way through the round trip.
        const std::int64_t roundTrip = arrival - requestSentAt;
        if (bestRoundTrip < 0 || roundTrip < bestRoundTrip) {
          bestRoundTrip = roundTrip;
          clockOffsetNs_ = reply.timeNs - (requestSentAt + roundTrip / 2);
        }
      }
      if (answersHello) {
        valveCurrentLimit_ = reply.valveCurrentLimit;
        helloAnswered_ = true;
        accepted = true;
        requestSequence = 0;  // send the ArmRequest now
        break;
      }
      if (!reply.armed) {
        armError_ = "rig-emulator at " + address() + " did not arm";
        return Status::Error;
      }
      counters_.clockOffsetNs.store(clockOffsetNs_, std::memory_order_relaxed);
      counters_.roundTripNs.store(std::max<std::int64_t>(0, bestRoundTrip),
                                  std::memory_order_relaxed);
      lastFreshNs_ = monotonicNs();
      armed_.store(true, std::memory_order_release);
      return Status::Ok;
    }
  }
}

}  // namespace rigbench::hw

namespace rigbench::hw {

Status NetworkedRig::probe(SensorFrame* state) {
  if (armed()) {
    armError_ = "probe: the rig at " + address() + " is armed";
    return Status::Error;
  }
  armError_.clear();
  const long timeoutMs = std::lround(config_.armTimeout * 1e3);
  std::random_device entropy;
  do {
    session_ = static_cast<std::uint32_t>(entropy());
  } while (session_ == 0);
  const std::int64_t deadline = monotonicNs() + toNs(config_.armTimeout);
  const std::int64_t retry = toNs(config_.retryInterval);
  bool answered = false;
  std::int64_t lastHello = 0;
  std::uint64_t helloSequence = 0;
  Status result = Status::Error;
  for (;;) {
    const std::int64_t now = monotonicNs();
    if (now >= deadline) {
      armError_ = answered ? "rig-emulator at " + address() +
                                 " answered but sent no sensor frame "
                                 "within " +
                                 std::to_string(timeoutMs) + " ms"
                           : "no rig-emulator answered at " + address() + " within " +
                                 std::to_string(timeoutMs) + " ms" + versionNote();
      break;
    }
    if (!answered && (helloSequence == 0 || now - lastHello >= retry)) {
      udp::Packet hello;
      hello.type = udp::PacketType::Hello;
      hello.sequence = helloSequence = ++controlSequence_;
      hello.periodNs = static_cast<std::uint32_t>(toNs(config_.controlPeriod));
      sendPacket(hello);
      lastHello = now;
    }
    const std::int64_t wait = std::min(deadline, lastHello + retry) - now;
    pollfd fd{socket_, POLLIN, 0};
    ::poll(&fd, 1, static_cast<int>(std::max<std::int64_t>(1, wait / 1000000)));
    udp::Packet reply;
    std::int64_t arrival = 0;
    int got = 0;
    bool done = false;
    while ((got = receive(&reply, &arrival)) != 0) {
      if (got < 0) continue;
      if (reply.type == udp::PacketType::Refuse) {
        armError_ = "rig-emulator at " + address() + " refused: " + toString(reply.reason);
        done = true;
        break;
      }
      if (reply.type == udp::PacketType::Hello) {
        answered = true;
        valveCurrentLimit_ = reply.valveCurrentLimit;
        helloAnswered_ = true;
      }
      if (answered && reply.type == udp::PacketType::SensorFrame) {
        if (state != nullptr) *state = udp::toSensorFrame(reply);
        result = Status::Ok;
        done = true;
        break;
      }
    }
    if (done) break;
  }
  if (answered) {  // end the session: the run's arm() opens its own
    for (int i = 0; i < 3; ++i) {
      udp::Packet p;
      p.type = udp::PacketType::Disarm;
      p.sequence = ++controlSequence_;
      sendPacket(p);
    }
  }
  session_ = 0;
  return result;
}

Status linkHandshake(RigInterface& rig, std::string* error, SensorFrame* state) {
  auto* net = dynamic_cast<NetworkedRig*>(&rig);
  if (net == nullptr) return Status::Ok;
  const Status s = net->probe(state);
  if (s != Status::Ok && error != nullptr) *error = net->armError();
  return s;
}

}  // namespace rigbench::hw
