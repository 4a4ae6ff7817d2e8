#pragma once
/// @file jointConfig.h
/// Configuration of the simulated joint (thesis chapter 3 and 5): two actuators in the calibrated
/// geometry of Table 3.1 driving the arm inertia, joint friction, the contact beam, the sensors,
/// the control/plant rates and the switchable unmodelled effects. Loaded from resources/rig.toml
/// ([geometry], [joint], [joint_model], [contact], [sensors], [effects.*] and [actuator...]);
/// docs/model.md section 5 gives the equations that use every field.

#include <array>
#include <cstdint>
#include <string>

#include "core/kinematics/jointGeometry.h"
#include "sim/actuator.h"
#include "sim/actuatorConfig.h"

namespace rigbench::sim {

/// Joint friction tau_f = viscous gamma' + coulomb tanh(gamma' / coulombVelocity) (N m).
struct JointFrictionConfig {
  double viscous = 0.02;          ///< N m s/rad, >= 0
  double coulomb = 0.05;          ///< N m, >= 0
  double coulombVelocity = 1e-3;  ///< rad/s, > 0: width of the smoothed sign
};

/// The contact environment: a beam touched by the end of a rod at `radius` from the joint axis.
/// Contact is one-sided. The rod's travel into the beam is p = radius side (gamma - angle) (m).
/// Massless beam (modalMass = 0, the published model): the beam is touched when p > 0 and
/// pushes back with F_b = max(0, stiffness p + damping p') (N, never pulls).
/// Beam with a modal mass (modalMass > 0, the rig as built): the rod hits the beam's modal mass
/// m_b, which sits on the beam's bending spring-damper (stiffness, damping) with deflection y
/// (m, along p; y = 0 at rest); the rod touches when the gap g = p - y > 0, and the local
/// contact (rod tip, rod bending, the beam's local deformation) pushes with the Hunt-Crossley
/// force F_b = max(0, contactStiffness g + contactDissipation g g') (damping in proportion to the
/// indentation, so the force starts from zero at the touch and the impact's restitution falls
/// with contactDissipation), and
/// m_b y'' = F_b - stiffness y - damping y'. docs/model.md section 5 and 7.1.
struct ContactConfig {
  bool enabled = false;
  double angle = 0.15;        ///< rad, arm angle at first touch
  int side = -1;              ///< -1: the beam stops motion towards negative gamma; +1: positive
  double radius = 0.49;       ///< m, > 0 (thesis: about 0.49 m)
  double stiffness = 2500.0;  ///< N/m, > 0 (beam bending at the contact point)
  double damping = 50.0;      ///< N s/m, >= 0
  double modalMass = 0.0;     ///< kg, >= 0: the beam's modal mass at the contact (0 = massless)
  double contactStiffness = 2.0e5;  ///< N/m, > 0 when modalMass > 0: rod-beam contact
  double contactDissipation = 2.0e7;  ///< N s/m^2, >= 0: rod-beam contact (Hunt-Crossley)
};

/// Sensors of the joint beyond what each actuator reports (12-bit LVDT and load-cell quantisation
/// are the actuator's, [actuator.sensors]). The LVDT noise here replaces the actuator's own.
struct JointSensorConfig {
  double lvdtNoise = 2e-6;  ///< m, standard deviation of the LVDT noise, >= 0
  std::uint64_t seed = 1;   ///< seed of the sensor noise (actuator i uses seed + i)
};

// --- Unmodelled effects (all off in the nominal model) -----------------------------------------

/// Looseness in the shaft between the actuators and the arm: the actuators drive a hub of inertia
/// hubInertia; the hub drives the arm through a dead band of total width `width`, with the
/// given engaged stiffness and damping (unless a resonance is on, which then sets them).
struct BacklashConfig {
  bool enabled = false;
  double width = 0.004;      ///< rad, total free play, > 0
  double hubInertia = 0.02;  ///< kg m^2, > 0 and < the arm inertia
  double stiffness = 2.0e4;  ///< N m/rad, engaged shaft stiffness, > 0
  double damping = 20.0;     ///< N m s/rad, engaged shaft damping, >= 0
};

/// Supply-pressure drop: P_eff = P_s - resistance Q, Q = sum_i A_i |v_p,i| the flow drawn by both
/// actuators (A_i the push area), clamped at minimumRatio P_s.
struct SupplyPressureDropConfig {
  bool enabled = false;
  double resistance = 2.0e10;  ///< Pa s/m^3, > 0
  double minimumRatio = 0.3;   ///< in (0, 1]
};

/// Fixture/mount compliance: the base of each actuator yields under its load force F with
/// hardening stiffness k(F) = k0 (1 + |F| / hardeningForce), k0 = pushStiffness for F > 0 and
/// pullStiffness for F < 0: delta = sgn(F) (hardeningForce / k0) ln(1 + |F| / hardeningForce).
struct MountComplianceConfig {
  bool enabled = false;
  double pushStiffness = 2.0e6;   ///< N/m, > 0
  double pullStiffness = 5.0e6;   ///< N/m, > 0
  double hardeningForce = 300.0;  ///< N, > 0
};

/// Pressure-dependent kinetic friction and stiction at each piston (Table 2.2):
/// F = sgn~(v) [F_k + (F_st - F_k) exp(-(v / stribeckVelocity)^2)], sgn~(v) = tanh(v / v_eps),
/// F_st = stictionPush for v > 0, -stictionPull magnitude for v < 0, and
/// F_k = kinetic (P_eff / P_s)^pressureExponent.
struct PistonFrictionConfig {
  bool enabled = false;
  double stictionPush = 27.0;       ///< N, >= 0 (thesis: 27 N pushing)
  double stictionPull = -15.0;      ///< N, <= 0 (thesis: -15 N pulling)
  double kinetic = 7.0;             ///< N at full supply pressure, >= 0
  double pressureExponent = 1.0;    ///< >= 0
  double stribeckVelocity = 1e-3;   ///< m/s, > 0
  double smoothingVelocity = 1e-4;  ///< m/s, v_eps, > 0
};

/// Sensor offset and gain errors: measured = gain (true) + offset, per actuator.
struct SensorErrorConfig {
  bool enabled = false;
  std::array<double, 2> lvdtOffset{0.0, 0.0};   ///< m
  std::array<double, 2> lvdtGain{1.0, 1.0};     ///< > 0
  std::array<double, 2> forceOffset{0.0, 0.0};  ///< N
  std::array<double, 2> forceGain{1.0, 1.0};    ///< > 0
};

/// Largest extra transport delay, in plant steps.
inline constexpr int kMaxDelaySteps = 256;

/// Extra transport delay of the force commands, rounded to whole plant steps.
struct TransportDelayConfig {
  bool enabled = false;
  double delay = 0.002;  ///< s, in [0, kMaxDelaySteps plant periods]
};

/// Structural resonance: a torsional shaft mode between the hub the actuators drive and the arm,
/// the two inertias I_h = hubInertia and I_a = inertia - hubInertia joined by a shaft of stiffness
/// k = m (2 pi frequencyHz)^2 and damping 2 dampingRatio (2 pi frequencyHz) m, m = I_h I_a / I.
struct StructuralResonanceConfig {
  bool enabled = false;
  double frequencyHz = 70.0;   ///< Hz, > 0
  double dampingRatio = 0.05;  ///< in [0, 2]
  double hubInertia = 0.02;    ///< kg m^2, > 0 and < the arm inertia
};

/// A higher LVDT noise level: the LVDT noise becomes this standard deviation.
struct LvdtNoiseConfig {
  bool enabled = false;
  double noise = 3.0e-5;  ///< m, >= 0
};

struct UnmodelledEffectsConfig {
  BacklashConfig backlash;
  SupplyPressureDropConfig supplyPressureDrop;
  MountComplianceConfig mountCompliance;
  PistonFrictionConfig pistonFriction;
  SensorErrorConfig sensorErrors;
  TransportDelayConfig transportDelay;
  StructuralResonanceConfig resonance;
  LvdtNoiseConfig lvdtNoise;
};

/// Complete configuration of the simulated joint.
struct JointSimulatorConfig {
  JointGeometry geometry = JointGeometry::thesisTable31();
  double inertia = 0.71;        ///< kg m^2, I of eq. 5.1, > 0
  double controlPeriod = 1e-3;  ///< s, controller sample-and-hold period; a whole multiple
                                ///< (1..100) of actuator.samplePeriod
  int jointSubsteps = 1;        ///< RK4 steps of the arm per plant period (1..64)
  ForceLoop forceLoop = ForceLoop::LeadLag;  ///< the analog force loops of both actuators
  ActuatorConfig actuator;  ///< both actuators (the thesis gives one set of values)
  JointFrictionConfig friction;
  ContactConfig contact;
  JointSensorConfig sensors;
  UnmodelledEffectsConfig effects;

  /// Plant steps per control period.
  int plantStepsPerControl() const;
  /// @return false with every violated rule (field, value, rule) in `error`. Never throws.
  bool isValid(std::string* error) const;
};

/// Loads the joint model from a parameter file: [geometry], [joint] inertia, [actuator...]
/// (loadActuatorConfig) and the optional sections [joint_model], [contact], [sensors],
/// [effects.<name>] (absent keys keep the defaults above).
/// @throws std::invalid_argument naming the file and key (parse error, wrong type) or the rule
///   (JointSimulatorConfig::isValid).
/// The file must be a regular file (checkParameterFilePath(): a directory or a device is refused
/// as such) that declares schema = "rigbench-rig/1"; integers (substeps, seeds, delayPoles,
/// jointSubsteps, contact.side) must be TOML integers in range, flags true or false.
JointSimulatorConfig loadJointSimulatorConfig(const std::string& path);
/// loadJointSimulatorConfig() of rig-file text; `path` names it in messages. Parsed once (no
/// file access), e.g. for the parameter-file fuzz target.
JointSimulatorConfig parseJointSimulatorConfig(const std::string& text, const std::string& path);

}  // namespace rigbench::sim
