#include "app/gui/diagnosisRunner.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "app/cli/diagnoseReport.h"
#include "app/session/rigBackends.h"
#include "db/runDatabase.h"
#include "sim/actuatorConfig.h"
#include "sim/diagnosis/augmentedParameters.h"
#include "sim/diagnosis/diagnosisEngine.h"
#include "sim/diagnosis/effectsCatalogue.h"
#include "sim/diagnosis/nominalParameterFile.h"
#include "sim/diagnosis/recordedRun.h"
#include "sim/jointConfig.h"

namespace rigbench::app {

namespace {

void checkCancel(const std::atomic<bool>& cancel) {
  if (cancel) throw diagnosis::DiagnosisCancelled();
}

/// The augmented parameter file as text: written to a temporary file (the writer works on
/// files), checked to load as the simulator's configuration, read back and removed.
std::string augmentedText(const diagnosis::NominalParameterFile& params,
                          const diagnosis::DiagnosisResult& result,
                          const std::vector<diagnosis::RecordedRun>& on,
                          const std::vector<diagnosis::RecordedRun>& held) {
  std::random_device seed;
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() /
      ("rigbench-augmented-" + std::to_string(seed()) + std::to_string(seed()) + ".toml");
  struct Remove {
    std::filesystem::path path;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } remove{tmp};
  cli::writeAugmentedModel(params, result, on, held, "the workbench's diagnosis", tmp.string());
  (void)sim::loadJointSimulatorConfig(tmp.string());
  std::ifstream in(tmp, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<double> residual(const diagnosis::RecordedRun& run, const diagnosis::ChannelMap& sim,
                             const std::string& channel) {
  const std::vector<double>& m = *run.channel(channel);
  std::vector<double> r(m.size(), std::numeric_limits<double>::quiet_NaN());
  const auto s = sim.find(channel);
  if (s == sim.end()) return r;
  for (std::size_t k = 0; k < m.size() && k < s->second.size(); ++k) r[k] = m[k] - s->second[k];
  return r;
}

std::vector<widgets::DiagnosisChannelCurves> curvesOf(
    const diagnosis::DiagnosisResult& result,
    const std::vector<cli::RunLocalisation>& localisation) {
  std::vector<widgets::DiagnosisChannelCurves> out;
  for (std::size_t i = 0; i < result.replays.size() && i < localisation.size(); ++i) {
    const diagnosis::RunReplays& r = result.replays[i];
    const cli::RunLocalisation& L = localisation[i];
    if (!L.ok) continue;
    for (const std::string& ch : result.channels) {
      if (r.run->channel(ch) == nullptr) continue;
      const auto* reinit = L.reinitBefore.channel(ch);
      const auto* before = L.before.channel(ch);
      const auto* after = L.after.channel(ch);
      if (reinit == nullptr || before == nullptr || after == nullptr) continue;
      widgets::DiagnosisChannelCurves c;
      c.run = r.run->name;
      c.heldOut = r.heldOut;
      c.channel = ch;
      c.t = r.run->t;
      c.residualBefore = residual(*r.run, r.nominalReinit, ch);
      c.residualAfter = residual(*r.run, r.augmentedReinit, ch);
      c.floorSigma = reinit->floorSigma;
      c.frequencyHz = before->residualSpectrum.frequencyHz;
      c.spectrumBefore = before->residualSpectrum.density;
      c.spectrumAfter = after->residualSpectrum.density;
      c.floorSpectrum = before->floorSpectrum;
      c.spectrumAfter.resize(c.frequencyHz.size(), std::numeric_limits<double>::quiet_NaN());
      c.floorSpectrum.resize(c.frequencyHz.size(), std::numeric_limits<double>::quiet_NaN());
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::map<std::string, widgets::ParameterBounds> boundsOf(
    const diagnosis::EffectsCatalogue& catalogue) {
  std::map<std::string, widgets::ParameterBounds> out;
  for (const auto& p : catalogue.nominal.fitted) {
    out["nominal." + p.key] = {p.low, p.high, true};
  }
  for (const auto& e : catalogue.effects) {
    for (const auto& p : e.fitted) out[e.name + "." + p.key] = {p.low, p.high, false};
  }
  return out;
}

// The nominal model: the workbench's rig model as loaded (its text and configuration: the file
// is not read again), else the runner's own file, read once.
diagnosis::NominalParameterFile nominalOf(const DiagnosisRunnerOptions& options) {
  if (options.rig && options.rig->simulator) {
    diagnosis::NominalParameterFile f;
    f.path = options.rig->path;
    f.text = options.rig->text;
    f.config = *options.rig->simulator;
    return f;
  }
  return diagnosis::loadNominalParameterFile(rigFilePath(options.parameterFile));
}

}  // namespace

widgets::DiagnosisRunner makeDiagnosisRunner(const DiagnosisRunnerOptions& options) {
  return [options](const widgets::DiagnosisRequest& request, const std::atomic<bool>& cancel,
                   const widgets::DiagnosisProgress& progress) {
    const auto say = [&progress](const std::string& line) {
      if (progress) progress(line);
    };
    const diagnosis::NominalParameterFile nominalFile = nominalOf(options);
    const std::string& params = nominalFile.path;
    const sim::JointSimulatorConfig& nominal = nominalFile.config;
    const std::string cataloguePath = options.catalogueFile.empty()
                                          ? diagnosis::defaultEffectsCataloguePath()
                                          : options.catalogueFile;
    const diagnosis::EffectsCatalogue catalogue =
        diagnosis::loadEffectsCatalogue(cataloguePath, nominal);
    std::vector<diagnosis::RecordedRun> on, held;
    for (db::RunId id : request.diagnosis) {
      checkCancel(cancel);
      say("diagnose: loading run " + std::to_string(id));
      on.push_back(diagnosis::loadRecordedRunFromDatabase(options.databasePath, id, nominal));
    }
    for (db::RunId id : request.heldOut) {
      checkCancel(cancel);
      say("diagnose: loading run " + std::to_string(id) + " (held out)");
      held.push_back(diagnosis::loadRecordedRunFromDatabase(options.databasePath, id, nominal));
    }
    diagnosis::DiagnosisOptions o;
    o.effects = request.effects;
    o.jobs = request.jobs;
    o.fitSecondsPerRun = request.fitSeconds;
    o.windowSeconds = options.windowSeconds;
    o.budgetBase = options.budgetBase;
    o.budgetPerParameter = options.budgetPerParameter;
    o.cancel = &cancel;
    o.progress = progress;
    const diagnosis::DiagnosisResult result = diagnosis::diagnose(on, held, nominal, catalogue, o);
    checkCancel(cancel);
    say("diagnose: localising the gaps before and after");
    const std::vector<cli::RunLocalisation> localisation =
        cli::localiseRuns(result, options.windowSeconds);
    checkCancel(cancel);
    cli::DiagnoseContext context;
    context.parameterFile = params;
    context.catalogueFile = cataloguePath;
    context.jobs = request.jobs;
    context.command = {"rigbench (workbench diagnosis panel)"};
    widgets::DiagnosisOutcome outcome;
    outcome.report = cli::diagnosisJson(result, localisation, context);
    outcome.curves = curvesOf(result, localisation);
    outcome.bounds = boundsOf(catalogue);
    outcome.augmentedToml = augmentedText(nominalFile, result, on, held);
    std::ostringstream prov;
    prov << "workbench diagnosis (docs/diagnosis.md): verdict " << result.verdict.kind;
    for (const auto& e : result.verdict.effects) prov << " " << e;
    prov << ", confidence " << result.verdict.confidence << "; held out: " << result.heldOutMode
         << "; NRMSE " << result.heldOutNrmseBefore << " -> " << result.heldOutNrmseAfter
         << "\nnominal parameter file: " << params << "\ncatalogue: " << cataloguePath;
    for (const auto& r : on) prov << "\ndiagnosis run: " << r.source;
    for (const auto& r : held) prov << "\nheld-out run: " << r.source;
    outcome.provenance = prov.str();
    db::DatabaseOptions ro;
    ro.readOnly = true;
    db::RunDatabase database(options.databasePath, ro);
    outcome.rigId = database.run(request.diagnosis.front()).spec.rigId.value_or(0);
    return outcome;
  };
}

}  // namespace rigbench::app
