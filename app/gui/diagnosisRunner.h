#pragma once
/// @file diagnosisRunner.h
/// What the workbench's diagnosis panel (widgets/diagnosisPanel.h) runs on its worker thread:
/// the runs loaded from the run database, the diagnosis engine (sim/diagnosis/diagnosisEngine.h),
/// the localisation before and after and the report JSON of `rigbench-cli diagnose`
/// (app/cli/diagnoseReport.h), the plot curves, and the augmented parameter file as text.

#include <memory>
#include <string>

#include "widgets/diagnosisPanel.h"

namespace rigbench::app {

struct RigModel;

struct DiagnosisRunnerOptions {
  std::string databasePath;  ///< the run database the request's ids are in
  /// The nominal model: the rig model the workbench loaded (loadRigModel(): its file's text and
  /// configuration as loaded, named by its path in the report; no file is read). The
  /// workbench's default. When not given, `parameterFile` is read at each diagnosis.
  std::shared_ptr<const RigModel> rig;
  /// Without `rig`: the nominal parameter file (its own, e.g. a fitted model); empty:
  /// rigFilePath("") (RIGBENCH_PARAMETERS, else resources/rig.toml).
  std::string parameterFile;
  std::string catalogueFile;    ///< effects catalogue; empty: the default catalogue
  double windowSeconds = 0.25;  ///< re-initialised replay window [s]
  /// Evaluations per fit: budgetBase + budgetPerParameter k (DiagnosisOptions).
  int budgetBase = 8;
  int budgetPerParameter = 8;
};

/// A runner for DiagnosisPanel::setRunner(). The returned function reads the files (but the rig
/// model when given) and the database itself (its own read-only connection; thread-safe) and
/// throws, with a message naming the run or file, what loadRecordedRun and diagnose throw;
/// diagnosis::DiagnosisCancelled once `cancel` is set. It writes nothing but a temporary file,
/// removed before it returns.
widgets::DiagnosisRunner makeDiagnosisRunner(const DiagnosisRunnerOptions& options);

}  // namespace rigbench::app
