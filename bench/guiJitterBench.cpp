// Jitter of the 1 kHz control loop with the workbench window open next to the window closed,
// measured in one run on the simulated rig (wall clock, recorded, same settings as the GUI uses:
// normal priority, no memory lock, no pinning):
//
//   closed  the experiment through app::ExperimentSession (what `rigbench-cli run --realtime`
//           does): control thread, recorder pump, no window
//   open    the same experiment started from app::MainWindow: live plot redrawing at 30 Hz,
//           the whole-run plot, the status bar, the recorder, all on the GUI thread
//
// The window is drawn offscreen unless QT_QPA_PLATFORM is set (e.g. run it under xvfb-run with
// QT_QPA_PLATFORM=xcb to include a real X server).
//
//   guiJitterBench [seconds per phase, default 10]
#include <cstdio>
#include <cstdlib>
#include <string>

#include <sys/utsname.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QTemporaryDir>

#include "app/gui/mainWindow.h"
#include "app/session/experimentSession.h"
#include "app/session/rigBackends.h"
#include "hw/experiment.h"
#include "hw/trajectorySpec.h"

namespace {

using namespace rigbench;

void printRow(const char* name, const hw::ExperimentResult& r) {
  const hw::JitterStats& j = r.jitter;
  std::printf("  %-12s %8.1f %8.1f %8.1f %8.1f %8.1f %9llu %8llu\n", name, j.p50 * 1e6, j.p99 * 1e6,
              j.p999 * 1e6, j.max * 1e6, j.mean * 1e6, static_cast<unsigned long long>(r.overruns),
              static_cast<unsigned long long>(r.ticks));
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "guiJitterBench: seconds per phase must be > 0 (got '%s')\n", argv[1]);
    return 2;
  }
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication application(argc, argv);
  QTemporaryDir dir;
  app::MainWindowOptions options;
  options.databasePath = dir.filePath(QStringLiteral("runs.sqlite")).toStdString();
  options.settingsPath = dir.filePath(QStringLiteral("settings.ini")).toStdString();
  options.restoreSettings = false;
  app::MainWindow window(options);
  window.resize(1600, 1000);
  window.setRunDuration(seconds);
  window.setAsFastAsPossible(false);
  const hw::Experiment experiment = window.currentExperiment();  // the GUI's own settings

  utsname machine{};
  uname(&machine);
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf("guiJitterBench: %.1f s per phase at %.0f Hz on '%s', %s (platform %s)\n", seconds,
              experiment.loop.rateHz, experiment.backend.c_str(),
              toString(experiment.law.controller), qgetenv("QT_QPA_PLATFORM").constData());
  std::printf("machine: %s %s %s, load average %.2f at start\n", machine.sysname, machine.release,
              machine.machine, load[0]);

  // Phase 1: window closed.
  app::BackendOptions where;
  where.initialAngle = hw::makeTrajectory(experiment.trajectory)->sample(0.0).position;
  where.forceLoop = experiment.forceLoop;
  const std::unique_ptr<RigInterface> rig = app::makeBackend(experiment.backend, where);
  app::SessionOptions session;
  session.databasePath = options.databasePath;
  const app::SessionResult closed = app::ExperimentSession(experiment, *rig, session).run();

  // Phase 2: window open, the experiment started from the UI.
  window.show();
  QApplication::processEvents();
  if (!window.arm() || !window.start()) {
    std::fprintf(stderr, "guiJitterBench: the window refused to start: %s\n",
                 window.statusMessage().toStdString().c_str());
    return 1;
  }
  while (window.running()) QApplication::processEvents(QEventLoop::AllEvents, 10);
  const hw::ExperimentResult& open = *window.lastResult();

  std::printf("conditions: SCHED_FIFO %s / %s, mlockall %s / %s (closed / open)%s%s\n",
              closed.result.realtimeScheduling ? "granted" : "not asked or refused",
              open.realtimeScheduling ? "granted" : "not asked or refused",
              closed.result.memoryLocked ? "granted" : "not asked or refused",
              open.memoryLocked ? "granted" : "not asked or refused",
              open.warning.empty() ? "" : "; ", open.warning.c_str());
  std::printf("\nwake-up latency past the deadline [us]\n");
  std::printf("  %-12s %8s %8s %8s %8s %8s %9s %8s\n", "window", "p50", "p99", "p99.9", "max",
              "mean", "overruns", "ticks");
  printRow("closed", closed.result);
  printRow("open", open);
  const auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
  std::printf("  %-12s %8.2f %8.2f %8.2f %8.2f %8.2f\n", "open/closed",
              ratio(open.jitter.p50, closed.result.jitter.p50),
              ratio(open.jitter.p99, closed.result.jitter.p99),
              ratio(open.jitter.p999, closed.result.jitter.p999),
              ratio(open.jitter.max, closed.result.jitter.max),
              ratio(open.jitter.mean, closed.result.jitter.mean));
  std::uint64_t drops = 0;
  for (const hw::ConsumerDrops& d : open.drops) drops += d.drops;
  std::printf("\ntelemetry drops: closed %llu (recorder ring), open %llu (live plot + recorder)\n",
              static_cast<unsigned long long>(closed.recorderDrops),
              static_cast<unsigned long long>(drops));
  std::printf("outcomes: closed %s, open %s\n", hw::toString(closed.result.outcome),
              hw::toString(open.outcome));
  getloadavg(load, 3);
  std::printf("load average %.2f at the end\n", load[0]);
  return 0;
}
