#include "widgets/nonModalDialogs.h"

#include <utility>

#include <QFileDialog>
#include <QInputDialog>

namespace rigbench::widgets {

namespace {

template <typename Dialog>
Dialog* unblocking(Dialog* dialog) {
  dialog->setWindowModality(Qt::NonModal);
  dialog->setModal(false);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  return dialog;
}

}  // namespace

QMessageBox* showMessage(QWidget* parent, QMessageBox::Icon icon, const QString& title,
                         const QString& text) {
  auto* box = unblocking(new QMessageBox(icon, title, text, QMessageBox::Ok, parent));
  box->show();
  return box;
}

QWidget* askFile(QWidget* parent, bool save, const QString& title, const QString& start,
                 const QString& filter, std::function<void(const QString&)> chosen) {
  auto* dialog = unblocking(new QFileDialog(parent, title, start, filter));
  dialog->setAcceptMode(save ? QFileDialog::AcceptSave : QFileDialog::AcceptOpen);
  dialog->setFileMode(save ? QFileDialog::AnyFile : QFileDialog::ExistingFile);
  // Qt's own dialog: a platform's native one may be modal whatever is asked of it.
  dialog->setOption(QFileDialog::DontUseNativeDialog);
  QObject::connect(dialog, &QFileDialog::fileSelected, dialog,
                   [chosen = std::move(chosen)](const QString& path) {
                     if (!path.isEmpty()) chosen(path);
                   });
  dialog->show();
  return dialog;
}

QWidget* askText(QWidget* parent, const QString& title, const QString& label,
                 std::function<void(const QString&)> entered) {
  auto* dialog = unblocking(new QInputDialog(parent));
  dialog->setWindowTitle(title);
  dialog->setLabelText(label);
  dialog->setInputMode(QInputDialog::TextInput);
  QObject::connect(dialog, &QInputDialog::textValueSelected, dialog,
                   [entered = std::move(entered)](const QString& text) {
                     if (!text.isEmpty()) entered(text);
                   });
  dialog->show();
  return dialog;
}

}  // namespace rigbench::widgets
