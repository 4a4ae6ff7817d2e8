#pragma once
/// @file diagnoseReport.h
/// What `rigbench-cli diagnose` writes (docs/diagnosis.md): diagnosis.json (schema
/// rigbench-diagnosis/1), report.md with its PNG figures, from a diagnosis result and the
/// localisation of every run before and after (core/diagnosis/localisation.h).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/diagnosis/heldOutShrink.h"
#include "core/diagnosis/localisation.h"
#include "sim/diagnosis/diagnosisEngine.h"
#include "sim/diagnosis/nominalParameterFile.h"

namespace rigbench::cli {

/// The localisation of one run: free-running replay before (nominal) and after (augmented), and
/// the re-initialised replays (whose time windows are not smeared by drift).
struct RunLocalisation {
  diagnosis::LocalisationReport before, after;
  diagnosis::LocalisationReport reinitBefore, reinitAfter;
  bool ok = false;
  std::string error;
};

/// Localises every run of `result` (same order as result.replays).
std::vector<RunLocalisation> localiseRuns(const diagnosis::DiagnosisResult& result,
                                          double windowSeconds);

/// The held-out NRMSE shrink (core/diagnosis/heldOutShrink.h) over the held-out runs (every run
/// of a leave-one-run-out diagnosis): localised = the channel's nominal residual is significant
/// in the free replay's localisation (`before`) of that run. Never throws.
diagnosis::HeldOutShrink heldOutShrinkOf(const diagnosis::DiagnosisResult& result,
                                         const std::vector<RunLocalisation>& localisation);

/// Inputs named in the report.
struct DiagnoseContext {
  std::string parameterFile;
  std::string catalogueFile;
  std::vector<std::string> command;  ///< argv, for the report
  int jobs = 1;
};

/// The JSON document (Contract 2 and the rest, docs/diagnosis.md "Schema").
nlohmann::json diagnosisJson(const diagnosis::DiagnosisResult& result,
                             const std::vector<RunLocalisation>& localisation,
                             const DiagnoseContext& context);

/// Writes the augmented parameter file of the verdict to `path`: the nominal file `params` (its
/// text as read and validated once) with
/// the verdict's effects switched on at their fitted values (none for a `none` or `unexplained`
/// verdict), headed by where it came from (`writtenBy`, the runs). The CLI and the workbench
/// write the same file. @throws as diagnosis::writeAugmentedParameterFile.
void writeAugmentedModel(const diagnosis::NominalParameterFile& params,
                         const diagnosis::DiagnosisResult& result,
                         const std::vector<diagnosis::RecordedRun>& on,
                         const std::vector<diagnosis::RecordedRun>& held,
                         const std::string& writtenBy, const std::string& path);

/// Writes DIR/report.md and its figures (PNG, unless noFigures).
/// @throws std::runtime_error naming a file that cannot be written.
void writeDiagnosisReport(const diagnosis::DiagnosisResult& result,
                          const std::vector<RunLocalisation>& localisation,
                          const DiagnoseContext& context, const std::filesystem::path& dir,
                          bool noFigures);

}  // namespace rigbench::cli
