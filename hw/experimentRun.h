#pragma once
/// @file experimentRun.h
/// One experiment assembled into a run on a backend, without blocking and without a database:
/// the checks before arming (validation, design check, the rig's handshake, the arm's position
/// against the trajectory's start), the trajectory, control law, supervisor and loop, then start,
/// pause, abort, emergency stop and wait. The only assembly of an experiment: runExperiment()
/// (experiment.h) and app::RunSession, which adds recording, are built on it.

#include <memory>
#include <string>

#include "core/control/jointControlLaw.h"
#include "core/control/rigInterface.h"
#include "hw/controlLoop.h"
#include "hw/directCommand.h"
#include "hw/experiment.h"
#include "hw/retuneChannel.h"
#include "hw/runResult.h"
#include "hw/safetySupervisor.h"
#include "hw/startRamp.h"
#include "hw/telemetry.h"

namespace rigbench::hw {

/// An experiment's run; see the file comment. Methods are for the owner's thread unless they say
/// "any thread". Not copyable; the destructor aborts and joins a started run.
class ExperimentRun {
 public:
  /// `rig` and `telemetry` (its consumers registered) must outlive the run. Nothing is checked or
  /// built yet.
  ExperimentRun(Experiment experiment, RigInterface& rig, Telemetry& telemetry);
  ExperimentRun(const ExperimentRun&) = delete;
  ExperimentRun& operator=(const ExperimentRun&) = delete;
  ~ExperimentRun();

  /// The checks before anything is energised, then the run is built: preRunCheck() (a refused
  /// design; an overridden one arms, overrideNote() says so), the handshake of a networked rig
  /// (linkHandshake()), and, where the rig reports its state before the run, the arm within
  /// loop.startTolerance of the trajectory's start unless loop.moveToStart (a rig that reports
  /// no state is checked by the loop at its first frame). Setup code.
  /// @return false when refused, with refusal() "arm refused: <reason>" in the operator's words.
  /// @throws std::invalid_argument for an invalid experiment or a rig whose name() differs from
  ///   experiment.backend; std::logic_error when armed or started already.
  bool arm();
  /// Gain changes while running through a RetuneChannel (retuneChannel()). Call before arm().
  void enableRetune() { retuneWanted_ = true; }

  /// Starts the control thread (ControlLoop::start()). @return its set-up warnings.
  /// @throws std::logic_error unless armed and not started.
  std::string start();
  /// Waits for the end (ControlLoop::wait()); an override note heads the result's warning.
  /// @throws std::logic_error unless started.
  ExperimentResult wait();

  /// Pauses (true) or resumes a started run. Any thread.
  void pause(bool paused) noexcept {
    if (started_) loop_->pause(paused);
  }
  /// Ends a started run at the next tick (outcome aborted). Any thread.
  void abort() noexcept {
    if (started_) loop_->abort();
  }
  /// Started: the supervisor trips at the next tick (any thread). Armed, not started: the rig
  /// goes to its safe state and the run is disarmed (owner's thread).
  void emergencyStop() noexcept;
  /// A run that stops at once because its recording failed (trip recording_failed). Any thread.
  void recordingFailed() noexcept {
    if (supervisor_) supervisor_->recordingFailed();
  }
  /// Lets an armed run that never started go (nothing was energised).
  void disarm() noexcept;

  bool armed() const noexcept { return loop_ != nullptr; }
  bool started() const noexcept { return started_; }
  /// A started run whose control thread ended. Any thread.
  bool ended() const noexcept { return started_ && !loop_->running(); }
  const std::string& refusal() const { return refusal_; }
  /// The refusal was the arm away from the trajectory's start: loop.moveToStart would arm it.
  bool moveToStartWouldHelp() const { return startOffered_; }
  /// "design check overridden by the operator: ..." when it was; else empty.
  const std::string& overrideNote() const { return overrideNote_; }

  // Status (any thread; zero before arm()).
  std::uint64_t ticks() const noexcept { return loop_ ? loop_->ticks() : 0; }
  double runTime() const noexcept { return loop_ ? loop_->runTime() : 0.0; }
  std::uint64_t overruns() const noexcept { return loop_ ? loop_->overruns() : 0; }
  bool tripping() const noexcept {
    return supervisor_ && (supervisor_->tripped() || supervisor_->emergencyStopRequested());
  }
  RetuneChannel* retuneChannel() { return retune_.get(); }
  const Experiment& experiment() const { return experiment_; }

 private:
  void release() noexcept;

  Experiment experiment_;
  RigInterface& rig_;
  Telemetry& telemetry_;
  bool retuneWanted_ = false;
  bool started_ = false;
  bool startOffered_ = false;
  std::string refusal_;
  std::string overrideNote_;
  // Destroyed in reverse order: the loop (which joins its thread) before what it references.
  std::unique_ptr<Trajectory> trajectory_;
  std::unique_ptr<StartRamp> ramp_;  // the law's trajectory: the move to start, then the run
  std::unique_ptr<JointControlLaw> law_;
  std::unique_ptr<SafetySupervisor> supervisor_;
  std::unique_ptr<RetuneChannel> retune_;
  std::unique_ptr<DirectCommandSource> direct_;  // a direct-command run's command
  std::unique_ptr<ControlLoop> loop_;
};

}  // namespace rigbench::hw
