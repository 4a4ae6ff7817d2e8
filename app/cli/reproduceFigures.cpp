#include "app/cli/reproduceFigures.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "sim/hydraulicDamping.h"
#include "sim/valveHysteresis.h"

namespace rigbench::cli {

namespace {

using widgets::FigurePanel;
using widgets::FigureSeries;
using widgets::FigureSpec;
constexpr double kPi = 3.141592653589793;

FigureSeries series(std::string name, std::vector<double> x, std::vector<double> y,
                    FigureSeries::Style style = FigureSeries::Style::Line) {
  FigureSeries s;
  s.name = std::move(name);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = style;
  return s;
}

// Desired and actual force of a simulated record.
std::vector<FigureSeries> desiredVsActual(const sim::Record& r) {
  return {series("desired F_des", r.time, r.command, FigureSeries::Style::Dashed),
          series("actual F_s", r.time, r.force)};
}

ReportFigure staticForce(const sim::ActuatorConfig& config) {
  const double full = 2.0 * config.controller.currentLimit;
  const sim::Record push = sim::simulate(
      config, sim::ForceLoop::OpenLoop, [&](double t) { return t >= 0.02 ? full : 0.0; }, 0.3);
  const sim::Record pull = sim::simulate(
      config, sim::ForceLoop::OpenLoop, [&](double t) { return t >= 0.02 ? -full : 0.0; }, 0.3);
  FigureSpec f;
  f.title = "A1, A2: force at full valve opening, piston locked (open loop)";
  f.xLabel = "time [s]";
  f.yLabel = "sensed force F_s [N]";
  f.series = {
      series("valve fully open, pushing", push.time, push.force),
      series("valve fully open, pulling", pull.time, pull.force, FigureSeries::Style::Dashed)};
  return {"a01_a02_static_force", "A1-A2", f};
}

ReportFigure frequencyResponse(const sim::ActuatorConfig& config) {
  std::vector<double> hz;
  for (double f = 2.0; f <= 400.0; f *= 1.35) hz.push_back(f);
  auto gainsDb = [&](sim::ForceLoop loop, double amplitude) {
    std::vector<double> db;
    const double reference = sim::sineGain(config, loop, amplitude, hz.front());
    for (double f : hz) {
      db.push_back(20.0 * std::log10(sim::sineGain(config, loop, amplitude, f) / reference));
    }
    return db;
  };
  FigureSpec f;
  f.title = "A3-A6: force frequency response, piston locked (normalised at 2 Hz)";
  f.xLabel = "frequency [Hz]";
  f.yLabel = "gain [dB]";
  f.logX = true;
  f.series = {
      series("open loop, 0.02 A", hz, gainsDb(sim::ForceLoop::OpenLoop, 0.02),
             FigureSeries::Style::Dots),
      series("closed loop K_f = 2.44, 20 N", hz, gainsDb(sim::ForceLoop::Proportional, 20.0)),
      series("closed loop K_f = 2.44, 120 N", hz, gainsDb(sim::ForceLoop::Proportional, 120.0),
             FigureSeries::Style::Dashed),
      series("closed loop K_f = 2.44, 510 N", hz, gainsDb(sim::ForceLoop::Proportional, 510.0),
             FigureSeries::Style::Dots)};
  // The -3 dB line the bandwidths are read against.
  f.series.push_back(
      series("-3 dB", {hz.front(), hz.back()}, {-3.0, -3.0}, FigureSeries::Style::Dashed));
  return {"a03_a06_frequency_response", "A3-A6", f};
}

ReportFigure limitCycle(const sim::ActuatorConfig& config, double onsetGain) {
  auto pulse = [](double t) { return t < 0.005 ? 20.0 : 0.0; };
  sim::ActuatorConfig onset = config;
  onset.controller.kf = onsetGain;
  const sim::Record nominal = sim::simulate(config, sim::ForceLoop::Proportional, pulse, 0.4);
  const sim::Record atOnset = sim::simulate(onset, sim::ForceLoop::Proportional, pulse, 0.4);
  char label[64];
  std::snprintf(label, sizeof label, "K_f = %.2f (onset)", onsetGain);
  FigureSpec f;
  f.title = "A7-A9: response to a 5 ms, 20 N command pulse, proportional loop";
  f.xLabel = "time [s]";
  f.yLabel = "sensed force F_s [N]";
  f.series = {series("K_f = 2.44 (nominal)", nominal.time, nominal.force),
              series(label, atOnset.time, atOnset.force, FigureSeries::Style::Dashed)};
  return {"a07_a09_limit_cycle", "A7-A9", f};
}

ReportFigure leadLagStep(const sim::ActuatorConfig& config) {
  const sim::StepMetrics step = sim::forceStep(config, sim::ForceLoop::LeadLag, 200.0);
  FigureSpec f;
  f.title = "A10-A14: 200 N step, lead-lag force loop (thesis Fig. 2.18)";
  f.xLabel = "time [s]";
  f.yLabel = "force [N]";
  f.series = desiredVsActual(step.record);
  return {"a10_a14_lead_lag_step", "A10-A14", f};
}

ReportFigure lowFrequency(const sim::ActuatorConfig& config) {
  const sim::Record r = sim::simulate(
      config, sim::ForceLoop::Proportional,
      [](double t) { return 100.0 * std::sin(2.0 * kPi * 0.5 * t); }, 4.0);
  FigureSpec f;
  f.title = "A15: 100 N, 0.5 Hz sinusoid, proportional loop";
  f.xLabel = "time [s]";
  f.yLabel = "force [N]";
  f.series = desiredVsActual(r);
  std::vector<double> error(r.force.size());
  for (std::size_t k = 0; k < error.size(); ++k) error[k] = r.command[k] - r.force[k];
  f.panels.push_back(FigurePanel{"error F_des - F_s [N]", {series("error", r.time, error)}, {}});
  return {"a15_low_frequency_error", "A15", f};
}

ReportFigure sinusoids(const sim::ActuatorConfig& config) {
  const sim::Record r20 = sim::simulate(
      config, sim::ForceLoop::Proportional,
      [](double t) { return 500.0 * std::sin(2.0 * kPi * 20.0 * t); }, 0.25);
  const sim::Record r63 = sim::simulate(
      config, sim::ForceLoop::Proportional,
      [](double t) { return 200.0 * std::sin(2.0 * kPi * 63.0 * t); }, 0.25);
  FigureSpec f;
  f.title = "A16: sinusoidal force commands, proportional loop (thesis Fig. 2.13)";
  f.xLabel = "time [s]";
  f.yLabel = "force, 20 Hz [N]";
  f.series = desiredVsActual(r20);
  f.panels.push_back(FigurePanel{"force, 63 Hz [N]", desiredVsActual(r63), {}});
  return {"a16_sinusoids", "A16", f};
}

ReportFigure dampingCurves(const sim::ActuatorConfig& config) {
  const sim::HydraulicDamping damping(config.damping, config.supplyPressure);
  std::vector<double> velocityCmPerS;
  for (double v = 0.0; v <= 3.5 + 1e-9; v += 0.05) velocityCmPerS.push_back(v);
  FigureSpec f;
  f.title = "A17: hydraulic damping force against piston velocity (thesis Fig. 2.9)";
  f.xLabel = "piston velocity v_p [cm/s]";
  f.yLabel = "damping force F_d [N]";
  for (std::size_t k = 0; k < config.damping.knotCount; k += 2) {
    const double opening = config.damping.openings[k];
    std::vector<double> force;
    for (double v : velocityCmPerS) force.push_back(damping.force(opening, v * 1e-2));
    char label[64];
    std::snprintf(label, sizeof label, "x_v = %.3g e-3 cm", opening * 1e5);
    f.series.push_back(series(label, velocityCmPerS, force));
  }
  return {"a17_damping_curves", "A17", f};
}

ReportFigure hysteresisLoops(const sim::ActuatorConfig& config) {
  sim::ValveHysteresis h(config.hysteresis);
  h.reset();
  const double span = config.controller.currentLimit;
  // Major loop from -span to span and back, then two partial reversals (minor loops).
  std::vector<double> path;
  auto sweep = [&](double from, double to) {
    const int n = 200;
    for (int k = 0; k <= n; ++k) path.push_back(from + (to - from) * k / n);
  };
  sweep(0.0, -span);
  sweep(-span, span);
  sweep(span, -span);
  std::vector<double> majorI, majorX, minorI, minorX;
  for (double i : path) {
    majorI.push_back(i);
    majorX.push_back(h.update(i) * 1e5);
  }
  path.clear();
  sweep(-span, 0.4 * span);
  sweep(0.4 * span, -0.3 * span);
  sweep(-0.3 * span, 0.4 * span);
  for (double i : path) {
    minorI.push_back(i);
    minorX.push_back(h.update(i) * 1e5);
  }
  FigureSpec f;
  f.title = "A18: valve hysteresis, major loop and a minor loop (thesis Fig. 2.8(b))";
  f.xLabel = "valve current i_v [A]";
  f.yLabel = "static valve position x~_v [1e-3 cm]";
  f.series = {series("major loop", majorI, majorX), series("minor loop (partial reversals)", minorI,
                                                           minorX, FigureSeries::Style::Dashed)};
  return {"a18_hysteresis", "A18", f};
}

}  // namespace

std::vector<ReportFigure> actuatorFigures(const sim::ActuatorConfig& config, double onsetGain) {
  return {staticForce(config),   frequencyResponse(config), limitCycle(config, onsetGain),
          leadLagStep(config),   lowFrequency(config),      sinusoids(config),
          dampingCurves(config), hysteresisLoops(config)};
}

ReportFigure jointFigure(const sim::JointExperiment& experiment) {
  const sim::TargetResult& target = experiment.target;
  FigureSpec f;
  f.title = target.id + ": " + target.what;
  f.xLabel = "time [s]";
  f.yLabel = "joint angle [rad]";
  FigurePanel forces{"force cmd [N]", {}, {}};
  FigurePanel beam{"beam force [N]", {}, {}};
  bool touching = false;
  const auto styleOf = [](std::size_t k) {
    return k == 0 ? FigureSeries::Style::Line : FigureSeries::Style::Dashed;
  };
  for (std::size_t k = 0; k < experiment.runs.size(); ++k) {
    const sim::JointRun& run = experiment.runs[k];
    const sim::RigLogSamples& r = run.samples;
    if (r.size() == 0) continue;
    if (k == 0 && !r.gammaDes.empty() && std::isfinite(r.gammaDes.front())) {
      f.series.push_back(series("desired", r.t, r.gammaDes, FigureSeries::Style::Dashed));
    }
    f.series.push_back(series("actual, " + run.label, r.t, r.gamma));
    if (k < 2) {  // more than two runs' forces make the panel unreadable
      forces.series.push_back(series("f1, " + run.label, r.t, r.f1Cmd, styleOf(k)));
      forces.series.push_back(series("f2, " + run.label, r.t, r.f2Cmd, styleOf(k)));
    }
    for (double b : r.beamForce) touching = touching || b != 0.0;
    if (!r.beamForce.empty())
      beam.series.push_back(series(run.label, r.t, r.beamForce, styleOf(k)));
  }
  f.panels.push_back(std::move(forces));
  if (touching) f.panels.push_back(std::move(beam));
  std::string stem = target.id;
  for (char& c : stem) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (stem.size() == 2) stem.insert(1, "0");  // j1 -> j01, so the files sort in order
  const int height = 450 + 220 * static_cast<int>(f.panels.size());
  return {stem + "_joint", target.id, f, height};
}

void writeFigureCsv(const widgets::FigureSpec& figure, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "# " << figure.title << "\n";
  out << "panel,series,x,y\n";
  out.precision(10);
  auto write = [&](const std::string& panel, const std::vector<FigureSeries>& all) {
    for (const auto& s : all) {
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        out << '"' << panel << "\",\"" << s.name << "\"," << s.x[k] << ',' << s.y[k] << '\n';
      }
    }
  };
  write(figure.yLabel, figure.series);
  for (const auto& p : figure.panels) write(p.yLabel, p.series);
  if (!out) throw std::runtime_error("error while writing " + path);
}

}  // namespace rigbench::cli
