#pragma once
/// @file contactDetector.h
/// Contact detection of section 5.5.2: contact is declared when one actuator's sensed force
/// changes by more than a threshold between two consecutive samples (actuator 2, 10 N, in the
/// thesis). Once detected it stays detected until reset().

#include <string>

namespace rigbench {

struct ContactDetectorConfig {
  double forceStepThreshold = 10.0;  ///< [N], > 0
  int actuator = 2;                  ///< 1 or 2: the actuator whose force is watched

  bool isValid(std::string* error) const;
};

class ContactDetector {
 public:
  /// @throws std::invalid_argument for an invalid configuration.
  explicit ContactDetector(const ContactDetectorConfig& config = {});

  /// Feeds one sample of the watched force [N] at time t [s]; returns true once contact has been
  /// detected (at this or an earlier sample). NaN samples are ignored (they neither trigger nor
  /// become the reference).
  /// @note real-time safe: no allocation, no locks, no I/O.
  bool update(double force, double t) noexcept;

  bool detected() const { return detected_; }
  double detectionTime() const { return detectionTime_; }
  const ContactDetectorConfig& config() const { return config_; }
  /// @note real-time safe.
  void reset() noexcept;

 private:
  ContactDetectorConfig config_;
  double previous_ = 0.0;
  bool havePrevious_ = false;
  bool detected_ = false;
  double detectionTime_ = 0.0;
};

}  // namespace rigbench
