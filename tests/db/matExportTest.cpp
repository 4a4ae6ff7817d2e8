#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>

#include <gtest/gtest.h>
#include <matio.h>

#include "db/dbTestSupport.h"
#include "db/matExport.h"

namespace rigbench::db {
namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};

std::vector<double> doublesOf(matvar_t* v) {
  EXPECT_NE(v, nullptr);
  if (v == nullptr) return {};
  EXPECT_EQ(v->class_type, MAT_C_DOUBLE);
  const std::size_t n = v->dims[0] * v->dims[1];
  const auto* p = static_cast<const double*>(v->data);
  return std::vector<double>(p, p + n);
}

std::string textOf(matvar_t* v) {
  EXPECT_NE(v, nullptr);
  if (v == nullptr) return {};
  EXPECT_EQ(v->class_type, MAT_C_CHAR);
  const std::size_t n = v->dims[0] * v->dims[1];
  if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {
    std::string ascii;  // the test strings are ASCII
    for (std::size_t i = 0; i < n; ++i) {
      ascii += static_cast<char>(static_cast<const std::uint16_t*>(v->data)[i]);
    }
    return ascii;
  }
  return std::string(static_cast<const char*>(v->data), n);
}

matvar_t* field(matvar_t* s, const char* name) {
  EXPECT_NE(s, nullptr);
  if (s == nullptr) return nullptr;
  matvar_t* f = Mat_VarGetStructFieldByName(s, name, 0);
  EXPECT_NE(f, nullptr) << name;
  return f;
}

RunId makeRun(RunDatabase& db) {
  RunSpec spec;
  spec.rigId = db.findOrAddRig("joint prototype");
  spec.controller = "pd";
  spec.sampleRateHz = 1000;
  spec.configJson =
      R"({"gains":{"kp":632,"kd":35.7},"limits":[1,2.5],"feedforward":true,"name":"step"})";
  spec.tags = {"step"};
  const RunId run =
      db.createRun(spec, {{"t", "s", 0}, {"lvdt1", "m", 0}, {"fs 1 (N)", "N", 0}, {"2nd", "", 0}});
  std::vector<double> t(1500), a(1500), b(1500), c(1500);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = 0.001 * static_cast<double>(i);
    a[i] = std::sin(t[i]) / 3.0;
    b[i] = i == 10 ? std::numeric_limits<double>::quiet_NaN() : -static_cast<double>(i);
    c[i] = 1e-300 * static_cast<double>(i);
  }
  db.appendSamples(run, 0, t.size(), {t.data(), a.data(), b.data(), c.data()});
  db.annotate(run, 0.5, "valve noise");
  RunOutcome outcome;
  outcome.status = RunStatus::Tripped;
  outcome.tripReason = "limit";
  outcome.statistics.overruns = 4;
  db.finishRun(run, outcome);
  return run;
}

void checkFile(const std::string& path, RunDatabase& db, RunId run) {
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  ASSERT_TRUE(mat);
  std::unique_ptr<matvar_t, VarFree> var(Mat_VarRead(mat.get(), "run"));
  ASSERT_TRUE(var);
  ASSERT_EQ(var->class_type, MAT_C_STRUCT);

  const auto time = doublesOf(field(var.get(), "time"));
  EXPECT_EQ(time, db.readChannel(run, "t"));
  matvar_t* time1 = field(var.get(), "time");
  EXPECT_EQ(time1->dims[0], 1500u);  // a column vector
  EXPECT_EQ(time1->dims[1], 1u);
  matvar_t* channels = field(var.get(), "channels");
  EXPECT_EQ(doublesOf(field(channels, "lvdt1")), db.readChannel(run, "lvdt1"));
  const auto b = doublesOf(field(channels, "fs_1__N_"));  // not an identifier: mapped
  const auto stored = db.readChannel(run, "fs 1 (N)");
  ASSERT_EQ(b.size(), stored.size());
  EXPECT_TRUE(std::isnan(b[10]));
  EXPECT_EQ(b[11], stored[11]);
  EXPECT_EQ(doublesOf(field(channels, "x2nd")), db.readChannel(run, "2nd"));
  matvar_t* units = field(var.get(), "units");
  EXPECT_EQ(textOf(field(units, "t")), "s");
  EXPECT_EQ(textOf(field(units, "lvdt1")), "m");

  EXPECT_EQ(textOf(field(var.get(), "config_json")), db.run(run).spec.configJson);
  matvar_t* config = field(var.get(), "config");
  EXPECT_EQ(doublesOf(field(field(config, "gains"), "kp")), std::vector<double>{632});
  EXPECT_EQ(doublesOf(field(config, "limits")), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(textOf(field(config, "name")), "step");

  matvar_t* info = field(var.get(), "info");
  EXPECT_EQ(textOf(field(info, "status")), "tripped");
  EXPECT_EQ(textOf(field(info, "trip_reason")), "limit");
  EXPECT_EQ(textOf(field(info, "rig")), "joint prototype");
  EXPECT_EQ(doublesOf(field(info, "sample_rate_hz")), std::vector<double>{1000});
  EXPECT_EQ(doublesOf(field(field(info, "statistics"), "overruns")), std::vector<double>{4});
  matvar_t* events = field(var.get(), "events");
  EXPECT_EQ(doublesOf(field(events, "t")), std::vector<double>{0.5});
  matvar_t* texts = field(events, "text");
  ASSERT_EQ(texts->class_type, MAT_C_CELL);
  EXPECT_EQ(textOf(Mat_VarGetCell(texts, 0)), "valve noise");
}

TEST(MatExport, AMat5FileReadBackWithMatioHoldsTheChannelsTimeUnitsAndConfiguration) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const RunId run = makeRun(db);
  exportRunMat(db, run, dir.file("run.mat"));
  checkFile(dir.file("run.mat"), db, run);
}

// Issue 12: a configuration nested 20,000 levels deep crashed `export --format mat` (fromJson()
// recursed per level until the stack ran out). The database refuses such text when written; one
// found in a file written by something else is exported as its text, not as a struct.
TEST(MatExport, AConfigurationNestedTooDeepIsExportedAsItsTextOnly) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const RunId run = makeRun(db);
  const std::string deep = std::string(20000, '[') + std::string(20000, ']');
  {
    test::RawDb raw(dir.file("runs.db"));
    raw.exec("UPDATE runs SET config_json = '" + deep + "' WHERE id = " + std::to_string(run));
  }
  exportRunMat(db, run, dir.file("run.mat"));
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(dir.file("run.mat").c_str(), MAT_ACC_RDONLY));
  ASSERT_TRUE(mat);
  std::unique_ptr<matvar_t, VarFree> var(Mat_VarRead(mat.get(), "run"));
  ASSERT_TRUE(var);
  EXPECT_EQ(textOf(field(var.get(), "config_json")), deep);
  EXPECT_TRUE(doublesOf(field(var.get(), "config")).empty());  // [] stands for "no structure"
}

TEST(MatExport, ACancelledExportCreatesNoFile) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const RunId run = makeRun(db);
  int calls = 0;
  EXPECT_THROW(
      exportRunMat(db, run, dir.file("run.mat"), {}, [&calls](double) { return ++calls < 3; }),
      Cancelled);
  EXPECT_EQ(calls, 3);
  EXPECT_FALSE(std::ifstream(dir.file("run.mat")).good());
}

TEST(MatExport, AMat73FileReadBackWithMatioHoldsTheSameContent) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const RunId run = makeRun(db);
  MatExportOptions v73;
  v73.mat73 = true;
  exportRunMat(db, run, dir.file("run73.mat"), v73);
  checkFile(dir.file("run73.mat"), db, run);
}

TEST(MatExport, NamesThatAreNotMatlabIdentifiersAreMappedAndBadRequestsRefused) {
  EXPECT_EQ(matFieldName("lvdt1"), "lvdt1");
  EXPECT_EQ(matFieldName("f1 cmd"), "f1_cmd");
  EXPECT_EQ(matFieldName("_x"), "x_x");
  EXPECT_EQ(matFieldName(""), "x");
  EXPECT_EQ(matFieldName(std::string(100, 'a')).size(), 63u);
  RunDatabase db(":memory:");
  EXPECT_THROW(exportRunMat(db, 1, "/tmp/none.mat"), std::out_of_range);
  MatExportOptions bad;
  bad.variableName = "1run";
  EXPECT_THROW(exportRunMat(db, 1, "/tmp/none.mat", bad), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::db
