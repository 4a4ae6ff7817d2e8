#include "hw/comediRig.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <stdexcept>

#ifdef RIGBENCH_HAVE_COMEDI
#include "hw/comediDevice.h"
#endif

namespace rigbench::hw {

namespace {

const DaqChannelMap& validated(const DaqChannelMap& map, const DaqDevice& device) {
  std::string error;
  if (!map.isValidFor(device, &error)) throw std::invalid_argument(error);
  return map;
}

DaqDevice& deref(const std::unique_ptr<DaqDevice>& device) {
  if (!device) throw std::invalid_argument("ComediRig: the device must not be null");
  return *device;
}

}  // namespace

bool comediAvailable() noexcept {
#ifdef RIGBENCH_HAVE_COMEDI
  return true;
#else
  return false;
#endif
}

ComediRig::ComediRig(const DaqChannelMap& map, DaqDevice& device)
    : device_(device), map_(validated(map, device)) {
  for (std::size_t i = 0; i < 2; ++i) {
    lvdt_[i] = scaled(map_.lvdt[i]);
    loadCell_[i] = scaled(map_.loadCell[i]);
    valveCurrent_[i] = scaled(map_.valveCurrent[i]);
    forceCommand_[i] = scaled(map_.forceCommand[i]);
    const Scaled& s = forceCommand_[i];
    const double counts = std::round(-s.atZero / s.perCount);
    zeroCounts_[i] =
        static_cast<std::uint32_t>(std::clamp(counts, 0.0, static_cast<double>(s.maxdata)));
  }
  epoch_ = monotonicNow();
  if (map_.arm.connected()) {
    const auto sub = static_cast<unsigned>(map_.arm.subdevice);
    const auto chan = static_cast<unsigned>(map_.arm.channel);
    if (device_.configureDigitalOutput(sub, chan) != Status::Ok) {
      throw std::invalid_argument("DaqChannelMap.arm: " + device_.fileName() +
                                  " refused to make subdevice " + std::to_string(sub) + " line " +
                                  std::to_string(chan) + " an output");
    }
  }
  safeState();  // a fresh rig starts de-energised, whatever the outputs held before
}

ComediRig::ComediRig(const DaqChannelMap& map, std::unique_ptr<DaqDevice> device)
    : ComediRig(map, deref(device)) {
  owned_ = std::move(device);
}

ComediRig::~ComediRig() { safeState(); }

ComediRig::Scaled ComediRig::scaled(const DaqAnalogChannel& c) const {
  Scaled s;
  if (!c.connected()) return s;
  s.connected = true;
  s.subdevice = static_cast<unsigned>(c.subdevice);
  s.channel = static_cast<unsigned>(c.channel);
  s.range = static_cast<unsigned>(c.range);
  const DaqRange r = device_.range(s.subdevice, s.channel, s.range);
  s.maxdata = r.maxdata;
  // volts = min + counts (max - min) / maxdata; value = offset + gain volts.
  s.atZero = c.offset + c.gain * r.minVolts;
  s.perCount = c.gain * (r.maxVolts - r.minVolts) / static_cast<double>(r.maxdata);
  return s;
}

double ComediRig::monotonicNow() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Status ComediRig::readValue(const Scaled& s, double* value) noexcept {
  std::uint32_t counts = 0;
  if (device_.readAnalog(s.subdevice, s.channel, s.range, map_.reference, &counts) != Status::Ok) {
    return Status::Error;
  }
  *value = s.atZero + s.perCount * static_cast<double>(counts);
  return Status::Ok;
}

Status ComediRig::read(SensorFrame* out) noexcept {
  if (out == nullptr) return Status::InvalidInput;
  SensorFrame f;
  for (std::size_t i = 0; i < 2; ++i) {
    if (readValue(lvdt_[i], &f.lvdt[i]) != Status::Ok) return Status::Error;
    if (readValue(loadCell_[i], &f.force[i]) != Status::Ok) return Status::Error;
    if (valveCurrent_[i].connected &&
        readValue(valveCurrent_[i], &f.valveCurrent[i]) != Status::Ok) {
      return Status::Error;
    }
  }
  f.time = monotonicNow() - epoch_;
  f.sequence = ++sequence_;
  *out = f;
  return Status::Ok;
}

std::uint32_t ComediRig::forceToCounts(int i, double newtons) const noexcept {
  const Scaled& s = forceCommand_[static_cast<std::size_t>(i & 1)];
  const double f = std::clamp(newtons, map_.minForceCommand, map_.maxForceCommand);
  const double counts = std::round((f - s.atZero) / s.perCount);
  return static_cast<std::uint32_t>(std::clamp(counts, 0.0, static_cast<double>(s.maxdata)));
}

Status ComediRig::write(const CommandFrame& command) noexcept {
  if (!armed_) return Status::Error;
  // No valve-current output in the channel map: the valves are reached through the force loops.
  if (command.mode != CommandMode::Force) return Status::InvalidInput;
  if (!std::isfinite(command.force[0]) || !std::isfinite(command.force[1])) {
    return Status::InvalidInput;
  }
  if (safe_) {
    writeZeroForce();
    return Status::Ok;
  }
  bool clamped = false;
  for (std::size_t i = 0; i < 2; ++i) {
    const Scaled& s = forceCommand_[i];
    const std::uint32_t counts = forceToCounts(static_cast<int>(i), command.force[i]);
    // Clamped when the limits or the converter changed the force by more than half a count.
    const double sent = s.atZero + s.perCount * static_cast<double>(counts);
    clamped = clamped || std::abs(sent - command.force[i]) > 0.5 * std::abs(s.perCount) + 1e-12;
    if (device_.writeAnalog(s.subdevice, s.channel, s.range, map_.reference, counts) !=
        Status::Ok) {
      return Status::Error;
    }
  }
  if (clamped) ++clamped_;
  return Status::Ok;
}

void ComediRig::writeZeroForce() noexcept {
  for (std::size_t i = 0; i < 2; ++i) {
    const Scaled& s = forceCommand_[i];
    device_.writeAnalog(s.subdevice, s.channel, s.range, map_.reference, zeroCounts_[i]);
  }
}

void ComediRig::setArmLine(bool armed) noexcept {
  if (!map_.arm.connected()) return;
  const bool level = armed == map_.arm.activeHigh;
  device_.writeDigital(static_cast<unsigned>(map_.arm.subdevice),
                       static_cast<unsigned>(map_.arm.channel), level);
}

void ComediRig::safeState() noexcept {
  // Zero force first, then pressure off: the force loops never see pressure with a stale
  // set-point.
  writeZeroForce();
  setArmLine(false);
  safe_ = true;
}

Status ComediRig::arm() {
  for (std::size_t i = 0; i < 2; ++i) {
    const Scaled& s = forceCommand_[i];
    if (device_.writeAnalog(s.subdevice, s.channel, s.range, map_.reference, zeroCounts_[i]) !=
        Status::Ok) {
      safeState();
      return Status::Error;
    }
  }
  if (map_.arm.connected()) {
    const bool level = map_.arm.activeHigh;
    if (device_.writeDigital(static_cast<unsigned>(map_.arm.subdevice),
                             static_cast<unsigned>(map_.arm.channel), level) != Status::Ok) {
      safeState();
      return Status::Error;
    }
  }
  epoch_ = monotonicNow();
  safe_ = false;
  armed_ = true;
  return Status::Ok;
}

Status ComediRig::disarm() noexcept {
  safeState();
  armed_ = false;
  return Status::Ok;
}

std::unique_ptr<RigInterface> makeComediRig(const std::string& mapFile) {
  const DaqChannelMap map =
      loadDaqChannelMap(mapFile.empty() ? defaultDaqChannelMapFile() : mapFile);
  std::string error;
  if (!map.isValid(&error)) throw std::invalid_argument(error);
#ifdef RIGBENCH_HAVE_COMEDI
  return std::make_unique<ComediRig>(map, std::make_unique<ComediDevice>(map.device));
#else
  throw std::runtime_error("comedi backend: built without comedilib");
#endif
}

}  // namespace rigbench::hw
