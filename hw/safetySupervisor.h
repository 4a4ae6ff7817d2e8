#pragma once
/// @file safetySupervisor.h
/// The safety supervisor of the control loop: limits on force, valve current, stroke, joint angle
/// and velocity; sensor sanity (not finite, out of the sensor's range, frozen); a communication
/// watchdog; an emergency stop callable from any thread. A trip puts the rig in its safe state,
/// is recorded (what, when, value, limit), latches, and blocks re-arming until acknowledged.

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <string>

#include "core/common/status.h"
#include "core/control/jointControlLaw.h"
#include "core/control/rigFrames.h"
#include "core/control/rigInterface.h"

namespace rigbench::hw {

/// What the supervisor enforces. SI units; index 0 of an array is actuator 1.
struct SupervisorLimits {
  double maxForce = 1000.0;      ///< [N] > 0: largest |sensed force| and |force command|
  double maxValveCurrent = 1.0;  ///< [A] > 0: largest |valve current|, when measured
  double minLvdt = -0.035;       ///< [m] stroke: lowest LVDT reading allowed (< maxLvdt)
  double maxLvdt = 0.035;        ///< [m] stroke: highest LVDT reading (73 mm stroke, centred)
  double minAngle = -0.25;       ///< [rad] lowest joint angle (< maxAngle)
  double maxAngle = 0.85;        ///< [rad] highest joint angle
  double maxVelocity = 3.0;      ///< [rad/s] > 0: largest |estimated joint velocity|
  double lvdtFullScale = 0.04;   ///< [m] > 0: |LVDT| beyond it is a sensor fault (>= stroke)
  double forceFullScale =
      2000.0;  ///< [N]: |load-cell force| beyond it is a sensor fault (>= maxForce)
  /// Samples with evidence of motion during which an LVDT or load cell stays bit-identical that
  /// declare it frozen; 0 disables the check, else >= 2. The count restarts whenever the reading
  /// changes. Evidence for LVDT i: the other LVDT has moved, since LVDT i last changed, by an
  /// amount that the kinematics map to more than frozenLvdtMotion on actuator i
  /// (min(1, |J_i / J_other|) |delta LVDT_other|). Evidence for load cell i: its force command
  /// has moved by more than frozenForceMotion. A rig at rest, a quantised LVDT where the joint is
  /// insensitive to it (LVDT 1 near gamma = 0, J_1 = 0) or a limit cycle within one LVDT count
  /// never trips; two LVDTs frozen together are not detected by this check.
  int frozenSamples = 100;
  /// [m] >= 0: expected LVDT motion that must show (default two 12-bit counts, 2 x 1.78e-5 m).
  double frozenLvdtMotion = 3.56e-5;
  /// [N] >= 0: force-command motion that must show on the load cell (about five 0.37 N counts).
  double frozenForceMotion = 2.0;
  /// [A] >= 0: in CommandMode::ValveCurrent, commanded valve-current motion that must show on
  /// the load cell (a locked piston answers 2 mA with about 3 N: see docs/identification.md).
  double frozenCurrentMotion = 0.002;
  /// [s] > 0: longest time without a fresh frame (larger sequence number) before the
  /// communication watchdog trips.
  double watchdogTimeout = 0.05;
  /// [s] > 0: start-up grace of the link. Until this much loop time has passed since the run
  /// began, the watchdog trips only on a silence longer than max(watchdogTimeout,
  /// linkStartupGrace): a rig's first frames may come late (a 51 ms gap was seen at the start of
  /// an emulator run) while its stream settles.
  double linkStartupGrace = 0.25;

  // Limit cycles and lost tracking (checked on every fresh frame; `inf` disables a detector).
  /// [s] > 0, inf disables: sustained force saturation. A saturation clock counts up by the tick's
  /// time step while a force command is clipped (the control law's `saturated` flag) and down at
  /// the same rate (not below 0) while none is; it trips `force_saturation` when it passes this.
  /// Continuous saturation trips after exactly this long; a 50 % duty cycle never.
  double maxSaturationTime = 0.5;
  /// [Hz] > 0: corner of the first-order high-pass applied to the tracking error
  /// e = gamma_des - gamma before the oscillation detector looks at it (removes the slow error
  /// of a move and a constant offset).
  double oscillationCornerHz = 5.0;
  /// [rad] > 0, inf disables: a swing is the high-passed error passing from beyond
  /// +oscillationAmplitude to beyond -oscillationAmplitude (or back): hysteresis, so noise
  /// around zero is no swing.
  double oscillationAmplitude = 0.005;
  /// Swings, in [2, 32], that make an oscillation when they all fall within oscillationTime;
  /// `oscillation` trips at the last of them (the first excursion out of the band is no swing). The
  /// default, 8 swings (4 cycles) within 0.5 s, sees limit cycles from about 8 Hz up; a step
  /// response (one or two overshoots) never trips.
  int oscillationSwings = 8;
  /// [s] > 0: the window that oscillationSwings swings must fall within.
  double oscillationTime = 0.5;
  /// [rad] > 0, inf disables: largest |tracking error| |gamma_des - gamma|; `tracking_error`
  /// trips when it stays above for trackingErrorTime. Both tracking checks are suspended after
  /// contact (the law then regulates force, not position).
  double maxTrackingError = 0.1;
  /// [s] > 0: how long the tracking error must stay above maxTrackingError.
  double trackingErrorTime = 0.2;

  /// @return false, with every broken rule (field, value, rule) in `error`.
  bool isValid(std::string* error) const;
};

/// Why the supervisor tripped.
enum class TripReason : std::uint8_t {
  None,               ///< not tripped
  EmergencyStop,      ///< the operator pressed the emergency stop
  SensorNotFinite,    ///< a reading was NaN or infinite (valve current / LVDT rate: infinite)
  SensorOutOfRange,   ///< a reading lay beyond its sensor's full scale
  SensorFrozen,       ///< a reading stayed bit-identical while the commands changed
  CommunicationLost,  ///< no fresh frame for longer than the watchdog timeout
  ForceLimit,         ///< |sensed force| or |force command| above maxForce
  ValveCurrentLimit,  ///< |valve current| (measured or commanded) above maxValveCurrent
  StrokeLimit,        ///< LVDT reading outside [minLvdt, maxLvdt]
  AngleLimit,         ///< joint angle outside [minAngle, maxAngle]
  VelocityLimit,      ///< |joint velocity| above maxVelocity
  ControlLawFailure,  ///< the control law returned an error status (singular, invalid input)
  BackendFailure,     ///< the backend refused a command
  ForceSaturation,    ///< a force command at its clip limit for longer than maxSaturationTime
  Oscillation,        ///< the high-passed tracking error swung too often, too far, too fast
  TrackingError,      ///< |gamma_des - gamma| above maxTrackingError for trackingErrorTime
  RecordingFailed,    ///< the run's recorder could not store it (a run that is not recorded stops)
};

/// snake_case name ("sensor_frozen", ...), never allocates.
const char* toString(TripReason reason) noexcept;

/// The record of one trip. Trivially copyable (signal points to a static string).
struct Trip {
  TripReason what = TripReason::None;
  /// Which signal: "lvdt", "load-cell force", "force command", "valve current", "lvdt velocity",
  /// "time", "joint angle", "joint velocity", "frame", "operator", or a Status name.
  const char* signal = "";
  int actuator = 0;        ///< 1 or 2 for a per-actuator signal, 0 otherwise
  double time = 0.0;       ///< [s] run time of the trip
  std::uint64_t tick = 0;  ///< control tick of the trip
  double value = std::numeric_limits<double>::quiet_NaN();  ///< offending value (units of signal)
  double limit = std::numeric_limits<double>::quiet_NaN();  ///< the limit it broke (NaN: none)

  bool tripped() const noexcept { return what != TripReason::None; }
  const char* name() const noexcept { return toString(what); }
};

/// One line for logs and reports, e.g. "joint_velocity_limit: joint velocity = 0.51 (limit 0.3)
/// at t = 0.612 s, tick 612". Setup code (allocates).
std::string describe(const Trip& trip);

/// Watches every tick and trips the rig to its safe state.
///
/// Threading: check(), noFreshFrame(), trip() and isFresh() are for the control thread;
/// emergencyStop(), emergencyStopRequested() and tripped() for any thread; arm(), acknowledge()
/// and beginRun() for the setup thread while no run is active. lastTrip() may be read by the
/// control thread, or by any thread once the run has ended.
class SafetySupervisor {
 public:
  /// @param rig the backend to protect; must outlive the supervisor.
  /// @throws std::invalid_argument for invalid limits (the message names the field).
  SafetySupervisor(const SupervisorLimits& limits, RigInterface& rig);
  SafetySupervisor(const SafetySupervisor&) = delete;
  SafetySupervisor& operator=(const SafetySupervisor&) = delete;

  /// Arms the rig unless a trip is latched or the emergency stop is engaged.
  /// @return Error (rig untouched) when refused, else the backend's arm() status.
  Status arm();
  /// Disarms the rig. Never throws.
  Status disarm() noexcept;

  /// Clears the latch and the emergency stop, so arm() is allowed again. lastTrip() keeps the
  /// record. Call from the setup thread while no run is active.
  void acknowledge() noexcept;

  /// Starts a run's history: frozen-sensor counters, last sequence number, watchdog at `now` [s].
  /// Does not clear a latched trip.
  /// @note real-time safe.
  void beginRun(double now) noexcept;

  /// True when the frame's sequence is newer than the last checked one (or it is the run's first).
  /// @note real-time safe.
  bool isFresh(const SensorFrame& frame) const noexcept;

  /// Checks one tick, in this order: emergency stop; sensor sanity (not finite, out of range,
  /// frozen); stroke; sensed force; valve current; the control law's status; joint angle; joint
  /// velocity; force command; sustained saturation; oscillation; tracking error. A violation
  /// calls trip().
  /// @param frame this tick's fresh frame; @param output what the control law computed from it;
  /// @param lawStatus the control law's return value; @param now run time [s]; @param tick index.
  /// @return the latched trip (tripped() false when everything is within its limits).
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Trip check(const SensorFrame& frame, const JointControlOutput& output, Status lawStatus,
             double now, std::uint64_t tick) noexcept;

  /// A tick without a fresh frame (read failed or returned the previous frame): checks the
  /// emergency stop and the watchdog.
  /// @return the latched trip (tripped() false while within the watchdog timeout).
  /// @note real-time safe.
  Trip noFreshFrame(double now, std::uint64_t tick) noexcept;

  /// Trips: puts the rig in its safe state and latches `trip` (the first trip of a latch is kept;
  /// later ones only repeat the safe state).
  /// @note real-time safe.
  void trip(const Trip& trip) noexcept;

  /// Requests an emergency stop: the control thread trips on its next tick, and arm() is refused
  /// until acknowledge(). Callable from any thread (one atomic store).
  void emergencyStop() noexcept { emergencyStop_.store(true, std::memory_order_release); }
  /// The run's recording failed: trip (`recording_failed`, signal "recorder") at the next tick,
  /// like an emergency stop. @note real-time safe; any thread.
  void recordingFailed() noexcept { recordingFailed_.store(true, std::memory_order_release); }
  bool emergencyStopRequested() const noexcept {
    return emergencyStop_.load(std::memory_order_acquire);
  }

  /// True while a trip is latched (any thread).
  bool tripped() const noexcept { return latched_.load(std::memory_order_acquire); }
  /// The latest trip (tripped() false if none has happened); kept after acknowledge().
  const Trip& lastTrip() const noexcept { return last_; }
  /// Trips latched since construction.
  std::uint64_t tripCount() const noexcept { return tripCount_; }

  const SupervisorLimits& limits() const { return limits_; }

 private:
  Trip sensorSanity(const SensorFrame& frame, const JointControlOutput& output, double now,
                    std::uint64_t tick) noexcept;
  bool motionEvidence(std::size_t channel, const std::array<double, 4>& reading,
                      const JointControlOutput& output) const noexcept;
  Trip limitChecks(const SensorFrame& frame, const JointControlOutput& output, Status lawStatus,
                   double now, std::uint64_t tick) noexcept;
  void updateFrozen(const SensorFrame& frame) noexcept;
  static std::array<double, 2> commandedCurrent(const JointControlOutput& out) noexcept;
  Trip dynamicChecks(const JointControlOutput& output, double now, std::uint64_t tick) noexcept;
  Trip raise(const Trip& t) noexcept;

  SupervisorLimits limits_;
  RigInterface& rig_;
  std::atomic<bool> emergencyStop_{false};
  std::atomic<bool> recordingFailed_{false};
  std::atomic<bool> latched_{false};
  Trip last_;
  std::uint64_t tripCount_ = 0;

  // Run history (control thread).
  bool haveFrame_ = false;
  std::uint64_t lastSequence_ = 0;
  double lastFreshTime_ = 0.0;
  std::array<double, 4> previousReading_{};  // lvdt 1, lvdt 2, force 1, force 2
  std::array<int, 4> frozenCount_{};
  // Where each channel's current stretch of identical readings began: the other LVDT's reading
  // and the force commands then.
  std::array<double, 4> stretchOtherLvdt_{};
  std::array<std::array<double, 2>, 4> stretchCommand_{};
  std::array<double, 2> previousCommand_{};  // the command written at the previous tick
  std::array<std::array<double, 2>, 4> stretchCurrent_{};  // valve-current commands, as above
  std::array<double, 2> previousCurrent_{};  // 0 unless the previous tick was ValveCurrent
  double runStart_ = 0.0;
  // Limit-cycle detectors: the time of the previous checked tick, the saturation clock, the
  // high-pass state (previous error and output), the swing detector (side of the hysteresis,
  // peak since the last swing, a ring of the last swings' times and peaks) and the time the
  // tracking error has been beyond its limit.
  static constexpr int kMaxSwings = 32;
  bool haveDynamics_ = false;
  double lastCheck_ = 0.0;
  double saturatedFor_ = 0.0;
  double previousError_ = 0.0;
  double highPassed_ = 0.0;
  int swingSide_ = 0;
  double swingPeak_ = 0.0;
  std::array<double, kMaxSwings> swingTimes_{};
  std::array<double, kMaxSwings> swingPeaks_{};
  int swingCount_ = 0;  // swings recorded (saturates at kMaxSwings); the newest at swingNext_ - 1
  int swingNext_ = 0;
  double trackingFor_ = 0.0;
};

}  // namespace rigbench::hw
