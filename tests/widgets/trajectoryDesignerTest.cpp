#include <cmath>
#include <limits>
#include <utility>

#include <gtest/gtest.h>

#include <QAbstractItemModelTester>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <QWindow>
#include <qwt_plot.h>
#include <qwt_scale_map.h>

#include "core/params/parameterFile.h"
#include "core/trajectory/linearParabolicBlend.h"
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

// A designer given the rig of resources/rig.toml, as the workbench gives it (the designer reads
// no file).
struct RiggedDesigner : TrajectoryDesigner {
  RiggedDesigner() {
    const ParameterFile file =
        ParameterFile::load(std::string(RIGBENCH_RESOURCE_DIR) + "/rig.toml");
    setRig(loadGeometry(file), loadActuatorLimits(file), file.number("joint.inertia", 0.71));
  }
};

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
  RiggedDesigner designer;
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
  RiggedDesigner designer;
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

// Before, the designer read the parameter file itself (a third parse, a second default-path
// rule), and a file it could not read was replaced by limits written into it. Now it reads no
// file: without a rig given, every move is refused, even where RIGBENCH_PARAMETERS names a good
// file, until the application gives one (or says why there is none).
TEST(TrajectoryDesigner, ReadsNoFileAndRefusesEveryMoveUntilARigIsGiven) {
  test::application();
  const QByteArray before = qgetenv("RIGBENCH_PARAMETERS");
  const bool had = qEnvironmentVariableIsSet("RIGBENCH_PARAMETERS");
  const std::string rigFile = std::string(RIGBENCH_RESOURCE_DIR) + "/rig.toml";
  qputenv("RIGBENCH_PARAMETERS", QByteArray::fromStdString(rigFile));
  TrajectoryDesigner designer;
  if (had) {
    qputenv("RIGBENCH_PARAMETERS", before);
  } else {
    qunsetenv("RIGBENCH_PARAMETERS");
  }
  EXPECT_FALSE(designer.feasible());  // the standard move, feasible on the rig of rig.toml
  EXPECT_EQ(designer.statusText(),
            QStringLiteral("Refused: no rig to check the move against: none was given"))
      << designer.statusText().toStdString();
  designer.setRigUnavailable("the parameter file /x/rig.toml cannot be used (no such file)");
  EXPECT_FALSE(designer.feasible());
  EXPECT_TRUE(designer.statusText().contains(QStringLiteral("/x/rig.toml cannot be used")))
      << designer.statusText().toStdString();
  // The rig given explicitly (here the one of rig.toml): the move is checked and passes.
  const ParameterFile file = ParameterFile::load(rigFile);
  designer.setRig(loadGeometry(file), loadActuatorLimits(file), file.number("joint.inertia", 0.71));
  EXPECT_TRUE(designer.feasible()) << designer.statusText().toStdString();
}

TEST(TrajectoryDesigner, AMoveThatCannotBeBuiltIsRefusedWithTheCoreMessage) {
  test::application();
  RiggedDesigner designer;
  designer.setSpec(viaPoints({0.0, 0.0}, {0.0, 0.1}, 10.0));  // times do not increase
  EXPECT_FALSE(designer.feasible());
  EXPECT_NE(designer.report().reason.find("TrajectorySpec(via_points)"), std::string::npos)
      << designer.report().reason;
}

TEST(TrajectoryDesigner, EditsInTheTableAreUndoneAndRedone) {
  test::application();
  RiggedDesigner designer;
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

// The canvas pixel of (t [s], gamma [rad]) on the designer's gamma plot, from its axis maps.
QPoint gammaPixel(const QwtPlot& plot, double t, double gamma) {
  return {qRound(plot.canvasMap(QwtPlot::xBottom).transform(t)),
          qRound(plot.canvasMap(QwtPlot::yLeft).transform(gamma))};
}

// What one pixel of the gamma plot is worth in time [s] and angle [rad].
std::pair<double, double> pixelWorth(const QwtPlot& plot) {
  const QwtScaleMap x = plot.canvasMap(QwtPlot::xBottom);
  const QwtScaleMap y = plot.canvasMap(QwtPlot::yLeft);
  return {std::fabs(x.invTransform(1.0) - x.invTransform(0.0)),
          std::fabs(y.invTransform(1.0) - y.invTransform(0.0))};
}

// A designer shown on screen (offscreen platform) so that its plots have their layout.
struct ShownDesigner {
  RiggedDesigner designer;
  QwtPlot* gamma = nullptr;
  explicit ShownDesigner(const hw::TrajectorySpec& spec) {
    designer.setSpec(spec);
    designer.resize(1000, 760);
    designer.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&designer));
    gamma = designer.findChild<QwtPlot*>(QStringLiteral("gammaPlot"));
    EXPECT_NE(gamma, nullptr);
    gamma->replot();
  }
  QWindow* window() { return designer.windowHandle(); }
  // A canvas pixel in the designer window's coordinates.
  QPoint inWindow(const QPoint& canvasPixel) const {
    return gamma->canvas()->mapTo(&designer, canvasPixel);
  }
  // Press on `from`, move in `steps` steps to `to`, (optionally screenshot), release.
  void drag(const QPoint& from, const QPoint& to, int steps, const std::string& screenshot = {}) {
    QTest::mousePress(window(), Qt::LeftButton, Qt::NoModifier, inWindow(from));
    for (int k = 1; k <= steps; ++k) {
      QTest::mouseMove(window(), inWindow(from + (to - from) * k / steps));
    }
    if (!screenshot.empty()) {
      designer.grab().save(QString::fromStdString(test::screenshotPath(screenshot)));
    }
    QTest::mouseRelease(window(), Qt::LeftButton, Qt::NoModifier, inWindow(to));
  }
};

TEST(TrajectoryDesigner, DraggingAViaPointUpdatesTableAndCurvesLiveAndIsOneUndoStep) {
  test::application();
  RiggedDesigner designer;
  const hw::TrajectorySpec start = viaPoints({0.0, 1.0, 1.25, 2.25}, {0.0, 0.5, 0.5, 0.0}, 10.0);
  designer.setSpec(start);
  ViaPointModel* model = designer.viaPointModel();
  const int before = designer.undoStack()->count();
  int changes = 0;
  QObject::connect(&designer, &TrajectoryDesigner::trajectoryChanged, [&changes] { ++changes; });
  for (int k = 1; k <= 5; ++k) {
    ASSERT_TRUE(designer.dragViaPoint(1, 1.0 - 0.02 * k, 0.5 - 0.02 * k));
    // Live: the table and the curves follow every step, no undo command yet.
    EXPECT_DOUBLE_EQ(model->times()[1], 1.0 - 0.02 * k);
    EXPECT_DOUBLE_EQ(model->angles()[1], 0.5 - 0.02 * k);
    EXPECT_EQ(model->data(model->index(1, ViaPointModel::kAngle)).toString(),
              QString::number(0.5 - 0.02 * k, 'g', 6));
    EXPECT_EQ(designer.undoStack()->count(), before);
  }
  EXPECT_EQ(changes, 5);
  EXPECT_EQ(designer.draggedViaPoint(), 1);
  // Another point cannot be taken while one is dragged.
  EXPECT_FALSE(designer.dragViaPoint(2, 1.3, 0.5));
  designer.finishViaPointDrag();
  EXPECT_EQ(designer.draggedViaPoint(), -1);
  EXPECT_EQ(designer.undoStack()->count(), before + 1);
  // The preview is core's LSPB through the moved point.
  const LinearParabolicBlend moved({0.0, 0.9, 1.25, 2.25}, {0.0, 0.4, 0.5, 0.0}, 10.0);
  const TrajectoryPreview& p = designer.preview();
  for (std::size_t k = 0; k < p.time.size(); k += 89) {
    EXPECT_NEAR(p.position[k], moved.sample(p.time[k]).position, 1e-12);
    EXPECT_NEAR(p.velocity[k], moved.sample(p.time[k]).velocity, 1e-12);
  }
  designer.undoStack()->undo();
  EXPECT_EQ(trajectoryToJson(designer.spec()), trajectoryToJson(start));
  EXPECT_EQ(model->times(), start.times);
  EXPECT_EQ(model->angles(), start.positions);
  designer.undoStack()->redo();
  EXPECT_NEAR(designer.spec().times[1], 0.9, 1e-15);
  EXPECT_NEAR(designer.spec().positions[1], 0.4, 1e-15);
  // An undo during a drag ends it: finishing then adds no undo step.
  ASSERT_TRUE(designer.dragViaPoint(2, 1.3, 0.45));
  designer.undoStack()->undo();
  EXPECT_EQ(designer.draggedViaPoint(), -1);
  EXPECT_EQ(trajectoryToJson(designer.spec()), trajectoryToJson(start));
  designer.finishViaPointDrag();
  EXPECT_EQ(designer.undoStack()->index(), before);
  designer.undoStack()->redo();
  // A drag that moves nothing adds no undo step.
  const int count = designer.undoStack()->count();
  ASSERT_TRUE(designer.dragViaPoint(2, 1.25, 0.5));
  designer.finishViaPointDrag();
  EXPECT_EQ(designer.undoStack()->count(), count);
}

TEST(TrajectoryDesigner, DraggedTimesStayBetweenTheNeighboursAndBadDragsAreRefused) {
  test::application();
  RiggedDesigner designer;
  designer.setSpec(viaPoints({0.0, 1.0, 1.25, 2.25}, {0.0, 0.5, 0.5, 0.0}, 10.0));
  const double gap = TrajectoryDesigner::kMinViaPointGap;
  ASSERT_TRUE(designer.dragViaPoint(1, 5.0, 0.5));
  EXPECT_DOUBLE_EQ(designer.spec().times[1], 1.25 - gap);
  ASSERT_TRUE(designer.dragViaPoint(1, -3.0, 0.5));
  EXPECT_DOUBLE_EQ(designer.spec().times[1], 0.0 + gap);
  designer.finishViaPointDrag();
  ASSERT_TRUE(designer.dragViaPoint(0, -1.0, 0.1));
  EXPECT_DOUBLE_EQ(designer.spec().times[0], 0.0);  // the move starts at t >= 0
  designer.finishViaPointDrag();
  ASSERT_TRUE(designer.dragViaPoint(3, 9.0, 0.0));
  EXPECT_DOUBLE_EQ(designer.spec().times[3], 9.0);  // the last point is open above
  designer.finishViaPointDrag();
  const std::string json = trajectoryToJson(designer.spec()).toStdString();
  EXPECT_FALSE(designer.dragViaPoint(4, 1.0, 0.1));
  EXPECT_FALSE(designer.dragViaPoint(-1, 1.0, 0.1));
  EXPECT_FALSE(designer.dragViaPoint(1, std::nan(""), 0.1));
  EXPECT_FALSE(designer.dragViaPoint(1, 0.5, std::numeric_limits<double>::infinity()));
  hw::TrajectorySpec step;
  step.kind = hw::TrajectoryKind::Step;
  designer.setSpec(step);
  EXPECT_FALSE(designer.dragViaPoint(0, 0.5, 0.1));  // only via points can be dragged
  designer.undoStack()->undo();
  EXPECT_EQ(trajectoryToJson(designer.spec()).toStdString(), json);
}

TEST(TrajectoryDesigner, AMouseDragOnTheGammaPlotMovesTheViaPointUnderTheMouse) {
  test::application();
  const hw::TrajectorySpec start = viaPoints({0.0, 1.0, 1.25, 2.25}, {0.0, 0.5, 0.5, 0.0}, 10.0);
  ShownDesigner shown(start);
  TrajectoryDesigner& designer = shown.designer;
  QWidget* canvas = shown.gamma->canvas();
  // Hovering over a marker shows the open hand; elsewhere the default cursor.
  QTest::mouseMove(shown.window(), shown.inWindow(gammaPixel(*shown.gamma, 1.25, 0.5)));
  EXPECT_EQ(canvas->cursor().shape(), Qt::OpenHandCursor);
  QTest::mouseMove(shown.window(), shown.inWindow(gammaPixel(*shown.gamma, 0.5, 0.0)));
  EXPECT_EQ(canvas->cursor().shape(), Qt::ArrowCursor);

  const int before = designer.undoStack()->count();
  const auto [dt, dgamma] = pixelWorth(*shown.gamma);
  // Press 3 px off the marker of point 2 (t = 1 s, 0.5 rad), drag to (0.85 s, 0.4 rad).
  const QPoint from = gammaPixel(*shown.gamma, 1.0, 0.5) + QPoint(2, -3);
  const QPoint to = gammaPixel(*shown.gamma, 0.85, 0.4);
  shown.drag(from, to, 8, "trajectoryDesigner_drag.png");
  EXPECT_NEAR(designer.spec().times[1], 0.85, dt);
  EXPECT_NEAR(designer.spec().positions[1], 0.4, dgamma);
  EXPECT_EQ(designer.viaPointModel()->times()[1], designer.spec().times[1]);
  EXPECT_EQ(designer.viaPointModel()->angles()[1], designer.spec().positions[1]);
  EXPECT_TRUE(designer.feasible()) << designer.statusText().toStdString();
  EXPECT_EQ(designer.undoStack()->count(), before + 1);  // the whole drag is one step
  EXPECT_EQ(designer.draggedViaPoint(), -1);
  // The other points did not move.
  for (std::size_t i : {0u, 2u, 3u}) {
    EXPECT_EQ(designer.spec().times[i], start.times[i]);
    EXPECT_EQ(designer.spec().positions[i], start.positions[i]);
  }
  designer.undoStack()->undo();
  EXPECT_EQ(trajectoryToJson(designer.spec()), trajectoryToJson(start));
  EXPECT_EQ(designer.viaPointModel()->times(), start.times);

  // A press away from every marker moves nothing and adds no undo step.
  const int count = designer.undoStack()->count();
  shown.drag(gammaPixel(*shown.gamma, 0.5, 0.25) + QPoint(0, 20), to, 4);
  EXPECT_EQ(trajectoryToJson(designer.spec()), trajectoryToJson(start));
  EXPECT_EQ(designer.undoStack()->count(), count);
}

TEST(TrajectoryDesigner, AMouseDragThatMakesTheMoveTooFastIsRefusedAndMarked) {
  test::application();
  // Feasible at first: 0 -> 0.5 rad in 1 s, blends of 30 rad/s^2 within the force range.
  const hw::TrajectorySpec start = viaPoints({0.0, 1.0, 1.5}, {0.0, 0.5, 0.5}, 30.0);
  ShownDesigner shown(start);
  TrajectoryDesigner& designer = shown.designer;
  ASSERT_TRUE(designer.feasible()) << designer.statusText().toStdString();
  // Dragged to t = 0.4 s: about 1.4 rad/s, beyond 3.5 cm/s of actuator travel.
  shown.drag(gammaPixel(*shown.gamma, 1.0, 0.5), gammaPixel(*shown.gamma, 0.4, 0.5), 6);
  const auto [dt, dgamma] = pixelWorth(*shown.gamma);
  EXPECT_NEAR(designer.spec().times[1], 0.4, dt);
  EXPECT_FALSE(designer.feasible());
  EXPECT_NE(designer.report().reason.find("velocity"), std::string::npos)
      << designer.report().reason;
  EXPECT_GT(designer.report().time, 0.0);
  EXPECT_LT(designer.report().time, designer.spec().times[1]);
  EXPECT_TRUE(designer.statusText().startsWith(QStringLiteral("Refused: t = ")));
  designer.grab().save(
      QString::fromStdString(test::screenshotPath("trajectoryDesigner_dragRefused.png")));
  designer.undoStack()->undo();
  EXPECT_TRUE(designer.feasible());
  EXPECT_EQ(trajectoryToJson(designer.spec()), trajectoryToJson(start));
}

TEST(TrajectoryDesigner, SavedMovesLoadBackUnchangedForEveryKind) {
  test::application();
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  RiggedDesigner a;
  RiggedDesigner b;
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
  RiggedDesigner designer;
  EXPECT_THROW(designer.loadFromFile(QStringLiteral("/nonexistent/move.json")), std::runtime_error);
}

}  // namespace
}  // namespace rigbench::widgets
