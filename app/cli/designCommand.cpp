#include "app/cli/designCommand.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/cli/textFormat.h"
#include "app/session/rigBackends.h"
#include "core/design/hInfLeadDesign.h"
#include "core/design/loopAnalysis.h"
#include "core/design/pdDesign.h"
#include "core/design/robustPidDesign.h"
#include "core/lti/discretisation.h"

namespace rigbench::cli {

namespace {

using nlohmann::json;
constexpr double kTwoPi = 6.283185307179586;

// One analysed design: what it is, its gains, its controller and its loop.
struct DesignEntry {
  // User-provided, so not implicitly noexcept: the defaulted one would be noexcept while the
  // json members' value constructors it calls may throw (bugprone-exception-escape).
  DesignEntry() {}   // NOLINT(modernize-use-equals-default)
  std::string name;  // "pd", "pid", "hinf"
  std::string title;
  double inertiaEstimate = 0.0;
  json parameters;  // design inputs
  json gains;
  std::string controllerS;  // C(s)
  std::string controllerZ;  // C(z)
  std::string discretisation;
  json discreteCoefficients;
  LoopAnalysis analysis;
};

// JSON has no infinity or NaN: both become null (documented in docs/cli.md).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json coefficientsOf(const lti::TransferFunction& tf) {
  return {{"numerator", tf.numerator().coefficients()},
          {"denominator", tf.denominator().coefficients()},
          {"powers", "ascending powers of z"}};
}

json toJson(const DesignEntry& e, double inertia) {
  const LoopAnalysis& a = e.analysis;
  json gm = json::array();
  for (const auto& g : a.margins.allGainMargins) {
    gm.push_back({{"gain", number(g.gain)},
                  {"gainDb", number(g.gainDb)},
                  {"frequencyRadPerS", number(g.frequencyRadPerS)},
                  {"lower", g.lower}});
  }
  json s = json::array();
  for (const auto& x : a.sensitivity) {
    s.push_back({{"frequencyRadPerS", x.frequencyRadPerS}, {"magnitude", x.magnitude}});
  }
  json poles = json::array();
  for (const auto& p : a.closedLoopPoles) poles.push_back({p.real(), p.imag()});
  return {
      {"name", e.name},
      {"title", e.title},
      {"inertia", inertia},
      {"inertiaEstimate", e.inertiaEstimate},
      {"parameters", e.parameters},
      {"gains", e.gains},
      {"controller",
       {{"continuous", e.controllerS},
        {"discrete", e.controllerZ},
        {"discretisation", e.discretisation},
        {"discreteCoefficients", e.discreteCoefficients}}},
      {"margins",
       {{"gainMargin", number(a.margins.gainMargin)},
        {"gainMarginDb", number(a.margins.gainMarginDb)},
        {"phaseCrossoverRadPerS", number(a.margins.phaseCrossoverRadPerS)},
        {"gainMarginIsLower", a.margins.gainMarginIsLower},
        {"allGainMargins", gm},
        {"phaseMarginDeg", number(a.margins.phaseMarginDeg)},
        {"gainCrossoverRadPerS", number(a.margins.gainCrossoverRadPerS)}}},
      {"bandwidth",
       {{"closedLoopRadPerS", number(a.closedLoopBandwidthRadPerS)},
        {"sensitivityRadPerS", number(a.sensitivityBandwidthRadPerS)}}},
      {"ms",
       {{"value", a.sensitivityPeak.value},
        {"frequencyRadPerS", number(a.sensitivityPeak.frequencyRadPerS)}}},
      {"mt",
       {{"value", a.complementaryPeak.value},
        {"frequencyRadPerS", number(a.complementaryPeak.frequencyRadPerS)}}},
      {"sensitivity", s},
      {"closedLoopPoles", poles},
      {"nyquist",
       {{"stable", a.nyquist.closedLoopStable},
        {"openLoopUnstablePoles", a.nyquist.openLoopUnstablePoles},
        {"imaginaryAxisPoles", a.nyquist.imaginaryAxisPoles},
        {"encirclements", a.nyquist.encirclements},
        {"closedLoopUnstablePoles", a.nyquist.closedLoopUnstablePoles},
        {"explanation", a.nyquist.explanation}}},
  };
}

std::string withHz(double radPerS) {
  if (!std::isfinite(radPerS)) return formatNumber(radPerS);
  return formatNumber(radPerS, 10) + " rad/s (" + formatNumber(radPerS / kTwoPi, 5) + " Hz)";
}

void printText(const DesignEntry& e, double inertia, std::ostream& out) {
  const LoopAnalysis& a = e.analysis;
  out << "== " << e.title << "\n";
  out << "   plant        G(s) = 1 / (I s^2), I = " << formatNumber(inertia)
      << "; inertia estimate I^ = " << formatNumber(e.inertiaEstimate) << "\n";
  out << "   design       " << e.parameters.dump() << "\n";
  out << "   gains        " << e.gains.dump() << "\n";
  out << "   C(s)         " << e.controllerS << "\n";
  out << "   C(z)         " << e.controllerZ << "   [" << e.discretisation << "]\n";
  const auto& m = a.margins;
  out << "   gain margin  ";
  if (std::isinf(m.gainMargin)) {
    out << "infinite (phase never crosses -180 deg)\n";
  } else {
    out << formatNumber(m.gainMargin) << " (" << formatNumber(m.gainMarginDb, 8) << " dB) at "
        << withHz(m.phaseCrossoverRadPerS)
        << (m.gainMarginIsLower ? "  LOWER margin: unstable if the loop gain drops by this factor"
                                : "")
        << "\n";
  }
  out << "   phase margin " << formatNumber(m.phaseMarginDeg) << " deg at "
      << withHz(m.gainCrossoverRadPerS) << "\n";
  out << "   bandwidth    closed loop -3 dB " << withHz(a.closedLoopBandwidthRadPerS)
      << "; |S| -3 dB " << withHz(a.sensitivityBandwidthRadPerS) << "\n";
  out << "   Ms           " << formatNumber(a.sensitivityPeak.value) << " at "
      << (std::isinf(a.sensitivityPeak.frequencyRadPerS)
              ? std::string("w -> inf")
              : withHz(a.sensitivityPeak.frequencyRadPerS))
      << "\n";
  out << "   Mt           " << formatNumber(a.complementaryPeak.value) << " at "
      << withHz(a.complementaryPeak.frequencyRadPerS) << "\n";
  out << "   |S(jw)|     ";
  for (const auto& s : a.sensitivity) {
    out << " w=" << formatNumber(s.frequencyRadPerS, 4) << ": " << formatNumber(s.magnitude);
  }
  out << "\n   CL poles    ";
  for (const auto& p : a.closedLoopPoles) out << " " << formatComplex(p, 8) << ";";
  out << "\n   Nyquist      " << (a.nyquist.closedLoopStable ? "STABLE" : "UNSTABLE") << ": "
      << a.nyquist.explanation << "\n";
  if (e.name == "pid" && m.gainMarginIsLower && std::isfinite(m.gainMargin)) {
    out << "   robustness   stable for inertia estimates down to I^ = "
        << formatNumber(e.inertiaEstimate * m.gainMargin, 6) << "\n";
  }
  out << "\n";
}

std::vector<DesignEntry> buildDesigns(const DesignOptions& o, double inertia) {
  std::vector<DesignEntry> entries;

  {  // PD computed torque, eq. 5.5
    const PdGains g{o.pdKp, o.pdKd};
    const PdGains designed = designPd(o.pdOmegaN, o.pdZeta);
    DesignEntry e;
    e.name = "pd";
    e.title = "PD computed torque (eq. 5.5)";
    e.inertiaEstimate = inertia;
    e.parameters = {{"omegaNRadPerS", o.pdOmegaN},
                    {"zeta", o.pdZeta},
                    {"designedKp", designed.kp},
                    {"designedKd", designed.kd},
                    {"note", "the thesis rounds the designed gains to the published kp, kd"}};
    e.gains = {{"kp", g.kp}, {"kd", g.kd}};
    e.controllerS = formatPolynomial(pdControllerPolynomial(g, inertia), "s");
    const auto cz = pdDiscreteEquivalent(g, inertia, o.sampleTime);
    e.controllerZ = formatTransferFunction(cz);
    e.discretisation = "backward-difference velocity, Ts = " + formatNumber(o.sampleTime) + " s";
    e.discreteCoefficients = coefficientsOf(cz);
    e.analysis = analyseLoop(pdLoop(g, inertia, inertia), o.frequencies);
    entries.push_back(std::move(e));
  }

  RobustPidSpec spec;
  spec.inner = PdGains{o.pidInnerKp, o.pidInnerKd};
  spec.robustPoles.fill({o.pidRobustPole, 0.0});
  const RobustPidDesign pid = designRobustPid(spec);
  const PidGains gains{o.pidKp, o.pidKd, o.pidKi};
  for (double estimate : o.inertiaEstimates) {  // robust PID, eq. 5.39
    DesignEntry e;
    e.name = "pid";
    e.title = "Robust PID, internal model principle (eq. 5.39), I^ = " + formatNumber(estimate);
    e.inertiaEstimate = estimate;
    e.parameters = {{"innerKp", o.pidInnerKp},
                    {"innerKd", o.pidInnerKd},
                    {"robustPolesRadPerS", {o.pidRobustPole, o.pidRobustPole, o.pidRobustPole}},
                    {"k1", pid.k1},
                    {"k2", pid.k2},
                    {"k3", pid.k3},
                    {"designedKp", pid.gains.kp},
                    {"designedKd", pid.gains.kd},
                    {"designedKi", pid.gains.ki},
                    {"note", "the thesis rounds the designed gains to the published kp, kd, ki"}};
    e.gains = {{"kp", gains.kp}, {"kd", gains.kd}, {"ki", gains.ki}};
    e.controllerS =
        "(" + formatPolynomial(pidControllerNumerator(gains, estimate), "s") + ") / (s)";
    const auto cz = pidDiscreteEquivalent(gains, estimate, o.sampleTime);
    e.controllerZ = formatTransferFunction(cz);
    e.discretisation =
        "backward-difference velocity, rectangular integral, Ts = " + formatNumber(o.sampleTime) +
        " s";
    e.discreteCoefficients = coefficientsOf(cz);
    e.analysis = analyseLoop(pidLoop(gains, estimate, inertia), o.frequencies);
    entries.push_back(std::move(e));
  }

  {  // H-infinity lead, eq. 5.53-5.64
    const HInfLeadSpec h{o.omegaA};
    const HInfLeadDesign d = designHInfLead(h, inertia);
    const FirstOrderSection c = hInfLeadTustin(h, inertia, o.sampleTime);
    DesignEntry e;
    e.name = "hinf";
    e.title = "H-infinity lead (eq. 5.53-5.64)";
    e.inertiaEstimate = inertia;
    e.parameters = {{"omegaARadPerS", o.omegaA},
                    {"bRadPerS", 3.0 * o.omegaA},
                    {"weighting", formatTransferFunction(d.weighting)},
                    {"sensitivity", formatTransferFunction(d.sensitivity)},
                    {"complementary", formatTransferFunction(d.complementary)}};
    e.gains = {{"b0", c.b0}, {"b1", c.b1}, {"a1", c.a1}};
    e.controllerS = formatTransferFunction(d.controller);
    const auto cz = lti::tustin(d.controller, o.sampleTime);
    e.controllerZ = formatTransferFunction(cz);
    e.discretisation = "bilinear (Tustin), Ts = " + formatNumber(o.sampleTime) + " s";
    e.discreteCoefficients = coefficientsOf(cz);
    e.analysis = analyseLoop(d.controller * jointPlant(inertia), o.frequencies);
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace

int runDesign(const DesignOptions& options) {
  try {
    double inertia = options.inertia;
    // The rig file (app::rigFilePath: --params, else RIGBENCH_PARAMETERS, else
    // resources/rig.toml) read once and validated, as every command reads it.
    if (inertia == 0.0) inertia = app::loadRigModel(options.parameterFile)->inertia;
    const std::vector<DesignEntry> entries = buildDesigns(options, inertia);
    if (options.json) {
      json out = {{"tool", "rigbench-cli design"},
                  {"sampleTime", options.sampleTime},
                  {"inertia", inertia},
                  {"designs", json::array()}};
      for (const auto& e : entries) out["designs"].push_back(toJson(e, inertia));
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << "RigBench controller designs (Boulet 1992, chapter 5); sample time "
                << formatNumber(options.sampleTime) << " s\n\n";
      for (const auto& e : entries) printText(e, inertia, std::cout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rigbench-cli design: " << e.what() << "\n";
    return 2;
  }
}

void addDesignCommand(CLI::App& app) {
  auto options = std::make_shared<DesignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design", "Print the PD, robust PID and H-infinity designs with margins and bandwidths");
  cmd->add_option(
      "--params", options->parameterFile,
      "Rig parameter file (TOML; default RIGBENCH_PARAMETERS, else resources/rig.toml)");
  cmd->add_option("--inertia", options->inertia, "True joint inertia I [kg m^2] (default: file)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sample-time", options->sampleTime, "Controller sample time [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--pd-kp", options->pdKp, "PD proportional gain")->capture_default_str();
  cmd->add_option("--pd-kd", options->pdKd, "PD derivative gain")->capture_default_str();
  cmd->add_option("--pid-kp", options->pidKp, "PID proportional gain")->capture_default_str();
  cmd->add_option("--pid-kd", options->pidKd, "PID derivative gain")->capture_default_str();
  cmd->add_option("--pid-ki", options->pidKi, "PID integral gain")->capture_default_str();
  cmd->add_option("--pid-inner-kp", options->pidInnerKp, "PID inner-loop Kp")
      ->capture_default_str();
  cmd->add_option("--pid-inner-kd", options->pidInnerKd, "PID inner-loop Kd")
      ->capture_default_str();
  cmd->add_option("--pid-robust-pole", options->pidRobustPole,
                  "Triple robust pole of the PID design [rad/s], < 0")
      ->capture_default_str();
  cmd->add_option("--omega-a", options->omegaA, "H-infinity weighting corner wa [rad/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--inertia-estimates", options->inertiaEstimates,
                  "Inertia estimates I^ at which the PID loop is analysed")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--frequencies", options->frequencies, "Frequencies [rad/s] for |S(jw)|")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "Machine-readable output");
  cmd->callback([options]() { throw CLI::RuntimeError(runDesign(*options)); });
}

}  // namespace rigbench::cli
