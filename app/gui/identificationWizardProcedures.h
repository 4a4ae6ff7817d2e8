#pragma once
/// @file identificationWizardProcedures.h
/// What the identification wizard runs, without Qt: the locked-actuator ARX identification with
/// order selection, the force loop's and the joint's measured frequency responses with coherence
/// (today sim/identificationExperiments.h on the simulator directly: this file is the one place to
/// switch to the rig-backend procedures), the model's and the design's responses beside them, and
/// how the identified models are stored (a parameter set of kind model) and exported (CSV of the
/// responses, JSON of the ARX model). docs/identification.md, docs/calibration.md.

#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/calibrationWizardProcedures.h"
#include "core/identification/arxModel.h"
#include "core/identification/measuredResponse.h"

namespace rigbench::app {

/// One frequency response as sampled points.
struct SampledResponse {
  std::string name;
  std::vector<double> frequencyHz;
  std::vector<std::complex<double>> response;
  std::vector<double> coherence;  ///< empty for a model's or design's curve
  bool empty() const { return frequencyHz.empty(); }
};

struct IdentificationWizardSettings {
  bool actuator = true;          ///< the locked actuator's ARX model
  bool forceLoop = true;         ///< the proportional force loop's response (A4)
  bool joint = true;             ///< the joint's response under PD (J11)
  double prbsAmplitudeA = 0.02;  ///< PRBS level on the valve current, A (> 0)
  double prbsDurationS = 2.0;    ///< PRBS record, s (> 0)
  double forcePeakN = 120.0;     ///< multisine peak on the force command, N (> 0)
  int forceRealisations = 4;     ///< random-phase realisations (>= 1)
  double jointPeakRad = 0.05;    ///< multisine peak on the angle, rad (> 0)
  int jointRealisations = 6;     ///< (>= 1)
  bool isValid(std::string* error) const;
};

struct IdentifiedActuator {
  identification::ArxOrderSelection selection;
  SampledResponse measured;      ///< H1 of the PRBS record, relative to the ARX model's DC gain
  SampledResponse identified;    ///< the chosen ARX model, relative to its DC gain
  SampledResponse linearBlocks;  ///< the simulator's linear blocks (the model), relative to DC
  SampledResponse thesis;        ///< eq. 2.14, relative to DC (the thesis' design model)
  std::vector<std::complex<double>> poles;  ///< of the chosen model, in z
  std::vector<std::complex<double>> zeros;
  std::vector<std::complex<double>> thesisPoles;
  double openLoopBandwidthHz = 0.0;  ///< A3 (15-25 Hz)
  std::string summary;
};

struct IdentifiedLoop {
  std::string title;
  SampledResponse measured;      ///< closed loop T, with coherence
  SampledResponse model;         ///< T of the model (may be empty)
  SampledResponse design;        ///< T of the design (may be empty)
  SampledResponse measuredLoop;  ///< L = T / (1 - T) from the measurement
  SampledResponse modelLoop;
  SampledResponse designLoop;
  double measuredBandwidthHz = 0.0;
  double designBandwidthHz = 0.0;   ///< NaN when the design gives none
  std::string designBandwidthText;  ///< e.g. "A4: 80-130 Hz"
  identification::MeasuredMargins measuredMargins{};
  std::optional<identification::MeasuredMargins> designMargins;
  std::string summary;
};

struct IdentificationWizardOutcome {
  bool completed = false;  ///< false: `error` says why (nothing is saved)
  std::string error;
  std::optional<IdentifiedActuator> actuator;
  std::optional<IdentifiedLoop> forceLoop;
  std::optional<IdentifiedLoop> joint;
};

/// Runs the chosen identifications ("sim" only for now); `step(text)` says which one starts (from
/// the calling thread); `cancelled()` is asked between them. Never throws. Blocks.
IdentificationWizardOutcome runIdentificationWizard(
    const WizardRig& rig, const IdentificationWizardSettings& settings,
    const std::function<void(const std::string&)>& step, const std::function<bool()>& cancelled);

/// The identified models as JSON (ARX coefficients, orders, fit, poles and zeros; bandwidths and
/// margins of the loops).
std::string identifiedModelJson(const IdentificationWizardOutcome& outcome);

/// Stores the identified models as a parameter set of kind model for the rig. @return its id.
/// @throws std::logic_error when not completed; std::runtime_error from the database.
db::ParameterSetId saveIdentifiedModels(const WizardRig& rig,
                                        const IdentificationWizardSettings& settings,
                                        const IdentificationWizardOutcome& outcome,
                                        const std::string& name);

/// Writes every response (measured with coherence, model, design) as CSV rows
/// "response,frequency_hz,magnitude_db,phase_deg,coherence". @throws std::runtime_error.
void exportResponsesCsv(const IdentificationWizardOutcome& outcome, const std::string& path);

/// Writes identifiedModelJson(). @throws std::runtime_error when the file cannot be written.
void exportArxJson(const IdentificationWizardOutcome& outcome, const std::string& path);

}  // namespace rigbench::app
