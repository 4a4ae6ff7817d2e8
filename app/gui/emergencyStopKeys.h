#pragma once
/// @file emergencyStopKeys.h
/// The emergency-stop keys (Esc, F12) for the whole application: an event filter on qApp that
/// sees every key before the focused widget of any window does, a modal dialog's included (Qt
/// ignores a blocked window's shortcuts, even application-wide ones, while a dialog is modal).

#include <QObject>

class QEvent;

namespace rigbench::app {

class EmergencyStopKeys : public QObject {
  Q_OBJECT
 public:
  /// Installs itself on QCoreApplication::instance() (removed when destroyed).
  explicit EmergencyStopKeys(QObject* parent = nullptr);
  ~EmergencyStopKeys() override;

  /// True for the stop keys: Esc and F12, with or without modifiers.
  static bool isStopKey(int key);

 signals:
  /// A stop key went down (auto-repeat ignored), in whatever window had the focus.
  void pressed();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
};

}  // namespace rigbench::app
