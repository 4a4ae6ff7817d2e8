#include "app/cli/reproduceCommand.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli/reproduceFigures.h"
#include "app/cli/reproduceFit.h"
#include "app/cli/textFormat.h"
#include "app/session/rigBackends.h"
#include "sim/actuatorConfig.h"
#include "sim/actuatorExperiments.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/targetTable.h"
#include "widgets/figureRenderer.h"

namespace rigbench::cli {

namespace {

struct ReproduceOptions {
  std::string outDir;
  std::string parameterFile;
  std::string baselineFile;
  bool noBaseline = false;
  bool noFigures = false;
  std::vector<std::string> fitTargets;
  std::vector<std::string> fitParameters;
  int fitBudget = 24;
  bool fitTrim = false;
};

// What a target fit did, for the report.
struct FitSummary {
  std::vector<std::string> targets;
  std::vector<FitParameter> parameters;
  TargetFitResult result;
  std::string baseFile;
};

std::vector<std::string> splitList(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const auto& item : items) {
    std::size_t start = 0;
    while (start <= item.size()) {
      const auto comma = item.find(',', start);
      const std::string part =
          item.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!part.empty()) out.push_back(part);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return out;
}

// The target's checks as the table states them (resources/targets.toml), e.g. "value in [3, 8],
// contactLosses <= 0".
std::string bandText(const sim::TargetResult& r) {
  std::string text;
  for (const sim::TargetCheck& c : sim::TargetTable::standard().at(r.id).checks) {
    text += (text.empty() ? "" : (sim::TargetTable::standard().at(r.id).anyOf ? " or " : ", ")) +
            c.describe();
  }
  return text;
}

// What the thesis reports for the target (targets.md, "thesis" column, as in the table).
const std::string& thesisValue(const sim::TargetResult& r) {
  return sim::TargetTable::standard().at(r.id).thesis;
}

std::string resultText(const sim::TargetResult& r) {
  return formatNumber(r.value, 5) + (r.pass ? " (pass)" : " (**miss**)");
}

void writeReport(const std::vector<sim::TargetResult>& results,
                 const std::vector<sim::TargetResult>& baseline, const std::string& params,
                 const std::string& baselineFile, const FitSummary* fit,
                 const std::vector<ReportFigure>& figures, const std::filesystem::path& dir,
                 double seconds) {
  std::ofstream md(dir / "report.md");
  if (!md) throw std::runtime_error("cannot write " + (dir / "report.md").string());
  std::size_t passed = 0;
  for (const auto& r : results) passed += r.pass ? 1 : 0;
  md << "# RigBench reproduction report\n\n"
     << "Every experiment behind `targets.md` run in simulation with the parameters of `" << params
     << "` (model: `docs/model.md`). " << passed << " of " << results.size()
     << " targets in their band; computed in " << formatNumber(seconds, 3) << " s.\n\n";
  if (fit != nullptr) {
    md << "## Target fit\n\nFitted to " << fit->targets.size() << " targets (";
    for (std::size_t i = 0; i < fit->targets.size(); ++i) md << (i ? ", " : "") << fit->targets[i];
    md << ") from `" << fit->baseFile << "` with the diagnosis's bounded simplex, "
       << fit->result.evaluations << " runs, cost " << formatNumber(fit->result.cost, 4)
       << " (sum of squared band distances); every other target is held out.\n\n"
       << "| parameter | range | fitted |\n|---|---|---|\n";
    for (std::size_t i = 0; i < fit->parameters.size(); ++i) {
      md << "| " << fit->parameters[i].key << " | [" << formatNumber(fit->parameters[i].low, 5)
         << ", " << formatNumber(fit->parameters[i].high, 5) << "] | "
         << formatNumber(fit->result.values[i], 6) << " |\n";
    }
    md << "\n";
  }
  if (!baseline.empty()) {
    std::size_t basePassed = 0;
    for (const auto& r : baseline) basePassed += r.pass ? 1 : 0;
    md << "Side by side with `" << baselineFile << "` (" << basePassed << " of " << baseline.size()
       << " in band)" << (fit != nullptr ? "; fit targets marked (fit)" : "") << ":\n\n"
       << "| ID | what | thesis | nominal | as built | band |\n|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const auto& r = results[i];
      bool fitted = false;
      if (fit != nullptr) {
        fitted = std::find(fit->targets.begin(), fit->targets.end(), r.id) != fit->targets.end();
      }
      md << "| " << r.id << (fitted ? " (fit)" : "") << " | " << r.what << " | " << thesisValue(r)
         << " | " << (i < baseline.size() ? resultText(baseline[i]) : std::string("-")) << " | "
         << resultText(r) << " | " << bandText(r) << " |\n";
    }
  } else {
    md << "| ID | what | thesis | model | band | result |\n|---|---|---|---|---|---|\n";
    for (const auto& r : results) {
      md << "| " << r.id << " | " << r.what << " | " << thesisValue(r) << " | "
         << formatNumber(r.value, 5) << " | " << bandText(r) << " | "
         << (r.pass ? "pass" : "**miss**") << " |\n";
    }
  }
  md << "\n## Notes\n\nHow each value was measured, and for every miss why no consistent "
        "parameter choice reaches the band (see `docs/model.md` for the evidence).\n\n";
  for (const auto& r : results) {
    if (r.note.empty()) continue;
    md << "- **" << r.id << (r.pass ? "" : " (miss)") << "**: " << r.note << "\n";
  }
  if (!figures.empty()) {
    md << "\n## Figures\n\n";
    for (const auto& f : figures) {
      md << "### " << f.targets << "\n\n![" << f.figure.title << "](" << f.stem << ".png)\n\n"
         << "Data: [`" << f.stem << ".csv`](" << f.stem << ".csv)\n\n";
    }
  }
}

void writeJson(const std::vector<sim::TargetResult>& results,
               const std::vector<sim::TargetResult>& baseline, const std::filesystem::path& dir) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    nlohmann::json nominal;
    if (i < baseline.size()) {
      const double v = baseline[i].value;
      nominal = {{"value", std::isfinite(v) ? nlohmann::json(v) : nlohmann::json()},
                 {"pass", baseline[i].pass}};
    }
    out.push_back({{"id", r.id},
                   {"nominal", nominal},
                   {"what", r.what},
                   {"thesis", thesisValue(r)},
                   {"value", std::isfinite(r.value) ? nlohmann::json(r.value) : nlohmann::json()},
                   {"low", std::isfinite(r.low) ? nlohmann::json(r.low) : nlohmann::json()},
                   {"high", std::isfinite(r.high) ? nlohmann::json(r.high) : nlohmann::json()},
                   {"band", bandText(r)},
                   {"pass", r.pass},
                   {"note", r.note}});
  }
  std::ofstream file(dir / "results.json");
  if (!file) throw std::runtime_error("cannot write " + (dir / "results.json").string());
  file << out.dump(2) << "\n";
}

int runReproduce(const ReproduceOptions& o) {
  try {
    const auto start = std::chrono::steady_clock::now();
    const std::filesystem::path dir(o.outDir);
    std::filesystem::create_directories(dir);
    std::string params = app::rigFilePath(o.parameterFile);
    std::unique_ptr<FitSummary> fit;
    const std::vector<std::string> fitTargets = splitList(o.fitTargets);
    if (!fitTargets.empty() || !o.fitParameters.empty()) {
      fit = std::make_unique<FitSummary>();
      fit->targets = fitTargets;
      fit->baseFile = params;
      for (const auto& text : o.fitParameters) fit->parameters.push_back(parseFitParameter(text));
      const std::string fitted = (dir / "fitted.toml").string();
      std::cerr << "reproduce: fitting " << fit->parameters.size() << " parameters to "
                << fitTargets.size() << " targets ..." << std::endl;
      fit->result =
          fitToTargets(params, fit->parameters, fitTargets, o.fitBudget, fitted, o.fitTrim);
      params = fitted;
    }
    // The rig file (or the fitted one) read once: the actuator and the joint targets run its one
    // validated value.
    const std::shared_ptr<const app::RigModel> rigModel = app::loadRigModel(params);
    const sim::ActuatorConfig& actuator = rigModel->simulator->actuator;

    std::cerr << "reproduce: actuator targets A1-A18 ..." << std::endl;
    std::vector<sim::TargetResult> results = sim::runActuatorTargets(actuator);
    std::cerr << "reproduce: joint targets J1-J11 (standard trajectory: "
                 "core/trajectory/standardTrajectory.h) ..."
              << std::endl;
    const std::vector<sim::JointExperiment> joint = sim::runJointTargets(*rigModel->simulator);
    for (const auto& j : joint) results.push_back(j.target);

    // The side-by-side baseline: the published model (or --baseline), unless that is what ran.
    std::string baselineFile = o.baselineFile;
    if (baselineFile.empty()) baselineFile = fit ? fit->baseFile : app::rigFilePath("");
    std::vector<sim::TargetResult> baseline;
    if (!o.noBaseline && std::filesystem::weakly_canonical(baselineFile) !=
                             std::filesystem::weakly_canonical(params)) {
      std::cerr << "reproduce: baseline " << baselineFile << " ..." << std::endl;
      const std::shared_ptr<const app::RigModel> baseModel = app::loadRigModel(baselineFile);
      baseline = sim::runActuatorTargets(baseModel->simulator->actuator);
      for (const auto& j : sim::runJointTargets(*baseModel->simulator)) {
        baseline.push_back(j.target);
      }
    }

    std::vector<ReportFigure> figures;
    if (!o.noFigures) {
      double onset = actuator.controller.kf;
      for (const auto& r : results) {
        if (r.id == "A7" && std::isfinite(r.value)) onset = r.value;
      }
      std::cerr << "reproduce: figures ..." << std::endl;
      widgets::ensureGuiApplication();
      figures = actuatorFigures(actuator, onset);
      for (const auto& j : joint) figures.push_back(jointFigure(j));
      for (const auto& f : figures) {
        widgets::renderFigure(f.figure, (dir / (f.stem + ".png")).string(), 900, f.heightPx);
        writeFigureCsv(f.figure, (dir / (f.stem + ".csv")).string());
      }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    writeReport(results, baseline, params, baselineFile, fit.get(), figures, dir, seconds);
    writeJson(results, baseline, dir);
    std::size_t passed = 0;
    for (const auto& r : results) passed += r.pass ? 1 : 0;
    std::cout << "reproduce: " << passed << " of " << results.size() << " targets in band";
    if (!baseline.empty()) {
      std::size_t basePassed = 0;
      for (const auto& r : baseline) basePassed += r.pass ? 1 : 0;
      std::cout << " (baseline " << basePassed << ")";
    }
    std::cout << "; report in " << (dir / "report.md").string() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rigbench-cli reproduce: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void addReproduceCommand(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Run the thesis's experiments in simulation and write a report against targets.md");
  cmd->add_option("--out", o->outDir, "Output folder (created)")->required();
  cmd->add_option(
      "--params", o->parameterFile,
      "Rig parameter file (TOML; default RIGBENCH_PARAMETERS, else resources/rig.toml)");
  cmd->add_flag("--no-figures", o->noFigures, "Skip the PNG/CSV figures");
  cmd->add_option("--baseline", o->baselineFile,
                  "Parameter file shown side by side (default resources/rig.toml, or the fit's "
                  "starting file)");
  cmd->add_flag("--no-baseline", o->noBaseline, "No side-by-side baseline run");
  cmd->add_option("--fit-targets", o->fitTargets,
                  "Target fit: fit the --fit parameters to these targets (e.g. A3,A7,A8,J1) "
                  "before the report; the others are held out");
  cmd->add_option("--fit", o->fitParameters,
                  "A fitted number of the parameter file, key=low:high (repeatable), e.g. "
                  "actuator.asBuilt.driverBandwidthHz=50:400");
  cmd->add_option("--fit-budget", o->fitBudget, "Largest number of fit runs")
      ->check(CLI::Range(2, 1000));
  cmd->add_flag("--fit-trim", o->fitTrim,
                "Target fit: give every evaluated file the rest trim of its own parameters "
                "(actuator.controller.currentOffset with F~ = 0 at rest)");
  cmd->callback([o]() { throw CLI::RuntimeError(runReproduce(*o)); });
}

}  // namespace rigbench::cli
