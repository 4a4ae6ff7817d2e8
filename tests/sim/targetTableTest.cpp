// The target table (resources/targets.toml, sim/targetTable.h): the checked-in rows against
// targets.md, pass derived from the bands alone, and malformed tables refused with file, line
// and key.
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/actuatorExperiments.h"
#include "sim/targetTable.h"

namespace rigbench::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(TargetTable, TheCheckedInTableHoldsEveryRigTargetOfTargetsMdInOrder) {
  const std::vector<TargetSpec>& all = TargetTable::standard().targets();
  ASSERT_EQ(all.size(), 29u);
  for (std::size_t i = 0; i < 18; ++i) EXPECT_EQ(all[i].id, "A" + std::to_string(i + 1));
  for (std::size_t i = 0; i < 11; ++i) EXPECT_EQ(all[18 + i].id, "J" + std::to_string(i + 1));
  for (const TargetSpec& t : all) {
    EXPECT_FALSE(t.what.empty()) << t.id;
    EXPECT_FALSE(t.thesis.empty()) << t.id;
    EXPECT_NE(t.valueCheck(), nullptr) << t.id << " has no band on its value";
  }
}

TEST(TargetTable, ValueBandsAreThoseOfTargetsMd) {
  // targets.md, "Rig: one actuator" and "Rig: the joint", band column.
  const struct {
    const char* id;
    double low, high;
  } bands[] = {{"A1", 810.0, 990.0},   {"A2", -800.0, -600.0}, {"A3", 15.0, 25.0},
               {"A4", 80.0, 130.0},    {"A5", 150.0, 240.0},   {"A7", 3.0, 4.4},
               {"A8", 75.0, 115.0},    {"A10", 2.0, 8.0},      {"A11", 0.006, 0.015},
               {"A12", 10.0, 22.0},    {"A13", 0.05, 0.15},    {"A15", 5.0, 25.0},
               {"A17", 900.0, 1300.0}, {"J2", 0.75, 1.25},     {"J4", 0.7, 1.3},
               {"J9", 3.0, 8.0},       {"J10", 9.0, 11.0},     {"J11", 0.0, 2.0}};
  for (const auto& b : bands) {
    const TargetCheck* c = TargetTable::standard().at(b.id).valueCheck();
    ASSERT_NE(c, nullptr) << b.id;
    EXPECT_EQ(c->low, b.low) << b.id;
    EXPECT_EQ(c->high, b.high) << b.id;
    EXPECT_FALSE(c->lowOpen || c->highOpen) << b.id;
  }
  // Open-ended and strict ones: J7 ">= 2", J5 "< 1", J3 "never changes sign" (> 0).
  EXPECT_EQ(TargetTable::standard().at("J7").valueCheck()->high, kInf);
  EXPECT_TRUE(TargetTable::standard().at("J5").valueCheck()->highOpen);
  EXPECT_TRUE(TargetTable::standard().at("J3").valueCheck()->lowOpen);
}

TargetResult measured(const char* id, double value, std::vector<TargetMeasure> measures = {}) {
  TargetResult r;
  r.id = id;
  r.value = value;
  r.measures = std::move(measures);
  r.pass = true;  // whatever the experiment thought: judge decides
  TargetTable::standard().judge(&r);
  return r;
}

TEST(TargetTable, PassIsDerivedFromTheBandAloneWithItsEndsAsWritten) {
  EXPECT_TRUE(measured("A1", 810.0).pass);  // atLeast: the end is in
  EXPECT_TRUE(measured("A1", 990.0).pass);
  EXPECT_FALSE(measured("A1", 990.0001).pass);
  EXPECT_FALSE(measured("A1", std::numeric_limits<double>::quiet_NaN()).pass);
  EXPECT_FALSE(measured("J5", 1.0).pass);  // below: the end is out
  EXPECT_TRUE(measured("J5", 0.999).pass);
  const TargetResult r = measured("A4", 140.0);
  EXPECT_EQ(r.what, "closed-loop -3 dB bandwidth at 120 N (Hz)");
  EXPECT_EQ(r.low, 80.0);
  EXPECT_EQ(r.high, 130.0);
  EXPECT_THAT(r.note, HasSubstr("value in [80, 130] (is 140)"));
}

TEST(TargetTable, EveryCheckMustHoldUnlessTheRuleIsAny) {
  EXPECT_TRUE(measured("J9", 5.0, {{"contactLosses", 0.0}}).pass);
  EXPECT_FALSE(measured("J9", 5.0, {{"contactLosses", 3.0}}).pass);
  // J6, rule any: overshoot above 30 % or damping below 0.35.
  EXPECT_TRUE(measured("J6", 0.1, {{"damping", 0.2}}).pass);
  EXPECT_TRUE(measured("J6", 0.4, {{"damping", 0.9}}).pass);
  EXPECT_FALSE(measured("J6", 0.1, {{"damping", 0.9}}).pass);
}

TEST(TargetTable, AMeasureTheExperimentDidNotReportFails) {
  // J10 when contact is never detected reports only a value: it must miss, whatever the value.
  const TargetResult r = measured("J10", 10.0);
  EXPECT_FALSE(r.pass);
  EXPECT_THAT(r.note, HasSubstr("worstDeviation <= 1 (not measured)"));
  EXPECT_TRUE(measured("J10", 10.0, {{"worstDeviation", 0.4}, {"overshoot", 0.2}}).pass);
}

TEST(TargetTable, AnUnknownIdIsNamed) {
  try {
    measured("A19", 1.0);
    FAIL() << "no throw";
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("no target 'A19'"));
  }
}

class MalformedTargetTable : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("rigbench-targets-" +
                      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir);
    path_ = (dir / "targets.toml").string();
    std::ofstream(path_) << text;
    return path_;
  }
  std::string errorOf(const std::string& text) {
    try {
      TargetTable::load(write(text));
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
  void TearDown() override {
    std::filesystem::remove_all(std::filesystem::path(path_).parent_path());
  }
  std::string path_;
};

const char* kRow = "[[target]]\nid = \"A1\"\nwhat = \"w\"\nthesis = \"t\"\n";

TEST_F(MalformedTargetTable, AWrongSchemaIsRefused) {
  EXPECT_THAT(errorOf(std::string("schema = 2\n") + kRow +
                      "checks = [{ measure = \"value\", atMost = 1.0 }]\n"),
              HasSubstr("key 'schema' must be 1"));
}

TEST_F(MalformedTargetTable, AnUnknownBoundIsNamedWithItsLine) {
  const std::string e = errorOf(std::string("schema = 1\n") + kRow +
                                "checks = [{ measure = \"value\", atmost = 1.0 }]\n");
  EXPECT_THAT(e, HasSubstr("targets.toml:2 (A1)"));
  EXPECT_THAT(e, HasSubstr("unknown key 'atmost'"));
}

TEST_F(MalformedTargetTable, ABandWhoseEndsAreSwappedIsRefused) {
  EXPECT_THAT(errorOf(std::string("schema = 1\n") + kRow +
                      "checks = [{ measure = \"value\", atLeast = 2.0, atMost = 1.0 }]\n"),
              HasSubstr("lower bound 2 above upper bound 1"));
}

TEST_F(MalformedTargetTable, ACheckWithoutABoundOrABandAsTextIsRefused) {
  EXPECT_THAT(errorOf(std::string("schema = 1\n") + kRow + "checks = [{ measure = \"value\" }]\n"),
              HasSubstr("check of 'value' has no bound"));
  EXPECT_THAT(errorOf(std::string("schema = 1\n") + kRow +
                      "checks = [{ measure = \"value\", atMost = \"1\" }]\n"),
              HasSubstr("'atMost' must be a number"));
}

TEST_F(MalformedTargetTable, ATargetTwiceIsRefused) {
  const std::string row = std::string(kRow) + "checks = [{ measure = \"value\", atMost = 1.0 }]\n";
  EXPECT_THAT(errorOf("schema = 1\n" + row + row), HasSubstr("ID 'A1' appears twice"));
}

TEST_F(MalformedTargetTable, ASyntaxErrorNamesLineAndColumn) {
  EXPECT_THAT(errorOf("schema = 1\n[[target]\n"), HasSubstr("targets.toml:2:"));
}

}  // namespace
}  // namespace rigbench::sim
