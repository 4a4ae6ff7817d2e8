// Live plot figures: frame time of the live plot with 16 telemetry channels at 1 kHz over a 60 s
// window, drawn offscreen (QT_QPA_PLATFORM=offscreen unless set).
//
//   LivePlotFrame      one 25 Hz frame: 40 new samples through the telemetry ring, drained,
//                      decimated and painted incrementally (the time axis scrolls, with a full
//                      replot, every 15 s of data, i.e. every 375 frames; those are included)
//   LivePlotFullRender the whole widget (16 curves over 60 s, decimated) painted into a QImage,
//                      what a scroll, a resize or a screenshot costs
//
// The frame budget at 25 frames per second is 40 ms.
//
//   livePlotBench [--benchmark_filter=...]

#include <cmath>
#include <cstdint>
#include <memory>

#include <benchmark/benchmark.h>

#include <QApplication>
#include <QImage>
#include <QPainter>

#include "hw/telemetry.h"
#include "widgets/figureRenderer.h"
#include "widgets/livePlot.h"

namespace {

using namespace rigbench;
using namespace rigbench::widgets;

constexpr double kPeriod = 1e-3;  // 1 kHz
constexpr int kPerFrame = 40;     // 25 frames per second
constexpr double kWindowS = 60.0;

hw::TelemetrySample sampleAt(std::uint64_t tick) {
  const double t = static_cast<double>(tick) * kPeriod;
  hw::TelemetrySample s;
  s.time = t;
  s.tick = tick;
  s.desiredAngle = 0.1 * std::sin(2.0 * M_PI * 0.5 * t);
  s.angle = s.desiredAngle + 0.002 * std::sin(2.0 * M_PI * 7.0 * t);
  s.desiredVelocity = 0.1 * M_PI * std::cos(M_PI * t);
  s.velocity = s.desiredVelocity + 0.01 * std::sin(2.0 * M_PI * 40.0 * t);
  s.desiredAcceleration = -0.1 * M_PI * M_PI * std::sin(M_PI * t);
  s.torque = 20.0 * std::sin(2.0 * M_PI * 1.3 * t) + std::sin(2.0 * M_PI * 90.0 * t);
  s.forceCommand = {200.0 + 50.0 * std::sin(3.0 * t), 200.0 - 50.0 * std::sin(3.0 * t)};
  s.sensedForce = {s.forceCommand[0] - 2.0 * std::sin(2.0 * M_PI * 60.0 * t),
                   s.forceCommand[1] + 1.5 * std::sin(2.0 * M_PI * 55.0 * t)};
  s.lvdt = {0.003 + 1e-4 * std::sin(t), 0.003 - 1e-4 * std::sin(t)};
  s.contact = std::fmod(t, 2.0) > 1.0;
  return s;
}

/// A shown live plot of 16 channels over 60 s, fed through its own telemetry ring and filled with
/// a full window of data.
struct Fixture {
  hw::Telemetry telemetry;
  LivePlot plot;
  std::uint64_t tick = 0;

  Fixture() {
    plot.attach(telemetry);
    plot.setRefreshing(false);
    plot.setWindowSeconds(kWindowS);
    std::vector<LiveChannel> channels = allLiveChannels();
    channels.resize(16);  // all but the two 0/1 flags
    plot.setChannels(channels);
    plot.resize(1600, 1200);
    plot.show();
    QApplication::processEvents();
    while (static_cast<double>(tick) * kPeriod < kWindowS) frame();
    QApplication::processEvents();
  }

  void frame() {
    for (int i = 0; i < kPerFrame; ++i) telemetry.push(sampleAt(tick++));
    plot.poll();
  }
};

void LivePlotFrame(benchmark::State& state) {
  Fixture f;
  const std::size_t replotsBefore = f.plot.fullReplots();
  std::int64_t frames = 0;
  for (auto _ : state) {
    f.frame();
    ++frames;
  }
  state.counters["drops"] = static_cast<double>(f.plot.drops());
  state.counters["full_replots"] = static_cast<double>(f.plot.fullReplots() - replotsBefore);
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["points_per_curve"] =
      static_cast<double>(f.plot.curvePointCount(LiveChannel::Torque));
  state.counters["samples_per_curve"] = static_cast<double>(f.plot.bufferedSamples());
}
BENCHMARK(LivePlotFrame)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void LivePlotFullRender(benchmark::State& state) {
  Fixture f;
  QImage image(f.plot.size(), QImage::Format_ARGB32_Premultiplied);
  for (auto _ : state) {
    f.frame();
    QPainter painter(&image);
    f.plot.render(&painter);
    benchmark::DoNotOptimize(image.constBits());
  }
  state.counters["points_per_curve"] =
      static_cast<double>(f.plot.curvePointCount(LiveChannel::Torque));
}
BENCHMARK(LivePlotFullRender)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  ensureGuiApplication();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
