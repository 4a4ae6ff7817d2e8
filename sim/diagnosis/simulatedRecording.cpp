#include "sim/diagnosis/simulatedRecording.h"

#include <cmath>
#include <stdexcept>

#include "core/trajectory/chirp.h"
#include "core/trajectory/prbs.h"
#include "core/trajectory/sinusoid.h"
#include "core/trajectory/standardTrajectory.h"
#include "core/trajectory/step.h"
#include "sim/replay.h"

namespace rigbench::diagnosis {

db::RigLog simulatedRigLog(const sim::JointSimulatorConfig& config,
                           const JointControlLawConfig& law, const Trajectory& trajectory,
                           double seconds, double initialAngle, const std::string& excitation) {
  if (!(seconds > 0.0)) throw std::invalid_argument("simulatedRigLog: seconds must be > 0");
  const auto n = static_cast<std::size_t>(std::lround(seconds / config.controlPeriod)) + 1;
  const sim::RigLogSamples s = sim::runClosedLoop(config, law, trajectory, n, initialAngle);
  db::RigLog log;
  log.metadata["format"] = db::kRigLogFormat;
  log.metadata["sample_rate_hz"] = 1.0 / config.controlPeriod;
  log.metadata["rig"] = "simulated joint (rigbench sim)";
  nlohmann::json gains = nlohmann::json::object();
  bool feedforward = true;
  double inertia = 0.71;
  switch (law.controller) {
    case ControllerKind::Pd:
      gains = {{"kp", law.pd.gains.kp}, {"kd", law.pd.gains.kd}};
      feedforward = law.pd.feedforward;
      inertia = law.pd.inertiaEstimate;
      break;
    case ControllerKind::RobustPid:
      gains = {{"kp", law.pid.gains.kp}, {"kd", law.pid.gains.kd}, {"ki", law.pid.gains.ki}};
      feedforward = law.pid.feedforward;
      inertia = law.pid.inertiaEstimate;
      break;
    case ControllerKind::HInfLead:
      gains = {{"wa", law.hinf.spec.omegaA}};
      feedforward = law.hinf.feedforward;
      inertia = law.hinf.inertiaEstimate;
      break;
  }
  log.metadata["controller"] = toString(law.controller);
  log.metadata["gains"] = gains;
  log.metadata["allocation"] = toString(law.allocation);
  log.metadata["preload_n"] = law.preloadN;
  log.metadata["nonlinear_fa_n"] = law.variableBandwidthFaN;
  log.metadata["feedforward"] = feedforward;
  log.metadata["inertia_estimate"] = inertia;
  const JointGeometry& g = law.geometry;
  log.metadata["kinematics"] = {{"k1", g.k1},       {"k2", g.k2},       {"r", g.r},
                                {"rho10", g.rho10}, {"rho20", g.rho20}, {"psi", g.psi}};
  if (config.forceLoop == sim::ForceLoop::Proportional) {
    log.metadata["force_loop"] = {{"type", "proportional"}, {"kf", config.actuator.controller.kf}};
  } else if (config.forceLoop == sim::ForceLoop::LeadLag) {
    log.metadata["force_loop"] = {{"type", "lead_lag"}};
  } else {
    log.metadata["force_loop"] = {{"type", "open_loop"}};
  }
  if (!excitation.empty()) log.metadata["excitation"] = excitation;
  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"t", &s.t},
      {"gamma_des", &s.gammaDes},
      {"gamma_des_dot", &s.gammaDesDot},
      {"gamma_des_ddot", &s.gammaDesDdot},
      {"f1_cmd", &s.f1Cmd},
      {"f2_cmd", &s.f2Cmd},
      {"lvdt1", &s.lvdt1},
      {"lvdt2", &s.lvdt2},
      {"fs1", &s.fs1},
      {"fs2", &s.fs2},
      {"gamma", &s.gamma},
      {"tau_cmd", &s.tauCmd},
      {"i1", &s.i1},
      {"i2", &s.i2},
      {"contact", &s.contact}};
  for (const auto& [name, values] : columns) {
    log.columnNames.emplace_back(name);
    log.columns.push_back(*values);
  }
  return log;
}

std::unique_ptr<Trajectory> excitationTrajectory(const std::string& kind, double seconds,
                                                 unsigned seed) {
  if (kind == "standard") return std::make_unique<LinearParabolicBlend>(standardTrajectory());
  if (kind == "step") return std::make_unique<Step>(0.5, 0.2, 0.4, seconds);
  if (kind == "sine") return std::make_unique<Sinusoid>(0.3, 0.1, 1.5, 0.0, seconds);
  if (kind == "chirp") return std::make_unique<Chirp>(0.3, 0.08, 0.5, 6.0, seconds);
  if (kind == "prbs") return std::make_unique<Prbs>(0.3, 0.08, 0.15, 7, seed, seconds);
  if (kind == "reversals") return std::make_unique<Sinusoid>(0.3, 0.2, 0.25, 0.0, seconds);
  throw std::invalid_argument("excitationTrajectory: unknown kind '" + kind +
                              "' (standard, step, sine, chirp, prbs, reversals)");
}

}  // namespace rigbench::diagnosis
