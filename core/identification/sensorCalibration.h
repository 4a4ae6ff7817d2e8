#pragma once
/// @file sensorCalibration.h
/// The mathematics of the actuator's sensor calibration and valve trim (thesis chapter 2,
/// "Sensor Calibration and Dynamics"; target A14): averages and straight-line fits with their
/// standard uncertainties, and the four results built from them. Plain value types, so that a
/// calibration store can save them as a parameter set (value and uncertainty per entry).
///
/// Uncertainties are standard (1 sigma) uncertainties. An average of readings quantised at
/// resolution q carries, besides its statistical part s / sqrt(N), the type-B part q / sqrt(12)
/// of the quantiser (a rig without noise reads the same count N times: s = 0, but the value is only
/// known to within a count).

#include <cstddef>
#include <string>
#include <vector>

namespace rigbench::identification {

/// A value with its standard uncertainty (same unit).
struct Estimate {
  double value = 0.0;
  double uncertainty = 0.0;  ///< >= 0
};

/// Mean of `samples` (finite, at least 2) with u = sqrt(s^2 / N + q^2 / 12), q = resolution >= 0.
/// @throws std::invalid_argument naming `what` for fewer than 2 samples, a non-finite sample or
///   a negative resolution.
Estimate averageReading(const std::vector<double>& samples, double resolution,
                        const std::string& what);

/// Least-squares line y = slope x + intercept with the standard errors of ordinary least squares
/// (residual variance with N - 2 degrees of freedom).
struct LineFit {
  double slope = 0.0;
  double intercept = 0.0;
  double slopeUncertainty = 0.0;
  double interceptUncertainty = 0.0;
  double covariance = 0.0;     ///< cov(slope, intercept)
  double residualSigma = 0.0;  ///< sqrt(sum r^2 / (N - 2))
  std::size_t samples = 0;
};
/// @throws std::invalid_argument naming `what` for different lengths, fewer than 3 points, a
///   non-finite value or an x that does not vary.
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y,
                const std::string& what);

/// LVDT reading = gain * length + offset (reading and length in m). The calibrated length of a
/// reading r is (r - offset) / gain.
struct LvdtCalibration {
  Estimate gain;              ///< dimensionless (reading m per true m)
  Estimate offset;            ///< m, the reading at length 0
  Estimate retractedReading;  ///< m, the average reading at the retracted stroke end
  Estimate extendedReading;   ///< m, at the extended end
};
/// From the average readings at the two stroke ends, whose true lengths (piston extension, m) are
/// known: gain = (r_ext - r_ret) / (L_ext - L_ret), offset = r_ret - gain L_ret, uncertainties
/// propagated from the two readings (independent). The lengths are taken as exact (the stroke's
/// mechanical stops).
/// @throws std::invalid_argument if L_ext <= L_ret or a reading's uncertainty is negative.
LvdtCalibration lvdtFromStrokeEnds(const Estimate& retractedReading,
                                   const Estimate& extendedReading, double retractedLength,
                                   double extendedLength);

/// Load-cell stiffness from a locked-piston force test: with the piston held, the LVDT reads the
/// piston extension plus the load-cell deflection F / k_s, so the calibrated LVDT length against
/// the measured force is a line of slope 1 / k_s. k_s = 1 / slope, u(k_s) = u(slope) / slope^2.
struct StiffnessEstimate {
  Estimate stiffness;  ///< k_s [N/m]
  LineFit line;        ///< length [m] against force [N]
};
/// @param forceN measured force, offset removed; @param lengthM calibrated LVDT length.
/// @throws as fitLine, or if the slope is not > 0 (the LVDT does not follow the load cell).
StiffnessEstimate stiffnessFromLockedPiston(const std::vector<double>& forceN,
                                            const std::vector<double>& lengthM);

/// Valve current trim: the current at which the force at rest is zero, from the forces measured
/// at a few currents around it: the root of the fitted line, -intercept / slope, with
/// u^2 = (u_c^2 + x0^2 u_m^2 + 2 x0 cov) / m^2 + q^2 / 12 (m the slope, c the intercept, q the
/// valve driver's current resolution: the set currents are only good to a step).
struct ValveTrim {
  Estimate currentOffset;  ///< A
  LineFit line;            ///< force [N] against current [A]
};
/// @throws as fitLine, or if the slope is 0 or the resolution negative.
ValveTrim valveTrimFromForces(const std::vector<double>& currentA,
                              const std::vector<double>& forceN, double currentResolutionA = 0.0);

}  // namespace rigbench::identification
