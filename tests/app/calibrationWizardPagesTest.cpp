// The calibration wizards' shared pages and worker (app/gui/calibrationWizardPages.h): the work
// runs on another thread and its end is reported on the GUI thread; a stop joins it without
// reporting; a save is stored once and a refused one says why and leaves Save enabled.
#include <atomic>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QThread>
#include <QVBoxLayout>
#include <QWidget>

#include "app/gui/calibrationWizardPages.h"

#include "tests/app/wizardTestFixture.h"

namespace rigbench::app {
namespace {

using namespace wizardTest;  // NOLINT(google-build-using-namespace): the shared fixture

TEST(WizardWorkerRun, RunsTheWorkOnAnotherThreadAndReportsItsEndOnTheGuiThread) {
  application();
  std::atomic<int> polls{0};
  WizardWorkerRun run(nullptr, 5, [&polls] { ++polls; });
  std::atomic<bool> release{false};
  std::thread::id worker;
  bool endedOnGui = false;
  int ended = 0;
  run.start(
      [&] {
        worker = std::this_thread::get_id();
        while (!release.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      },
      [&] {
        ++ended;
        endedOnGui = QThread::currentThread() == QApplication::instance()->thread();
      });
  EXPECT_TRUE(run.running());
  EXPECT_THROW(run.start([] {}, [] {}), std::logic_error);  // one at a time
  ASSERT_TRUE(waitUntil([&] { return polls.load() >= 2; }, 5000));
  release.store(true);
  ASSERT_TRUE(waitUntil([&] { return ended > 0; }, 5000));
  EXPECT_FALSE(run.running());
  EXPECT_EQ(ended, 1);
  EXPECT_TRUE(endedOnGui);
  EXPECT_NE(worker, std::this_thread::get_id());
  const int pollsAtEnd = polls.load();
  waitUntil([] { return false; }, 50);
  EXPECT_EQ(polls.load(), pollsAtEnd);  // the poll stops with the work
}

TEST(WizardWorkerRun, StopCancelsAndJoinsTheWorkWithoutReportingItsEnd) {
  application();
  WizardWorkerRun run;
  std::atomic<bool> cancelled{false};
  int ended = 0;
  run.start(
      [&cancelled] {
        while (!cancelled.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      },
      [&ended] { ++ended; });
  run.stop([&cancelled] { cancelled.store(true); });
  EXPECT_FALSE(run.running());
  // A new work at once: the stopped one's end (queued, if any) is not taken for its end.
  std::atomic<bool> release{false};
  int endedAgain = 0;
  run.start(
      [&release] {
        while (!release.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      },
      [&endedAgain] { ++endedAgain; });
  waitUntil([] { return false; }, 50);  // a queued end, if any, would arrive now
  EXPECT_EQ(ended, 0);
  EXPECT_EQ(endedAgain, 0);
  EXPECT_TRUE(run.running());
  release.store(true);
  ASSERT_TRUE(waitUntil([&] { return endedAgain > 0; }, 5000));
  EXPECT_EQ(endedAgain, 1);
}

TEST(WizardSaveRow, SavesOnceAndARefusedSaveSaysWhyAndStaysEnabled) {
  application();
  QWidget page;
  auto* layout = new QVBoxLayout(&page);
  const WizardSaveRow row =
      addSaveRow(layout, QStringLiteral("kinematic <date>"), QStringLiteral("Save calibration"));
  EXPECT_EQ(row.name->placeholderText(), QStringLiteral("kinematic <date>"));
  EXPECT_EQ(row.save->text(), QStringLiteral("Save calibration"));

  const db::ParameterSetId refused = saveOnce(
      row, []() -> db::ParameterSetId { throw std::runtime_error("database is read-only"); },
      [](db::ParameterSetId) { return QStringLiteral("never"); });
  EXPECT_EQ(refused, 0);
  EXPECT_EQ(row.status->text(), QStringLiteral("database is read-only"));
  EXPECT_TRUE(row.status->styleSheet().contains(QStringLiteral("#b00000")));
  EXPECT_TRUE(row.save->isEnabled());

  const db::ParameterSetId saved = saveOnce(
      row, [] { return db::ParameterSetId{7}; },
      [](db::ParameterSetId id) { return QStringLiteral("Saved as calibration %1.").arg(id); });
  EXPECT_EQ(saved, 7);
  EXPECT_EQ(row.status->text(), QStringLiteral("Saved as calibration 7."));
  EXPECT_TRUE(row.status->styleSheet().isEmpty());
  EXPECT_FALSE(row.save->isEnabled());
}

TEST(WizardTexts, NothingDoneSaysWhatWasNotDoneWhyAndHowToGoOn) {
  EXPECT_EQ(nothingDoneText(QStringLiteral("fitted"), "the LVDT did not follow the stroke"),
            QStringLiteral("Nothing was fitted or saved: the LVDT did not follow the stroke\nGo "
                           "Back to change the settings and run again."));
}

}  // namespace
}  // namespace rigbench::app
