// The diagnosis's nominal model is read once (sim/diagnosis/nominalParameterFile.h): the
// simulator's loader validates it, a bad file is refused with that loader's message, and the
// augmented model is written from the text that was validated, not from the file again.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "sim/actuatorConfig.h"
#include "sim/diagnosis/augmentedParameters.h"
#include "sim/diagnosis/nominalParameterFile.h"

namespace rigbench::diagnosis {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() /
         ("rigbench-nominal-" + std::to_string(::getpid()) + "-" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(NominalParameterFile, ABadFileIsRefusedWithTheSimulatorLoadersMessage) {
  std::string text = slurp(sim::defaultRigFile());
  const std::string from = "\nsubsteps = 2 ";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "\nsubsteps = 2.5 ");
  const fs::path bad = scratch("substeps.toml");
  std::ofstream(bad) << text;
  std::string loader;
  try {
    (void)sim::loadJointSimulatorConfig(bad.string());
  } catch (const std::invalid_argument& e) {
    loader = e.what();
  }
  ASSERT_NE(loader.find("substeps"), std::string::npos) << loader;
  try {
    (void)loadNominalParameterFile(bad.string());
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), loader);
  }
  fs::remove(bad);
  // A directory is refused as one, not as a missing key.
  try {
    (void)loadNominalParameterFile(fs::temp_directory_path().string());
    ADD_FAILURE() << "a directory was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(NominalParameterFile, TheAugmentedModelIsWrittenFromTheValidatedText) {
  const fs::path copy = scratch("rig.toml");
  fs::copy_file(sim::defaultRigFile(), copy, fs::copy_options::overwrite_existing);
  const NominalParameterFile nominal = loadNominalParameterFile(copy.string());
  EXPECT_EQ(nominal.path, copy.string());
  EXPECT_DOUBLE_EQ(nominal.config.inertia, 0.71);  // rig.toml [joint] inertia
  // The file changes (or goes) after it was read: the augmented model still comes from the
  // validated text.
  fs::remove(copy);
  const fs::path out = scratch("augmented.toml");
  writeAugmentedParameterFile(nominal, {"backlash"}, {{"backlash.width", 0.004}},
                              sim::ForceLoop::LeadLag, {"test"}, out.string());
  const sim::JointSimulatorConfig augmented = sim::loadJointSimulatorConfig(out.string());
  EXPECT_TRUE(augmented.effects.backlash.enabled);
  EXPECT_DOUBLE_EQ(augmented.effects.backlash.width, 0.004);
  EXPECT_DOUBLE_EQ(augmented.inertia, 0.71);
  fs::remove(out);
  EXPECT_EQ(loadNominalParameterFile("").path, sim::defaultRigFile());
}

}  // namespace
}  // namespace rigbench::diagnosis
