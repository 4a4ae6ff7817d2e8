#include "hw/comediDevice.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <comedilib.h>

namespace rigbench::hw {

namespace {

unsigned aref(AnalogReference r) noexcept {
  switch (r) {
    case AnalogReference::Ground:
      return AREF_GROUND;
    case AnalogReference::Common:
      return AREF_COMMON;
    case AnalogReference::Differential:
      return AREF_DIFF;
    case AnalogReference::Other:
      return AREF_OTHER;
  }
  return AREF_GROUND;
}

}  // namespace

ComediDevice::ComediDevice(std::string fileName) : fileName_(std::move(fileName)) {
  errno = 0;
  device_ = comedi_open(fileName_.c_str());
  if (device_ == nullptr) {
    // comedi_open keeps the errno of the failed open(2); comedi_errno() says the same.
    const int err = errno != 0 ? errno : comedi_errno();
    const char* why = errno != 0 ? std::strerror(err) : comedi_strerror(err);
    throw std::runtime_error("no DAQ card: cannot open " + fileName_ + " (" + why + ")");
  }
}

ComediDevice::~ComediDevice() {
  if (device_ != nullptr) comedi_close(device_);
}

DaqSubdeviceKind ComediDevice::kind(unsigned subdevice) const {
  if (static_cast<int>(subdevice) >= comedi_get_n_subdevices(device_)) {
    return DaqSubdeviceKind::None;
  }
  switch (comedi_get_subdevice_type(device_, subdevice)) {
    case COMEDI_SUBD_AI:
      return DaqSubdeviceKind::AnalogInput;
    case COMEDI_SUBD_AO:
      return DaqSubdeviceKind::AnalogOutput;
    case COMEDI_SUBD_DI:
      return DaqSubdeviceKind::DigitalInput;
    case COMEDI_SUBD_DO:
      return DaqSubdeviceKind::DigitalOutput;
    case COMEDI_SUBD_DIO:
      return DaqSubdeviceKind::DigitalIo;
    case COMEDI_SUBD_UNUSED:
    case -1:
      return DaqSubdeviceKind::None;
    default:
      return DaqSubdeviceKind::Other;
  }
}

unsigned ComediDevice::channelCount(unsigned subdevice) const {
  if (kind(subdevice) == DaqSubdeviceKind::None) return 0;
  const int n = comedi_get_n_channels(device_, subdevice);
  return n > 0 ? static_cast<unsigned>(n) : 0;
}

unsigned ComediDevice::rangeCount(unsigned subdevice, unsigned channel) const {
  if (channel >= channelCount(subdevice)) return 0;
  const int n = comedi_get_n_ranges(device_, subdevice, channel);
  return n > 0 ? static_cast<unsigned>(n) : 0;
}

DaqRange ComediDevice::range(unsigned subdevice, unsigned channel, unsigned range) const {
  const comedi_range* r = range < rangeCount(subdevice, channel)
                              ? comedi_get_range(device_, subdevice, channel, range)
                              : nullptr;
  if (r == nullptr) {
    throw std::invalid_argument(fileName_ + ": subdevice " + std::to_string(subdevice) +
                                " channel " + std::to_string(channel) + " has no range " +
                                std::to_string(range));
  }
  DaqRange out;
  out.maxdata = comedi_get_maxdata(device_, subdevice, channel);
  out.minVolts = r->min;
  out.maxVolts = r->max;
  // Ranges in mA (current outputs) are kept as given: the map's gain is per unit of the range.
  return out;
}

Status ComediDevice::configureDigitalOutput(unsigned subdevice, unsigned channel) {
  if (kind(subdevice) == DaqSubdeviceKind::DigitalOutput) return Status::Ok;
  return comedi_dio_config(device_, subdevice, channel, COMEDI_OUTPUT) >= 0 ? Status::Ok
                                                                            : Status::Error;
}

Status ComediDevice::readAnalog(unsigned subdevice, unsigned channel, unsigned range,
                                AnalogReference reference, std::uint32_t* counts) noexcept {
  lsampl_t data = 0;
  if (comedi_data_read(device_, subdevice, channel, range, aref(reference), &data) < 0) {
    return Status::Error;
  }
  *counts = data;
  return Status::Ok;
}

Status ComediDevice::writeAnalog(unsigned subdevice, unsigned channel, unsigned range,
                                 AnalogReference reference, std::uint32_t counts) noexcept {
  return comedi_data_write(device_, subdevice, channel, range, aref(reference), counts) < 0
             ? Status::Error
             : Status::Ok;
}

Status ComediDevice::writeDigital(unsigned subdevice, unsigned channel, bool high) noexcept {
  return comedi_dio_write(device_, subdevice, channel, high ? 1u : 0u) < 0 ? Status::Error
                                                                           : Status::Ok;
}

}  // namespace rigbench::hw
