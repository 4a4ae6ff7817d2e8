#pragma once
/// @file identificationExperiments.h
/// Identification procedures on the simulated rig (issue 13, docs/identification.md):
/// - the actuator with its piston locked: a low-amplitude PRBS on the valve current at the plant
///   rate, an ARX fit with order selection, compared with the simulator's linear blocks and with
///   the thesis's ARX model (eq. 2.14 as read in the model sheet);
/// - the force loop: a multisine on the force command, the H1 response with coherence, its
///   bandwidth and the margins of the loop behind it, beside targets A3-A5;
/// - the joint under PD: a multisine on the desired angle, the H1 response beside the ideal
///   (Kp + Kd s) / (s^2 + Kd s + Kp) (target J11), measured and designed bandwidth and margins.
/// Setup code: allocates, not real-time safe; throws std::invalid_argument for bad options.

#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "core/diagnosis/spectralEstimates.h"
#include "core/identification/arxModel.h"
#include "core/identification/measuredResponse.h"
#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"

namespace rigbench::sim {

/// The thesis's tenth-order ARX model of the locked actuator (eq. 2.14, the sign reading of
/// reference/model-sheet.md): na 10, nb 8, nk 3 at T = 0.2 ms, valve current [A] to force [N]
/// up to an unpublished scale (its B is scaled, so only the response relative to DC is meant).
identification::ArxModel thesisActuatorArx();

/// The simulator's linear blocks from valve position to sensed force, G(z) D(z) k_s S(j w)
/// (valve dynamics, fluid dynamics, load cell), relative to their DC gain: the shape an
/// identified current-to-force model should have if the nonlinear blocks only scale it.
std::complex<double> linearBlocksRelativeResponse(const ActuatorConfig& config, double frequencyHz);

struct ActuatorIdentificationOptions {
  double amplitudeA = 0.02;  ///< PRBS level +-amplitude about the trim [A], > 0
  int registerLength = 12;   ///< PRBS register (period 2^n - 1 plant samples), 4..20
  std::uint32_t seed = 1;    ///< PRBS seed
  double settleS = 0.2;      ///< PRBS run before the record starts [s], >= 0
  double durationS = 2.0;    ///< PRBS record [s], > 0
  double pistonPosition =
      0.0;  ///< m, where the piston is locked (mid-stroke: only the LVDT sees it)
  /// Orders searched (empty: na in {2, 4, 6, 8, 10}, nb in {2, 4, 6, 8}, nk in {1..4}).
  std::vector<identification::ArxOrders> candidates;
  identification::ArxSearchOptions search;

  bool isValid(std::string* error) const;
};

/// One frequency of the comparison, each response relative to its own DC gain.
struct ResponseComparisonPoint {
  double frequencyHz = 0.0;
  std::complex<double> identified;    ///< chosen ARX model
  std::complex<double> linearBlocks;  ///< linearBlocksRelativeResponse
  std::complex<double> thesisArx;     ///< eq. 2.14
};

struct ActuatorIdentification {
  std::vector<double> current;  ///< A, PRBS about the trim (mean removed)
  std::vector<double> force;    ///< N, measured F_s (mean removed)
  double sampleTime = 0.0;      ///< s
  identification::ArxOrderSelection selection;
  diagnosis::FrequencyResponseEstimate measured;    ///< H1 of the same record (N/A)
  std::vector<ResponseComparisonPoint> comparison;  ///< logarithmic grid 1-500 Hz
  /// Largest |20 log10 |identified| - 20 log10 |linear blocks|| up to 185 Hz, relative to DC [dB].
  double worstMagnitudeDeviationDb = 0.0;
  double identifiedPhaseAt95HzDeg = 0.0;    ///< relative to DC, unwrapped from 1 Hz
  double linearBlocksPhaseAt95HzDeg = 0.0;  ///< same, of the linear blocks
  double thesisArxPhaseAt95HzDeg = 0.0;     ///< same, of eq. 2.14
  double openLoopBandwidthHz = 0.0;         ///< -3 dB of the chosen model against 2 Hz (A3)
};

/// @throws std::invalid_argument for invalid options or configuration.
ActuatorIdentification identifyLockedActuator(const ActuatorConfig& config,
                                              const ActuatorIdentificationOptions& options = {});

struct ForceLoopIdentificationOptions {
  ForceLoop loop = ForceLoop::Proportional;
  double peakAmplitudeN =
      120.0;           ///< multisine peak on F_des [N] (OpenLoop: on the current [A]), > 0
  double minHz = 2.0;  ///< excited band [Hz]
  double maxHz = 400.0;
  std::size_t periodSamples = 2048;  ///< one multisine period at the plant rate (also the segment)
  std::size_t periods = 2;           ///< analysed periods per realisation (one more settles), >= 1
  /// Random-phase realisations, each run from rest (1: one Schroeder-phase multisine); >= 1.
  /// Their average is the best linear approximation; nonlinear distortion lowers the coherence.
  std::size_t realisations = 4;
  double attenuationDb = 3.0;  ///< bandwidth definition (A4: 3 dB, A5: 6 dB)
  double minCoherence = 0.9;

  bool isValid(std::string* error) const;
};

struct ForceLoopIdentification {
  diagnosis::FrequencyResponseEstimate measured;  ///< F_s / F_des
  double bandwidthHz = 0.0;                       ///< at attenuationDb against minHz
  identification::LoopFromClosedLoop loop;        ///< L = T / (1 - T) and its margins
  std::size_t coherentBins = 0;
};

/// @throws std::invalid_argument for invalid options, or if too few bins are coherent.
ForceLoopIdentification identifyForceLoop(const ActuatorConfig& config,
                                          const ForceLoopIdentificationOptions& options = {});

struct JointIdentificationOptions {
  double offsetRad = 0.3;          ///< operating angle
  double peakAmplitudeRad = 0.05;  ///< multisine peak about it, > 0
  double minHz = 0.25;
  double maxHz = 8.0;
  std::size_t periodSamples = 4096;  ///< at the control rate
  std::size_t periods = 2;           ///< analysed per realisation (one more settles), >= 1
  std::size_t realisations = 6;      ///< random-phase realisations (1: Schroeder phases), >= 1
  double minCoherence = 0.9;

  bool isValid(std::string* error) const;
};

struct JointIdentification {
  diagnosis::FrequencyResponseEstimate measured;  ///< gamma / gamma_des
  double kp = 0.0, kd = 0.0;                      ///< PD gains of the standard law
  std::vector<double> frequencyHz;                ///< coherent bins
  std::vector<double> deviationDb;                ///< 20 log10 |measured / ideal| at each
  double worstDeviationUpTo4HzDb = 0.0;           ///< J11: <= 2 dB
  double bandwidthHz = 0.0;                       ///< measured -3 dB against minHz
  double designBandwidthHz = 0.0;                 ///< of the ideal T
  identification::LoopFromClosedLoop loop;        ///< measured L = T / (1 - T)
  double designPhaseMarginDeg = 0.0;              ///< of L = (Kp + Kd s) / s^2
  double designGainCrossoverHz = 0.0;
};

/// PD law of the standard conditions (feedforward off, as J11), joint from rest at the offset.
/// @throws std::invalid_argument for invalid options or configuration, too few coherent bins.
JointIdentification identifyJoint(const JointSimulatorConfig& config,
                                  const JointIdentificationOptions& options = {});

}  // namespace rigbench::sim
