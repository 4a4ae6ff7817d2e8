#include "app/gui/emergencyStopKeys.h"

#include <QCoreApplication>
#include <QEvent>
#include <QKeyEvent>

namespace rigbench::app {

EmergencyStopKeys::EmergencyStopKeys(QObject* parent) : QObject(parent) {
  QCoreApplication::instance()->installEventFilter(this);
}

EmergencyStopKeys::~EmergencyStopKeys() {
  if (QCoreApplication* app = QCoreApplication::instance()) app->removeEventFilter(this);
}

bool EmergencyStopKeys::isStopKey(int key) { return key == Qt::Key_Escape || key == Qt::Key_F12; }

bool EmergencyStopKeys::eventFilter(QObject* watched, QEvent* event) {
  const QEvent::Type type = event->type();
  if (type != QEvent::ShortcutOverride && type != QEvent::KeyPress) {
    return QObject::eventFilter(watched, event);
  }
  auto* key = static_cast<QKeyEvent*>(event);
  if (!isStopKey(key->key())) return QObject::eventFilter(watched, event);
  if (type == QEvent::ShortcutOverride) {
    // Claimed here, so that no shortcut (a dialog's Esc, a blocked window's action) takes it;
    // the key press that follows is the stop.
    key->accept();
    return true;
  }
  // Consumed at its first receiver (the window, or the focus widget), so one press is one stop;
  // a held key's auto-repeat is not a new press.
  if (!key->isAutoRepeat()) emit pressed();
  key->accept();
  return true;
}

}  // namespace rigbench::app
