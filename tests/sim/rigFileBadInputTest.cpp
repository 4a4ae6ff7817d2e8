// Issue 12: parameter files found by fuzzing that were accepted, truncated or misreported. Each
// file of tests/data/params/bad/ is the shipped rig.toml with one fault (or a foreign TOML file);
// it must be refused with a message naming the file, the key, the value and the rule.

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/jointConfig.h"

namespace rigbench::sim {
namespace {

using ::testing::HasSubstr;

const std::string kBad = RIGBENCH_TEST_DATA_DIR "/params/bad/";

std::string refusal(const std::string& path) {
  try {
    loadJointSimulatorConfig(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(RigFileBadInput, EveryFileOfTheBadCorpusIsRefusedNamingFileKeyValueAndRule) {
  struct Case {
    const char* file;
    const char* key;   // the key named, with its value
    const char* rule;  // the rule broken
  };
  const Case cases[] = {
      {"forceLoopInteger.toml", "key 'joint_model.forceLoop' = 3 (integer)", "must be a string"},
      {"substepsFraction.toml", "key 'actuator.substeps' = 2.5 (floating-point)",
       "must be an integer"},
      {"jointSubstepsFloat.toml", "key 'joint_model.jointSubsteps' = 1.0 (floating-point)",
       "must be an integer"},
      {"actuatorSeedNegative.toml", "key 'actuator.sensors.seed' = -1 (integer)",
       "must lie in [0, 9223372036854775807]"},
      {"sensorsSeedNegative.toml", "key 'sensors.seed' = -1", "must be >= 0"},
      {"sensorsSeedBeyondInt.toml", "key 'sensors.seed' = 99999999999 (integer)",
       "is out of range"},
      {"flagInteger.toml", "key 'effects.backlash.enabled' = 3 (integer)", "must be true or false"},
      {"schemaMissing.toml", "key 'schema' is missing", "schema = \"rigbench-rig/1\""},
      {"schemaOtherVersion.toml", "key 'schema' = 'rigbench-rig/2' (string)",
       "must be \"rigbench-rig/1\""},
      {"schemaNumber.toml", "key 'schema' = 1 (integer)", "must be \"rigbench-rig/1\""},
      {"foreignToml.toml", "key 'schema' is missing", "a rig parameter file"},
      {"deeplyNestedArray.toml", "rig file", "line 2"},
      {"integratorUnknown.toml", "key 'actuator.integrator' = 'euler' (string)",
       "must be \"rk4\" or \"exponential\""},
  };
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kBad)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, std::size(cases)) << "every corpus file has its case here";
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = kBad + c.file;
    const std::string message = refusal(path);
    EXPECT_THAT(message, HasSubstr(path));
    EXPECT_THAT(message, HasSubstr(c.key));
    EXPECT_THAT(message, HasSubstr(c.rule));
  }
}

TEST(RigFileBadInput, ADirectoryIsReportedAsADirectory) {
  EXPECT_EQ(refusal(kBad), kBad + ": is a directory, not a parameter file");
}

TEST(RigFileBadInput, ADeviceIsReportedAsNotARegularFile) {
  // /dev/zero would never end; /dev/null used to read as an empty file ("key 'geometry.k1' is
  // missing").
  for (const char* device : {"/dev/null", "/dev/zero"}) {
    EXPECT_EQ(refusal(device), std::string(device) +
                                   ": is not a regular file (a device, pipe or socket), not a "
                                   "parameter file");
  }
}

TEST(RigFileBadInput, TheShippedFileStillLoads) {
  EXPECT_NO_THROW(loadJointSimulatorConfig(defaultRigFile()));
}

}  // namespace
}  // namespace rigbench::sim
