#include "app/gui/calibrationMenu.h"

#include <exception>

#include <QAction>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QPointer>

#include "app/gui/identificationWizard.h"
#include "app/gui/kinematicCalibrationWizard.h"
#include "app/gui/sensorCalibrationWizard.h"
#include "widgets/nonModalDialogs.h"

namespace rigbench::app {

namespace {

template <typename Wizard>
QWidget* openOne(QMainWindow& window, const CalibrationMenuHooks& hooks) {
  if (auto* open = window.findChild<Wizard*>()) {
    open->show();
    open->raise();
    open->activateWindow();
    return open;
  }
  auto* wizard = new Wizard(hooks.rig(), &window);
  wizard->setAttribute(Qt::WA_DeleteOnClose);
  // A wizard is a window of its own: F12 / Esc reach the application-wide stop keys, and the
  // window's stop button and tool bar stay clickable (non-modal).
  wizard->setWindowFlag(Qt::Window, true);
  if (hooks.emergencyStop != nullptr) {
    QObject::connect(hooks.emergencyStop, &QAction::triggered, wizard, &Wizard::emergencyStop);
  }
  wizard->show();
  return wizard;
}

}  // namespace

QWidget* openCalibrationWizard(QMainWindow& window, const CalibrationMenuHooks& hooks,
                               const QString& which) {
  const QString busy = hooks.busy ? hooks.busy() : QString();
  if (!busy.isEmpty()) {
    widgets::showMessage(&window, QMessageBox::Warning, QStringLiteral("Calibration"),
                         QStringLiteral("No calibration now: ") + busy);
    return nullptr;
  }
  if (which == QStringLiteral("kinematic")) {
    return openOne<KinematicCalibrationWizard>(window, hooks);
  }
  if (which == QStringLiteral("sensors")) return openOne<SensorCalibrationWizard>(window, hooks);
  if (which == QStringLiteral("identification")) {
    return openOne<IdentificationWizard>(window, hooks);
  }
  return nullptr;
}

QWidget* showCalibrationsInUse(QMainWindow& window, const CalibrationMenuHooks& hooks) {
  QString text;
  QMessageBox::Icon icon = QMessageBox::Information;
  try {
    text = QString::fromStdString(calibrationsInUseReport(hooks.rig()));
  } catch (const std::exception& e) {
    text = QStringLiteral("The calibrations in use cannot be read: ") + QString::fromUtf8(e.what());
    icon = QMessageBox::Warning;
  }
  QMessageBox* box =
      widgets::showMessage(&window, icon, QStringLiteral("Calibrations in use"), text);
  // Wide enough for a parameter with its deviation on one line.
  if (box != nullptr)
    box->setStyleSheet(QStringLiteral("QLabel#qt_msgbox_label { min-width: 560px; }"));
  return box;
}

QMenu* addCalibrationMenu(QMainWindow& window, const CalibrationMenuHooks& hooks) {
  QMenu* menu = window.menuBar()->addMenu(QStringLiteral("&Calibration"));
  QMainWindow* w = &window;
  menu->addAction(QStringLiteral("&Kinematic calibration..."), w,
                  [w, hooks] { openCalibrationWizard(*w, hooks, QStringLiteral("kinematic")); });
  menu->addAction(QStringLiteral("&Sensor calibration and valve trim..."), w,
                  [w, hooks] { openCalibrationWizard(*w, hooks, QStringLiteral("sensors")); });
  menu->addSeparator();
  menu->addAction(QStringLiteral("&Identification..."), w, [w, hooks] {
    openCalibrationWizard(*w, hooks, QStringLiteral("identification"));
  });
  menu->addSeparator();
  menu->addAction(QStringLiteral("Calibrations in &use..."), w,
                  [w, hooks] { showCalibrationsInUse(*w, hooks); });
  return menu;
}

}  // namespace rigbench::app
