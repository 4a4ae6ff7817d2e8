#pragma once
/// @file experimentSession.h
/// Runs an experiment on a rig backend and records it in the run database, blocking: the
/// convenience on top of RunSession (runSession.h), the one run path that the workbench window
/// drives without blocking. Used by `rigbench-cli run` and the procedures (calibration,
/// diagnosis). Also the recorded channels and how outcomes are stored.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/control/rigInterface.h"
#include "db/runRecorder.h"
#include "db/runTypes.h"
#include "hw/experiment.h"
#include "hw/telemetry.h"

namespace rigbench::app {

struct RigModel;  // rigBackends.h

struct SessionOptions {
  std::string databasePath;  ///< where the run is recorded; empty: not recorded
  std::string notes;
  std::vector<std::string> tags;
  /// The program's version stored with the run; empty: softwareVersion() (softwareVersion.h).
  /// The source revision is always sourceRevision().
  std::string softwareVersion;
  /// Called about every 0.1 s of wall time from the pump thread with (run time [s], ticks).
  std::function<void(double, std::uint64_t)> progress;
  /// Extra telemetry consumers (e.g. a live plot) registered before the run: name -> capacity.
  std::function<void(hw::Telemetry&)> addConsumers;
  /// How the recorder writes (commit interval, the file's busy timeout, ...).
  db::RecorderOptions recorder;
  /// The rig and the calibration (a parameter set of kind calibration) the run is made with, stored
  /// with the run (db::RunSpec) so that every run says which calibration it ran with.
  std::optional<db::RigId> rigId;
  std::optional<db::ParameterSetId> calibrationId;
  /// The rig the experiment's move must be feasible on (loadRigModel(): its geometry, actuator
  /// limits and inertia, checked as the workbench's trajectory designer checks them): a move
  /// beyond them is refused at arm. Null: not checked (the procedures, whose runs drive the
  /// actuators directly or stay within their own ranges).
  std::shared_ptr<const RigModel> rig;
  /// Every calibration the run is made with (kinematic and sensor calibrations), stored with the
  /// run in the calibration store's run_calibrations when it is recorded (calibrationInUse.h).
  std::vector<db::ParameterSetId> calibrationIds;
  /// Gain changes while running through a hw::RetuneChannel (RunSession::retuneChannel()).
  bool retune = false;
  /// Samples the recorder's telemetry ring holds (32 s at 1 kHz: the pump may fall far behind).
  std::size_t recorderRingCapacity = std::size_t{1} << 15;
};

struct SessionResult {
  hw::ExperimentResult result;
  db::RunId run = 0;                 ///< 0 when not recorded
  std::uint64_t framesRecorded = 0;  ///< frames handed to the recorder
  /// Frames missing from the recording: the recorder's telemetry ring's drops (also in
  /// result.drops, under "recorder") plus those the recorder's own ring could not take. The
  /// stored statistics' drops.
  std::uint64_t recordingDrops = 0;
  std::uint64_t recorderDrops = 0;  ///< of those, the recorder's own ring's
};

/// The channels recorded for every run, named as the rig-log CSV columns (so an export is a valid
/// rig log), with SI units: i1, i2 the measured valve currents, i1_cmd, i2_cmd the commanded ones
/// (hw::TelemetrySample::valveCurrentCommand; NaN in a force-mode run).
std::vector<db::ChannelSpec> recordedChannels(double rateHz);

/// Number of recorded channels (the size of a frame).
inline constexpr std::size_t kRecordedChannelCount = 20;

/// Fills `frame` (kRecordedChannelCount values, in recordedChannels() order) from one sample; a
/// sample without a fresh frame gives its time and NaN in every other channel.
/// @note real-time safe: no allocation.
void recordedFrame(const hw::TelemetrySample& sample, double* frame) noexcept;

/// How a run's outcome is stored: completed, aborted, tripped, refused.
db::RunStatus storedStatus(hw::RunOutcome outcome) noexcept;

/// What the database stores about a run of `experiment` when it starts: controller, the
/// experiment as JSON, backend, the software version given (softwareVersion() when empty), the
/// source revision (sourceRevision()) and rate.
db::RunSpec runSpecFor(const hw::Experiment& experiment, const std::string& softwareVersion = "");

/// Records a start refused before anything moved (the design check, the rig's handshake, the
/// start position): a run with status refused, the recorded channels and no samples, the reason
/// as its trip reason and as a Refusal event at t = 0, in the words the operator was shown.
/// Setup code. @return the run. @throws std::runtime_error from the database.
db::RunId recordRefusedStart(const std::string& databasePath, const db::RunSpec& spec,
                             const std::string& reason);

/// An experiment run to its end (RunSession underneath); abort(), pause() and emergencyStop() may
/// be called from any thread (abort() from a signal handler) while run() blocks in another.
class ExperimentSession {
 public:
  ExperimentSession(hw::Experiment experiment, RigInterface& rig, SessionOptions options);
  ExperimentSession(const ExperimentSession&) = delete;
  ExperimentSession& operator=(const ExperimentSession&) = delete;

  /// Arms, starts, supervises, records and finishes the run (RunSession). A refused arm ends with
  /// outcome Refused, the reason in the result's warning, recorded as a refused run. Setup code;
  /// blocks.
  /// @throws std::invalid_argument for an invalid experiment; std::runtime_error from the
  ///   database (the run itself is then still reported in the exception message).
  SessionResult run();

  /// Ends the run at the next tick with outcome aborted. Any thread.
  void abort() noexcept { abortRequested_.store(true); }
  /// Pauses or resumes the trajectory (the joint holds). Any thread.
  void pause(bool paused) noexcept { pauseRequested_.store(paused); }
  /// Trips the supervisor: safe state at the next tick, outcome tripped. Any thread.
  void emergencyStop() noexcept { emergencyStopRequested_.store(true); }
  const hw::Experiment& experiment() const { return experiment_; }

 private:
  hw::Experiment experiment_;
  RigInterface& rig_;
  SessionOptions options_;
  // Requests from any thread; the pump thread, which owns the loop during the run, forwards them.
  std::atomic<bool> abortRequested_{false};
  std::atomic<bool> pauseRequested_{false};
  std::atomic<bool> emergencyStopRequested_{false};
};

}  // namespace rigbench::app
