#pragma once
/// @file calibrationProcedures.h
/// The session-level calibration and identification procedures (issue 13) that the command line
/// (`rigbench-cli identify ...`, `rigbench-cli calibrate sensors ...`) and the workbench's wizards
/// call, in the style of runKinematicCalibration (kinematicCalibrationRun.h): each takes a base
/// experiment (controller with the calibration in use, loop rate, limits, backend), a rig backend
/// and options, runs its excitation as one recorded run through ExperimentSession (supervisor,
/// recording, events: a calibration run is a recorded run in the database), reads the recorded
/// run back and fits. Progress is reported through ProcedureControl::progress and an atomic the
/// GUI may poll; a cancel flag aborts the run at the next tick (the supervisor puts the rig in its
/// safe state) and nothing is fitted or saved. docs/identification.md, docs/calibration.md.
///
/// Storing the result is a separate, explicit step (toCalibration + db::CalibrationStore::add):
/// a procedure never saves a half-done result.
///
/// Setup code: allocates and blocks for the run; call from a worker thread in a GUI.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/session/experimentSession.h"
#include "core/control/rigInterface.h"
#include "core/diagnosis/spectralEstimates.h"
#include "core/identification/arxModel.h"
#include "core/identification/measuredResponse.h"
#include "core/identification/sensorCalibration.h"
#include "db/calibrationStore.h"
#include "db/runTypes.h"
#include "hw/experiment.h"

namespace rigbench::app {

/// Where a procedure is. Reported from the thread that runs the procedure and, during the
/// recorded run, from the session's recorder pump thread (about every 0.1 s).
struct ProcedureProgress {
  std::string step;           ///< "checking", "running", "fitting", "done"
  double fraction = 0.0;      ///< of the whole procedure, 0..1
  double runTimeS = 0.0;      ///< s of the recorded run so far
  double runDurationS = 0.0;  ///< s the recorded run lasts
};

/// Progress and cancel between a procedure and its caller. Every member may be left empty.
struct ProcedureControl {
  /// Called with each progress report (see ProcedureProgress for the threads); must not block.
  std::function<void(const ProcedureProgress&)> progress;
  /// Polled: the procedure stores its fraction (0..1) here as it goes, for a GUI timer.
  std::atomic<double>* fraction = nullptr;
  /// Set to true from any thread to cancel: the run is aborted at its next tick (outcome aborted,
  /// recorded as such), nothing is fitted, and the procedure throws ProcedureCancelled.
  const std::atomic<bool>* cancel = nullptr;
};

/// Thrown when ProcedureControl::cancel was set. The aborted run stays in the database (status
/// aborted) so that the log says what happened; no result exists to save.
class ProcedureCancelled : public std::runtime_error {
 public:
  ProcedureCancelled(const std::string& what, db::RunId run)
      : std::runtime_error(what), run_(run) {}
  db::RunId run() const noexcept { return run_; }

 private:
  db::RunId run_;
};

/// What every procedure shares: how the run is recorded and how it is watched.
/// session.databasePath must be set: the fit reads the recorded run back.
struct ProcedureOptions {
  SessionOptions session;
  ProcedureControl control;
};

// ---------------------------------------------------------------------------------------------
// Joint and force loop: measured frequency responses (H1 with coherence, Welch averaging, FFTW)

/// Joint identification: a logarithmic chirp on the desired angle about an operating angle, under
/// the base experiment's controller; H1 of gamma / gamma_des over Hann-windowed Welch segments.
struct JointIdentificationRunOptions {
  double offsetRad = 0.3;  ///< operating angle; the arm is first moved there
  double amplitudeRad =
      0.02;            ///< chirp amplitude about it, > 0 (0.05 saturates the forces near 8 Hz)
  double f0Hz = 0.25;  ///< chirp start, > 0
  double f1Hz = 8.0;   ///< chirp end, > f0Hz, below half the loop rate
  double chirpDurationS = 40.0;       ///< > 0
  std::size_t segmentSamples = 4096;  ///< Welch segment at the loop rate (50 % overlap), >= 64
  double minCoherence = 0.9;          ///< bins below are not used for bandwidth and margins
  ProcedureOptions run;

  bool isValid(std::string* error) const;
};

struct JointIdentificationRun {
  SessionResult session;
  diagnosis::FrequencyResponseEstimate measured;  ///< gamma / gamma_des
  std::vector<double> frequencyHz;                ///< coherent bins within [f0Hz, f1Hz]
  std::vector<double> deviationDb;       ///< 20 log10 |measured / design| at each (design: the PD
                                         ///< ideal (Kp + Kd s) / (s^2 + Kd s + Kp) of the base law)
  double worstDeviationUpTo4HzDb = 0.0;  ///< J11: <= 2 dB
  double bandwidthHz = 0.0;              ///< measured -3 dB against the lowest coherent bin
  double designBandwidthHz = 0.0;
  identification::LoopFromClosedLoop loop;  ///< measured L = T / (1 - T) and its margins
  double designPhaseMarginDeg = 0.0;
  double designGainCrossoverHz = 0.0;
};

/// @throws std::invalid_argument for invalid options or experiment, no database path, a
///   controller other than PD (the design curve is the PD ideal);
///   ProcedureCancelled when cancelled; std::runtime_error when the run did not complete (the
///   supervisor's reason; nothing was fitted), when a sensor is frozen ("lvdt1 read the same
///   value for the whole run: a frozen sensor; nothing was fitted"), when the arm did not follow
///   the excitation, or when too few bins are coherent.
JointIdentificationRun runJointIdentification(const hw::Experiment& base, RigInterface& rig,
                                              const JointIdentificationRunOptions& options);

/// Force-loop identification in situ: a PRBS on the desired angle about an operating angle under
/// the base controller excites the force set-points over the band; H1 of the sensed force F_s,i
/// over the commanded F_des,i of each actuator (the analog force loop with the arm's motion
/// as its load, not the locked piston).
struct ForceLoopIdentificationRunOptions {
  double offsetRad = 0.3;
  double amplitudeRad = 0.01;  ///< PRBS level about the offset, > 0
  double bitPeriodS = 0.002;   ///< PRBS bit, >= one loop period
  int registerLength = 12;
  std::uint32_t seed = 1;
  double durationS = 20.0;            ///< > 0
  std::size_t segmentSamples = 1024;  ///< Welch segment at the loop rate, >= 64
  double maxHz = 300.0;               ///< upper end of the band used, below half the loop rate
  double attenuationDb = 3.0;         ///< bandwidth definition (A4: 3 dB, A5: 6 dB)
  double minCoherence = 0.9;
  ProcedureOptions run;

  bool isValid(std::string* error) const;
};

struct ForceLoopIdentificationRun {
  SessionResult session;
  diagnosis::FrequencyResponseEstimate measured[2];  ///< F_s,i / F_des,i
  double bandwidthHz[2] = {0.0, 0.0};                ///< at attenuationDb
  /// L = T / (1 - T) and its margins, as read off the in-situ response: the arm moves with the
  /// forces, so this is no loop of the rig's (not stored by toCalibration; for a view only).
  identification::LoopFromClosedLoop loop[2];
  std::size_t coherentBins[2] = {0, 0};
};

/// @throws as runJointIdentification (a frozen load cell, too few coherent bins, ...).
ForceLoopIdentificationRun runForceLoopIdentification(
    const hw::Experiment& base, RigInterface& rig,
    const ForceLoopIdentificationRunOptions& options);

// ---------------------------------------------------------------------------------------------
// Actuator with its piston locked (PRBS on the valve current, ARX) and sensor calibration

/// A recorded run through the rig interface (docs/identification.md "Locked actuator"): both
/// pistons locked (RigInterface::lockPistons; on a backend that cannot, the operator's fixture,
/// confirmed by fixtureConfirmed), the arm held where it rests, the valve current of `actuator`
/// commanded directly (CommandMode::ValveCurrent: the trim plus a PRBS, one bit per loop period,
/// the other actuator at the trim), the supervisor armed as in any run; the commanded current and
/// the sensed force read back from the run database and fitted (ARX order search, H1).
struct ActuatorIdentificationRunOptions {
  int actuator = 0;          ///< 0 or 1
  double amplitudeA = 0.02;  ///< PRBS +-amplitude about the trim [A], > 0
  /// [A] the trim current the PRBS is about; NaN: the simulated rig's own (its actuator model),
  /// required on the other backends (the sensor calibration's valve_current_offset).
  double trimA = std::numeric_limits<double>::quiet_NaN();
  /// The operator has fitted the locked-piston fixture (for a backend that cannot lock itself).
  bool fixtureConfirmed = false;
  int registerLength = 12;
  std::uint32_t seed = 1;
  double settleS = 0.2;
  double durationS = 2.0;
  std::vector<identification::ArxOrders> candidates;  ///< empty: the default search
  ProcedureOptions run;

  bool isValid(std::string* error) const;
};

struct ActuatorIdentificationRun {
  db::RunId run = 0;  ///< the recorded run (0 when the backend records none)
  /// The ARX input was the valve current the rig measured (else the recorded command).
  bool inputMeasured = false;
  identification::ArxOrderSelection selection;
  diagnosis::FrequencyResponseEstimate measured;  ///< H1 of the same record (N/A)
  double sampleTimeS = 0.0;
  double openLoopBandwidthHz = 0.0;  ///< -3 dB of the chosen model against 2 Hz (A3)
};

/// @throws std::invalid_argument for invalid options, no database, or no trim on a backend that
///   does not say its own; std::runtime_error when the backend cannot command a valve current or
///   lock the piston without a confirmed fixture (the message names the backend and what it
///   lacks), when the run did not complete (the supervisor's reason: a frozen load cell among
///   them), when the load cell did not answer the PRBS, or when frames were lost;
///   ProcedureCancelled when cancelled (the aborted run stays recorded, nothing is fitted).
ActuatorIdentificationRun runActuatorIdentification(
    const hw::Experiment& base, RigInterface& rig, const ActuatorIdentificationRunOptions& options);

struct SensorCalibrationRunOptions {
  int actuator = 0;                  ///< 0 or 1
  double retractedLength = 0.0;      ///< m, piston extension at the retracted stop
  double extendedLength = 0.05;      ///< m, at the extended stop
  std::size_t samplesPerPose = 100;  ///< readings averaged per pose (the thesis: 100)
  std::vector<double> testForcesN{-500.0, -250.0, 0.0, 250.0, 500.0};  ///< stiffness test
  double holdS = 0.3;
  std::vector<double> trimStepsA{-0.01, -0.005, 0.0, 0.005, 0.01};
  ProcedureOptions run;

  bool isValid(std::string* error) const;
};

/// The force at rest of one valve-trim step, read back from the recorded run.
struct ValveTrimStep {
  int pass = 0;           ///< 0: about the trim in use, 1: about the first pass's root
  double currentA = 0.0;  ///< [A] the commanded valve current (absolute)
  double forceN = 0.0;    ///< [N] mean sensed force, second half of the hold, offset removed
  double stdN = 0.0;      ///< [N] its standard deviation over those samples
  std::size_t samples = 0;
};

/// The valve current trim (target A14: the force at rest with zero command is zero) as recorded
/// runs through the rig interface: both pistons locked (RigInterface::lockPistons; on a backend
/// that cannot, the operator's fixture, confirmed by fixtureConfirmed), the valve current of
/// `actuator` commanded directly (CommandMode::ValveCurrent; the other actuator at its trim)
/// through the steps about the trim in use, each held holdS, an annotation event per step. Each
/// step is approached from approachA above (the valve's hysteresis is wider than the steps: from
/// above by more than twice its widest play, every step sees the valve state the trim in use sees
/// at power-up, the current coming down from 0 A), then dithered above it with a decaying
/// amplitude (the friction the load cell holds after the approach, measured 1.7 mA of trim on the
/// simulated rig without it, 0.17 mA with the 10 pairs). The force at rest of each step is the mean
/// over the second half of its hold; the root of the line through them (identification::ValveTrim)
/// is the trim; a second run about that root (secondPass) straddles it. Tag calibration.
struct ValveTrimRunOptions {
  int actuator = 0;                                             ///< 0 or 1
  std::vector<double> stepsA{-0.01, -0.005, 0.0, 0.005, 0.01};  ///< [A] about the centre, >= 3
  double holdS = 0.3;       ///< [s] per step, > 0 (the second half is used)
  double approachA = 0.06;  ///< [A] above each step before it, >= 0
  /// [A] the largest of the decaying dither above each step after its approach, in [0, approachA]
  /// (0: none): it shakes off the friction the load cell holds after the approach (Dahl, up to
  /// F_c), and stays below twice the valve's narrowest hysteresis play so as to keep the state
  /// the approach set (the rig file's: 0.011 A).
  double ditherA = 0.02;
  std::size_t ditherLevels = 10;  ///< dither pairs per step, a tenth hold each level, <= 40
  bool secondPass = true;         ///< a second run about the first pass's root
  double forceOffsetN = 0.0;      ///< [N] the load cell's offset, subtracted from the readings
  /// [A] the trims in use of both actuators (the centre of the first pass, the other actuator's
  /// hold); NaN: the simulated rig's own, required on the other backends.
  std::array<double, 2> trimInUseA{std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::quiet_NaN()};
  /// [A] the driver's current step (in the trim's uncertainty); NaN: the simulated rig's, else 0.
  double currentResolutionA = std::numeric_limits<double>::quiet_NaN();
  bool fixtureConfirmed = false;
  ProcedureOptions run;

  bool isValid(std::string* error) const;
};

struct ValveTrimRun {
  std::vector<db::RunId> runs;          ///< the recorded runs, one per pass
  std::vector<ValveTrimStep> steps;     ///< every step of every pass
  identification::ValveTrim valveTrim;  ///< the last pass's fit: absolute trim current (A)
  double trimInUseA = 0.0;
  /// [N] |force at rest| measured at the trim in use (the first pass's step 0, else its line)
  double residualBeforeN = 0.0;
  /// [N] |force at rest| measured at the first pass's root (the second pass's step 0, else its
  /// line at the fitted trim); without a second pass, the first line at its root (0)
  double residualAfterN = 0.0;
};

/// @throws std::invalid_argument for invalid options, no database, or no trim on a backend that
///   does not say its own; std::runtime_error when the backend cannot command a valve current or
///   lock the pistons without a confirmed fixture, when a run did not complete (the supervisor's
///   reason), when the load cell did not move (a frozen sensor) or the fit fails;
///   ProcedureCancelled when cancelled (the aborted run stays recorded, nothing is fitted).
ValveTrimRun runValveTrim(const hw::Experiment& base, RigInterface& rig,
                          const ValveTrimRunOptions& options);

struct SensorCalibrationRun {
  db::RunId run = 0;                ///< the recorded locked-piston run (0 without a database)
  db::RunId trimRun = 0;            ///< the valve trim's last recorded run (0 without a database)
  std::vector<db::RunId> trimRuns;  ///< all of its recorded runs (one per pass)
  std::vector<ValveTrimStep> trimSteps;  ///< its per-step forces at rest (empty on the model)
  identification::LvdtCalibration lvdt;
  identification::Estimate forceOffset;  ///< N
  identification::StiffnessEstimate stiffness;
  identification::ValveTrim valveTrim;  ///< absolute trim current (A)
  double trimInUseA = 0.0;
  double residualBeforeN = 0.0;  ///< A14 residual with the trim in use
  double residualAfterN = 0.0;   ///< with the fitted trim
};

/// Only the simulated rig runs it. The stroke ends and the zero-load offset (supply pressure off)
/// run on its actuator model with the simulator's sensor errors (effects.sensor_errors); the
/// locked-piston force test for k_s (RigInterface::lockPistons, force levels as a direct command,
/// an annotation event per level) and the valve trim (runValveTrim, with the zero-load offset
/// found) are recorded runs on the rig, tag calibration, when options.run.session.databasePath is
/// set; without a database both run on the model too (run = trimRun = 0, a fresh actuator per
/// trim current, residuals from the model's lead-lag loop).
/// @throws std::invalid_argument for invalid options; std::runtime_error when the backend cannot
///   switch the supply pressure off or lock the piston (the message says so), or when a fit fails;
///   ProcedureCancelled when cancelled.
SensorCalibrationRun runSensorCalibration(const hw::Experiment& base, RigInterface& rig,
                                          const SensorCalibrationRunOptions& options);

/// Target A14 on the rig as a recorded run: both pistons locked (RigInterface::lockPistons; on a
/// backend that cannot, the operator's fixture, confirmed by fixtureConfirmed), zero force
/// set-points on both analog force loops (a direct command in Force mode) for holdS, the force
/// at rest read back: the mean and standard deviation of each sensed force over the second half
/// of the hold. The readings are those of the rig it is given: through a CorrectedRig (the sensor
/// calibrations in use) they are the corrected forces.
struct RestForceRunOptions {
  double holdS = 1.0;  ///< s, > 0
  bool fixtureConfirmed = false;
  ProcedureOptions run;

  bool isValid(std::string* error) const;
};

struct RestForceRun {
  db::RunId run = 0;
  std::array<double, 2> meanForceN{0.0, 0.0};  ///< A14: |.| below 1 N
  std::array<double, 2> stdForceN{0.0, 0.0};
  std::size_t samples = 0;  ///< averaged per actuator
};

/// @throws std::invalid_argument for invalid options or no database; std::runtime_error when the
///   piston cannot be locked without a confirmed fixture, or the run did not complete (the
///   supervisor's reason), or recorded no force; ProcedureCancelled when cancelled.
RestForceRun runRestForceCheck(const hw::Experiment& base, RigInterface& rig,
                               const RestForceRunOptions& options);

// ---------------------------------------------------------------------------------------------
// Storage: an identified model or a sensor calibration as a parameter set with provenance

/// The result as a calibration to store (db::CalibrationStore::add): its values with their
/// uncertainties, the source run, the procedure ("joint_identification",
/// "force_loop_identification", "actuator_identification", "sensor_calibration"), its settings,
/// the verdict, and the model (frequency response points, ARX coefficients) for export.
db::Calibration toCalibration(const JointIdentificationRun& result,
                              const JointIdentificationRunOptions& options, const std::string& rig);
db::Calibration toCalibration(const ForceLoopIdentificationRun& result,
                              const ForceLoopIdentificationRunOptions& options,
                              const std::string& rig);
db::Calibration toCalibration(const ActuatorIdentificationRun& result,
                              const ActuatorIdentificationRunOptions& options,
                              const std::string& rig);
db::Calibration toCalibration(const SensorCalibrationRun& result,
                              const SensorCalibrationRunOptions& options, const std::string& rig);

}  // namespace rigbench::app
