// rigbench-blind-generate: writes a blind suite of seeded scenarios (runs as rig-log CSV files, the
// hidden truth apart) into a directory; blindSuiteWriter.h describes the layout.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sim/blindSuite/blindSuiteWriter.h"

int main(int argc, char** argv) {
  // Everything inside: an exception from building the options (or from CLI11's own exit) is a
  // message and exit code 1, never std::terminate.
  try {
    using namespace rigbench::diagnosis;
    CLI::App app{
        "Writes a blind suite for the sim-to-real diagnosis: per scenario 6 diagnosis and 4 "
        "held-out rig-log CSV runs, and the hidden truth in a separate truth.json."};
    BlindSuiteOptions options;
    std::string out;
    std::vector<std::string> only;
    std::string nominalOff = "drawn";
    bool noDetectability = false;
    app.add_option("--out", out, "directory to write the suite into")->required();
    app.add_option("-n,--scenarios", options.scenarios, "number of scenarios")
        ->check(CLI::Range(1, 10000));
    app.add_option("--seed", options.seed, "suite seed");
    app.add_option("--params", options.rigFile,
                   "nominal parameter file (default resources/rig.toml)");
    app.add_option("--catalogue", options.catalogueFile,
                   "effects catalogue with the bounds (default resources/effects-catalogue.toml "
                   "when it exists, else the blind suite's own table)");
    app.add_option("--only", only,
                   "these scenarios instead of a drawn suite: none, <effect>[:small|medium|large]"
                   "[@sim|@alt], e.g. --only none transport_delay:large backlash:large");
    app.add_option("--nominal-off", nominalOff,
                   "slightly-off nominal parameters: drawn, never, always")
        ->check(CLI::IsMember({"drawn", "never", "always"}));
    app.add_flag(
        "--no-detectability", noDetectability,
        "skip the noise-only and effect-free simulations behind truth.json's detectability");
    CLI11_PARSE(app, argc, argv);
    options.detectability = !noDetectability;
    for (const std::string& text : only) {
      BlindScenarioRequest q = parseBlindScenarioRequest(text);
      options.only.push_back(q);
    }
    const int off = nominalOff == "drawn" ? -1 : (nominalOff == "always" ? 1 : 0);
    if (options.only.empty()) {
      options.only = planBlindSuite(options.scenarios, options.seed);
    }
    for (BlindScenarioRequest& q : options.only) q.nominalOff = off;
    writeBlindSuite(options, out, [](const BlindScenarioFiles& f, int i, int count) {
      std::fprintf(stderr, "[%d/%d] %s written\n", i + 1, count, f.id.c_str());
    });
    std::printf("%s/suite.json\n", out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rigbench-blind-generate: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "rigbench-blind-generate: unknown error\n");
    return 1;
  }
}
