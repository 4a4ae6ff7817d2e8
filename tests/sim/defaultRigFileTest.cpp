// sim::defaultRigFile() follows the one default-path rule (core's defaultParameterFilePath()):
// before, it ignored RIGBENCH_PARAMETERS, so the trajectory designer checked one file while the
// simulator ran another.
#include <cstdlib>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "core/params/parameterFile.h"
#include "sim/actuatorConfig.h"

namespace rigbench::sim {
namespace {

/// Sets an environment variable for one scope and puts the old value back.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnvironment() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(DefaultRigFile, IsTheFileRigbenchParametersNames) {
  const ScopedEnvironment file("RIGBENCH_PARAMETERS", "/somewhere/else/rig-b.toml");
  EXPECT_EQ(defaultRigFile(), "/somewhere/else/rig-b.toml");
  EXPECT_EQ(defaultRigFile(), defaultParameterFilePath());
}

TEST(DefaultRigFile, WithoutTheVariablesIsTheBuildsResourcesRigToml) {
  const ScopedEnvironment file("RIGBENCH_PARAMETERS", nullptr);
  const ScopedEnvironment dir("RIGBENCH_RESOURCE_DIR", nullptr);
  EXPECT_EQ(defaultRigFile(), std::string(RIGBENCH_RESOURCE_DIR) + "/rig.toml");
}

}  // namespace
}  // namespace rigbench::sim
