#pragma once
/// @file rigInterface.h
/// The one interface every rig backend implements (simulator, networked rig, DAQ card, test
/// doubles), so the control loop, the supervisor and the controllers are the same for all of them.

#include <array>
#include <string>

#include "core/common/status.h"
#include "core/control/rigFrames.h"

namespace rigbench {

/// A request to hold pistons still (the locked-piston tests of the actuator identification and
/// the sensor calibration). A locked piston no longer drives the arm; with one locked the arm of
/// the one-degree-of-freedom joint cannot move either.
struct PistonLock {
  std::array<bool, 2> locked{};  ///< index 0 actuator 1
};

/// A rig: sensors in, force set-points (or valve currents) out, arm/disarm, and a safe state.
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

  /// Sends the force set-points of one tick [N] or, in CommandMode::ValveCurrent, its valve
  /// currents [A], each clamped to +-valveCurrentLimit() on the rig side whatever the caller
  /// clamped. A lockstep backend advances one control period per write.
  /// @return Ok, InvalidInput for non-finite values of the mode (nothing sent) and for
  ///   ValveCurrent on a backend that cannot command it (valveCurrentLimit() 0) or, on a
  ///   simulated joint, without a locked piston; Error when the rig is not armed or cannot be
  ///   reached; never throws.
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

  /// [A] The largest |valve current| the backend commands in CommandMode::ValveCurrent (its
  /// valves' saturation); 0 when it cannot command valve currents (then write() refuses that mode
  /// and valveCurrentMissing() says why). @note real-time safe.
  virtual double valveCurrentLimit() const noexcept { return 0.0; }
  /// Setup code: what the backend lacks to command valve currents, in the operator's words and
  /// naming the backend; "" when it can.
  virtual std::string valveCurrentMissing() const {
    return std::string("the '") + name() +
           "' backend cannot command a valve current directly (it drives force set-points only)";
  }

  /// Locks or releases pistons (setup code, not while a run is active). On a simulated rig the
  /// backend holds them where they are; real hardware cannot: the locked-piston fixture is a
  /// mechanical part the operator fits, so such a backend refuses and a procedure asks the
  /// operator to fit it and confirm.
  /// @return Ok; Error with `error` naming the backend and what is missing. Never throws.
  virtual Status lockPistons(const PistonLock& lock, std::string* error) {
    const bool any = lock.locked[0] || lock.locked[1];
    if (!any) return Status::Ok;
    if (error != nullptr) {
      *error = std::string("the '") + name() +
               "' backend cannot lock a piston: on the rig the locked-piston fixture is fitted by "
               "the operator (fit it and confirm that it is fitted)";
    }
    return Status::Error;
  }
  /// The pistons the backend itself holds locked now.
  virtual PistonLock pistonLock() const noexcept { return {}; }

  /// Short name of the backend ("sim", "emulator", "comedi", ...), a static string.
  virtual const char* name() const = 0;

  /// True when the backend advances exactly one control period per write() (a simulator stepped
  /// with the loop): the loop may then run as fast as possible instead of on the wall clock.
  virtual bool lockstep() const { return false; }

 protected:
  RigInterface() = default;
};

}  // namespace rigbench
