// rigbench-cli: the headless face of the workbench.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/cli/calibrationCommands.h"
#include "app/cli/databaseCommands.h"
#include "app/cli/designCommand.h"
#include "app/cli/diagnoseCommand.h"
#include "app/cli/identifyCommand.h"
#include "app/cli/reproduceCommand.h"
#include "app/cli/runCommand.h"

int main(int argc, char** argv) {
  // Each command maps its own errors to exit codes; what escapes them (building the options, an
  // unexpected failure) is a message and exit code 1, never std::terminate.
  try {
    CLI::App app{"RigBench: workbench for the hydraulic redundant parallel joint (headless)"};
    app.require_subcommand(1);
    rigbench::cli::addCalibrationCommands(app);
    rigbench::cli::addDesignCommand(app);
    rigbench::cli::addDatabaseCommands(app);
    rigbench::cli::addDiagnoseCommand(app);
    rigbench::cli::addIdentifyCommand(app);
    rigbench::cli::addReproduceCommand(app);
    rigbench::cli::addRunCommand(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::Error& e) {
      return app.exit(e);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rigbench-cli: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "rigbench-cli: unknown error\n";
    return 1;
  }
}
