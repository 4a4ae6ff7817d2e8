#include "app/gui/calibrationWizardPages.h"

#include <cstdint>
#include <exception>
#include <stdexcept>
#include <utility>

#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>

namespace rigbench::app {

namespace {
const QString kRefusalColour = QStringLiteral("color: #b00000");
}  // namespace

QLabel* wrappedLabel(const QString& text) {
  auto* label = new QLabel(text);
  label->setWordWrap(true);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

QLabel* refusalLabel() {
  QLabel* label = wrappedLabel();
  label->setStyleSheet(kRefusalColour + QStringLiteral("; font-weight: bold"));
  return label;
}

void showPlain(QLabel* label, const QString& text) {
  label->setStyleSheet(QString());
  label->setText(text);
}

void showRefusal(QLabel* label, const QString& text, bool bold) {
  label->setStyleSheet(bold ? kRefusalColour + QStringLiteral("; font-weight: bold")
                            : kRefusalColour);
  label->setText(text);
}

QString nothingDoneText(const QString& what, const std::string& error) {
  return QStringLiteral(
             "Nothing was %1 or saved: %2\nGo Back to change the settings and run "
             "again.")
      .arg(what, q(error));
}

// -- the worker ----------------------------------------------------------------------------------

WizardWorkerRun::WizardWorkerRun(QObject* parent, int pollMs, std::function<void()> poll)
    : QObject(parent) {
  if (poll) {
    poll_ = new QTimer(this);
    poll_->setInterval(pollMs);
    connect(poll_, &QTimer::timeout, this, std::move(poll));
  }
}

WizardWorkerRun::~WizardWorkerRun() { stop({}); }

void WizardWorkerRun::start(std::function<void()> work, std::function<void()> ended) {
  if (running()) throw std::logic_error("WizardWorkerRun::start: a procedure is running");
  ended_ = std::move(ended);
  thread_ = QThread::create(std::move(work));
  // Queued to this (GUI) thread: ended_ runs once the work returned. The generation drops the
  // end of a work that stop() already joined, should it arrive after a new start().
  const std::uint64_t generation = ++generation_;
  connect(thread_, &QThread::finished, this, [this, generation] {
    if (generation == generation_) finished();
  });
  thread_->start();
  if (poll_ != nullptr) poll_->start();
}

void WizardWorkerRun::stop(const std::function<void()>& cancel) {
  if (thread_ == nullptr) return;
  if (cancel) cancel();
  if (poll_ != nullptr) poll_->stop();
  thread_->wait();
  delete thread_;
  thread_ = nullptr;
  ended_ = nullptr;
  ++generation_;
}

void WizardWorkerRun::finished() {
  if (thread_ == nullptr) return;  // stopped meanwhile
  if (poll_ != nullptr) poll_->stop();
  thread_->wait();
  delete thread_;
  thread_ = nullptr;
  std::function<void()> ended = std::move(ended_);
  ended_ = nullptr;
  if (ended) ended();
}

// -- pages ---------------------------------------------------------------------------------------

WizardSettingsPage::WizardSettingsPage(const QString& title, const QString& description,
                                       QFormLayout* form, QLabel* information,
                                       std::function<bool(QString*)> start)
    : start_(std::move(start)) {
  setTitle(title);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(wrappedLabel(description));
  layout->addLayout(form);
  if (information != nullptr) layout->addWidget(information);
  error_ = refusalLabel();
  layout->addWidget(error_);
  layout->addStretch(1);
}

void WizardSettingsPage::initializePage() {
  if (onShow_) onShow_();
}

bool WizardSettingsPage::validatePage() {
  QString error;
  if (!start_(&error)) {
    error_->setText(error);
    return false;
  }
  error_->clear();
  return true;
}

WizardRunPage::WizardRunPage(const QString& title, const QString& description, bool determinate,
                             std::function<bool()> complete)
    : determinate_(determinate), complete_(std::move(complete)) {
  setTitle(title);
  auto* layout = new QVBoxLayout(this);
  if (!description.isEmpty()) layout->addWidget(wrappedLabel(description));
  progress_ = new QProgressBar;
  if (determinate_) {
    progress_->setRange(0, 1000);
    progress_->setValue(0);
    progress_->setTextVisible(true);
  } else {
    progress_->setRange(0, 0);  // the procedure reports no progress of its own
  }
  layout->addWidget(progress_);
  message_ = wrappedLabel();
  layout->addWidget(message_);
  layout->addStretch(1);
}

void WizardRunPage::changed(bool running) {
  if (!determinate_) {
    progress_->setRange(0, running ? 0 : 1);
    progress_->setValue(running ? 0 : 1);
  }
  emit completeChanged();
}

void WizardRunPage::cleanupPage() {
  if (onBack_) onBack_();
}

// -- the result ----------------------------------------------------------------------------------

WizardResultPage::WizardResultPage(const QString& title, std::function<void()> onShow)
    : onShow_(std::move(onShow)) {
  setTitle(title);
}

void WizardResultPage::initializePage() {
  if (onShow_) onShow_();
}

QTableWidget* parameterTable(int rows, const QStringList& headers) {
  auto* table = new QTableWidget(rows, headers.size());
  table->setHorizontalHeaderLabels(headers);
  table->verticalHeader()->setVisible(false);
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table->horizontalHeader()->setStretchLastSection(true);
  return table;
}

void setTableRow(QTableWidget* table, int row, const QStringList& cells, bool poor) {
  for (int c = 0; c < cells.size(); ++c) {
    auto* item = new QTableWidgetItem(cells[c]);
    if (poor) item->setForeground(QColor(0xb0, 0, 0));
    table->setItem(row, c, item);
  }
}

WizardSaveRow addSaveRow(QVBoxLayout* layout, const QString& namePlaceholder,
                         const QString& saveText) {
  WizardSaveRow r;
  r.row = new QHBoxLayout;
  r.row->addWidget(new QLabel(QStringLiteral("Name")));
  r.name = new QLineEdit;
  r.name->setPlaceholderText(namePlaceholder);
  r.row->addWidget(r.name, 1);
  r.save = new QPushButton(saveText);
  r.row->addWidget(r.save);
  layout->addLayout(r.row);
  r.status = wrappedLabel();
  layout->addWidget(r.status);
  return r;
}

db::ParameterSetId saveOnce(const WizardSaveRow& row,
                            const std::function<db::ParameterSetId()>& store,
                            const std::function<QString(db::ParameterSetId)>& saved) {
  try {
    const db::ParameterSetId id = store();
    showPlain(row.status, saved(id));
    row.save->setEnabled(false);
    return id;
  } catch (const std::exception& e) {
    showRefusal(row.status, q(e.what()));
    return 0;
  }
}

}  // namespace rigbench::app
