#pragma once
/// @file diagnosisPanel.h
/// The workbench's sim-to-real diagnosis panel (issue 11, item 6; docs/workbench.md "Diagnosis"):
/// choose the runs (diagnose on, hold out, or leave-one-run-out), start the diagnosis on a worker
/// thread with progress and cancel, then read the verdict, the ranked candidates with their
/// fitted parameters and bounds, the localisation (per channel residual against the floor, time
/// windows on a residual-vs-time plot, frequency bands on a residual spectrum, operating regions)
/// and the held-out runs before and after; export the report (diagnosis.json, figures as PNG and
/// SVG, augmented.toml) and save the augmented model as a file or as a parameter set of the run
/// database with its provenance.
///
/// The panel shows a report in the schema of `rigbench-cli diagnose` (rigbench-diagnosis/1,
/// docs/diagnosis.md) plus the curves of the plots; it does not run the engine itself: a
/// DiagnosisRunner (app/gui/diagnosisRunner.h) does, on the panel's worker thread. Qwt is an
/// implementation detail.

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <QWidget>

#include "db/runDatabase.h"

class QTableWidget;
class QTabWidget;
class QPushButton;
class QProgressBar;
class QLabel;

namespace rigbench::widgets {

/// The runs and options of one diagnosis.
struct DiagnosisRequest {
  std::vector<db::RunId> diagnosis;  ///< diagnose on; at least one
  /// Held out; empty: leave-one-run-out over `diagnosis` (which then needs at least 2 runs).
  std::vector<db::RunId> heldOut;
  std::vector<std::string> effects;  ///< catalogue effects considered; empty: all
  int jobs = 1;                      ///< worker threads fitting candidates, >= 1
  double fitSeconds = 3.0;           ///< each diagnosis run is fitted on its first seconds
};

/// Search bounds of one fitted parameter. For the nominal refit the bounds are factors on the
/// nominal value (factorOfNominal), for an effect they are in the parameter's own unit.
struct ParameterBounds {
  double low = 0.0;
  double high = 0.0;
  bool factorOfNominal = false;
};

/// The curves of one channel of one run for the localisation plots.
struct DiagnosisChannelCurves {
  std::string run;  ///< the run's name in the report (runs[].name)
  bool heldOut = false;
  std::string channel;    ///< rig-log channel name ("gamma", "fs1", ...)
  std::vector<double> t;  ///< s
  /// measured - simulated on the re-initialised replay (the one the time windows come from),
  /// nominal (before) and augmented (after), in the channel's unit; NaN where not compared.
  std::vector<double> residualBefore, residualAfter;
  double floorSigma = 0.0;  ///< the residual floor of the re-initialised replay, channel unit
  /// Welch PSD of the free-running replay's residual before and after, and the floor it is
  /// compared with (unit^2/Hz), on frequencyHz (Hz, > 0).
  std::vector<double> frequencyHz, spectrumBefore, spectrumAfter, floorSpectrum;
};

/// What a finished diagnosis gives the panel.
struct DiagnosisOutcome {
  // User-provided, so not implicitly noexcept: the defaulted one would be noexcept while the
  // json member's value constructor it calls may throw (bugprone-exception-escape).
  DiagnosisOutcome() {}   // NOLINT(modernize-use-equals-default)
  nlohmann::json report;  ///< rigbench-diagnosis/1 (docs/diagnosis.md)
  std::vector<DiagnosisChannelCurves> curves;
  std::map<std::string, ParameterBounds> bounds;  ///< "<effect>.<key>", "nominal.<name>"
  std::string augmentedToml;  ///< the augmented parameter file (rig.toml form), verbatim
  std::string provenance;     ///< the runs and the diagnosis, one line each
  db::RigId rigId = 0;        ///< rig of the first diagnosis run (for the parameter set); 0: none
};

/// Progress lines of a running diagnosis (called on the worker thread).
using DiagnosisProgress = std::function<void(const std::string&)>;
/// Runs a diagnosis on the panel's worker thread. Must return promptly (throwing anything) once
/// `cancel` is set; any exception is reported as a failure, except that a set `cancel` makes it
/// a cancellation.
using DiagnosisRunner = std::function<DiagnosisOutcome(
    const DiagnosisRequest&, const std::atomic<bool>& cancel, const DiagnosisProgress&)>;

class DiagnosisPanel : public QWidget {
  Q_OBJECT

 public:
  enum class State { Idle, Running, Cancelling, Finished, Cancelled, Failed };

  explicit DiagnosisPanel(QWidget* parent = nullptr);
  /// Cancels a running diagnosis and waits for its worker.
  ~DiagnosisPanel() override;

  /// Names the runs in the run list and is where saveAugmentedParameterSet() writes (not owned,
  /// must outlive the panel or be reset to nullptr first). Used from the GUI thread only.
  void setDatabase(db::RunDatabase* database);
  void setRunner(DiagnosisRunner runner);

  /// Puts `runs` in the run list with the role "diagnose on" (true) or "hold out" (false);
  /// runs already listed change their role.
  void addRuns(const std::vector<db::RunId>& runs, bool diagnoseOn);
  void clearRuns();
  /// The request the panel would start now.
  DiagnosisRequest request() const;
  /// true: ignore the held-out roles and hold out by run (leave-one-run-out).
  void setLeaveOneRunOut(bool on);
  void setEffects(const std::vector<std::string>& effects);
  void setJobs(int jobs);
  void setFitSeconds(double seconds);

  /// Starts request() on the worker thread. Refused (false, the reason in statusText()) while one
  /// runs, without a runner, without runs, or with one run and nothing held out.
  bool start();
  /// Asks the running diagnosis to stop; the worker ends at its next simulation and the panel
  /// shows "Cancelled" with no result. Nothing is saved by a cancelled diagnosis.
  void cancel();
  State state() const;
  bool busy() const;
  QString statusText() const;
  /// Progress lines of the current (or last) diagnosis.
  QStringList progressLines() const;

  /// Shows a finished diagnosis (what the worker delivers; also for tests and for reports read
  /// back). @throws std::invalid_argument when the report is not rigbench-diagnosis/1 or lacks
  /// the verdict.
  void showOutcome(const DiagnosisOutcome& outcome);
  bool hasOutcome() const;
  const DiagnosisOutcome& outcome() const;

  /// Selects the run and channel of the localisation plots (names as in the report).
  /// @return false when the outcome has no curves for them.
  bool selectCurves(const std::string& run, const std::string& channel);

  /// Writes diagnosis.json, augmented.toml and the figures (residual and spectrum of the
  /// selected channel of every run, the ranked candidates) as PNG and SVG into `dir` (created).
  /// @throws std::logic_error without an outcome; std::runtime_error naming a file that cannot
  ///   be written.
  void exportReport(const std::string& dir) const;
  /// Writes the augmented parameter file. @throws as exportReport().
  void saveAugmentedFile(const std::string& path) const;
  /// Stores the augmented model as a model parameter set of the database, its provenance the
  /// runs and the verdict. @throws std::logic_error without an outcome or database; as
  /// db::RunDatabase::addParameterSet.
  db::ParameterSetId saveAugmentedParameterSet(const std::string& name);

  // The parts, for tests and screenshots.
  QLabel& verdictLabel();
  QLabel& summaryLabel();  ///< the verdict's reason and the held-out figures
  QTableWidget& runTable();
  QTableWidget& parameterTable();
  QTableWidget& candidateTable();
  QTableWidget& channelTable();
  QTableWidget& regionTable();
  QTableWidget& heldOutTable();
  QTabWidget& resultTabs();
  QPushButton& startButton();
  QPushButton& cancelButton();

 signals:
  void progressed(const QString& line);
  /// The diagnosis ended: finished (outcome shown), cancelled or failed (statusText()).
  void diagnosisEnded();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::widgets
