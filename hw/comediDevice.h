#pragma once
/// @file comediDevice.h
/// The DaqDevice of a real card, over libcomedi (Debian libcomedi-dev). Only built when
/// pkg-config finds comedilib (RIGBENCH_HAVE_COMEDI).

#include <string>

#include "hw/daqDevice.h"

struct comedi_t_struct;

namespace rigbench::hw {

/// An open Comedi device. Reads and writes are single synchronous instructions
/// (comedi_data_read / comedi_data_write / comedi_dio_write): one ioctl each, no allocation.
class ComediDevice final : public DaqDevice {
 public:
  /// Opens `fileName`, e.g. "/dev/comedi0". Comedi's own out-of-range handling is left alone:
  /// counts are passed through raw.
  /// @throws std::runtime_error "no DAQ card: cannot open /dev/comedi0 (No such file or
  ///   directory)" when the device cannot be opened.
  explicit ComediDevice(std::string fileName);
  ~ComediDevice() override;

  const std::string& fileName() const override { return fileName_; }
  DaqSubdeviceKind kind(unsigned subdevice) const override;
  unsigned channelCount(unsigned subdevice) const override;
  unsigned rangeCount(unsigned subdevice, unsigned channel) const override;
  DaqRange range(unsigned subdevice, unsigned channel, unsigned range) const override;
  Status configureDigitalOutput(unsigned subdevice, unsigned channel) override;

  /// @note real-time safe: no allocation, no locks; one comedi_data_read (ioctl).
  Status readAnalog(unsigned subdevice, unsigned channel, unsigned range, AnalogReference reference,
                    std::uint32_t* counts) noexcept override;
  /// @note real-time safe: no allocation, no locks; one comedi_data_write (ioctl).
  Status writeAnalog(unsigned subdevice, unsigned channel, unsigned range,
                     AnalogReference reference, std::uint32_t counts) noexcept override;
  /// @note real-time safe: no allocation, no locks; one comedi_dio_write (ioctl).
  Status writeDigital(unsigned subdevice, unsigned channel, bool high) noexcept override;

 private:
  std::string fileName_;
  comedi_t_struct* device_ = nullptr;
};

}  // namespace rigbench::hw
