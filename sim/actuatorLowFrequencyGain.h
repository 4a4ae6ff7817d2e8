#pragma once

namespace rigbench::sim {

/// The valve's pressure gain at null as the rig had it at low frequency (as-built effect,
/// docs/model.md 7.1, `[actuator.asBuilt] lowFrequencyGainRatio`, `lowFrequencyGainCornerHz`).
///
/// The opening the static characteristic F~ sees is x_v + (g - 1) y with y a first-order
/// low-pass (corner f_c) of the opening from null, x_v - x_null: a lag-lead of static gain g and
/// high-frequency gain 1, H(s) = 1 + (g - 1) / (1 + s / (2 pi f_c)), pole at f_c, zero at g f_c.
/// Discretely (plant period T), y_n = y_(n-1) + alpha (u_n - y_(n-1)), alpha = 1 - exp(-2 pi f_c
/// T), so a step of the opening u reaches u (1 + (g - 1) (1 - (1 - alpha)^n)) after n periods. Off
/// (g = 1) it returns the opening unchanged.
class LowFrequencyGain {
 public:
  /// gainRatio g >= 1 (1 = off); cornerHz f_c > 0 when on (Hz); samplePeriod T > 0 (s). The
  /// caller validates (AsBuiltEffectsConfig::isValid via ActuatorConfig).
  /// span (m, >= 0): the low-passed opening is clamped to [-span, span] (the boost acts within
  /// that opening from null only, e.g. the underlap); 0 = unlimited.
  LowFrequencyGain(double gainRatio, double cornerHz, double samplePeriod, double span = 0.0);

  bool enabled() const { return extraGain_ != 0.0; }
  /// Sets the low-pass state to `openingFromNull` (m): the steady state of that opening.
  /// @note real-time safe.
  void reset(double openingFromNull) { lowPassed_ = clamped(openingFromNull); }
  /// One plant period: updates the low-pass with `openingFromNull` (m) and returns the opening
  /// F~ sees, relative to null (m). @note real-time safe: no allocation, no locks, no I/O.
  double step(double openingFromNull) {
    lowPassed_ = clamped(lowPassed_ + alpha_ * (openingFromNull - lowPassed_));
    return openingFromNull + extraGain_ * lowPassed_;
  }

 private:
  double clamped(double value) const {
    if (span_ <= 0.0) return value;
    return value > span_ ? span_ : (value < -span_ ? -span_ : value);
  }

  double extraGain_ = 0.0;  // g - 1
  double alpha_ = 0.0;
  double span_ = 0.0;       // m, 0 = unlimited
  double lowPassed_ = 0.0;  // m
};

}  // namespace rigbench::sim
