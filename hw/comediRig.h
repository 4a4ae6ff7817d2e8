#pragma once
/// @file comediRig.h
/// The real rig on a data-acquisition card: a RigInterface backend (name "comedi", wall clock)
/// over a DaqDevice and a DaqChannelMap. Counts are converted to SI units with the map's scales
/// and the card's converter ranges; commands are clamped and converted back to counts.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "core/control/rigInterface.h"
#include "hw/daqChannelMap.h"
#include "hw/daqDevice.h"

namespace rigbench::hw {

/// True when this build has the Comedi device (pkg-config found comedilib).
bool comediAvailable() noexcept;

/// A rig wired to a card.
///
/// read(): one conversion per connected input (LVDTs, load cells, valve currents if mapped);
/// lvdtVelocity is NaN (no analog derivative channel), valveCurrent NaN when not mapped;
/// sequence counts successful reads from 1, time is CLOCK_MONOTONIC since the last arm() (since
/// construction before the first). write(): clamps each force to [minForceCommand,
/// maxForceCommand] and to the output converter, then writes counts. safeState(): writes the
/// counts of zero force on both outputs and drops the arm line; until the next arm() every
/// write holds zero force.
class ComediRig final : public RigInterface {
 public:
  /// Uses `device` (which must outlive the rig).
  /// @throws std::invalid_argument when the map is invalid for this card (every broken rule:
  ///   field, value, rule, see DaqChannelMap::isValidFor).
  ComediRig(const DaqChannelMap& map, DaqDevice& device);
  /// Owns `device`. @throws as above, and std::invalid_argument for a null device.
  ComediRig(const DaqChannelMap& map, std::unique_ptr<DaqDevice> device);
  /// Puts the rig in its safe state.
  ~ComediRig() override;

  /// @return Ok; InvalidInput for a null `out`; Error when a conversion failed (frame
  ///   untouched, sequence not advanced).
  /// @note real-time safe: no allocation, no locks; one device access per input channel.
  Status read(SensorFrame* out) noexcept override;
  /// @return Ok (also when a force was clamped: see clampedWrites()); InvalidInput for a
  ///   non-finite force or CommandMode::ValveCurrent (nothing written); Error when not armed or
  ///   the card refused.
  /// @note real-time safe: no allocation, no locks; one device access per output.
  Status write(const CommandFrame& command) noexcept override;
  /// Zero force on both outputs, then the arm line (if any) to its armed level.
  /// @return Ok, or Error when the card refused (the rig is then left in its safe state).
  Status arm() override;
  /// Safe state, and commands are refused until the next arm().
  Status disarm() noexcept override;
  /// @note real-time safe: no allocation, no locks; three device accesses at most.
  void safeState() noexcept override;
  const char* name() const override { return "comedi"; }
  bool lockstep() const override { return false; }
  /// The channel map has no valve-current output: valve currents cannot be commanded (0).
  std::string valveCurrentMissing() const override {
    return "the 'comedi' backend has no valve-current output channel in its DAQ channel map (the "
           "valves are driven through the analog force loops only): wire one to command valve "
           "currents directly";
  }

  bool armed() const noexcept { return armed_; }
  bool inSafeState() const noexcept { return safe_; }
  /// Writes in which a force was clamped, since construction.
  std::uint64_t clampedWrites() const noexcept { return clamped_; }
  /// Counts written for zero force on output i (0 or 1).
  std::uint32_t zeroForceCounts(int i) const { return zeroCounts_.at(static_cast<std::size_t>(i)); }
  /// Counts for force `newtons` on output i after clamping (what write() would send).
  /// @note real-time safe.
  std::uint32_t forceToCounts(int i, double newtons) const noexcept;
  const DaqChannelMap& map() const { return map_; }

 private:
  /// A channel with its scale folded into counts: value = atZero + perCount * counts.
  struct Scaled {
    unsigned subdevice = 0, channel = 0, range = 0;
    bool connected = false;
    std::uint32_t maxdata = 0;
    double atZero = 0.0;
    double perCount = 0.0;
  };
  Scaled scaled(const DaqAnalogChannel& c) const;
  Status readValue(const Scaled& s, double* value) noexcept;
  void writeZeroForce() noexcept;
  void setArmLine(bool armed) noexcept;
  double monotonicNow() const noexcept;

  std::unique_ptr<DaqDevice> owned_;
  DaqDevice& device_;
  DaqChannelMap map_;
  std::array<Scaled, 2> lvdt_, loadCell_, valveCurrent_, forceCommand_;
  std::array<std::uint32_t, 2> zeroCounts_{};
  double epoch_ = 0.0;
  std::uint64_t sequence_ = 0;
  std::uint64_t clamped_ = 0;
  bool armed_ = false;
  bool safe_ = true;
};

/// The Comedi backend from a channel-map file: loads and validates the map, opens the card it
/// names and builds the rig. Setup code.
/// @param mapFile TOML channel map; "" = resources/comedi.toml.
/// @throws std::invalid_argument for a bad map; std::runtime_error "no DAQ card: cannot open
///   /dev/comedi0 (No such file or directory)" when the card is absent, and "comedi backend:
///   built without comedilib" in a build without it.
std::unique_ptr<RigInterface> makeComediRig(const std::string& mapFile = "");

}  // namespace rigbench::hw
