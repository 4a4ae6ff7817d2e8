// The workbench's whole-run plot (app/gui/runPlot): the cost of one refresh (the 40 ms GUI tick)
// as the run grows to 10 minutes at 1 kHz (600,000 samples x 6 curves), offscreen.
// Prints ms per refresh at 10 s, 1 min and 10 min of history: flat when drawing is bounded.
#include <chrono>
#include <cmath>
#include <cstdio>

#include <QApplication>

#include "app/gui/runPlot.h"

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  rigbench::app::RunPlot plot;
  plot.resize(1200, 700);
  plot.show();
  std::size_t k = 0;
  auto add = [&](std::size_t n) {
    for (std::size_t i = 0; i < n; ++i, ++k) {
      rigbench::hw::TelemetrySample s;
      s.time = static_cast<double>(k) * 1e-3;
      s.desiredAngle = 0.5 * std::sin(0.7 * s.time);
      s.angle = s.desiredAngle + 1e-3 * std::sin(90.0 * s.time);
      s.forceCommand = {300.0 * std::sin(3.0 * s.time), -300.0 * std::sin(3.0 * s.time)};
      s.sensedForce = s.forceCommand;
      plot.append(s);
    }
  };
  std::printf("history [s]  ms per refresh (40 new samples each, mean of 50)\n");
  for (std::size_t history : {10000u, 60000u, 600000u}) {
    add(history - k);
    plot.refresh();
    const auto start = std::chrono::steady_clock::now();
    for (int r = 0; r < 50; ++r) {
      add(40);
      plot.refresh();
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        50.0;
    std::printf("%10.0f  %8.3f\n", static_cast<double>(history) * 1e-3, ms);
  }
  return 0;
}
