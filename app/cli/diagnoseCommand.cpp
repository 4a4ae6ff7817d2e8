#include "app/cli/diagnoseCommand.h"

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli/diagnoseReport.h"
#include "app/session/rigBackends.h"
#include "sim/actuatorConfig.h"
#include "sim/diagnosis/augmentedParameters.h"
#include "sim/diagnosis/diagnosisEngine.h"
#include "sim/diagnosis/effectsCatalogue.h"
#include "sim/diagnosis/nominalParameterFile.h"
#include "sim/diagnosis/recordedRun.h"
#include "sim/jointConfig.h"

namespace rigbench::cli {

namespace {

struct DiagnoseOptions {
  std::vector<std::string> on;
  std::vector<std::string> heldOut;
  std::string parameterFile;
  std::string catalogue;
  std::string effects;
  std::string database;
  std::string outDir;
  int jobs = 2;
  double windowSeconds = 0.25;
  double fitSeconds = 3.0;
  bool noFigures = false;
};

std::atomic<bool> interrupted{false};

extern "C" void onDiagnoseInterrupt(int /*signal*/) { interrupted = true; }

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

int runDiagnose(const DiagnoseOptions& o) {
  interrupted = false;
  auto* previous = std::signal(SIGINT, onDiagnoseInterrupt);
  struct Restore {
    decltype(previous) handler;
    ~Restore() { std::signal(SIGINT, handler); }
  } restore{previous};
  try {
    // Read and validated once; the runs, the catalogue, the diagnosis and the augmented model
    // all take this value.
    // (app::rigFilePath: --params, else RIGBENCH_PARAMETERS, else resources/rig.toml.)
    const diagnosis::NominalParameterFile nominalFile =
        diagnosis::loadNominalParameterFile(app::rigFilePath(o.parameterFile));
    const std::string& params = nominalFile.path;
    const sim::JointSimulatorConfig& nominal = nominalFile.config;
    const std::string cataloguePath =
        o.catalogue.empty() ? diagnosis::defaultEffectsCataloguePath() : o.catalogue;
    const diagnosis::EffectsCatalogue catalogue =
        diagnosis::loadEffectsCatalogue(cataloguePath, nominal);
    if (o.on.empty()) throw std::invalid_argument("no runs to diagnose (--on RUN|FILE...)");
    std::vector<diagnosis::RecordedRun> on, held;
    for (const auto& spec : o.on) {
      std::cerr << "diagnose: loading " << spec << std::endl;
      on.push_back(diagnosis::loadRecordedRun(spec, o.database, nominal));
    }
    for (const auto& spec : o.heldOut) {
      std::cerr << "diagnose: loading " << spec << " (held out)" << std::endl;
      held.push_back(diagnosis::loadRecordedRun(spec, o.database, nominal));
    }
    diagnosis::DiagnosisOptions options;
    options.effects = splitList(o.effects);
    options.jobs = o.jobs;
    options.windowSeconds = o.windowSeconds;
    options.fitSecondsPerRun = o.fitSeconds;
    options.cancel = &interrupted;
    options.progress = [](const std::string& line) { std::cerr << line << std::endl; };
    const diagnosis::DiagnosisResult result =
        diagnosis::diagnose(on, held, nominal, catalogue, options);
    if (interrupted) throw diagnosis::DiagnosisCancelled();

    const std::filesystem::path dir(o.outDir);
    std::filesystem::create_directories(dir);
    std::cerr << "diagnose: localising the gaps before and after" << std::endl;
    const std::vector<RunLocalisation> localisation = localiseRuns(result, o.windowSeconds);
    DiagnoseContext context;
    context.parameterFile = params;
    context.catalogueFile = cataloguePath;
    context.jobs = o.jobs;
    {
      std::ofstream json(dir / "diagnosis.json");
      if (!json) throw std::runtime_error("cannot write " + (dir / "diagnosis.json").string());
      json << diagnosisJson(result, localisation, context).dump(2) << "\n";
    }
    writeAugmentedModel(nominalFile, result, on, held, "rigbench-cli diagnose",
                        (dir / "augmented.toml").string());
    // The file must load as the simulator's configuration (what reproduce and the emulator do).
    (void)sim::loadJointSimulatorConfig((dir / "augmented.toml").string());
    writeDiagnosisReport(result, localisation, context, dir, o.noFigures);
    std::cout << "diagnose: verdict " << result.verdict.kind;
    for (const auto& e : result.verdict.effects) std::cout << " " << e;
    std::cout << " (confidence " << result.verdict.confidence << "); held-out NRMSE "
              << result.heldOutNrmseBefore << " -> " << result.heldOutNrmseAfter << "; report in "
              << (dir / "report.md").string() << "\n";
    return 0;
  } catch (const diagnosis::DiagnosisCancelled&) {
    std::cerr << "rigbench-cli diagnose: cancelled (SIGINT); nothing written" << std::endl;
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "rigbench-cli diagnose: " << e.what() << std::endl;
    return 2;
  }
}

}  // namespace

void addDiagnoseCommand(CLI::App& app) {
  auto o = std::make_shared<DiagnoseOptions>();
  CLI::App* cmd = app.add_subcommand(
      "diagnose",
      "Sim-to-real gap diagnosis: where the model and recorded runs disagree, which unmodelled "
      "effect explains it, and how far the gap shrinks on held-out runs (docs/diagnosis.md)");
  cmd->add_option("--on", o->on, "Runs to diagnose on: rig-log CSV files or database run ids")
      ->required();
  cmd->add_option("--held-out", o->heldOut,
                  "Held-out runs (files or ids); without them, leave-one-run-out");
  cmd->add_option(
      "--params", o->parameterFile,
      "Nominal rig parameter file (TOML; default RIGBENCH_PARAMETERS, else resources/rig.toml)");
  cmd->add_option("--catalogue", o->catalogue,
                  "Effects catalogue (default resources/effects-catalogue.toml)");
  cmd->add_option("--effects", o->effects, "Only these catalogue effects, comma-separated");
  cmd->add_option("--jobs", o->jobs, "Candidates fitted in parallel")->check(CLI::Range(1, 64));
  cmd->add_option("--db", o->database, "Run database for run ids");
  cmd->add_option("--window", o->windowSeconds, "Re-initialised replay window [s] (0.1-0.5)")
      ->check(CLI::Range(0.05, 5.0));
  cmd->add_option("--fit-seconds", o->fitSeconds,
                  "Fit each diagnosis run on its first seconds (0: whole runs)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--out", o->outDir, "Output folder (created)")->required();
  cmd->add_flag("--no-figures", o->noFigures, "Skip the PNG figures");
  cmd->callback([o]() { throw CLI::RuntimeError(runDiagnose(*o)); });
}

}  // namespace rigbench::cli
