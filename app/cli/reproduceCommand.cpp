#include "app/cli/reproduceCommand.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "app/cli/reproduceFigures.h"
#include "app/cli/textFormat.h"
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
  bool noFigures = false;
};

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

void writeReport(const std::vector<sim::TargetResult>& results,
                 const std::vector<ReportFigure>& figures, const std::filesystem::path& dir,
                 double seconds) {
  std::ofstream md(dir / "report.md");
  if (!md) throw std::runtime_error("cannot write " + (dir / "report.md").string());
  std::size_t passed = 0;
  for (const auto& r : results) passed += r.pass ? 1 : 0;
  md << "# RigBench reproduction report\n\n"
     << "Every experiment behind `targets.md` run in simulation with the parameters of "
        "`resources/rig.toml` (model: `docs/model.md`). "
     << passed << " of " << results.size() << " targets in their band; computed in "
     << formatNumber(seconds, 3) << " s.\n\n"
     << "| ID | what | thesis | model | band | result |\n|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    md << "| " << r.id << " | " << r.what << " | " << thesisValue(r) << " | "
       << formatNumber(r.value, 5) << " | " << bandText(r) << " | "
       << (r.pass ? "pass" : "**miss**") << " |\n";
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

void writeJson(const std::vector<sim::TargetResult>& results, const std::filesystem::path& dir) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : results) {
    out.push_back({{"id", r.id},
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
    const std::string params = o.parameterFile.empty() ? sim::defaultRigFile() : o.parameterFile;
    const sim::ActuatorConfig actuator = sim::loadActuatorConfig(params);

    std::cerr << "reproduce: actuator targets A1-A18 ..." << std::endl;
    std::vector<sim::TargetResult> results = sim::runActuatorTargets(actuator);
    std::cerr << "reproduce: joint targets J1-J11 (standard trajectory: "
                 "core/trajectory/standardTrajectory.h) ..."
              << std::endl;
    const std::vector<sim::JointExperiment> joint =
        sim::runJointTargets(sim::loadJointSimulatorConfig(params));
    for (const auto& j : joint) results.push_back(j.target);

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
    writeReport(results, figures, dir, seconds);
    writeJson(results, dir);
    std::size_t passed = 0;
    for (const auto& r : results) passed += r.pass ? 1 : 0;
    std::cout << "reproduce: " << passed << " of " << results.size()
              << " targets in band; report in " << (dir / "report.md").string() << "\n";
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
  cmd->add_option("--params", o->parameterFile, "Rig parameter file (TOML)");
  cmd->add_flag("--no-figures", o->noFigures, "Skip the PNG/CSV figures");
  cmd->callback([o]() { throw CLI::RuntimeError(runReproduce(*o)); });
}

}  // namespace rigbench::cli
