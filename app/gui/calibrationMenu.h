#pragma once
/// @file calibrationMenu.h
/// The workbench's Calibration menu: opens the kinematic calibration, the sensor calibration and
/// valve trim, and the identification wizards, each non-modal (one of each at a time), on the
/// backend and database the window uses, with the window's emergency stop wired to the run a
/// wizard has going; and shows the calibrations in use on the rig (one of each kind).

#include <functional>

#include <QString>

#include "app/gui/calibrationWizardProcedures.h"

class QAction;
class QMainWindow;
class QMenu;
class QWidget;

namespace rigbench::app {

/// What the menu needs from the window.
struct CalibrationMenuHooks {
  /// The backend, database and rig of the next wizard (read when one is opened).
  std::function<WizardRig()> rig;
  /// Why no wizard may run now (the window's own run is armed or running), or empty.
  std::function<QString()> busy;
  /// The window's emergency stop: each wizard's run trips when it triggers.
  QAction* emergencyStop = nullptr;
};

/// Adds the menu to `window`'s menu bar. @return the menu.
QMenu* addCalibrationMenu(QMainWindow& window, const CalibrationMenuHooks& hooks);

/// Opens (or raises) the wizard of the menu entry: "kinematic", "sensors" or "identification".
/// @return the wizard, or nullptr when refused (the reason shown in a non-modal box).
QWidget* openCalibrationWizard(QMainWindow& window, const CalibrationMenuHooks& hooks,
                               const QString& which);

/// Shows the calibrations in use on the rig (calibrationsInUseReport) in a non-modal box.
/// @return the box.
QWidget* showCalibrationsInUse(QMainWindow& window, const CalibrationMenuHooks& hooks);

}  // namespace rigbench::app
