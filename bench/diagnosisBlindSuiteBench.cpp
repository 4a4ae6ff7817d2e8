// The blind suite of the sim-to-real diagnosis (issue 11): generates a seeded suite of scenarios
// whose truth the diagnosis never sees (sim/blindSuite), runs `rigbench-cli diagnose` on each
// (--on the 6 diagnosis runs, --held-out the 4 others, --params the nominal model, --out a
// directory), scores the verdicts against the hidden truth and prints the figures against the
// targets: top-1 attribution >= 90 % (medium/large), false attribution <= 5 %, unexplained >= 80 %
// (out of catalogue), median held-out NRMSE shrink >= 50 %, and the time per scenario.
//
//   diagnosisBlindSuiteBench [--scenarios 30] [--seed 1] [--cli PATH] [--jobs N] [--work DIR]
//                            [--timeout S] [--diagnose-arg ARG]... [--require-targets]
// The CLI is --cli, else $RIGBENCH_CLI, else the build tree's rigbench-cli. Without a CLI that
// has the diagnose command, it says so and exits with 2 before generating anything.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sim/blindSuite/blindScorer.h"
#include "sim/blindSuite/blindSuiteWriter.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace rigbench::diagnosis;

struct Outcome {
  int status = -1;  ///< exit code; -1 when it could not start, 124 on time-out
  double seconds = 0.0;
};

/// Runs `argv` with stdout and stderr to `log`; kills it after `timeout` s (0: never).
Outcome run(const std::vector<std::string>& argv, const std::string& log, double timeout) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  Outcome o;
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int error = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return o;
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done == pid) break;
    if (timeout > 0.0 && o.seconds > timeout) {
      kill(pid, SIGTERM);
      waitpid(pid, &status, 0);
      o.status = 124;
      return o;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  o.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return o;
}

std::string defaultCli(const char* argv0) {
  if (const char* env = std::getenv("RIGBENCH_CLI"); env != nullptr && *env != '\0') return env;
#ifdef RIGBENCH_CLI_PATH
  (void)argv0;
  return RIGBENCH_CLI_PATH;
#else
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  return ((ec ? fs::path(argv0).parent_path() : self.parent_path()) / ".." / "app" / "rigbench-cli")
      .lexically_normal()
      .string();
#endif
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Blind suite of the sim-to-real diagnosis: generate, diagnose, score."};
  int scenarios = 30;
  std::uint64_t seed = 1;
  std::string cli = defaultCli(argv[0]);
  int jobs = 0;
  std::string work;
  double timeout = 600.0;
  bool requireTargets = false;
  std::vector<std::string> extra;
  app.add_option("-n,--scenarios", scenarios, "scenarios in the suite")->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "suite seed");
  app.add_option("--cli", cli,
                 "the rigbench-cli binary (default $RIGBENCH_CLI, else the build tree's)");
  app.add_option("--jobs", jobs, "passed to diagnose --jobs (0: not passed)");
  app.add_option("--work", work,
                 "directory for the suite and the diagnoses (default a fresh /tmp one)");
  app.add_option("--timeout", timeout, "seconds one diagnosis may take (0: no limit)");
  app.add_option("--diagnose-arg", extra,
                 "an extra argument for every diagnose call (repeatable), e.g. "
                 "--diagnose-arg=--no-figures");
  app.add_flag("--require-targets", requireTargets, "exit 1 when a target is not met");
  CLI11_PARSE(app, argc, argv);

  // The diagnosis must exist before anything is generated.
  if (access(cli.c_str(), X_OK) != 0) {
    std::fprintf(stderr,
                 "diagnosisBlindSuiteBench: rigbench-cli not found at %s (build it, or give --cli "
                 "or RIGBENCH_CLI); nothing was diagnosed\n",
                 cli.c_str());
    return 2;
  }
  const bool ownWork = work.empty();
  if (ownWork) {
    work =
        (fs::temp_directory_path() / ("rigbench-blind-suite-" + std::to_string(getpid()))).string();
  }
  fs::create_directories(work);
  const Outcome help =
      run({cli, "diagnose", "--help"}, (fs::path(work) / "diagnose-help.log").string(), 60.0);
  if (help.status != 0) {
    std::fprintf(stderr,
                 "diagnosisBlindSuiteBench: %s has no 'diagnose' command (`%s diagnose --help` "
                 "exited with %d); nothing was diagnosed\n",
                 cli.c_str(), cli.c_str(), help.status);
    if (ownWork) fs::remove_all(work);
    return 2;
  }

  std::printf("blind suite: %d scenarios, seed %llu, in %s\n", scenarios,
              static_cast<unsigned long long>(seed), work.c_str());
  BlindSuiteOptions options;
  options.scenarios = scenarios;
  options.seed = seed;
  const auto generateStart = std::chrono::steady_clock::now();
  std::vector<BlindScenarioFiles> suite;
  try {
    suite = writeBlindSuite(options, work, [](const BlindScenarioFiles& f, int i, int count) {
      std::fprintf(stderr, "generated %s (%d/%d)\n", f.id.c_str(), i + 1, count);
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "diagnosisBlindSuiteBench: generating the suite failed: %s\n", e.what());
    return 1;
  }
  const double generateSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - generateStart).count();
  std::printf("generated in %.1f s\n", generateSeconds);

  std::vector<BlindScenarioScore> scores;
  for (std::size_t i = 0; i < suite.size(); ++i) {
    const BlindScenarioFiles& f = suite[i];
    const fs::path out = fs::path(work) / "diagnosis" / f.id;
    fs::create_directories(out);
    std::vector<std::string> argvDiagnose{cli, "diagnose", "--on"};
    argvDiagnose.insert(argvDiagnose.end(), f.diagnosis.begin(), f.diagnosis.end());
    argvDiagnose.push_back("--held-out");
    argvDiagnose.insert(argvDiagnose.end(), f.heldOut.begin(), f.heldOut.end());
    argvDiagnose.insert(argvDiagnose.end(), {"--params", (fs::path(work) / "rig.toml").string(),
                                             "--out", out.string()});
    if (jobs > 0) argvDiagnose.insert(argvDiagnose.end(), {"--jobs", std::to_string(jobs)});
    argvDiagnose.insert(argvDiagnose.end(), extra.begin(), extra.end());
    const Outcome o = run(argvDiagnose, (out / "stderr.log").string(), timeout);
    BlindScenarioScore s =
        scoreBlindScenarioFiles(f.truth, (out / "diagnosis.json").string(), o.seconds);
    if (o.status != 0) {
      s.problem = "diagnose exited with " + std::to_string(o.status) + " (see " +
                  (out / "stderr.log").string() + ")" + (s.problem.empty() ? "" : "; " + s.problem);
    }
    std::fprintf(stderr, "diagnosed %s (%zu/%zu) in %.1f s: %s\n", f.id.c_str(), i + 1,
                 suite.size(), o.seconds, s.diagnosed ? s.verdictKind.c_str() : "no diagnosis");
    scores.push_back(std::move(s));
  }

  const BlindSuiteScore total = aggregateBlindScores(std::move(scores));
  std::printf("\n%s", formatBlindSuiteScore(total).c_str());
  const std::string scoreFile = (fs::path(work) / "scores.json").string();
  std::ofstream(scoreFile) << toJson(total).dump(2) << '\n';
  std::printf("scores: %s\n", scoreFile.c_str());
  return requireTargets && !total.allMet() ? 1 : 0;
}
