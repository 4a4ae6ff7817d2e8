#pragma once
/// @file fakeDaqDevice.h
/// A scripted data-acquisition card for tests: the layout of the nominal map
/// (resources/comedi.toml): subdevice 0 analog input (16 channels), 1 analog output (2
/// channels), 2 digital I/O (8 lines), 3 a counter; every analog channel 12-bit on one range,
/// +-10 V by default. Inputs return scripted counts; writes are recorded; reads or writes can be
/// made to fail. Real-time safe itself (fixed arrays, no allocation after construction).

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "hw/daqDevice.h"

namespace rigbench::test {

class FakeDaqDevice final : public hw::DaqDevice {
 public:
  static constexpr unsigned kInputs = 16;
  static constexpr unsigned kOutputs = 2;
  static constexpr unsigned kLines = 8;

  explicit FakeDaqDevice(hw::DaqRange range = {4095, -10.0, 10.0}) : range_(range) {
    inputCounts_.fill(range.maxdata / 2 + 1);
    outputCounts_.fill(0);
  }

  // ---- script ---------------------------------------------------------------------------------
  /// Counts that input `channel` (subdevice 0) reads from now on.
  void setInput(unsigned channel, std::uint32_t counts) { inputCounts_.at(channel) = counts; }
  /// Makes every analog read fail (true) or succeed again.
  void failReads(bool fail) { failReads_ = fail; }
  /// Makes every analog and digital write fail (true) or succeed again.
  void failWrites(bool fail) { failWrites_ = fail; }

  // ---- what was written -----------------------------------------------------------------------
  std::uint32_t output(unsigned channel) const { return outputCounts_.at(channel); }
  bool line(unsigned channel) const { return lines_.at(channel); }
  bool lineIsOutput(unsigned channel) const { return lineOutput_.at(channel); }
  std::uint64_t analogWrites() const { return analogWrites_; }
  std::uint64_t digitalWrites() const { return digitalWrites_; }
  std::uint64_t analogReads() const { return analogReads_; }
  hw::AnalogReference lastReference() const { return lastReference_; }

  // ---- DaqDevice ------------------------------------------------------------------------------
  const std::string& fileName() const override { return fileName_; }
  hw::DaqSubdeviceKind kind(unsigned subdevice) const override {
    switch (subdevice) {
      case 0:
        return hw::DaqSubdeviceKind::AnalogInput;
      case 1:
        return hw::DaqSubdeviceKind::AnalogOutput;
      case 2:
        return hw::DaqSubdeviceKind::DigitalIo;
      case 3:
        return hw::DaqSubdeviceKind::Other;
      default:
        return hw::DaqSubdeviceKind::None;
    }
  }
  unsigned channelCount(unsigned subdevice) const override {
    switch (subdevice) {
      case 0:
        return kInputs;
      case 1:
        return kOutputs;
      case 2:
        return kLines;
      case 3:
        return 1;
      default:
        return 0;
    }
  }
  unsigned rangeCount(unsigned subdevice, unsigned channel) const override {
    return (subdevice <= 1 && channel < channelCount(subdevice)) ? 1 : 0;
  }
  hw::DaqRange range(unsigned subdevice, unsigned channel, unsigned r) const override {
    if (r >= rangeCount(subdevice, channel)) {
      throw std::invalid_argument("fake: subdevice " + std::to_string(subdevice) + " channel " +
                                  std::to_string(channel) + " has no range " + std::to_string(r));
    }
    return range_;
  }
  Status configureDigitalOutput(unsigned subdevice, unsigned channel) override {
    if (subdevice != 2 || channel >= kLines || failWrites_) return Status::Error;
    lineOutput_[channel] = true;
    return Status::Ok;
  }
  Status readAnalog(unsigned subdevice, unsigned channel, unsigned, hw::AnalogReference reference,
                    std::uint32_t* counts) noexcept override {
    ++analogReads_;
    lastReference_ = reference;
    if (failReads_ || subdevice != 0 || channel >= kInputs) return Status::Error;
    *counts = inputCounts_[channel];
    return Status::Ok;
  }
  Status writeAnalog(unsigned subdevice, unsigned channel, unsigned, hw::AnalogReference,
                     std::uint32_t counts) noexcept override {
    if (failWrites_ || subdevice != 1 || channel >= kOutputs || counts > range_.maxdata) {
      return Status::Error;
    }
    ++analogWrites_;
    outputCounts_[channel] = counts;
    return Status::Ok;
  }
  Status writeDigital(unsigned subdevice, unsigned channel, bool high) noexcept override {
    if (failWrites_ || subdevice != 2 || channel >= kLines || !lineOutput_[channel]) {
      return Status::Error;
    }
    ++digitalWrites_;
    lines_[channel] = high;
    return Status::Ok;
  }

 private:
  std::string fileName_ = "/dev/fake-comedi";
  hw::DaqRange range_;
  std::array<std::uint32_t, kInputs> inputCounts_{};
  std::array<std::uint32_t, kOutputs> outputCounts_{};
  std::array<bool, kLines> lines_{};
  std::array<bool, kLines> lineOutput_{};
  bool failReads_ = false;
  bool failWrites_ = false;
  std::uint64_t analogWrites_ = 0;
  std::uint64_t digitalWrites_ = 0;
  std::uint64_t analogReads_ = 0;
  hw::AnalogReference lastReference_ = hw::AnalogReference::Ground;
};

}  // namespace rigbench::test
