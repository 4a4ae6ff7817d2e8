#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <QAbstractItemModelTester>
#include <QSortFilterProxyModel>

#include "widgets/runTableModel.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

db::RunInfo makeRun(db::RunId id, const std::string& controller, std::uint64_t samples,
                    db::RunStatus status, std::vector<std::string> tags, const std::string& notes) {
  db::RunInfo run;
  run.id = id;
  run.spec.controller = controller;
  run.spec.startedAt = "2026-12-0" + std::to_string(id) + "T10:00:00.000Z";
  run.spec.tags = std::move(tags);
  run.spec.notes = notes;
  run.status = status;
  run.sampleCount = samples;
  if (status == db::RunStatus::Tripped) run.tripReason = "force limit";
  return run;
}

std::vector<db::RunInfo> threeRuns() {
  return {makeRun(1, "pd", 100, db::RunStatus::Completed, {"step"}, "first try"),
          makeRun(2, "hinf", 9, db::RunStatus::Tripped, {}, "contact"),
          makeRun(3, "pid", 10, db::RunStatus::Aborted, {"step", "slow"}, "")};
}

class RunTableModelTest : public ::testing::Test {
 protected:
  void SetUp() override { test::application(); }
};

TEST_F(RunTableModelTest, PassesTheItemModelTesterThroughResets) {
  RunTableModel model;
  QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::Fatal);
  model.setRuns(threeRuns());
  model.setRuns({});
  model.setRuns(threeRuns());
  EXPECT_EQ(model.rowCount(), 3);
  EXPECT_EQ(model.columnCount(), RunTableModel::ColumnCount);
  QSortFilterProxyModel proxy;
  proxy.setSourceModel(&model);
  QAbstractItemModelTester proxyTester(&proxy,
                                       QAbstractItemModelTester::FailureReportingMode::Fatal);
  proxy.sort(RunTableModel::Samples);
  proxy.setFilterFixedString(QStringLiteral("step"));
}

TEST_F(RunTableModelTest, ShowsEveryFieldOfARun) {
  RunTableModel model;
  model.setRuns(threeRuns());
  auto text = [&](int row, int column) {
    return model.index(row, column).data().toString().toStdString();
  };
  EXPECT_EQ(model.index(0, RunTableModel::Id).data().toLongLong(), 1);
  EXPECT_EQ(text(0, RunTableModel::Date), "2026-12-01 10:00:00");
  EXPECT_EQ(text(1, RunTableModel::Controller), "hinf");
  EXPECT_EQ(text(1, RunTableModel::Outcome), "tripped: force limit");
  EXPECT_EQ(model.index(1, RunTableModel::Outcome).data(Qt::ToolTipRole).toString(),
            QStringLiteral("force limit"));
  EXPECT_EQ(model.index(0, RunTableModel::Samples).data().toULongLong(), 100U);
  EXPECT_EQ(text(2, RunTableModel::Tags), "step, slow");
  EXPECT_EQ(text(0, RunTableModel::Notes), "first try");
  EXPECT_EQ(model.index(2, RunTableModel::Notes).data(Qt::UserRole).toLongLong(), 3);
  EXPECT_EQ(model.headerData(RunTableModel::Outcome, Qt::Horizontal).toString(),
            QStringLiteral("Outcome"));
  EXPECT_EQ(model.rowOf(2), 1);
  EXPECT_EQ(model.rowOf(42), -1);
  EXPECT_THROW(model.runAt(3), std::out_of_range);
}

TEST_F(RunTableModelTest, SortsSampleCountsAsNumbersAndFiltersEveryColumn) {
  RunTableModel model;
  model.setRuns(threeRuns());
  QSortFilterProxyModel proxy;
  proxy.setSourceModel(&model);
  proxy.setFilterKeyColumn(-1);
  proxy.setFilterCaseSensitivity(Qt::CaseInsensitive);
  proxy.sort(RunTableModel::Samples, Qt::AscendingOrder);
  // As text, "10" < "100" < "9"; as numbers 9 < 10 < 100.
  EXPECT_EQ(proxy.index(0, RunTableModel::Samples).data().toULongLong(), 9U);
  EXPECT_EQ(proxy.index(1, RunTableModel::Samples).data().toULongLong(), 10U);
  EXPECT_EQ(proxy.index(2, RunTableModel::Samples).data().toULongLong(), 100U);
  proxy.sort(RunTableModel::Controller, Qt::DescendingOrder);
  EXPECT_EQ(proxy.index(0, RunTableModel::Controller).data().toString(), QStringLiteral("pid"));

  proxy.setFilterFixedString(QStringLiteral("STEP"));  // tags, case-insensitive
  EXPECT_EQ(proxy.rowCount(), 2);
  proxy.setFilterFixedString(QStringLiteral("force limit"));  // outcome
  ASSERT_EQ(proxy.rowCount(), 1);
  EXPECT_EQ(proxy.index(0, 0).data(Qt::UserRole).toLongLong(), 2);
  proxy.setFilterFixedString(QStringLiteral("nothing like this"));
  EXPECT_EQ(proxy.rowCount(), 0);
}

}  // namespace
}  // namespace rigbench::widgets
