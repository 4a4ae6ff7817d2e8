#pragma once
/// @file localisation.h
/// Where a simulated run disagrees with the measured one (issue 11, step 2): per channel, the
/// residual e = measured - simulated against the channel's measurement floor; the time windows,
/// the frequency bands and the operating regions where it rises above that floor; and the bands
/// where the measured frequency response from the reference to the angle differs from the
/// simulated one. Scores, not only plots: every finding carries its share of the residual energy.
///
/// Floors (measurementFloor.h): sigma_floor = sqrt(sigma_m^2 + sigma_s^2), sigma_m and sigma_s
/// the measurement floors of the measured and simulated channel: the residual's standard
/// deviation if the model were exact up to independent white noise and rounding on both sides.
/// On a closed-loop run that is too low for the forces and the angle (the loop turns sensor noise
/// into slow wander): give a second replay with other noise seeds (simulatedAgain) and the floor
/// is raised to the difference of the two replays, per sample and per frequency.
/// Thresholds are stated in LocalisationOptions; why they are what they are in
/// docs/diagnosisAnalysis.md.
///
/// Missing samples (NaN) in any signal are skipped wherever they occur.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/diagnosis/spectralEstimates.h"
#include "core/diagnosis/whiteness.h"

namespace rigbench::diagnosis {

/// One run, measured and simulated, on the same time stamps.
struct LocalisationInput {
  std::vector<double> t;  ///< [s], strictly increasing, nominally equally spaced
  /// Channel name -> samples, the same length as t. The rig-log names: "gamma" [rad] (required),
  /// "fs1", "fs2" [N], "lvdt1", "lvdt2" [m]; any other channel is localised too.
  std::map<std::string, std::vector<double>> measured;
  /// The same channels from the replay; a channel is localised when it is in both maps.
  std::map<std::string, std::vector<double>> simulated;
  /// Optional, per channel: the same replay once more with other noise seeds. Its difference to
  /// `simulated` is what a perfect model would leave: the measurement noise and the noise the
  /// closed loop propagates into its outputs (a controller reacting to LVDT noise moves the
  /// forces far above the load cell's own noise). Where given, it raises the floor to that.
  std::map<std::string, std::vector<double>> simulatedAgain;
  std::vector<double> gammaDes;  ///< [rad] reference; empty: no frequency-response comparison
  std::vector<double> i1;        ///< [A] valve currents as measured; empty (either): no
  std::vector<double> i2;        ///<     "both valves drawing high flow" bins
  std::vector<double> contact;   ///< 1 while in contact, else 0; empty: no contact bins
};

/// Thresholds of the localisation; defaults as documented in docs/diagnosisAnalysis.md.
struct LocalisationOptions {
  // Per channel.
  double channelFactor = 1.5;  ///< a channel is significant when RMS(e) > this * floor, > 1
  double confidence = 0.99;    ///< ... and the chi-square test rejects "e is floor noise", (0, 1)
  // Time windows.
  double windowSeconds = 0.1;  ///< moving-RMS window [s], > 0 (at least 4 samples)
  double windowFactor = 2.5;   ///< a window is flagged when its RMS > this * floor, > 1
  // Frequency bands.
  std::size_t segmentLength = 0;  ///< Welch segment [samples]; 0: defaultSegmentLength(N)
  double bandFactor = 4.0;  ///< residual PSD above this * the floor's white PSD 2 sigma^2/fs, > 1
  double frfMagnitudeDb = 2.0;  ///< FRF mismatch when |20 log10 |Hm/Hs|| > this [dB], > 0
  double frfPhaseDeg = 15.0;    ///< ... or |arg(Hm/Hs)| > this [deg], > 0
  double frfCoherence = 0.9;    ///< ... where both coherences exceed this, in (0, 1)
  // Operating regions.
  int angleBins = 6;              ///< equal-width bins over the 1st..99th percentile of gamma, >= 1
  int velocityBins = 6;           ///< even, >= 2: symmetric about 0 over +-99th pct of |gamma'|
  int forceBins = 4;              ///< over 0..99th percentile of (|fs1| + |fs2|) / 2, >= 1
  double highFlowFraction = 0.5;  ///< |i| high above this * 99th percentile of |i|, in (0, 1)
  std::size_t minBinSamples = 200;  ///< fewer samples: the bin is reported but not scored, >= 10
  double regionFactor = 1.5;        ///< a bin is above the floor when its RMS > this * floor, > 1
  double velocityWindowSeconds = 0.02;  ///< least-squares slope window for gamma' [s], > 0

  bool isValid(std::string* error) const;
};

/// A stretch of time where the moving RMS of the residual stays above windowFactor * floor.
struct TimeWindow {
  double start = 0.0;      ///< [s], time of the first window centre above the threshold
  double end = 0.0;        ///< [s], time of the last one (accurate to about +-windowSeconds / 2)
  double peakRatio = 0.0;  ///< largest moving RMS / floor inside
  double rmsRatio = 0.0;   ///< RMS(e) over [start, end] / floor
  /// Excess energy share: sum over [start, end] of (e^2 - floor^2), clipped at 0, over the run's
  /// sum of e^2; in [0, 1]. The part of the residual's energy this window holds beyond the floor.
  double score = 0.0;
};

/// A contiguous band where the residual PSD exceeds bandFactor * the floor's white level.
struct FrequencyBand {
  double fLowHz = 0.0;     ///< lower edge [Hz] (bin centre - df/2, >= 0)
  double fHighHz = 0.0;    ///< upper edge [Hz] (bin centre + df/2, <= fs/2)
  double peakHz = 0.0;     ///< frequency of the largest PSD in the band
  double peakRatio = 0.0;  ///< that PSD / floor level
  /// Share of the residual's (mean-removed) energy in the band, sum_band S df / sum_all S df.
  double energyShare = 0.0;
  double score = 0.0;  ///< excess share: sum_band (S - floor level) df / sum_all S df, in [0, 1]
};

/// A band where the measured and simulated frequency responses from gamma_des to gamma differ.
struct FrequencyResponseMismatch {
  double fLowHz = 0.0;
  double fHighHz = 0.0;
  double worstMagnitudeDb = 0.0;  ///< 20 log10 |Hm/Hs| of largest size in the band (signed)
  double worstPhaseDeg = 0.0;     ///< arg(Hm/Hs) of largest size in the band, (-180, 180]
  double meanCoherence = 0.0;     ///< mean of min(Cm, Cs) over the band's bins
  std::size_t bins = 0;
};

/// One bin of an operating-region map.
struct OperatingRegionBin {
  /// "angle" [rad], "velocity" [rad/s], "force" [N], "high_flow" (0 or 1: both |i1| and |i2|
  /// high) or "contact" (0 or 1).
  std::string variable;
  double low = 0.0;   ///< bin edge in the variable's unit (the outer bins also hold the values
  double high = 0.0;  ///< beyond the percentile range); low == high for the 0/1 variables
  std::size_t samples = 0;
  bool enoughSamples = false;  ///< samples >= minBinSamples; if false the figures below are 0
  double residualRms = 0.0;    ///< RMS(e) over the bin's samples, channel unit
  double ratioToFloor = 0.0;   ///< residualRms / floor
  /// Excess energy share: sum over the bin of (e^2 - floor^2), clipped at 0, over the run's sum
  /// of e^2; in [0, 1]. Bins of one variable partition the samples, so their scores sum to <= 1.
  double score = 0.0;
  bool aboveFloor = false;  ///< enoughSamples and ratioToFloor > regionFactor
};

/// Everything localised on one channel.
struct ChannelResidualReport {
  std::string channel;
  std::size_t samples = 0;   ///< finite residual samples
  double residualRms = 0.0;  ///< RMS(e), offset included, channel unit
  double residualMean = 0.0;
  double measuredFloorSigma = 0.0;   ///< measurementFloorSigma(measured)
  double simulatedFloorSigma = 0.0;  ///< measurementFloorSigma(simulated)
  /// RMS(simulatedAgain - simulated), the perfect-model residual; 0 without simulatedAgain.
  double replayFloorSigma = 0.0;
  /// The floor: sqrt of the mean over the samples of the floor variance, which is
  /// measured^2 + simulated^2 (floors), raised where simulatedAgain is given to the moving mean
  /// square (over windowSeconds) of simulatedAgain - simulated.
  double floorSigma = 0.0;
  /// measuredFloorSigma > channelFactor * simulatedFloorSigma: the rig is noisier than the model
  /// says. Extra white noise raises the measured floor with the residual, so it shows here and
  /// not as a significant residual.
  bool measuredNoiseExceedsSimulated = false;
  double ratioToFloor = 0.0;  ///< residualRms / floorSigma (0 if both are 0)
  /// P(chi2(N) >= N RMS(e)^2 / floor^2): the chance that floor noise is this large; N the finite
  /// samples, or with simulatedAgain the effective samples of the replay difference.
  double pValue = 1.0;
  bool significant = false;  ///< ratioToFloor > channelFactor and pValue < 1 - confidence
  /// normalisedRmsError(measured, simulated); NaN where the measured channel is constant.
  double nrmse = 0.0;
  WhitenessResult whiteness;        ///< of e, lag defaultWhitenessLag(N)
  std::vector<TimeWindow> windows;  ///< by score, largest first
  PowerSpectrum residualSpectrum;   ///< Welch PSD of e
  double floorDensity = 0.0;        ///< white level 2 (measured^2 + simulated^2) / fs [unit^2/Hz]
  /// What the bands were compared with, per frequency of residualSpectrum: floorDensity, raised
  /// where simulatedAgain is given to the PSD of the replay difference (smoothed over 9 bins).
  std::vector<double> floorSpectrum;
  std::vector<FrequencyBand> bands;         ///< by score, largest first
  std::vector<OperatingRegionBin> regions;  ///< grouped by variable, in increasing value
};

/// The localisation of one run.
struct LocalisationReport {
  double sampleRateHz = 0.0;                    ///< 1 / median sampling interval
  std::vector<ChannelResidualReport> channels;  ///< in the input's channel-name order
  /// False when there is no reference or it is constant; then the fields below are empty.
  bool frequencyResponseCompared = false;
  FrequencyResponseEstimate measuredResponse;   ///< gamma_des -> measured gamma
  FrequencyResponseEstimate simulatedResponse;  ///< gamma_des -> simulated gamma
  std::size_t coherentBins = 0;                 ///< bins where both coherences exceed frfCoherence
  std::vector<FrequencyResponseMismatch> responseMismatches;  ///< in increasing frequency

  /// The channel's report, or nullptr.
  const ChannelResidualReport* channel(const std::string& name) const;
};

/// Localise the gap of one run.
/// @throws std::invalid_argument if !options.isValid(), t has fewer than 64 samples or is not
///         strictly increasing, "gamma" is missing from measured or simulated, a signal's length
///         differs from t's (naming it), a channel has fewer than 64 samples where both sides
///         are finite or no Welch segment of finite samples (naming the channel).
LocalisationReport localise(const LocalisationInput& input, const LocalisationOptions& options);

// The pieces, for the engine's before/after comparisons and for tests.

/// Centred moving RMS of e over `window` samples (>= 1; at the ends the window is truncated);
/// NaN samples are left out of each window; NaN where a window has no finite sample.
std::vector<double> movingRms(const std::vector<double>& e, std::size_t window);

/// Time windows where movingRms(e, round(windowSeconds fs)) > factor * floorSigma, merged when
/// less than one window apart; score as in TimeWindow. floorSigma > 0.
std::vector<TimeWindow> findTimeWindows(const std::vector<double>& t, const std::vector<double>& e,
                                        double floorSigma, double windowSeconds, double factor);
/// The same against a floor that varies in time: floorVariance[i] > 0 per sample [unit^2]; a
/// window is flagged when its RMS > factor * the RMS of the floor over the same window.
std::vector<TimeWindow> findTimeWindows(const std::vector<double>& t, const std::vector<double>& e,
                                        const std::vector<double>& floorVariance,
                                        double windowSeconds, double factor);

/// Bands where psd.density > factor * floorDensity (bins 1 .. M/2; DC is the segments' removed
/// mean), merged across a single bin below; score as in FrequencyBand. floorDensity > 0.
std::vector<FrequencyBand> findFrequencyBands(const PowerSpectrum& psd, double floorDensity,
                                              double factor);
/// The same against a floor density per frequency of psd (each > 0 from bin 1 on).
std::vector<FrequencyBand> findFrequencyBands(const PowerSpectrum& psd,
                                              const std::vector<double>& floorDensity,
                                              double factor);

/// Bands where measured and simulated responses differ (see LocalisationOptions), merged across
/// a single bin; both estimates on the same frequencies.
/// @throws std::invalid_argument if their frequency grids differ.
std::vector<FrequencyResponseMismatch> compareFrequencyResponses(
    const FrequencyResponseEstimate& measured, const FrequencyResponseEstimate& simulated,
    double magnitudeDb, double phaseDeg, double coherence, std::size_t* coherentBins = nullptr);

// Before/after on the same scale. The region bins' edges depend on the measured signals only, so
// the reports of the nominal and of an augmented replay of the same run have the same bins; time
// windows and bands are found from each residual, so measure the "before" ones on the "after"
// residual with these.

/// Sum of e^2 over the finite samples with start <= t <= end [unit^2].
/// @throws std::invalid_argument if t and e differ in length.
double residualEnergyBetween(const std::vector<double>& t, const std::vector<double>& e,
                             double start, double end);

/// Power of psd in [fLowHz, fHighHz]: sum of S df over the bins whose centre lies inside [unit^2].
double bandPower(const PowerSpectrum& psd, double fLowHz, double fHighHz);

}  // namespace rigbench::diagnosis
