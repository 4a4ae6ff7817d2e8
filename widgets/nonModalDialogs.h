#pragma once
/// @file nonModalDialogs.h
/// Message boxes, file and text prompts that block no window. On a rig console the emergency-stop
/// button must stay clickable whatever is open; a modal dialog (QDialog::exec, the static
/// QFileDialog / QMessageBox / QInputDialog helpers) would swallow every click on the main window.
/// Each dialog here is shown, deletes itself when closed and hands its answer to a callback.

#include <functional>

#include <QMessageBox>
#include <QString>

class QWidget;

namespace rigbench::widgets {

/// Shows a message box (OK only) and returns at once. @return the box (deleted when closed).
QMessageBox* showMessage(QWidget* parent, QMessageBox::Icon icon, const QString& title,
                         const QString& text);

/// Asks for a file to open (save = false) or to write (save = true: asks before overwriting);
/// `chosen` is called with the path once one is accepted, never on Cancel.
/// @return the dialog (deleted when closed).
QWidget* askFile(QWidget* parent, bool save, const QString& title, const QString& start,
                 const QString& filter, std::function<void(const QString&)> chosen);

/// Asks for a line of text; `entered` is called with it on OK (not on Cancel).
/// @return the dialog (deleted when closed).
QWidget* askText(QWidget* parent, const QString& title, const QString& label,
                 std::function<void(const QString&)> entered);

}  // namespace rigbench::widgets
