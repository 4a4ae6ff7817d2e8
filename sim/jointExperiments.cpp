#include "sim/jointExperiments.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>

#include "core/allocation/forceAllocation.h"
#include "core/kinematics/jointKinematics.h"
#include "core/trajectory/linearParabolicBlend.h"
#include "core/trajectory/sinusoid.h"
#include "core/trajectory/standardTrajectory.h"
#include "core/trajectory/step.h"
#include "sim/targetTable.h"

namespace rigbench::sim {

namespace {
constexpr double kPi = 3.141592653589793;

std::size_t samplesFor(const JointSimulatorConfig& config, double duration) {
  return static_cast<std::size_t>(std::lround(duration / config.controlPeriod));
}

std::string format(double value, int digits = 4) {
  std::ostringstream out;
  out.precision(digits);
  out << value;
  return out.str();
}

// A measured target, judged by the target table (its what, band and pass are the table's).
TargetResult makeTarget(const char* id, double value, std::string note,
                        std::vector<TargetMeasure> measures = {}) {
  TargetResult t;
  t.id = id;
  t.value = value;
  t.note = std::move(note);
  t.measures = std::move(measures);
  TargetTable::standard().judge(&t);
  return t;
}

/// Appends the reason of a miss (docs/model.md section 5, "Why the misses") to the target's note.
void explainMiss(TargetResult* t, const std::string& why) {
  if (t->pass) return;
  if (t->value < t->low || t->value > t->high) {
    t->note += "; MISS by " + format(t->value < t->low ? t->low - t->value : t->value - t->high) +
               ": " + why;
  } else {
    t->note += "; MISS on the second condition: " + why;
  }
}

/// Step-response metrics of the angle from `from` to `to` after the step at index `start`.
struct AngleStep {
  double overshoot = 0.0;  // fraction of the step
  double riseTime = 0.0;   // s, 10-90 %
  double damping = 1.0;    // from the logarithmic decrement of the first two error peaks
};

AngleStep angleStep(const RigLogSamples& run, std::size_t start, double from, double to) {
  AngleStep m;
  const double size = to - from;
  double peak = from;
  double t10 = -1.0;
  double t90 = -1.0;
  for (std::size_t k = start; k < run.size(); ++k) {
    const double y = run.gammaTrue[k];
    const double progress = (y - from) / size;
    if (t10 < 0.0 && progress >= 0.1) t10 = run.t[k];
    if (t90 < 0.0 && progress >= 0.9) t90 = run.t[k];
    if ((y - from) / size > (peak - from) / size) peak = y;
  }
  m.overshoot = std::max(0.0, (peak - to) / size);
  m.riseTime = (t10 >= 0.0 && t90 >= 0.0) ? t90 - t10 : run.t.back() - run.t[start];
  // Peaks of the error about the final value: local extrema of e = y - to.
  std::vector<double> peaks;
  for (std::size_t k = start + 1; k + 1 < run.size(); ++k) {
    const double e0 = run.gammaTrue[k - 1] - to;
    const double e1 = run.gammaTrue[k] - to;
    const double e2 = run.gammaTrue[k + 1] - to;
    if (std::abs(e1) > 1e-4 * std::abs(size) && ((e1 > e0 && e1 >= e2) || (e1 < e0 && e1 <= e2))) {
      peaks.push_back(e1);
    }
  }
  // Logarithmic decrement between successive peaks of opposite sign (half periods).
  for (std::size_t i = 0; i + 1 < peaks.size(); ++i) {
    if (peaks[i] > 0.0 && peaks[i + 1] < 0.0) {
      const double ratio = std::abs(peaks[i] / peaks[i + 1]);
      const double delta = 2.0 * std::log(ratio);  // per full period
      m.damping = delta / std::sqrt(4.0 * kPi * kPi + delta * delta);
      break;
    }
  }
  return m;
}

double rmsOf(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return a.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(a.size()));
}

JointSimulatorConfig withContact(const JointSimulatorConfig& config, double angle) {
  JointSimulatorConfig c = config;
  c.contact.enabled = true;
  c.contact.angle = angle;
  c.contact.side = -1;
  return c;
}

// The approach of J9/J10: from 0.3 rad down through the beam to 0 rad.
constexpr double kApproachStart = 0.3;
constexpr double kApproachEnd = 0.0;
constexpr double kBeamAngle = 0.15;

LinearParabolicBlend approachTrajectory() {
  return LinearParabolicBlend({0.2, 1.2}, {kApproachStart, kApproachEnd}, 10.0);
}

// J10 starts further out and accelerates gently: the feedforward force step where a blend starts
// (I^ a j2 / |J|^2, about 3 N on actuator 2 at 0.5 rad) must stay below the 10 N detection
// threshold, so that only the impact on the beam (at about 0.35 rad/s) is detected.
constexpr double kGentleStart = 0.5;
LinearParabolicBlend gentleApproachTrajectory() {
  return LinearParabolicBlend({0.2, 2.2}, {kGentleStart, kApproachEnd}, 0.6);
}
}  // namespace

RegulationOvershoot regulationOvershoot(double atDetection, double peak, double lowest,
                                        double setPoint) noexcept {
  RegulationOvershoot o;
  o.step = setPoint - atDetection;
  // The step is measured against at least 1 N (J10's tolerance): a regulator that starts within
  // 1 N of its set-point has no step to overshoot, and its excursions count against 1 N.
  const double size = std::max(std::abs(o.step), 1.0);
  const double beyond = o.step >= 0.0 ? peak - setPoint : setPoint - lowest;
  o.overshoot = std::max(0.0, beyond) / size;
  return o;
}

JointControlLawConfig standardControlLaw(const JointSimulatorConfig& config, ControllerKind kind,
                                         double inertiaEstimate, bool feedforward) {
  JointControlLawConfig law;
  law.geometry = config.geometry;
  law.velocity.sampleTime = config.controlPeriod;
  law.velocity.loadCellStiffness.setConstant(config.actuator.mechanics.sensorStiffness);
  law.controller = kind;
  law.allocation = AllocationKind::MinimumTwoNorm;
  law.pd.inertiaEstimate = inertiaEstimate;
  law.pd.feedforward = feedforward;
  law.pid.inertiaEstimate = inertiaEstimate;
  law.pid.feedforward = feedforward;
  law.pid.sampleTime = config.controlPeriod;
  law.hinf.inertiaEstimate = inertiaEstimate;
  law.hinf.feedforward = feedforward;
  law.hinf.sampleTime = config.controlPeriod;
  return law;
}

double rmsTrackingError(const RigLogSamples& run) { return rmsOf(run.gammaDes, run.gamma); }

RigLogSamples runStandardTrajectory(const JointSimulatorConfig& config,
                                    const JointControlLawConfig& law, double duration) {
  const LinearParabolicBlend trajectory = standardTrajectory();
  return runClosedLoop(config, law, trajectory, samplesFor(config, duration), 0.0);
}

JointExperiment targetJ1(const JointSimulatorConfig& config) {
  JointExperiment e;
  e.runs.push_back(
      {"pd", runStandardTrajectory(config, standardControlLaw(config, ControllerKind::Pd))});
  e.runs.push_back({"hinf", runStandardTrajectory(
                                config, standardControlLaw(config, ControllerKind::HInfLead))});
  e.runs.push_back({"pid", runStandardTrajectory(
                               config, standardControlLaw(config, ControllerKind::RobustPid))});
  const double pd = rmsTrackingError(e.runs[0].samples);
  const double hinf = rmsTrackingError(e.runs[1].samples);
  const double pid = rmsTrackingError(e.runs[2].samples);
  const double ratio = pd / std::min(hinf, pid);
  e.target = makeTarget("J1", ratio,
                        "RMS error PD " + format(pd) + " rad, H-inf " + format(hinf) +
                            " rad, PID " + format(pid) + " rad");
  return e;
}

JointExperiment targetJ2(const JointSimulatorConfig& config) {
  JointExperiment e;
  JointControlLawConfig inf = standardControlLaw(config, ControllerKind::Pd);
  inf.allocation = AllocationKind::MinimumInfinityNorm;
  e.runs.push_back({"pd, min 2-norm",
                    runStandardTrajectory(config, standardControlLaw(config, ControllerKind::Pd))});
  e.runs.push_back({"pd, min inf-norm", runStandardTrajectory(config, inf)});
  const RigLogSamples& r = e.runs[1].samples;
  double worst = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double scale = std::max({1.0, std::abs(r.f1Cmd[k]), std::abs(r.f2Cmd[k])});
    worst = std::max(worst, std::abs(std::abs(r.f1Cmd[k]) - std::abs(r.f2Cmd[k])) / scale);
  }
  const double ratio = rmsTrackingError(r) / rmsTrackingError(e.runs[0].samples);
  const bool equal = worst < 1e-9;
  e.target = makeTarget("J2", ratio,
                        "largest relative | |f1| - |f2| | of the commands " + format(worst) +
                            (equal ? " (equal magnitudes)" : " (NOT equal)"),
                        {{"magnitudeDifference", worst}});
  return e;
}

JointExperiment targetJ3(const JointSimulatorConfig& config) {
  JointExperiment e;
  JointControlLawConfig law = standardControlLaw(config, ControllerKind::Pd);
  law.preloadN = 50.0;
  e.runs.push_back({"pd, 50 N pre-load", runStandardTrajectory(config, law)});
  const RigLogSamples& r = e.runs[0].samples;
  // Component of the sensed forces along the arm (the null-space direction at the true angle),
  // from the sample where the pre-load has first built up to half its value (the run starts
  // from zero force).
  double smallest = std::numeric_limits<double>::infinity();
  double largest = -std::numeric_limits<double>::infinity();
  double built = -1.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const Eigen::Vector2d n = nullSpaceDirection(jacobian(config.geometry, r.gammaTrue[k]));
    const double along = n.dot(Eigen::Vector2d(r.fs1[k], r.fs2[k]));
    if (built < 0.0 && along >= 0.5 * law.preloadN) built = r.t[k];
    if (built < 0.0) continue;
    smallest = std::min(smallest, along);
    largest = std::max(largest, along);
  }
  if (built < 0.0) smallest = largest = 0.0;
  e.target =
      makeTarget("J3", smallest,
                 "component of the sensed forces along the null space n of J^T, from " +
                     format(built) + " s (half the pre-load built up) on: " + format(smallest) +
                     " .. " + format(largest) + " N; it never changes sign if > 0");
  return e;
}

JointExperiment targetJ4(const JointSimulatorConfig& config) {
  JointExperiment e;
  e.runs.push_back({"pd, I^ = 0.71",
                    runStandardTrajectory(config, standardControlLaw(config, ControllerKind::Pd))});
  e.runs.push_back(
      {"pd, I^ = 0.36",
       runStandardTrajectory(config, standardControlLaw(config, ControllerKind::Pd, 0.36))});
  const double a = rmsTrackingError(e.runs[0].samples);
  const double b = rmsTrackingError(e.runs[1].samples);
  const double ratio = b / a;
  e.target = makeTarget("J4", ratio, "RMS " + format(b) + " rad against " + format(a) + " rad");
  explainMiss(&e.target,
              "the nominal PD error is small (exact feedforward and inertia, only force-loop "
              "errors), so halving I^ multiplies it; the rig's larger baseline error (friction, "
              "backlash) made the same degradation relatively slight");
  return e;
}

JointExperiment targetJ5(const JointSimulatorConfig& config) {
  JointExperiment e;
  e.runs.push_back(
      {"hinf, I^ = 0.36",
       runStandardTrajectory(config, standardControlLaw(config, ControllerKind::HInfLead, 0.36))});
  e.runs.push_back(
      {"pid, I^ = 0.36",
       runStandardTrajectory(config, standardControlLaw(config, ControllerKind::RobustPid, 0.36))});
  const double hinf = rmsTrackingError(e.runs[0].samples);
  const double pid = rmsTrackingError(e.runs[1].samples);
  const double ratio = hinf / pid;
  e.target =
      makeTarget("J5", ratio, "RMS H-inf " + format(hinf) + " rad, PID " + format(pid) + " rad");
  explainMiss(&e.target,
              "the dominant disturbance is the actuators' hydraulic damping that the lead-lag "
              "force loops cancel only in part; it acts like viscous friction, which the PID "
              "integrator rejects and the lead (no integrator) does not");
  return e;
}

JointExperiment targetJ6(const JointSimulatorConfig& config) {
  JointExperiment e;
  const double stepTime = 0.5;
  const double duration = 4.0;
  const Step step(stepTime, 0.2, 0.4, duration);
  const JointControlLawConfig law =
      standardControlLaw(config, ControllerKind::RobustPid, 0.2, false);
  e.runs.push_back({"pid, I^ = 0.2, no feedforward, step 0.2 -> 0.4 rad",
                    runClosedLoop(config, law, step, samplesFor(config, duration), 0.2)});
  const AngleStep m = angleStep(e.runs[0].samples, samplesFor(config, stepTime), 0.2, 0.4);
  e.target = makeTarget("J6", m.overshoot,
                        "overshoot " + format(100.0 * m.overshoot) + " %, dominant damping " +
                            format(m.damping) + " (pass: overshoot > 30 % or damping < 0.35)",
                        {{"damping", m.damping}});
  return e;
}

JointExperiment targetJ7(const JointSimulatorConfig& config) {
  JointExperiment e;
  const ControllerKind kinds[2] = {ControllerKind::RobustPid, ControllerKind::HInfLead};
  double ratios[2] = {0.0, 0.0};
  std::string note;
  for (int i = 0; i < 2; ++i) {
    const std::string name = toString(kinds[i]);
    e.runs.push_back({name + ", feedforward",
                      runStandardTrajectory(config, standardControlLaw(config, kinds[i]))});
    e.runs.push_back(
        {name + ", no feedforward",
         runStandardTrajectory(config, standardControlLaw(config, kinds[i], 0.71, false))});
    const double with = rmsTrackingError(e.runs[e.runs.size() - 2].samples);
    const double without = rmsTrackingError(e.runs.back().samples);
    ratios[i] = without / with;
    note += name + ": RMS " + format(with) + " -> " + format(without) + " rad (x" +
            format(ratios[i], 3) + "); ";
  }
  const double worst = std::min(ratios[0], ratios[1]);
  e.target = makeTarget("J7", worst, note);
  explainMiss(
      &e.target,
      "the lead's nominal error is already large (finite static stiffness I^ wa^2 / 3 against the "
      "damping disturbance), so dropping the feedforward multiplies it by less");
  return e;
}

JointExperiment targetJ8(const JointSimulatorConfig& config) {
  JointExperiment e;
  const double stepTime = 1.0;
  const double duration = 3.0;
  const Step step(stepTime, 0.2, 0.4, duration);
  JointControlLawConfig pid = standardControlLaw(config, ControllerKind::RobustPid);
  JointControlLawConfig vb = pid;
  vb.variableBandwidthFaN = 200.0;
  const std::size_t n = samplesFor(config, duration);
  e.runs.push_back({"pid", runClosedLoop(config, pid, step, n, 0.2)});
  e.runs.push_back(
      {"pid + variable bandwidth, Fa = 200 N", runClosedLoop(config, vb, step, n, 0.2)});
  const RigLogSamples& r = e.runs[1].samples;
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < r.size(); ++k) {
    smallest = std::min({smallest, std::abs(r.f1Cmd[k]), std::abs(r.f2Cmd[k])});
  }
  const std::size_t start = samplesFor(config, stepTime);
  const AngleStep plain = angleStep(e.runs[0].samples, start, 0.2, 0.4);
  const AngleStep fast = angleStep(r, start, 0.2, 0.4);
  const bool faster = fast.riseTime < plain.riseTime;
  e.target = makeTarget("J8", smallest,
                        "10-90 % rise " + format(fast.riseTime) + " s against PID alone " +
                            format(plain.riseTime) + " s" + (faster ? "" : " (NOT faster)"),
                        {{"riseRatio", fast.riseTime / plain.riseTime}});
  explainMiss(&e.target,
              "the opened valves shift the model's damping curves little at the piston speeds of a "
              "0.2 rad step, and the force loops already cancel much of the damping");
  return e;
}

JointExperiment targetJ9(const JointSimulatorConfig& config) {
  JointExperiment e;
  const JointSimulatorConfig c = withContact(config, kBeamAngle);
  const LinearParabolicBlend approach = approachTrajectory();
  const std::size_t n = samplesFor(c, 2.5);
  e.runs.push_back({"pd, contact", runClosedLoop(c, standardControlLaw(c, ControllerKind::Pd),
                                                 approach, n, kApproachStart)});
  e.runs.push_back(
      {"hinf, contact", runClosedLoop(c, standardControlLaw(c, ControllerKind::HInfLead), approach,
                                      n, kApproachStart)});
  // The thesis compares "the control forces produced by the H-inf-optimal controller" with "the
  // control forces produced by the PD controller" (Figs. 5.46, 5.48: "about five times smaller"):
  // the value is the ratio of the largest commanded actuator force of either actuator. The beam
  // force's peaks stay in the note: with a beam that has a modal mass they are the impact's,
  // about the same for both controllers, which the thesis's statement is not about.
  double peaks[2] = {0.0, 0.0};
  double control[2] = {0.0, 0.0};
  int losses[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const RigLogSamples& r = e.runs[static_cast<std::size_t>(i)].samples;
    bool touched = false;
    for (std::size_t k = 0; k < r.size(); ++k) {
      peaks[i] = std::max(peaks[i], r.beamForce[k]);
      control[i] = std::max({control[i], std::abs(r.f1Cmd[k]), std::abs(r.f2Cmd[k])});
      if (r.touching[k] > 0.5)
        touched = true;
      else if (touched)
        ++losses[i];
      touched = touched && r.touching[k] > 0.5 ? true : touched;
    }
  }
  const double ratio = control[0] / control[1];
  e.target = makeTarget("J9", ratio,
                        "largest commanded actuator force PD " + format(control[0]) + " N, H-inf " +
                            format(control[1]) + " N; peak beam force PD " + format(peaks[0]) +
                            " N, H-inf " + format(peaks[1]) +
                            " N; samples without contact after first touch: PD " +
                            std::to_string(losses[0]) + ", H-inf " + std::to_string(losses[1]),
                        {{"contactLosses", static_cast<double>(losses[0] + losses[1])},
                         {"beamForceRatio", peaks[0] / peaks[1]}});
  return e;
}

JointExperiment targetJ10(const JointSimulatorConfig& config) {
  JointExperiment e;
  const JointSimulatorConfig c = withContact(config, kBeamAngle);
  const LinearParabolicBlend approach = gentleApproachTrajectory();
  JointControlLawConfig law = standardControlLaw(c, ControllerKind::Pd);
  law.contactRegulation = true;
  law.contactTorque = -c.contact.radius * 10.0;  // 10 N on the beam
  e.runs.push_back({"pd, force regulation after contact",
                    runClosedLoop(c, law, approach, samplesFor(c, 3.5), kGentleStart)});
  const RigLogSamples& r = e.runs[0].samples;
  std::size_t detected = r.size();
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (r.contact[k] > 0.5) {
      detected = k;
      break;
    }
  }
  if (detected == r.size()) {
    e.target = makeTarget("J10", 0.0, "contact was never detected (no 10 N force step)");
    return e;
  }
  const std::size_t later = std::min(r.size() - 1, detected + samplesFor(c, 0.5));
  double peak = 0.0;
  double lowest = std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t k = detected; k < r.size(); ++k) {
    peak = std::max(peak, r.beamForce[k]);
    lowest = std::min(lowest, r.beamForce[k]);
    if (k >= later) worst = std::max(worst, std::abs(r.beamForce[k] - 10.0));
  }
  const RegulationOvershoot o = regulationOvershoot(r.beamForce[detected], peak, lowest, 10.0);
  const double value = r.beamForce[later];
  e.target = makeTarget(
      "J10", value,
      "detected at " + format(r.t[detected]) + " s with " + format(r.beamForce[detected]) +
          " N on the beam; largest |F_b - 10| from 0.5 s after detection on " + format(worst) +
          " N; regulation overshoot " + format(100.0 * o.overshoot) + " % of the " +
          format(o.step) + " N step from detection to 10 N (peak " + format(peak) + " N, lowest " +
          format(lowest) + " N after detection; peak above 10 N: " + format(10.0 * (peak - 10.0)) +
          " % of 10 N)",
      {{"worstDeviation", worst},
       {"overshoot", o.overshoot},
       {"detectedAt", r.t[detected]},
       {"forceAtDetection", r.beamForce[detected]},
       {"peakAfterDetection", peak}});
  if (!e.target.pass && worst <= 1.0) {
    e.target.note += "; MISS on the overshoot (" + format(100.0 * o.overshoot) +
                     " % against 50 %): the regulated force passes 10 N by more than half the "
                     "step it made from detection (docs/model.md section 5)";
  }
  return e;
}

JointExperiment targetJ11(const JointSimulatorConfig& config) {
  JointExperiment e;
  const double frequencies[] = {0.5, 1.0, 2.0, 3.0, 4.0};
  const JointControlLawConfig law = standardControlLaw(config, ControllerKind::Pd, 0.71, false);
  const double kp = law.pd.gains.kp;
  const double kd = law.pd.gains.kd;
  const double offset = 0.3;
  const double amplitude = 0.05;
  double worst = 0.0;
  std::string note;
  for (double f : frequencies) {
    const double settle = 1.0;
    const int cycles = std::max(2, static_cast<int>(std::ceil(2.0 * f)));
    const double duration = settle + cycles / f;
    const Sinusoid sine(offset, amplitude, f, 0.0, duration + 1.0);
    const RigLogSamples r = runClosedLoop(config, law, sine, samplesFor(config, duration), offset);
    // Fundamental of input and output over the whole cycles after settling.
    std::complex<double> in(0.0, 0.0);
    std::complex<double> out(0.0, 0.0);
    const double w = 2.0 * kPi * f;
    for (std::size_t k = samplesFor(config, settle); k < r.size(); ++k) {
      const std::complex<double> phasor = std::polar(1.0, -w * r.t[k]);
      in += (r.gammaDes[k] - offset) * phasor;
      out += (r.gamma[k] - offset) * phasor;
    }
    const std::complex<double> s(0.0, w);
    const double ideal = std::abs((kp + kd * s) / (s * s + kd * s + kp));
    const double deviationDb = 20.0 * std::log10(std::abs(out / in) / ideal);
    worst = std::max(worst, std::abs(deviationDb));
    note += format(f, 2) + " Hz: " + format(deviationDb, 3) + " dB; ";
    if (f == 1.0 || f == 4.0) e.runs.push_back({"pd, no feedforward, " + format(f, 2) + " Hz", r});
  }
  e.target = makeTarget("J11", worst, note);
  return e;
}

std::vector<JointExperiment> runJointTargets(const JointSimulatorConfig& config) {
  std::vector<JointExperiment> all;
  all.push_back(targetJ1(config));
  all.push_back(targetJ2(config));
  all.push_back(targetJ3(config));
  all.push_back(targetJ4(config));
  all.push_back(targetJ5(config));
  all.push_back(targetJ6(config));
  all.push_back(targetJ7(config));
  all.push_back(targetJ8(config));
  all.push_back(targetJ9(config));
  all.push_back(targetJ10(config));
  all.push_back(targetJ11(config));
  return all;
}

}  // namespace rigbench::sim
