#pragma once
/// @file actuator.h
/// One ASI jet-pipe hydraulic actuator with its force loop: every block of thesis Fig. 2.4.
/// Discrete blocks (valve G(z), fluid D(z)) run at the plant sample period (5 kHz) with
/// zero-order holds; the continuous parts (load-cell mechanics, band-limited velocity, Dahl
/// friction, analog lead-lag) are integrated over each sample period by Boost.Odeint's fixed-step
/// runge_kutta4 or by an exponential integrator (ETDRK4 with the linear part exact), as
/// ActuatorConfig::integrator says (docs/model.md 1.1). The piston is either locked (pistonVelocity
/// = 0) or driven by a load (the joint) that imposes the piston velocity each step and receives the
/// actuator's force on it.
///
/// Sign conventions (docs/model.md): positive force pushes (extends the actuator); the load-cell
/// deflection x_s > 0 under push; piston velocity v_p > 0 extends; the velocity of the piston
/// relative to the cylinder is v_rel = v_p + x_s' (+ x_f' with a compliant fixture: the as-built
/// effect of AsBuiltEffectsConfig, a massless spring x_f(F_s) between the actuator body and ground,
/// so x_f' = k_s x_f'(F_s) x_s' with the compliance held over each period).

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "core/common/standardNormal.h"
#include "core/common/status.h"
#include "sim/actuatorConfig.h"
#include "sim/actuatorLowFrequencyGain.h"
#include "sim/forceCharacteristic.h"
#include "sim/hydraulicDamping.h"
#include "sim/linearBlocks.h"
#include "sim/valveHysteresis.h"

namespace rigbench::sim {

/// Which force controller closes the loop (or none).
enum class ForceLoop : std::uint8_t {
  OpenLoop,      ///< valve current = currentCommand + trim
  Proportional,  ///< i_v = K_a K_f (F_des - F_s) + trim
  LeadLag,       ///< i_v = K_a C(s)(F_des - F_s) + trim, C(s) integrated as the analog circuit
};

/// Inputs held over one sample period.
struct ActuatorInput {
  double forceCommand = 0.0;    ///< N, F_des (closed loops)
  double currentCommand = 0.0;  ///< A, valve current before the trim (open loop only)
  double pistonVelocity = 0.0;  ///< m/s, extension rate imposed by the load; 0 = locked
};

/// Signals after one sample period (values at the end of the period unless stated).
struct ActuatorOutput {
  double time = 0.0;           ///< s, end of the period
  double sensedForce = 0.0;    ///< N, F_s = k_s x_s (analog, exact)
  double measuredForce = 0.0;  ///< N, F_s quantised (and noisy if configured)
  /// m, LVDT: piston extension relative to the cylinder x_p + x_s + x_f, quantised (+ noise)
  double measuredLength = 0.0;
  double forceOnLoad = 0.0;          ///< N, F - F_d - F_f, the force the piston applies to the load
  double hydraulicForce = 0.0;       ///< N, F (output of D(z), held over the period)
  double staticForce = 0.0;          ///< N, F~(x_v)
  double valveCurrent = 0.0;         ///< A, after saturation and driver resolution
  double valveStaticPosition = 0.0;  ///< m, x~_v (hysteresis output)
  double valvePosition = 0.0;        ///< m, x_v (output of G(z), held over the period)
  double dampingForce = 0.0;         ///< N, F_d
  double frictionForce = 0.0;        ///< N, F_f
  double deflection = 0.0;           ///< m, load-cell deflection x_s
  /// m, fixture deflection x_f = x_f(F_s) (> 0 compressed under push; 0 with a rigid fixture)
  double fixtureDeflection = 0.0;
  double relativeVelocity = 0.0;  ///< m/s, v_rel = v_p + x_s' + x_f'
  double pistonPosition = 0.0;    ///< m, x_p, integral of the imposed piston velocity
  double supplyPressure = 0.0;    ///< Pa, P_s in force over the period
  /// m^3/s, flow drawn from the supply by the piston over the period: the filling chamber's area
  /// times |v_rel| (A1 v_rel when extending, A2 |v_rel| when retracting)
  double supplyFlow = 0.0;
};

/// Running state of the continuous part: x_s, x_s', filtered v_rel, F_f, lead-lag (x1, x2).
using ActuatorContinuousState = std::array<double, 6>;

/// Coefficients of the exponential integrator (ActuatorIntegrator::Exponential) for one step
/// length, on a grid of damping slopes (defined in actuator.cpp; shared by the actuators whose
/// linear part is the same).
struct ExponentialTable;

class Actuator {
 public:
  /// @throws std::invalid_argument if `config` fails ActuatorConfig::isValid (message names the
  ///   fields). Allocates; not real-time safe.
  explicit Actuator(const ActuatorConfig& config, ForceLoop loop = ForceLoop::Proportional);

  /// Back to rest at t = 0: hysteresis virgin and loaded to the trim current, discrete filters at
  /// their steady state, load cell at the resulting force, friction and velocity at zero, the
  /// lead-lag at rest, piston at `pistonPosition` (m), noise generator reseeded.
  void reset(double pistonPosition = 0.0);

  /// Advances one sample period.
  /// @return Ok; Saturated if the valve current was clipped (outputs valid); InvalidInput if an
  ///   input is not finite (state and `out` untouched).
  /// @note real-time safe: no allocation, no locks, no I/O.
  Status step(const ActuatorInput& input, ActuatorOutput* out);

  /// Advances `a` and `b` one sample period each with the same results, bit for bit, as
  /// a.step(inputA, outA) followed by b.step(inputB, outB), but with their continuous parts
  /// integrated together stage by stage (one RK4 on the joined 12-entry state, or the exponential
  /// integrator's stages side by side), so that the two independent evaluations of every stage
  /// overlap in the CPU (the joint's hot path). Actuators with different sample periods,
  /// substeps or integrators are simply stepped one after the other.
  /// @return the two statuses as step() gives them (an InvalidInput one leaves that actuator and
  /// its
  ///   output untouched; the other still advances).
  /// @note real-time safe: no allocation, no locks, no I/O.
  static std::array<Status, 2> stepPair(Actuator& a, const ActuatorInput& inputA,
                                        ActuatorOutput* outA, Actuator& b,
                                        const ActuatorInput& inputB, ActuatorOutput* outB);

  void setForceLoop(ForceLoop loop) { loop_ = loop; }
  ForceLoop forceLoop() const { return loop_; }
  /// Sets the piston position x_p (m), e.g. from the joint's kinematics. @note real-time safe.
  void setPistonPosition(double position) { pistonPosition_ = position; }
  /// Sets the supply pressure P_s (Pa, finite, >= 0) used from the next step on by the static
  /// force characteristic F~ (eq. 2.8, linear in P_s) and the damping amplitude (P_s / P_ref).
  /// reset() restores config().supplyPressure.
  /// @return Ok, or InvalidInput (nothing changed) for a negative or non-finite value.
  /// @note real-time safe: no allocation, no locks, no I/O.
  Status setSupplyPressure(double pressure);
  /// Supply pressure in force (Pa).
  double supplyPressure() const { return supplyPressure_; }

  const ActuatorConfig& config() const { return config_; }
  const ValveHysteresis& hysteresis() const { return hysteresis_; }
  const ForceCharacteristic& forceCharacteristic() const { return force_; }
  const HydraulicDamping& damping() const { return damping_; }
  const ActuatorContinuousState& continuousState() const { return x_; }
  double time() const { return static_cast<double>(steps_) * config_.samplePeriod; }
  /// Valve position where F~ = 0 (m): the origin of the valve opening used by the damping.
  double nullPosition() const { return nullPosition_; }

 private:
  // step() in three parts, so that stepPair() can integrate two actuators together:
  // beginStep: controller, valve current, hysteresis, G(z), F~, D(z), damping curve; sets the
  //   inputs held over the period (the caller has checked that the input is finite).
  // derivatives: the continuous part at state x[offset .. offset + 5] with the held inputs.
  // endStep: friction clip, piston position, sensors and outputs after the integration.
  Status beginStep(const ActuatorInput& input);
  template <class State>
  void derivatives(const State& x, std::size_t offset, State& dxdt) const;
  void endStep(const ActuatorInput& input, ActuatorOutput* out);
  // The exponential integrator's remainder g = f - L_j x in its rows 1, 2, 3, 5 (rows 0 and 4
  // are zero) at state x, with L_j's damping slope `slope` (N s/m) and F_d(x) = `damping` (N).
  void remainder(const double* x, double slope, double damping, double* g) const;
  // `substeps` exponential steps of the continuous parts of `count` (1 or 2) actuators whose
  // beginStep() has run, stage by stage together (the CPU overlaps them).
  template <std::size_t Count>
  static void exponentialSteps(const std::array<Actuator*, Count>& actuators);
  static bool isFinite(const ActuatorInput& input);
  // The valve opening F~ sees (m): x_v itself, or with the low-frequency null gain when on.
  double seenOpening(double xv);

  ActuatorConfig config_;
  ForceLoop loop_;
  ValveHysteresis hysteresis_;
  ValveFilter valve_;
  FluidFilter fluid_;
  // As-built force-loop effects (AsBuiltEffectsConfig), inert when off.
  ArxFilter arx_;
  bool useArx_ = false;
  double fluidDcGain_ = 1.0;  // D(1), the fluid block's static gain with the ARX linear part
  int delaySteps_ = 0;
  double driverAlpha_ = 0.0;  // 1 - exp(-2 pi f T); 0 = ideal driver
  std::array<double, kMaxLoopDelaySteps + 1> delayLine_{};
  int delayIndex_ = 0;
  double driverCurrent_ = 0.0;   // A, coil current behind the driver's lag
  double slewStep_ = 0.0;        // A per plant period, 0 = no driver slew limit
  double slewCurrent_ = 0.0;     // A, coil current behind the slew limit
  double forceStepLimit_ = 0.0;  // N per plant period, 0 = no flow limit
  double limitedForce_ = 0.0;    // N, F~ behind the flow limit
  bool fixtureCompliant_ = false;
  // 1 + k_s dx_f/dF at the period's start: v_rel = v_p + factor x_s' (exactly 1 when rigid, so
  // the published model's arithmetic is unchanged).
  double heldVelocityFactor_ = 1.0;
  double fixtureDeflection_ = 0.0;     // m, x_f(F_s) at the end of the period
  LowFrequencyGain lowFrequencyGain_;  // the opening F~ sees: null pressure gain at low frequency
  ForceCharacteristic force_;
  HydraulicDamping damping_;
  LeadLagRealisation leadLag_;
  double nullPosition_ = 0.0;
  double velocityPole_ = 0.0;  // rad/s
  double inverseMass_ = 0.0;   // 1/kg: a product in the derivatives instead of a division

  // Running state.
  ActuatorContinuousState x_{};
  std::int64_t steps_ = 0;
  double pistonPosition_ = 0.0;
  double supplyPressure_ = 0.0;  // Pa
  StandardNormal noise_;         // defined sequence: a seed is the same run with every library
  boost::numeric::odeint::runge_kutta4<ActuatorContinuousState> stepper_;
  std::shared_ptr<const ExponentialTable> exponential_;  // null with the RK4 integrator

  // Inputs held over the current period (read by derivatives()).
  double heldForce_ = 0.0;
  double heldCommand_ = 0.0;
  double heldPistonVelocity_ = 0.0;
  DampingCurve heldCurve_;
  // Values of the current period's discrete part, from beginStep() to endStep().
  double stepCurrent_ = 0.0;
  double stepStaticPosition_ = 0.0;
  double stepValvePosition_ = 0.0;
  double stepStaticForce_ = 0.0;
};

/// Trim current (A) that puts the actuator at rest at F~ = 0: the current whose virgin-curve
/// hysteresis output, through G(1), is the null position of F~ (bisection on the loop span).
double restCurrentOffset(const ActuatorConfig& config);

}  // namespace rigbench::sim
