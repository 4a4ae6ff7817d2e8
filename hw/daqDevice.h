#pragma once
/// @file daqDevice.h
/// A small abstract data-acquisition card: analog inputs read as raw counts, analog outputs
/// written as raw counts, digital output lines, and the setup-time queries (subdevice kinds,
/// channel and range counts, converter ranges) a channel map is checked against. The Comedi card
/// (hw/comediDevice.h) implements it; tests implement it with a scripted fake.

#include <cstdint>
#include <string>

#include "core/common/status.h"

namespace rigbench::hw {

/// What a subdevice of a card does (Comedi's subdevice types, reduced to what a rig uses).
enum class DaqSubdeviceKind : std::uint8_t {
  None,           ///< no such subdevice
  AnalogInput,    ///< A/D converter channels
  AnalogOutput,   ///< D/A converter channels
  DigitalInput,   ///< input lines only
  DigitalOutput,  ///< output lines only
  DigitalIo,      ///< lines configurable as input or output
  Other,          ///< counters, timers, calibration, ...
};

/// "none", "analog input", "analog output", "digital input", "digital output", "digital I/O",
/// "other".
constexpr const char* toString(DaqSubdeviceKind kind) noexcept {
  switch (kind) {
    case DaqSubdeviceKind::None:
      return "none";
    case DaqSubdeviceKind::AnalogInput:
      return "analog input";
    case DaqSubdeviceKind::AnalogOutput:
      return "analog output";
    case DaqSubdeviceKind::DigitalInput:
      return "digital input";
    case DaqSubdeviceKind::DigitalOutput:
      return "digital output";
    case DaqSubdeviceKind::DigitalIo:
      return "digital I/O";
    case DaqSubdeviceKind::Other:
      return "other";
  }
  return "unknown";
}

/// Ground reference of the analog channels (Comedi's AREF_*).
enum class AnalogReference : std::uint8_t { Ground, Common, Differential, Other };

/// One converter range of one channel: counts 0..maxdata map linearly onto [minVolts, maxVolts]
/// (Comedi's comedi_to_phys without out-of-range handling).
struct DaqRange {
  std::uint32_t maxdata = 0;  ///< largest count, e.g. 4095 for a 12-bit converter
  double minVolts = 0.0;      ///< [V] at count 0
  double maxVolts = 0.0;      ///< [V] at count maxdata
};

/// A data-acquisition card.
///
/// Threading: the setup queries (kind(), channelCount(), rangeCount(), range(),
/// configureDigitalOutput()) belong to the setup thread; readAnalog(), writeAnalog() and
/// writeDigital() to the control thread (or the setup thread while no run is active). Not
/// copyable (owns a device handle).
class DaqDevice {
 public:
  virtual ~DaqDevice() = default;
  DaqDevice(const DaqDevice&) = delete;
  DaqDevice& operator=(const DaqDevice&) = delete;
  DaqDevice(DaqDevice&&) = delete;
  DaqDevice& operator=(DaqDevice&&) = delete;

  /// The device's file name, e.g. "/dev/comedi0".
  virtual const std::string& fileName() const = 0;
  /// Kind of subdevice `subdevice` (None when it does not exist).
  virtual DaqSubdeviceKind kind(unsigned subdevice) const = 0;
  /// Channels (lines) of a subdevice; 0 when it does not exist.
  virtual unsigned channelCount(unsigned subdevice) const = 0;
  /// Converter ranges of one channel; 0 when the channel does not exist.
  virtual unsigned rangeCount(unsigned subdevice, unsigned channel) const = 0;
  /// Range `range` of one channel. @throws std::invalid_argument naming subdevice, channel and
  ///   range when it does not exist.
  virtual DaqRange range(unsigned subdevice, unsigned channel, unsigned range) const = 0;
  /// Makes a digital line an output (a no-op on an output-only subdevice). Setup code.
  /// @return Ok, or Error when the card refuses.
  virtual Status configureDigitalOutput(unsigned subdevice, unsigned channel) = 0;

  /// One A/D conversion, raw counts in [0, maxdata].
  /// @param counts receives the reading; untouched unless Ok.
  /// @return Ok, or Error when the conversion failed; never throws.
  /// @note real-time safe: no allocation, no locks; one device access.
  virtual Status readAnalog(unsigned subdevice, unsigned channel, unsigned range,
                            AnalogReference reference, std::uint32_t* counts) noexcept = 0;
  /// One D/A conversion of raw counts (in [0, maxdata]).
  /// @return Ok, or Error when the card refused; never throws.
  /// @note real-time safe: no allocation, no locks; one device access.
  virtual Status writeAnalog(unsigned subdevice, unsigned channel, unsigned range,
                             AnalogReference reference, std::uint32_t counts) noexcept = 0;
  /// Sets one digital output line high (true) or low.
  /// @return Ok, or Error when the card refused; never throws.
  /// @note real-time safe: no allocation, no locks; one device access.
  virtual Status writeDigital(unsigned subdevice, unsigned channel, bool high) noexcept = 0;

 protected:
  DaqDevice() = default;
};

}  // namespace rigbench::hw
