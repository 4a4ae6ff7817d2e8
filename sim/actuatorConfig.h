#pragma once
/// @file actuatorConfig.h
/// Configuration of one simulated ASI jet-pipe hydraulic actuator (thesis Fig. 2.4): every
/// published and chosen parameter of the model, in SI units, validated as a whole. Loaded from the
/// `[actuator]` section of resources/rig.toml; docs/model.md gives the equations that use it.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace rigbench::sim {

/// Largest number of points of the hysteresis major loop's ascending branch.
inline constexpr std::size_t kMaxHysteresisPoints = 16;
/// Largest number of knots of the hydraulic-damping splines.
inline constexpr std::size_t kMaxDampingKnots = 16;

/// Force-loop controller and valve driver (Fig. 2.4, eq. 2.17-2.18).
struct ControllerConfig {
  double ka = 0.0013;  ///< A/N per unit of controller gain, K_a of Fig. 2.4, > 0
  double kf = 2.44;    ///< proportional force gain K_f (dimensionless), > 0
  /// Lead-lag C(s) = gain (tz1 s + 1)(tz2 s + 1) / ((tp1 s + 1)(tp2 s + 1)); time constants in s.
  double leadLagGain = 7.5;
  std::array<double, 2> leadLagZeroTimeConstants{0.008, 0.027};  ///< s, each > 0
  std::array<double, 2> leadLagPoleTimeConstants{0.0008, 0.3};   ///< s, each > 0
  double currentOffset = 0.0;           ///< A, trim added to the controller output, |.| < limit
  double currentLimit = 1.0;            ///< A, valve current saturation +-limit, > 0
  double currentResolution = 0.488e-3;  ///< A, driver resolution (0 = none), >= 0
};

/// Valve hysteresis i_v -> x~_v, a Prandtl-Ishlinskii model identified from the ascending branch
/// of the major loop (the descending branch is its point reflection about the loop centre).
struct HysteresisConfig {
  /// Number of points used in `currents` / `positions` (2..kMaxHysteresisPoints).
  std::size_t pointCount = 0;
  /// A, increasing, first = -limit of the loop, last = +limit (the loop spans [first, last]).
  std::array<double, kMaxHysteresisPoints> currents{};
  /// m, static valve tip position on the ascending branch at each current; the slopes between
  /// consecutive points must be positive and non-decreasing (convex branch, PI weights >= 0).
  std::array<double, kMaxHysteresisPoints> positions{};

  /// Checks the loop points (messages name field, value, rule). Never throws.
  bool isValid(std::string* error) const;
};

/// Valve dynamics G(z) = gain z / ((z - p1)(z - p2)) at the plant sample period (eq. 2.15).
struct ValveDynamicsConfig {
  double gain = 0.01203;
  std::array<double, 2> poles{0.9762, 0.4947};  ///< real poles, each in (-1, 1)
};

/// Static force characteristic from the orifice-area model (eq. 2.1-2.8).
struct ForceCharacteristicConfig {
  double pushArea = 2.6087e-4;  ///< m^2, piston area A1 on the push side, > 0
  double pullArea = 2.0290e-4;  ///< m^2, piston area A2 on the pull side, > 0
  /// Ratio P~s/Ps of the effective stall pressure to the supply pressure, in (0, 1].
  double stallPressureRatio = 1.0;
  /// m, half-width of the orifice opening: every orifice area is a = clamp(underlap +- x_v, 0, 2
  /// underlap), so the force saturates at |x_v - centre| >= underlap; > 0.
  double underlap = 2.5e-5;
  double centre = 0.0;  ///< m, valve position where the four orifices are equal
};

/// Fluid dynamics D(z) = K (z - zr) prod(z^2 + n1 z + n0) / (z^d prod(z^2 + a1 z + a0)) (eq. 2.16).
struct FluidDynamicsConfig {
  double gain = -0.7;     ///< K (sign reconstructed, model-sheet)
  double realZero = 2.0;  ///< zr
  std::array<std::array<double, 2>, 3> numeratorQuadratics{{{-1.7, 2.2}, {0.14, 1.4}, {2.2, 1.3}}};
  std::array<std::array<double, 2>, 3> denominatorQuadratics{
      {{1.55, 0.67}, {0.04, 0.66}, {0.63, 0.47}}};
  int delayPoles = 2;  ///< d, poles at z = 0 (0..4)
};

/// Hydraulic damping, eq. 2.13: F_d = A [tanh(s(|v|+d)) - tanh(s d)] sgn(v) + c v, with A, s, d
/// monotone-cubic (PCHIP) interpolated over the valve opening |x_v - x_null|.
struct DampingConfig {
  std::size_t knotCount = 0;                          ///< 2..kMaxDampingKnots
  std::array<double, kMaxDampingKnots> openings{};    ///< m, increasing from 0
  std::array<double, kMaxDampingKnots> amplitudes{};  ///< N (A), >= 0, at the reference pressure
  std::array<double, kMaxDampingKnots> sharpness{};   ///< s/m (s), > 0
  std::array<double, kMaxDampingKnots> offsets{};     ///< m/s (d)
  double linear = 4000.0;             ///< N s/m, linear term (40 N/(cm/s) in the thesis), >= 0
  double velocityFilterHz = 40.0;     ///< Hz, pole of the band-limited velocity, > 0
  double referencePressure = 3.45e6;  ///< Pa, supply pressure at which A was fitted, > 0

  /// Checks knots and coefficients (messages name field, value, rule). Never throws.
  bool isValid(std::string* error) const;
};

/// Modified Dahl friction, eq. 2.9: dF_f/dt = sigma (F_f - F_c sgn v)^2 v.
struct FrictionConfig {
  double sigma = 1.0e4;  ///< 1/(N m) (100 1/(N cm) in the thesis), >= 0
  double coulomb = 7.0;  ///< N, F_c, >= 0
};

/// Actuator mechanics and load cell, eq. 2.10-2.11.
struct MechanicsConfig {
  double mass = 0.560;                ///< kg, actuator minus piston, > 0
  double sensorStiffness = 3.7592e6;  ///< N/m (37592 N/cm), > 0
  double sensorDamping = 425.0;       ///< N s/m (4.25 N/(cm/s)), >= 0
};

/// Sensors as the rig has them (12-bit A/D), with optional seeded Gaussian noise.
struct SensorConfig {
  double lvdtResolution = 1.78e-5;  ///< m per count (0 = unquantised), >= 0
  double forceResolution = 0.37;    ///< N per count (0 = unquantised), >= 0
  double lvdtNoise = 0.0;           ///< m, standard deviation, >= 0
  double forceNoise = 0.0;          ///< N, standard deviation, >= 0
  std::uint64_t seed = 1;           ///< noise generator seed
};

/// Force-loop effects of the rig as built that the published blocks leave out (docs/model.md,
/// section 7). All off by default and in resources/rig.toml (the published model); the optional
/// table `[actuator.asBuilt]` of a rig file switches them on.
struct AsBuiltEffectsConfig {
  /// Replace G(z) and D(z) by the tenth-order ARX model of eq. 2.14 (sign reading of the model
  /// sheet), normalised to G(1): x_v = G(1) B(z)/(A(z) B(1)/A(1)) x~_v and F = D(1) F~(x_v).
  bool arxLinearPart = false;
  /// Hz, bandwidth of the valve driver (a first-order lag on the valve current after the
  /// saturation); 0 = ideal driver (off), else in [20, 5000].
  double driverBandwidthHz = 0.0;
  /// A/s, largest rate of change of the valve coil current the driver delivers (its slew rate:
  /// the amplifier's voltage limit over the coil's inductance), after the saturation, the delay
  /// and the driver's lag; 0 = off (the current follows the controller at once), else in
  /// [1, 1e6].
  double driverSlewRate = 0.0;
  /// s, extra transport delay between the controller's current and the valve, a whole number of
  /// plant periods (rounded), 0 = off, at most kMaxLoopDelaySteps periods.
  double loopDelay = 0.0;
  /// N/s, largest rate of change of the pressure force F~ (the valve's flow limit charging the
  /// oil volume: dF/dt <= A beta Q_max / V); 0 = off (F~ follows x_v at once), else >= 1e3.
  double forceRateLimit = 0.0;
  /// N/m, stiffness of the actuator's fixture (the mount between the actuator body and ground)
  /// under push, when the fixture is compressed; 0 = rigid fixture (off, the published model's
  /// assumption). On: fixtureStiffnessPush and fixtureStiffnessPull both in [1e4, 1e9].
  double fixtureStiffnessPush = 0.0;
  /// N/m, the fixture's stiffness under pull (tension); 0 only together with the push side.
  double fixtureStiffnessPull = 0.0;
  /// Shape of the fixture's stiffness characteristic, dimensionless, in [-0.45, 10]: the fixture
  /// deflection is x_f(F) = F / k(F) (1 + n |F| / kFixtureReferenceForce) with k the push or pull
  /// stiffness by the sign of F; n > 0 softens (bends more at high force), n < 0 hardens, 0 is
  /// linear. The lower bound keeps the compliance dx_f/dF > 0 up to 1000 N.
  double fixtureNonlinearity = 0.0;
  /// Static pressure gain at null over the identified (high-frequency) one, g, dimensionless:
  /// the opening F~ sees is x_v + (g - 1) LP(x_v - x_null), LP a first-order low-pass at
  /// lowFrequencyGainCornerHz (sim/actuatorLowFrequencyGain.h). 1 = off, else in (1, 10].
  double lowFrequencyGainRatio = 1.0;
  /// Hz, corner of that low-pass (the pole; the zero is at g times it); in [0.01, 100] when on.
  double lowFrequencyGainCornerHz = 0.0;
  /// m, largest low-passed opening from null the boost acts on (the underlap region: the gain
  /// rises near null only); 0 = unlimited, else in [1e-8, 1e-3].
  double lowFrequencyGainSpan = 0.0;
};

/// N, the force at which the fixture's nonlinear term changes its compliance by n (see
/// AsBuiltEffectsConfig::fixtureNonlinearity).
inline constexpr double kFixtureReferenceForce = 1000.0;

/// Fixture deflection (m, > 0 compressed under push) carrying the force `force` (N, > 0 push):
/// F / k (1 + n |F| / F_ref) with the push or pull stiffness of `effects`; 0 with a rigid fixture.
/// @note real-time safe.
double fixtureDeflection(const AsBuiltEffectsConfig& effects, double force);

/// Fixture compliance dx_f/dF (m/N) at `force` (N): (1 + 2 n |F| / F_ref) / k; 0 with a rigid
/// fixture. @note real-time safe.
double fixtureCompliance(const AsBuiltEffectsConfig& effects, double force);

/// Largest extra force-loop delay, in plant periods.
inline constexpr int kMaxLoopDelaySteps = 32;

/// How the continuous part (docs/model.md 1.1) is integrated over each sample period.
enum class ActuatorIntegrator : std::uint8_t {
  RungeKutta4,  ///< Boost.Odeint runge_kutta4, `substeps` fixed steps (rig file: "rk4")
  /// Exponential (ETDRK4, Cox-Matthews) on the load cell, band-limited velocity and lead-lag with
  /// the damping linearised on a slope grid, exactly; the rest explicitly ("exponential")
  Exponential,
};

/// Complete configuration of one actuator. Defaults are the published values; the chosen values
/// (hysteresis loop, damping knots, trim) come from rig.toml.
struct ActuatorConfig {
  double samplePeriod = 2.0e-4;  ///< s, plant rate of the discrete blocks (5 kHz), > 0
  int substeps = 4;              ///< integrator steps per sample period (1..64)
  /// rig file key `integrator` ("rk4" when absent)
  ActuatorIntegrator integrator = ActuatorIntegrator::RungeKutta4;
  double supplyPressure = 3.45e6;  ///< Pa, > 0; hydraulic and damping forces scale with it
  ControllerConfig controller;
  HysteresisConfig hysteresis;
  ValveDynamicsConfig valve;
  ForceCharacteristicConfig force;
  FluidDynamicsConfig fluid;
  DampingConfig damping;
  FrictionConfig friction;
  MechanicsConfig mechanics;
  SensorConfig sensors;
  AsBuiltEffectsConfig asBuilt;  ///< off unless the rig file has [actuator.asBuilt]

  /// Checks every field; on failure fills `error` (if given) with messages naming field, value,
  /// rule. Never throws.
  bool isValid(std::string* error) const;
};

/// Loads the `[actuator]` section (and its sub-tables) of a rig parameter file.
/// @throws std::invalid_argument if the file is not a regular file (checkParameterFilePath()),
///   cannot be parsed, does not declare schema = "rigbench-rig/1", a key is missing or has the
///   wrong type (an integer key such as substeps given 2.5; message names file, key, value and
///   rule), or the result fails ActuatorConfig::isValid.
ActuatorConfig loadActuatorConfig(const std::string& path);

/// Path of the rig parameter file in use: the same rule as core's defaultParameterFilePath()
/// (RIGBENCH_PARAMETERS, else $RIGBENCH_RESOURCE_DIR/rig.toml, else the build's
/// resources/rig.toml), so that the simulator and every checker read one file.
std::string defaultRigFile();

}  // namespace rigbench::sim
