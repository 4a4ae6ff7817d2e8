#pragma once
/// @file valveHysteresis.h
/// Valve hysteresis i_v -> x~_v (static valve tip position) as a Prandtl-Ishlinskii model: a
/// weighted sum of play operators identified from the ascending branch of the major loop. It
/// generates minor loops from the major loop: they close (return-point memory), stay inside the
/// major loop, and are the major loop's shape scaled to the reversal amplitude (Masing's rules).

#include <array>
#include <cstddef>

#include "sim/actuatorConfig.h"

namespace rigbench::sim {

class ValveHysteresis {
 public:
  /// @throws std::invalid_argument if the loop points break HysteresisConfig's rules (names them).
  explicit ValveHysteresis(const HysteresisConfig& config);

  /// Demagnetised state: every play operator at zero, output centre() for zero current.
  void reset();
  /// Sets the state reached by a long excursion to `current` from the virgin state (it lies on
  /// the initial loading curve).
  void resetTo(double current);

  /// Advances the model with input current (A; clipped to the loop span) and returns x~_v (m).
  /// @note real-time safe: no allocation, no locks, no I/O.
  double update(double current);

  /// Output for the current state without changing it (m).
  double output() const;

  /// Points of the ascending major-loop branch as given: position at `current` (m).
  double ascendingBranch(double current) const;
  /// Descending branch: the point reflection of the ascending one about (0, centre()).
  double descendingBranch(double current) const {
    return 2.0 * centre_ - ascendingBranch(-current);
  }

  double centre() const { return centre_; }
  double span() const { return span_; }  ///< A, the loop spans [-span, span]
  std::size_t operatorCount() const { return count_; }
  double threshold(std::size_t i) const { return thresholds_[i]; }
  double weight(std::size_t i) const { return weights_[i]; }

 private:
  HysteresisConfig config_;
  std::size_t count_ = 0;
  double centre_ = 0.0;
  double span_ = 1.0;
  std::array<double, kMaxHysteresisPoints> thresholds_{};
  std::array<double, kMaxHysteresisPoints> weights_{};
  std::array<double, kMaxHysteresisPoints> plays_{};
};

}  // namespace rigbench::sim
