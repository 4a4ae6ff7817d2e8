// Issue 12: experiment files found by fuzzing that were accepted and then misbehaved (a run of
// 1e308 s "completed" after one tick; 2^31-1 jitter bins asked for gigabytes). Each file of
// tests/data/experiment/bad/ is refused by the reader or by Experiment::isValid(), naming the
// JSON path or field and the rule.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hw/experiment.h"

namespace rigbench::hw {
namespace {

using ::testing::HasSubstr;

const std::string kBad = RIGBENCH_TEST_DATA_DIR "/experiment/bad/";

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Why the file is refused (reader or isValid), or "(accepted)".
std::string refusal(const std::string& text) {
  try {
    const Experiment e = experimentFromJson(text);
    std::string error;
    if (!e.isValid(&error)) return error;
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ExperimentBadInput, EveryFileOfTheBadCorpusIsRefusedNamingWhereAndTheRule) {
  struct Case {
    const char* file;
    const char* where;
    const char* rule;
  };
  const Case cases[] = {
      {"durationHuge.json", "duration = 1e+308", "must lie in (0, 86400] s"},
      {"durationTenToTheSixteen.json", "duration = 1e+16", "must lie in (0, 86400] s"},
      {"durationInfinite.json", "duration = inf", "must lie in (0, 86400] s"},
      {"durationNan.json", "experiment.duration", "\"nan\" is not a number"},
      {"gainNan.json", "experiment.law.controller.pd.kp", "\"nan\" is not a number"},
      {"limitNan.json", "experiment.limits.maxForce", "\"nan\" is not a number"},
      {"jitterBinsHuge.json", "jitterBins = 2.14748e+09", "must lie in [1, 1000000]"},
      {"overrunLogCapacityHuge.json", "overrunLogCapacity = 2.14748e+09",
       "must lie in [1, 100000]"},
      {"overrunLogCapacityBeyondInt64.json", "experiment.loop.overrunLogCapacity",
       "integer 18446744073709551615 out of range"},
      {"viaPointsTooMany.json", "1001 times and 1001 positions", "at most 1000 via points"},
      {"deeplyNested.json", "experiment: JSON nested deeper than 16 levels", "at byte 60"},
      // Found by fuzzing this branch: nlohmann's out_of_range escaped as a non-input error.
      {"numberOverflow.json", "experiment: malformed JSON", "number overflow parsing '1e3080'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string message = refusal(readText(kBad + c.file));
    EXPECT_THAT(message, HasSubstr(c.where));
    EXPECT_THAT(message, HasSubstr(c.rule));
  }
}

TEST(ExperimentBadInput, AFileLargerThanOneMebibyteIsRefusedBeforeParsing) {
  const std::string text = "{\"schema\": \"rigbench-experiment/1\", \"name\": \"" +
                           std::string(kMaxExperimentJsonBytes, 'x') + "\"}";
  EXPECT_THAT(refusal(text), HasSubstr("bytes, larger than the 1048576 bytes"));
}

TEST(ExperimentBadInput, TheLongestRunAndTheLargestBuffersAreStillAccepted) {
  Experiment e;
  e.loop.duration = kMaxRunDuration;
  e.loop.jitterBins = kMaxJitterBins;
  e.loop.overrunLogCapacity = kMaxOverrunLogCapacity;
  std::string error;
  EXPECT_TRUE(e.isValid(&error)) << error;
  EXPECT_EQ(refusal(toJson(e)), "(accepted)");
}

TEST(ExperimentBadInput, TheFilesBackendIsKeptByTheReader) {
  EXPECT_EQ(experimentFromJson(readText(kBad + "backendUnknown.json")).backend, "nonesuch");
}

}  // namespace
}  // namespace rigbench::hw
