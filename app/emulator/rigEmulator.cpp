#include "app/emulator/rigEmulator.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "core/common/validation.h"

namespace rigbench::emulator {

namespace udp = hw::udp;

namespace {

constexpr std::int64_t kNsPerS = 1000000000;
constexpr std::size_t kMaxHeld = 4096;     // delayed frames in flight (1 s at 4 kHz)
constexpr std::int64_t kMaxCatchUp = 100;  // missed periods simulated after a late wake-up

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void bump(std::atomic<std::uint64_t>& c, std::uint64_t by = 1) {
  c.store(c.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
}

bool sameAddress(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

const sim::JointSimulatorConfig& validated(const EmulatorConfig& c) {
  std::string error;
  if (!c.isValid(&error)) throw std::invalid_argument(error);
  return c.rig;
}

}  // namespace

bool EmulatorConfig::isValid(std::string* error) const {
  Validator v("EmulatorConfig");
  std::string inner;
  if (!rig.isValid(&inner)) v.require(false, "rig", 0.0, inner);
  in_addr probe{};
  v.require(inet_pton(AF_INET, bindAddress.c_str(), &probe) == 1, "bindAddress", 0.0,
            "'" + bindAddress + "' must be a numeric IPv4 address")
      .require(port >= 0 && port <= 65535, "port", port, "must lie in [0, 65535]")
      .finite("initialAngle", initialAngle)
      .positive("maxPushForce", maxPushForce)
      .require(maxPullForce < 0.0 && std::isfinite(maxPullForce), "maxPullForce", maxPullForce,
               "must be finite and < 0 (a pulling force)")
      .require(maxValveCurrent > 0.0 && maxValveCurrent <= 65.0, "maxValveCurrent", maxValveCurrent,
               "must lie in (0, 65] A")
      .positive("commandTimeout", commandTimeout)
      .positive("sessionTimeout", sessionTimeout)
      .require(priority >= 0 && priority <= 99, "priority", priority, "must lie in [0, 99]")
      .inRange("faults.drop", faults.drop, 0.0, 1.0)
      .inRange("faults.delayMs", faults.delayMs, 0.0, 1000.0)
      .inRange("faults.delayProbability", faults.delayProbability, 0.0, 1.0)
      .inRange("faults.duplicate", faults.duplicate, 0.0, 1.0)
      .inRange("faults.reorder", faults.reorder, 0.0, 1.0);
  return v.report(error);
}

void enableEffects(const std::string& list, sim::UnmodelledEffectsConfig* e) {
  const char* known =
      "backlash, supply_pressure_drop, mount_compliance, piston_friction, sensor_errors, "
      "transport_delay, resonance, lvdt_noise, all, none";
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    const bool all = name == "all";
    bool matched = all || name.empty() || name == "none";
    const auto on = [&](const char* effect, bool* flag) {
      if (all || name == effect) {
        *flag = true;
        matched = true;
      }
    };
    on("backlash", &e->backlash.enabled);
    on("supply_pressure_drop", &e->supplyPressureDrop.enabled);
    on("mount_compliance", &e->mountCompliance.enabled);
    on("piston_friction", &e->pistonFriction.enabled);
    on("sensor_errors", &e->sensorErrors.enabled);
    on("transport_delay", &e->transportDelay.enabled);
    on("resonance", &e->resonance.enabled);
    on("lvdt_noise", &e->lvdtNoise.enabled);
    if (!matched) {
      throw std::invalid_argument("--effects: unknown effect '" + name + "' (known: " + known +
                                  ")");
    }
    begin = end + 1;
  }
}

RigEmulator::RigEmulator(const EmulatorConfig& config)
    : config_(config),
      simulator_(validated(config), config.initialAngle),
      random_(config.faults.seed) {
  simulator_.arm();  // the card's plant always runs; arming is the session's state
  periodNs_ = std::llround(config_.rig.controlPeriod * 1e9);
  held_.reserve(kMaxHeld);

  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (socket_ < 0) {
    throw std::runtime_error(std::string("rig-emulator: cannot open a UDP socket (") +
                             std::strerror(errno) + ")");
  }
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(static_cast<std::uint16_t>(config_.port));
  inet_pton(AF_INET, config_.bindAddress.c_str(), &local.sin_addr);
  if (::bind(socket_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int err = errno;
    ::close(socket_);
    throw std::runtime_error("rig-emulator: cannot bind " + config_.bindAddress + ":" +
                             std::to_string(config_.port) + " (" + std::strerror(err) + ")");
  }
  socklen_t length = sizeof local;
  getsockname(socket_, reinterpret_cast<sockaddr*>(&local), &length);
  port_ = ntohs(local.sin_port);
}

RigEmulator::~RigEmulator() {
  if (socket_ >= 0) ::close(socket_);
}

std::string RigEmulator::address() const {
  return config_.bindAddress + ":" + std::to_string(port_);
}

EmulatorStatistics RigEmulator::statistics() const {
  const auto get = [](const std::atomic<std::uint64_t>& c) {
    return c.load(std::memory_order_relaxed);
  };
  EmulatorStatistics s;
  s.periods = get(counters_.periods);
  s.overruns = get(counters_.overruns);
  s.framesSent = get(counters_.framesSent);
  s.framesDropped = get(counters_.framesDropped);
  s.framesDelayed = get(counters_.framesDelayed);
  s.framesDuplicated = get(counters_.framesDuplicated);
  s.framesReordered = get(counters_.framesReordered);
  s.commandsApplied = get(counters_.commandsApplied);
  s.commandsStale = get(counters_.commandsStale);
  s.commandsClamped = get(counters_.commandsClamped);
  s.commandTimeouts = get(counters_.commandTimeouts);
  s.malformed = get(counters_.malformed);
  s.refused = get(counters_.refused);
  s.sessions = get(counters_.sessions);
  s.lockChanges = get(counters_.lockChanges);
  return s;
}

bool RigEmulator::chance(double probability) {
  if (probability <= 0.0) return false;
  return std::uniform_real_distribution<double>(0.0, 1.0)(random_) < probability;
}

void RigEmulator::reply(udp::Packet packet, const sockaddr_in& to) {
  packet.sequence = ++controlSequence_;
  packet.timeNs = monotonicNs();
  std::uint8_t bytes[udp::kMaxPacketSize];
  std::size_t size = 0;
  if (udp::encode(packet, bytes, sizeof bytes, &size) != Status::Ok) return;
  ::sendto(socket_, bytes, size, MSG_DONTWAIT | MSG_NOSIGNAL,
           reinterpret_cast<const sockaddr*>(&to), sizeof to);
}

void RigEmulator::sendBytes(const std::uint8_t* bytes, std::size_t size) {
  if (!connected_) return;
  const ssize_t sent = ::sendto(socket_, bytes, size, MSG_DONTWAIT | MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
  if (sent == static_cast<ssize_t>(size)) bump(counters_.framesSent);
}

void RigEmulator::handle(const udp::Packet& p, const sockaddr_in& from, std::int64_t nowNs) {
  const bool ours = connected_ && p.session == session_ && sameAddress(from, peer_);
  udp::Packet answer;
  answer.session = p.session;
  answer.requestSequence = p.sequence;

  if (p.type == udp::PacketType::Hello) {
    const bool sessionAlive =
        connected_ && nowNs - lastHeardNs_ < std::llround(config_.sessionTimeout * 1e9);
    if (sessionAlive && !sameAddress(from, peer_)) {
      answer.type = udp::PacketType::Refuse;
      answer.reason = udp::RefuseReason::Busy;
      bump(counters_.refused);
      reply(answer, from);
      return;
    }
    if (!ours) {
      bump(counters_.sessions);
      // Each session starts from the safe state: the arm at rest at the initial angle with zero
      // force, whatever the last session left (an arm driven past its stroke would otherwise
      // trip every later run at its first tick).
      simulator_.reset(config_.initialAngle);
      wantedLock_ = PistonLock{};
    }
    connected_ = true;
    armed_ = false;
    session_ = p.session;
    peer_ = from;
    lastHeardNs_ = nowNs;
    haveCommand_ = false;
    commandSequence_ = 0;
    answer.type = udp::PacketType::Hello;
    answer.periodNs = static_cast<std::uint32_t>(periodNs_);
    answer.valveCurrentLimit = std::min(config_.maxValveCurrent, simulator_.valveCurrentLimit());
    reply(answer, from);
    return;
  }
  if (!ours) {
    // Requests of no accepted session are refused; stray frames and heartbeats are ignored.
    if (p.type == udp::PacketType::ArmRequest) {
      answer.type = udp::PacketType::Refuse;
      answer.reason = udp::RefuseReason::NotConnected;
      bump(counters_.refused);
      reply(answer, from);
    }
    return;
  }
  lastHeardNs_ = nowNs;
  switch (p.type) {
    case udp::PacketType::ArmRequest:
      armed_ = true;
      haveCommand_ = false;
      answer.type = udp::PacketType::ArmAck;
      answer.armed = true;
      reply(answer, from);
      break;
    case udp::PacketType::Disarm:
      armed_ = false;
      connected_ = false;  // the session ends; a new Hello opens the next one
      break;
    case udp::PacketType::CommandFrame:
      if (haveCommand_ && p.sequence <= commandSequence_) {
        bump(counters_.commandsStale);
        break;
      }
      haveCommand_ = true;
      commandSequence_ = p.sequence;
      wantedLock_.locked = {(p.flags & udp::kCommandLockPiston1) != 0,
                            (p.flags & udp::kCommandLockPiston2) != 0};
      commandMode_ = p.mode;
      if (commandMode_ == CommandMode::ValveCurrent) {
        // Valve currents only with a piston held (the joint's plant takes forces only).
        const bool lockWanted = wantedLock_.locked[0] || wantedLock_.locked[1];
        commandZeroForce_ = (p.flags & udp::kCommandZeroForce) != 0 || !lockWanted ||
                            !std::isfinite(p.valveCurrent[0]) || !std::isfinite(p.valveCurrent[1]);
        const double limit = std::min(config_.maxValveCurrent, simulator_.valveCurrentLimit());
        for (std::size_t i = 0; i < 2; ++i) {
          commandCurrent_[i] =
              commandZeroForce_ ? 0.0 : std::clamp(p.valveCurrent[i], -limit, limit);
        }
        if (!commandZeroForce_ &&
            (commandCurrent_[0] != p.valveCurrent[0] || commandCurrent_[1] != p.valveCurrent[1])) {
          bump(counters_.commandsClamped);
        }
      } else {
        commandZeroForce_ = (p.flags & udp::kCommandZeroForce) != 0 || !std::isfinite(p.force[0]) ||
                            !std::isfinite(p.force[1]);
        // The card's own limits: a command beyond what the actuators can do is clamped to it.
        for (std::size_t i = 0; i < 2; ++i) {
          commandForce_[i] = commandZeroForce_ ? 0.0
                                               : std::clamp(p.force[i], config_.maxPullForce,
                                                            config_.maxPushForce);
        }
        if (commandForce_[0] != p.force[0] || commandForce_[1] != p.force[1]) {
          if (!commandZeroForce_) bump(counters_.commandsClamped);
        }
      }
      lastCommandNs_ = nowNs;
      bump(counters_.commandsApplied);
      break;
    default:  // heartbeat (or a packet only a rig sends): the session is alive
      break;
  }
}

void RigEmulator::handlePackets(std::int64_t nowNs) {
  for (int i = 0; i < 1024; ++i) {
    std::uint8_t bytes[512];
    sockaddr_in from{};
    socklen_t fromLength = sizeof from;
    const ssize_t n = ::recvfrom(socket_, bytes, sizeof bytes, MSG_DONTWAIT,
                                 reinterpret_cast<sockaddr*>(&from), &fromLength);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return;
      continue;  // e.g. ECONNREFUSED from an earlier send to a vanished workbench
    }
    udp::Packet packet;
    udp::PacketError error = udp::PacketError::None;
    if (udp::decode(bytes, static_cast<std::size_t>(n), &packet, &error) != Status::Ok) {
      bump(counters_.malformed);
      if (error == udp::PacketError::WrongVersion) {
        udp::Packet answer;
        answer.type = udp::PacketType::Refuse;
        answer.reason = udp::RefuseReason::VersionMismatch;
        bump(counters_.refused);
        reply(answer, from);
      }
      continue;
    }
    handle(packet, from, nowNs);
  }
}

void RigEmulator::simulatePeriod(std::int64_t nowNs) {
  if (connected_ && nowNs - lastHeardNs_ > std::llround(config_.sessionTimeout * 1e9)) {
    connected_ = armed_ = false;  // the workbench vanished: end its session
  }
  const bool commandTimedOut =
      haveCommand_ && nowNs - lastCommandNs_ > std::llround(config_.commandTimeout * 1e9);
  if (armed_ && commandTimedOut) bump(counters_.commandTimeouts);
  zeroForceNow_ = !armed_ || !haveCommand_ || commandZeroForce_ || commandTimedOut;
  // The emulated fixture follows the workbench's request (allocates the locked actuators' state:
  // the card's loop, not the workbench's real-time path).
  if (armed_ && haveCommand_ && wantedLock_.locked != simulator_.pistonLock().locked) {
    simulator_.lockPistons(wantedLock_, nullptr);
    bump(counters_.lockChanges);
  }
  CommandFrame command;
  command.sequence = commandSequence_;
  const bool current = commandMode_ == CommandMode::ValveCurrent && simulator_.locked();
  if (current && !zeroForceNow_) {
    command.mode = CommandMode::ValveCurrent;
    command.valveCurrent = commandCurrent_;
  } else {
    command.force = zeroForceNow_ || commandMode_ == CommandMode::ValveCurrent
                        ? std::array<double, 2>{0.0, 0.0}
                        : commandForce_;
  }
  simulator_.write(command);
  ++frameSequence_;
  bump(counters_.periods);
}

void RigEmulator::sendFrame(std::int64_t nowNs) {
  if (!connected_) return;
  SensorFrame frame;
  simulator_.read(&frame);
  frame.sequence = frameSequence_;
  std::uint32_t flags = 0;
  if (armed_) flags |= udp::kSensorArmed;
  if (zeroForceNow_) flags |= udp::kSensorZeroForce;
  const PistonLock lock = simulator_.pistonLock();
  if (lock.locked[0]) flags |= udp::kSensorPiston1Locked;
  if (lock.locked[1]) flags |= udp::kSensorPiston2Locked;
  if (commandMode_ == CommandMode::ValveCurrent && simulator_.locked() && !zeroForceNow_) {
    flags |= udp::kSensorValveCurrentMode;
  }
  const udp::Packet packet = udp::sensorPacket(frame, session_, nowNs, commandSequence_, flags);
  Held h;
  if (udp::encode(packet, h.bytes, sizeof h.bytes, &h.size) != Status::Ok) return;

  const FaultInjection& f = config_.faults;
  if (chance(f.drop)) {
    bump(counters_.framesDropped);
    return;
  }
  if (f.delayMs > 0.0 && chance(f.delayProbability) && held_.size() < kMaxHeld) {
    h.dueNs = nowNs + std::llround(f.delayMs * 1e6);
    held_.push_back(h);
    bump(counters_.framesDelayed);
    return;
  }
  const bool twice = chance(f.duplicate);
  if (!haveReordered_ && chance(f.reorder)) {
    reordered_ = h;  // goes out right after the next frame
    haveReordered_ = true;
    bump(counters_.framesReordered);
    return;
  }
  sendBytes(h.bytes, h.size);
  if (twice) {
    sendBytes(h.bytes, h.size);
    bump(counters_.framesDuplicated);
  }
  if (haveReordered_) {
    sendBytes(reordered_.bytes, reordered_.size);
    haveReordered_ = false;
  }
}

void RigEmulator::sendDue(std::int64_t nowNs) {
  // Delayed frames keep their order (one delay for all).
  std::size_t sent = 0;
  while (sent < held_.size() && held_[sent].dueNs <= nowNs) {
    sendBytes(held_[sent].bytes, held_[sent].size);
    ++sent;
  }
  held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(sent));
}

std::string RigEmulator::setUpScheduling() {
  std::string warning;
  if (config_.priority > 0) {
    sched_param param{};
    param.sched_priority = config_.priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err != 0) {
      warning = "SCHED_FIFO priority " + std::to_string(config_.priority) + " refused (" +
                std::strerror(err) + "): running at normal priority";
    }
  }
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // wake-ups within 1 ns of the deadline asked
  return warning;
}

void RigEmulator::run(const std::atomic<bool>& stop) {
  std::int64_t next = monotonicNs() + periodNs_;
  while (!stop.load(std::memory_order_acquire)) {
    // Until the deadline: answer packets as they arrive (prompt handshake replies).
    std::int64_t now = monotonicNs();
    while (now < next && !stop.load(std::memory_order_acquire)) {
      const std::int64_t wait = next - now;
      const timespec timeout{static_cast<time_t>(wait / kNsPerS),
                             static_cast<long>(wait % kNsPerS)};
      pollfd fd{socket_, POLLIN, 0};
      if (ppoll(&fd, 1, &timeout, nullptr) > 0) handlePackets(monotonicNs());
      now = monotonicNs();
    }
    if (stop.load(std::memory_order_acquire)) break;
    handlePackets(now);
    // A late wake-up: the plant went on in the meantime; simulate the missed periods too and send
    // their frames in a burst (the card's samples are late, not lost; the workbench keeps the
    // newest).
    const std::int64_t missed = std::min<std::int64_t>((now - next) / periodNs_, kMaxCatchUp);
    if (missed > 0) bump(counters_.overruns);
    for (std::int64_t k = 0; k <= missed; ++k) {
      simulatePeriod(now);
      sendFrame(now);
    }
    sendDue(now);
    next += (1 + (now - next) / periodNs_) * periodNs_;
  }
  if (connected_) {
    udp::Packet bye;
    bye.type = udp::PacketType::Refuse;
    bye.reason = udp::RefuseReason::ShuttingDown;
    bye.session = session_;
    reply(bye, peer_);
    connected_ = armed_ = false;
  }
}

}  // namespace rigbench::emulator
