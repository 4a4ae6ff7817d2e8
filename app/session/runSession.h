#pragma once
/// @file runSession.h
/// The one run path: an experiment armed, started, supervised, recorded and finished on a rig
/// backend, without blocking the caller. The workbench window polls it from its GUI timer; the
/// command line and every procedure use ExperimentSession::run() (experimentSession.h), the
/// blocking convenience on top of it. Whatever is stored about a run (its spec with the software
/// version and source revision, the refusal reason, the trip and override events, the outcome
/// and its statistics, the recording drops) is decided here, once.
///
/// The run itself (checks, law, supervisor, loop) is an hw::ExperimentRun, as in
/// hw::runExperiment(); this adds the database.
///
/// Threads: start() starts the control thread (hw::ControlLoop) and a recorder pump thread that
/// drains the session's own telemetry ring into db::RunRecorder (which commits from its writer
/// thread) and stops the run at once when the recording fails. Neither can make the control
/// thread wait: a full ring drops and counts. Every method is for the thread that owns the
/// session (the workbench's GUI thread; ExperimentSession forwards requests made from any thread,
/// a signal handler's included, from the thread that runs it).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "app/session/experimentSession.h"
#include "core/control/rigInterface.h"
#include "db/runRecorder.h"
#include "db/runTypes.h"
#include "hw/experiment.h"
#include "hw/experimentRun.h"
#include "hw/retuneChannel.h"
#include "hw/telemetry.h"

namespace rigbench::app {

/// Where a session is.
enum class SessionState {
  Idle,      ///< built, not armed (or disarmed)
  Armed,     ///< checks passed, loop built, nothing energised
  Refused,   ///< arm() refused; refusal() says why
  Running,   ///< start() returned; the control thread may have ended already (ended())
  Finished,  ///< finish() recorded the run
};

/// The experiment's spec as stored when its run starts: controller, experiment JSON, backend,
/// softwareVersion() and sourceRevision(), rate, and the options' notes, tags, rig and
/// calibration. The one place every run's stamp comes from.
db::RunSpec sessionRunSpec(const hw::Experiment& experiment, const SessionOptions& options);

/// One experiment's run (see the file comment).
class RunSession {
 public:
  /// `rig` must outlive the session. Nothing is checked or built yet.
  RunSession(hw::Experiment experiment, RigInterface& rig, SessionOptions options);
  /// A started run still going is aborted, waited for and recorded as aborted.
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  /// Checks the experiment and builds its run: with options.rig, the move within the actuators'
  /// limits on that rig (checkFeasibility() every 1 ms, as the trajectory designer; "arm refused:
  /// the trajectory is infeasible on the rig of <file>: t = ... s: ..."); then
  /// hw::ExperimentRun::arm(): the design check, the rig's handshake, the arm's position against
  /// the trajectory's start where the rig reports it before the run. A refusal returns
  /// false with the operator's words in refusal(), "arm refused: <reason>", and is recorded as a
  /// refused run (status refused, no samples, the reason as its trip reason and as a Refusal
  /// event) when a database is set and `recordRefusal`.
  /// @throws std::invalid_argument for an invalid experiment (bad input, not a run: nothing is
  ///   recorded) or a rig whose name() differs from experiment.backend; std::logic_error unless
  ///   Idle.
  bool arm(bool recordRefusal = true);

  /// Starts recording (when a database is set) and the control thread.
  /// @return the control thread's set-up warnings (e.g. SCHED_FIFO refused), empty when none.
  /// @throws std::logic_error unless Armed; std::runtime_error from the database (nothing was
  ///   started; the session is Idle again).
  std::string start();

  /// Pauses (true) or resumes (false) a started run: the joint holds.
  void pause(bool paused) noexcept;
  /// Ends a started run at the next tick, outcome aborted.
  void abort() noexcept;
  /// The reason an aborted run is stored with (default "aborted by the operator"). Call before
  /// finish().
  void setAbortReason(std::string reason) { abortReason_ = std::move(reason); }
  /// The emergency stop. Started: the supervisor trips at the next tick. Armed, not started: the
  /// backend goes to its safe state and the session is disarmed.
  void emergencyStop() noexcept;
  /// An armed run that never started is let go (nothing was energised); Idle again.
  void disarm();

  SessionState state() const { return state_; }
  /// The refusal of the last arm() ("arm refused: ..."), empty when it was not refused.
  const std::string& refusal() const { return refusal_; }
  /// The refusal was the arm away from the trajectory's start: "move to start" would arm it.
  bool moveToStartWouldHelp() const { return startOffered_; }
  /// The design check was overridden by the operator: "design check overridden ..."; else empty.
  const std::string& overrideNote() const { return overrideNote_; }
  /// The database id of the run being recorded or of the refusal (0: none).
  db::RunId runId() const { return runId_; }

  /// A started run whose control thread ended: finish() does not wait.
  bool ended() const noexcept;
  /// Waits for the control thread to end, stops the pump, records the outcome (status, reason,
  /// statistics, trip and refusal events) and returns the result; Finished. Safe to call once.
  /// @throws std::logic_error unless Running. A failed final write is reported in the result's
  ///   warning ("recording failed: ..."), not thrown.
  SessionResult finish();

  // Status while running.
  std::uint64_t ticks() const noexcept { return run_ ? run_->ticks() : 0; }
  double runTime() const noexcept { return run_ ? run_->runTime() : 0.0; }
  std::uint64_t overruns() const noexcept { return run_ ? run_->overruns() : 0; }
  /// The supervisor tripped or an emergency stop is pending.
  bool tripping() const noexcept { return run_ && run_->tripping(); }
  /// Frames missing from the recording so far: those the recorder's telemetry ring and the
  /// recorder's own ring could not take (the stored statistics' drops). Live consumers' drops
  /// (a plot) are not the recording's and are counted per consumer in the result.
  std::uint64_t recordingDrops() const noexcept;

  /// Adds an event to the run being recorded (e.g. a gain change). Not real-time safe.
  /// @throws std::logic_error when nothing is being recorded.
  void addEvent(const db::Event& event);
  /// The retune channel of the running law (options.retune), else nullptr.
  hw::RetuneChannel* retuneChannel() { return run_ ? run_->retuneChannel() : nullptr; }
  /// The session's telemetry (add consumers with options.addConsumers: before arm()).
  hw::Telemetry& telemetry() { return *telemetry_; }
  const hw::Experiment& experiment() const { return experiment_; }
  RigInterface& rig() { return rig_; }
  const SessionOptions& options() const { return options_; }

 private:
  void pumpMain();
  void releaseRun();

  hw::Experiment experiment_;
  RigInterface& rig_;
  SessionOptions options_;
  SessionState state_ = SessionState::Idle;
  std::string refusal_;
  std::string overrideNote_;
  std::string abortReason_ = "aborted by the operator";
  bool startOffered_ = false;
  db::RunId runId_ = 0;
  // Destroyed in reverse order: the run (which joins the control thread) before the telemetry.
  std::unique_ptr<hw::Telemetry> telemetry_;
  hw::Telemetry::Ring* recorderRing_ = nullptr;
  std::size_t recorderConsumer_ = 0;
  std::unique_ptr<hw::ExperimentRun> run_;
  std::unique_ptr<db::RunRecorder> recorder_;
  struct Pump;
  std::unique_ptr<Pump> pump_;
};

}  // namespace rigbench::app
