#include <cmath>

#include <gtest/gtest.h>

#include <QAbstractItemModelTester>
#include <QTemporaryDir>
#include <QUndoStack>

#include "core/trajectory/standardTrajectory.h"
#include "widgets/trajectoryDesigner.h"
#include "widgets/viaPointModel.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

hw::TrajectorySpec viaPoints(std::vector<double> times, std::vector<double> positions,
                             double acceleration) {
  hw::TrajectorySpec s;
  s.kind = hw::TrajectoryKind::ViaPoints;
  s.times = std::move(times);
  s.positions = std::move(positions);
  s.acceleration = acceleration;
  return s;
}

TEST(ViaPointModel, PassesTheItemModelTesterThroughEditsInsertsAndRemovals) {
  test::application();
  ViaPointModel model;
  QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::Fatal);
  model.setPoints({0.0, 1.0, 2.0}, {0.0, 0.5, 0.0});
  EXPECT_EQ(model.rowCount(), 3);
  EXPECT_EQ(model.columnCount(), 2);
  EXPECT_TRUE(model.setData(model.index(1, ViaPointModel::kAngle), 0.4));
  EXPECT_DOUBLE_EQ(model.angles()[1], 0.4);
  EXPECT_FALSE(model.setData(model.index(1, ViaPointModel::kTime), QStringLiteral("abc")));
  EXPECT_FALSE(model.setData(model.index(1, ViaPointModel::kTime), std::nan("")));
  EXPECT_TRUE(model.insertPoint(3, 3.0, 0.1));
  EXPECT_FALSE(model.insertPoint(7, 3.0, 0.1));
  EXPECT_TRUE(model.removeRows(0, 2));
  EXPECT_FALSE(model.removeRows(1, 5));
  EXPECT_EQ(model.rowCount(), 2);
  EXPECT_EQ(model.headerData(0, Qt::Horizontal).toString(), QStringLiteral("time [s]"));
}

TEST(TrajectoryDesigner, TheStandardMoveIsFeasibleAndItsPlotsHoldTheMove) {
  test::application();
  TrajectoryDesigner designer;
  designer.setSpec(viaPoints({0.0, 1.0, 1.25, 2.25}, {0.0, 0.5, 0.5, 0.0}, 10.0));
  EXPECT_TRUE(designer.feasible()) << designer.statusText().toStdString();
  // Same samples as core's standard trajectory, and rho' = J gamma' within 2.3 cm/s.
  const LinearParabolicBlend standard = standardTrajectory();
  const TrajectoryPreview& p = designer.preview();
  ASSERT_FALSE(p.time.empty());
  double peak = 0.0;
  for (std::size_t k = 0; k < p.time.size(); k += 97) {
    EXPECT_DOUBLE_EQ(p.position[k], standard.sample(p.time[k]).position);
  }
  for (double v : p.actuatorVelocity[1]) peak = std::fmax(peak, std::fabs(v));
  EXPECT_GT(peak, 0.015);
  EXPECT_LT(peak, 0.035);
  designer.resize(1000, 760);
  designer.grab().save(QString::fromStdString(test::screenshotPath("trajectoryDesigner_ok.png")));
}

TEST(TrajectoryDesigner, RefusesAMoveTooFastForTheActuatorsAndSaysWhereAndWhy) {
  test::application();
  TrajectoryDesigner designer;
  // 0 -> 0.5 rad in 0.4 s: about 1.4 rad/s, beyond 3.5 cm/s of actuator travel, while the
  // blend forces (30 rad/s^2) stay within the actuators' force range.
  designer.setSpec(viaPoints({0.0, 0.4, 1.5}, {0.0, 0.5, 0.5}, 30.0));
  EXPECT_FALSE(designer.feasible());
  EXPECT_NE(designer.report().reason.find("velocity"), std::string::npos)
      << designer.report().reason;
  EXPECT_GT(designer.report().time, 0.0);
  EXPECT_LT(designer.report().time, 0.4);
  EXPECT_TRUE(designer.statusText().startsWith(QStringLiteral("Refused: t = ")));
  designer.resize(1000, 760);
  designer.grab().save(
      QString::fromStdString(test::screenshotPath("trajectoryDesigner_refused.png")));
}

TEST(TrajectoryDesigner, AMoveThatCannotBeBuiltIsRefusedWithTheCoreMessage) {
  test::application();
  TrajectoryDesigner designer;
  designer.setSpec(viaPoints({0.0, 0.0}, {0.0, 0.1}, 10.0));  // times do not increase
  EXPECT_FALSE(designer.feasible());
  EXPECT_NE(designer.report().reason.find("TrajectorySpec(via_points)"), std::string::npos)
      << designer.report().reason;
}

TEST(TrajectoryDesigner, EditsInTheTableAreUndoneAndRedone) {
  test::application();
  TrajectoryDesigner designer;
  designer.setSpec(viaPoints({0.0, 1.0, 1.25, 2.25}, {0.0, 0.5, 0.5, 0.0}, 10.0));
  ViaPointModel* model = designer.viaPointModel();
  const int before = designer.undoStack()->count();
  ASSERT_TRUE(model->setData(model->index(1, ViaPointModel::kAngle), 0.3));
  EXPECT_EQ(designer.undoStack()->count(), before + 1);
  EXPECT_DOUBLE_EQ(designer.spec().positions[1], 0.3);
  designer.undoStack()->undo();
  EXPECT_DOUBLE_EQ(designer.spec().positions[1], 0.5);
  EXPECT_DOUBLE_EQ(model->angles()[1], 0.5);
  designer.undoStack()->redo();
  EXPECT_DOUBLE_EQ(designer.spec().positions[1], 0.3);
  EXPECT_DOUBLE_EQ(model->angles()[1], 0.3);
}

TEST(TrajectoryDesigner, SavedMovesLoadBackUnchangedForEveryKind) {
  test::application();
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  TrajectoryDesigner a;
  TrajectoryDesigner b;
  hw::TrajectorySpec chirp;
  chirp.kind = hw::TrajectoryKind::Chirp;
  chirp.offset = 0.3;
  chirp.amplitude = 0.05;
  chirp.f0Hz = 0.1;
  chirp.f1Hz = 2.0;
  chirp.logarithmic = true;
  chirp.duration = 4.0;
  hw::TrajectorySpec prbs;
  prbs.kind = hw::TrajectoryKind::Prbs;
  prbs.offset = 0.3;
  prbs.amplitude = 0.01;
  prbs.registerLength = 7;
  prbs.seed = 5;
  for (const hw::TrajectorySpec& s :
       {viaPoints({0.0, 1.5, 3.0}, {0.1, 0.4, 0.1}, 5.0), chirp, prbs}) {
    a.setSpec(s);
    const QString path = dir.filePath(QStringLiteral("move.json"));
    a.saveToFile(path);
    b.loadFromFile(path);
    EXPECT_EQ(trajectoryToJson(b.spec()), trajectoryToJson(s));
    EXPECT_EQ(b.spec().kind, s.kind);
  }
}

TEST(TrajectoryDesigner, BadFilesAreRejectedNamingTheProblem) {
  test::application();
  EXPECT_THROW(trajectoryFromJson("[1, 2]"), std::invalid_argument);
  try {
    trajectoryFromJson(R"({"schema": "rigbench-trajectory/1", "kind": "spiral"})");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.kind"), std::string::npos) << e.what();
  }
  try {
    trajectoryFromJson(R"({"schema": "rigbench-trajectory/1", "kind": "step", "to": "x"})");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.to"), std::string::npos) << e.what();
  }
  TrajectoryDesigner designer;
  EXPECT_THROW(designer.loadFromFile(QStringLiteral("/nonexistent/move.json")), std::runtime_error);
}

}  // namespace
}  // namespace rigbench::widgets
