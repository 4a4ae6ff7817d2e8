#pragma once
/// @file daqChannelMap.h
/// Where each rig signal is wired on a data-acquisition card and how its volts scale to SI
/// units: the configuration of the Comedi backend (hw/comediRig.h), read from a TOML file
/// (resources/comedi.toml) or a section of one.

#include <array>
#include <string>

#include "hw/daqDevice.h"

namespace rigbench::hw {

/// One analog channel and its linear scale: value [SI] = offset + gain * volts.
struct DaqAnalogChannel {
  int subdevice = -1;   ///< Comedi subdevice; -1: not connected (optional signals only)
  int channel = 0;      ///< >= 0, below the subdevice's channel count
  int range = 0;        ///< converter range index, >= 0, below the channel's range count
  double gain = 0.0;    ///< [SI unit / V], finite and non-zero
  double offset = 0.0;  ///< [SI unit] at 0 V, finite

  bool connected() const { return subdevice >= 0; }
};

/// One digital output line (the rig's "pressure on / arm" relay).
struct DaqDigitalLine {
  int subdevice = -1;      ///< -1: not connected
  int channel = 0;         ///< >= 0
  bool activeHigh = true;  ///< level that arms the rig

  bool connected() const { return subdevice >= 0; }
};

/// The wiring and scales of one rig on one card. Index 0 is actuator 1. Defaults: the nominal
/// rig of resources/comedi.toml (12-bit converters on +-10 V; LVDT 1.78e-5 m, load cell 0.37 N
/// and force command 0.49 N per count; valve currents and their channels not connected).
struct DaqChannelMap {
  std::string device = "/dev/comedi0";                  ///< device file, non-empty
  AnalogReference reference = AnalogReference::Ground;  ///< of every analog channel
  /// Piston displacement [m] (inputs, required).
  std::array<DaqAnalogChannel, 2> lvdt{{{0, 0, 0, 3.64455e-3, 0.0}, {0, 1, 0, 3.64455e-3, 0.0}}};
  /// Load-cell force [N], positive pushing (inputs, required).
  std::array<DaqAnalogChannel, 2> loadCell{{{0, 2, 0, 75.7575, 0.0}, {0, 3, 0, 75.7575, 0.0}}};
  /// Valve current [A] (inputs, optional: NaN in the frame when not connected).
  std::array<DaqAnalogChannel, 2> valveCurrent{};
  /// Force set-points of the analog force loops [N] (outputs, required).
  std::array<DaqAnalogChannel, 2> forceCommand{{{1, 0, 0, 100.0, 0.0}, {1, 1, 0, 100.0, 0.0}}};
  double minForceCommand = -700.0;  ///< [N] commands are clamped to [min, max]; min < 0
  double maxForceCommand = 900.0;   ///< [N] max > 0 (zero force must be commandable)
  DaqDigitalLine arm{2, 0, true};   ///< pressure on / arm line (optional)

  /// The rules that need no card: required signals connected, indices >= 0, gains finite and
  /// non-zero, offsets finite, no analog channel used twice, force limits around zero.
  /// @return false, with every broken rule (field as in the TOML file, value, rule) in `error`,
  ///   e.g. "DaqChannelMap.loadCell2.gain = 0: must be finite and non-zero".
  bool isValid(std::string* error) const;

  /// isValid() and the rules of this card: subdevice kinds (inputs on an analog input subdevice,
  /// outputs on an analog output, the arm line on a digital output or I/O), channels and ranges
  /// that exist, zero force inside each output converter's range.
  bool isValidFor(const DaqDevice& card, std::string* error) const;
};

/// Name in the TOML file of the signals: "lvdt1", "loadCell2", "valveCurrent1",
/// "forceCommand2", ... (`index` 0 or 1).
std::string daqSignalName(const char* signal, int index);

/// Parses a channel map from TOML text. Keys left out keep the defaults of DaqChannelMap, except
/// that an optional signal (valveCurrent1/2, arm) left out is not connected. Unknown keys are
/// errors. The result is not validated: call isValid() / isValidFor().
/// @param text TOML; @param section dotted path of the table holding the map ("" = the root),
///   e.g. "comedi"; @param source name used in messages (a file name).
/// @throws std::invalid_argument naming source and key, e.g.
///   "comedi.toml: lvdt1.gain: expected a number, got string", for malformed TOML, a missing
///   section, wrong types or unknown keys.
DaqChannelMap parseDaqChannelMap(const std::string& text, const std::string& section = "",
                                 const std::string& source = "<text>");

/// Reads a channel map file (parseDaqChannelMap on its contents).
/// @throws std::invalid_argument when the file cannot be read, and as parseDaqChannelMap.
DaqChannelMap loadDaqChannelMap(const std::string& path, const std::string& section = "");

/// resources/comedi.toml of the source tree: the nominal map.
std::string defaultDaqChannelMapFile();

}  // namespace rigbench::hw
