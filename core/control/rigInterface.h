#pragma once
/// @file rigInterface.h
/// The one interface every rig backend implements (simulator, networked rig, DAQ card, test
/// doubles), so the control loop, the supervisor and the controllers are the same for all of them.

#include "core/common/status.h"
#include "core/control/rigFrames.h"

namespace rigbench {

/// A rig: sensors in, force set-points out, arm/disarm, and a safe state.
///
/// Threading: read(), write() and safeState() are called by the control thread only (and, while no
/// run is active, by the setup thread); arm() and disarm() by the thread that starts and ends a
/// run. A backend owns devices or sockets, so it is neither copyable nor movable.
class RigInterface {
 public:
  virtual ~RigInterface() = default;
  RigInterface(const RigInterface&) = delete;
  RigInterface& operator=(const RigInterface&) = delete;
  RigInterface(RigInterface&&) = delete;
  RigInterface& operator=(RigInterface&&) = delete;

  /// The newest sensor frame. A frame is fresh when its sequence number is larger than the last
  /// one returned; a backend without a new reading may return the previous frame again.
  /// @param out receives the frame; untouched unless Ok.
  /// @return Ok, or Error when no frame can be read (device gone, link down); never throws.
  /// @note real-time safe: no allocation, no locks, no I/O beyond the backend's own device access.
  virtual Status read(SensorFrame* out) noexcept = 0;

  /// Sends the force set-points of one tick [N]. A lockstep backend advances one control period
  /// per write.
  /// @return Ok, InvalidInput for non-finite forces (nothing sent), Error when the rig is not
  ///   armed or cannot be reached; never throws.
  /// @note real-time safe: no allocation, no locks, no I/O beyond the backend's own device access.
  virtual Status write(const CommandFrame& command) noexcept = 0;

  /// Energises the rig (pressure on, force loops closed). Setup code: may block and allocate.
  /// @return Ok, or Error when the rig refuses (its reason is the backend's to report).
  virtual Status arm() = 0;

  /// De-energises the rig; commands are refused until the next arm(). Never throws.
  virtual Status disarm() noexcept = 0;

  /// Puts the rig in its defined safe state at once: valves centred / zero force set-points.
  /// Idempotent; callable armed or not.
  /// @note real-time safe: no allocation, no locks, no I/O beyond the backend's own device access.
  virtual void safeState() noexcept = 0;

  /// Short name of the backend ("sim", "emulator", "comedi", ...), a static string.
  virtual const char* name() const = 0;

  /// True when the backend advances exactly one control period per write() (a simulator stepped
  /// with the loop): the loop may then run as fast as possible instead of on the wall clock.
  virtual bool lockstep() const { return false; }

 protected:
  RigInterface() = default;
};

}  // namespace rigbench
