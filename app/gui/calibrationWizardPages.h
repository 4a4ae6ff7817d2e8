#pragma once
/// @file calibrationWizardPages.h
/// What the Calibration menu's wizards (kinematic, sensors, identification) share: the settings
/// page that starts the procedure on Next, the run page, the procedure on a worker thread with
/// its progress poll, the result page's parameter table and save row, the save/refuse logic and
/// the status texts. Each wizard keeps its own settings, procedure and result. GUI thread only.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <QObject>
#include <QString>
#include <QStringList>
#include <QWizardPage>

#include "db/runTypes.h"

class QFormLayout;
class QHBoxLayout;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QThread;
class QTimer;
class QVBoxLayout;

namespace rigbench::app {

inline QString q(const std::string& s) { return QString::fromStdString(s); }

/// A selectable label that wraps (a wizard's subtitle is clipped at one line).
QLabel* wrappedLabel(const QString& text = {});
/// A wrapped label for refusals: dark red, bold.
QLabel* refusalLabel();
/// Shows `text` in the label's plain style.
void showPlain(QLabel* label, const QString& text);
/// Shows `text` in dark red (bold when `bold`).
void showRefusal(QLabel* label, const QString& text, bool bold = false);

/// The run page's message when the procedure ended without a result: "Nothing was <what> or
/// saved: <error>" and how to go on. `what`: "fitted", "identified".
QString nothingDoneText(const QString& what, const std::string& error);

/// The procedure on a worker thread: one at a time; `ended` runs on the GUI thread once the work
/// returned and its thread is joined; `poll` (if any) every `pollMs` while it runs.
class WizardWorkerRun : public QObject {
 public:
  explicit WizardWorkerRun(QObject* parent = nullptr, int pollMs = 0,
                           std::function<void()> poll = {});
  /// Calls cancel() first when running: see stop().
  ~WizardWorkerRun() override;
  bool running() const { return thread_ != nullptr; }
  /// Starts `work` (throws std::logic_error when one is running).
  void start(std::function<void()> work, std::function<void()> ended);
  /// Cancels (the caller's signal to the work) and waits for the thread; `ended` is not called.
  void stop(const std::function<void()>& cancel);

 private:
  void finished();

  QThread* thread_ = nullptr;
  QTimer* poll_ = nullptr;
  std::function<void()> ended_;
  std::uint64_t generation_ = 0;  // of the work started last
};

/// The settings page: a description, the settings' form, an information line (the caller's),
/// the refusal; Next starts the procedure (`start` returns false with the reason, shown).
class WizardSettingsPage : public QWizardPage {
 public:
  WizardSettingsPage(const QString& title, const QString& description, QFormLayout* form,
                     QLabel* information, std::function<bool(QString*)> start);
  QLabel* errorLabel() const { return error_; }
  /// Called when the page is shown (e.g. to describe the run the settings make).
  void setOnShow(std::function<void()> onShow) { onShow_ = std::move(onShow); }
  void initializePage() override;
  bool validatePage() override;

 private:
  QLabel* error_ = nullptr;
  std::function<bool(QString*)> start_;
  std::function<void()> onShow_;
};

/// The run page: an optional description, a progress bar (busy, i.e. without a range, while the
/// procedure runs, unless `determinate`) and the run's message. Next is enabled by `complete`.
class WizardRunPage : public QWizardPage {
 public:
  WizardRunPage(const QString& title, const QString& description, bool determinate,
                std::function<bool()> complete);
  QProgressBar* progressBar() const { return progress_; }
  QLabel* messageLabel() const { return message_; }
  /// Back to the settings (e.g. to abort the run).
  void setOnBack(std::function<void()> onBack) { onBack_ = std::move(onBack); }
  /// The procedure started or ended: the busy bar and Next follow.
  void changed(bool running);
  bool isComplete() const override { return complete_(); }
  void cleanupPage() override;

 private:
  bool determinate_;
  QProgressBar* progress_ = nullptr;
  QLabel* message_ = nullptr;
  std::function<bool()> complete_;
  std::function<void()> onBack_;
};

/// The result page: `onShow` fills it when it is shown.
class WizardResultPage : public QWizardPage {
 public:
  WizardResultPage(const QString& title, std::function<void()> onShow);
  void initializePage() override;

 private:
  std::function<void()> onShow_;
};

/// The result page's table of values: read-only, no row numbers, columns sized to their text.
QTableWidget* parameterTable(int rows, const QStringList& headers);
/// Fills row `row` with `cells` (in red when `poor`).
void setTableRow(QTableWidget* table, int row, const QStringList& cells, bool poor = false);

/// The result page's save row: "Name", the name, the save button; `status` below it says what
/// was saved or why not. The caller may add widgets to `row`.
struct WizardSaveRow {
  QHBoxLayout* row = nullptr;
  QLineEdit* name = nullptr;
  QPushButton* save = nullptr;
  QLabel* status = nullptr;
};
/// Adds the row and its status line to `layout`.
WizardSaveRow addSaveRow(QVBoxLayout* layout, const QString& namePlaceholder,
                         const QString& saveText);

/// Saves once: `store` (throws with the reason) returns the new id; the status then says
/// `saved(id)` and the button is disabled; a throw shows its message in red and returns 0.
db::ParameterSetId saveOnce(const WizardSaveRow& row,
                            const std::function<db::ParameterSetId()>& store,
                            const std::function<QString(db::ParameterSetId)>& saved);

}  // namespace rigbench::app
