#include <cstdlib>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/params/parameterFile.h"

namespace rigbench {
namespace {

using ::testing::HasSubstr;

const std::string kShipped = std::string(RIGBENCH_RESOURCE_DIR) + "/rig.toml";

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

const char* const kGeometry =
    "[geometry]\n"
    "k1 = 0.2230\n"
    "k2 = 0.2229\n"
    "r = 0.06374\n"
    "rho10 = 0.2209\n"
    "rho20 = 0.2204\n"
    "psi = 0.633\n";

TEST(ParameterFile, ShippedRigFileGivesTheTable31Geometry) {
  const JointGeometry g = loadGeometry(kShipped);
  EXPECT_DOUBLE_EQ(g.k1, 0.2230);
  EXPECT_DOUBLE_EQ(g.k2, 0.2229);
  EXPECT_DOUBLE_EQ(g.r, 0.06374);
  EXPECT_DOUBLE_EQ(g.rho10, 0.2209);
  EXPECT_DOUBLE_EQ(g.rho20, 0.2204);
  EXPECT_DOUBLE_EQ(g.psi, 0.633);
}

TEST(ParameterFile, ShippedRigFileGivesTheChapter2ActuatorLimits) {
  const ActuatorLimits limits = loadActuatorLimits(ParameterFile::load(kShipped));
  EXPECT_DOUBLE_EQ(limits.maxPushForce, 900.0);
  EXPECT_DOUBLE_EQ(limits.maxPullForce, -700.0);
  // 73 mm stroke centred on the LVDT zero.
  EXPECT_NEAR(limits.maxLength(0) - limits.minLength(0), 0.073, 1e-15);
  EXPECT_NEAR(0.5 * (limits.maxLength(1) + limits.minLength(1)), 0.2204, 1e-15);
  EXPECT_GT(limits.maxVelocity, 0.0);
}

TEST(ParameterFile, ReadsNumbersTextArraysAndDefaults) {
  const ParameterFile file = ParameterFile::parse(
      "name = \"rig\"\n"
      "[a]\n"
      "x = 3\n"
      "y = -2.5\n"
      "list = [1, 2.5, -3]\n"
      "[a.b]\n"
      "z = 1e-3\n",
      "inline.toml");
  EXPECT_EQ(file.number("a.x"), 3.0);
  EXPECT_EQ(file.number("a.y"), -2.5);
  EXPECT_EQ(file.number("a.b.z"), 1e-3);
  EXPECT_EQ(file.numbers("a.list"), (std::vector<double>{1.0, 2.5, -3.0}));
  EXPECT_EQ(file.text("name"), "rig");
  EXPECT_TRUE(file.has("a.b.z"));
  EXPECT_FALSE(file.has("a.missing"));
  EXPECT_EQ(file.number("a.missing", 7.0), 7.0);
  EXPECT_EQ(file.number("a.x", 7.0), 3.0);
  EXPECT_EQ(file.text("nothing", "fallback"), "fallback");
  EXPECT_EQ(file.path(), "inline.toml");
}

TEST(ParameterFile, MalformedFileNamesFileLineAndColumn) {
  const std::string path = writeFile("malformed.toml",
                                     "[geometry]\n"
                                     "k1 = 0.2230\n"
                                     "k2 = = 0.2229\n");
  const std::string message = messageOf([&] { ParameterFile::load(path); });
  EXPECT_THAT(message, HasSubstr(path + ":3:"));
}

TEST(ParameterFile, MissingKeyNamesFileAndKey) {
  const std::string path = writeFile("missing.toml",
                                     "[geometry]\n"
                                     "k1 = 0.2230\n"
                                     "k2 = 0.2229\n");
  EXPECT_EQ(messageOf([&] { loadGeometry(path); }), path + ": key 'geometry.r' is missing");
}

TEST(ParameterFile, IllTypedKeyNamesFileLineKeyAndType) {
  const std::string path = writeFile("typed.toml",
                                     "[geometry]\n"
                                     "k1 = 0.2230\n"
                                     "k2 = \"wide\"\n");
  EXPECT_EQ(messageOf([&] { loadGeometry(path); }),
            path + ":3: key 'geometry.k2' must be a number, found string");
  const ParameterFile file = ParameterFile::load(path);
  EXPECT_THAT(messageOf([&] { file.text("geometry.k1"); }),
              HasSubstr(":2: key 'geometry.k1' must be a string, found floating-point"));
  EXPECT_THAT(messageOf([&] { file.number("geometry.k2", 1.0); }), HasSubstr("geometry.k2"));
}

TEST(ParameterFile, IllTypedArrayElementIsNamedByIndex) {
  const ParameterFile file = ParameterFile::parse("v = [1.0, \"two\"]\n", "array.toml");
  EXPECT_THAT(messageOf([&] { file.numbers("v"); }),
              HasSubstr("array.toml:1: key 'v[1]' must be a number, found string"));
}

TEST(ParameterFile, InvalidGeometryValuesNameFileAndField) {
  std::string text = kGeometry;
  text.replace(text.find("psi = 0.633"), 11, "psi = 4.0");
  const std::string path = writeFile("badpsi.toml", text);
  const std::string message = messageOf([&] { loadGeometry(path); });
  EXPECT_THAT(message, HasSubstr(path + ": [geometry]: JointGeometry.psi = 4"));
}

TEST(ParameterFile, UnreadableFileNamesThePath) {
  EXPECT_EQ(messageOf([] { ParameterFile::load("/nonexistent/rig.toml"); }),
            "/nonexistent/rig.toml: cannot open the parameter file");
}

TEST(DefaultParameterFilePath, FollowsTheEnvironmentThenTheSourceTree) {
  unsetenv("RIGBENCH_PARAMETERS");
  unsetenv("RIGBENCH_RESOURCE_DIR");
  EXPECT_EQ(defaultParameterFilePath(), kShipped);
  setenv("RIGBENCH_RESOURCE_DIR", "/opt/rig", 1);
  EXPECT_EQ(defaultParameterFilePath(), "/opt/rig/rig.toml");
  setenv("RIGBENCH_PARAMETERS", "/tmp/other.toml", 1);
  EXPECT_EQ(defaultParameterFilePath(), "/tmp/other.toml");
  unsetenv("RIGBENCH_PARAMETERS");
  unsetenv("RIGBENCH_RESOURCE_DIR");
}

}  // namespace
}  // namespace rigbench
