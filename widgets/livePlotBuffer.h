#pragma once
/// @file livePlotBuffer.h
/// The data side of the live plot, without Qt: the channels derived from a telemetry sample, the
/// rolling buffer of the last seconds of every channel, min/max decimation per pixel column and
/// the value of a sampled signal at a time (for the measurement cursors).

#include <cstddef>
#include <string>
#include <vector>

#include "hw/telemetry.h"

namespace rigbench::widgets {

/// The channels a live plot can show, each computed from one hw::TelemetrySample.
enum class LiveChannel {
  DesiredAngle,         ///< gamma_d [rad]
  Angle,                ///< gamma [rad]
  TrackingError,        ///< gamma_d - gamma [rad]
  DesiredVelocity,      ///< gamma_d' [rad/s]
  Velocity,             ///< gamma' [rad/s]
  DesiredAcceleration,  ///< gamma_d'' [rad/s^2]
  Torque,               ///< commanded joint torque [N m]
  ForceCommand1,        ///< f1 set-point [N]
  ForceCommand2,        ///< f2 set-point [N]
  SensedForce1,         ///< load cell 1 [N]
  SensedForce2,         ///< load cell 2 [N]
  ForceError1,          ///< f1 set-point - load cell 1 [N]
  ForceError2,          ///< f2 set-point - load cell 2 [N]
  Length1,              ///< LVDT 1 [m]
  Length2,              ///< LVDT 2 [m]
  ValveCurrent1,        ///< valve 1 current [A] (NaN when the backend does not measure it)
  ValveCurrent2,        ///< valve 2 current [A]
  ValveCurrentCommand1,  ///< valve 1 current commanded [A] (NaN in a force-mode run)
  ValveCurrentCommand2,  ///< valve 2 current commanded [A]
  Contact,              ///< contact detected, 0 or 1 [-]
  Saturated,            ///< a force command was clipped, 0 or 1 [-]
};

/// Number of LiveChannel values.
constexpr std::size_t kLiveChannelCount = 21;

/// Every channel, in declaration order.
std::vector<LiveChannel> allLiveChannels();

/// Legend name, e.g. "gamma_d" or "f1 cmd".
std::string channelName(LiveChannel channel);
/// SI unit text, e.g. "rad", "N m"; "-" for the 0/1 flags.
std::string channelUnit(LiveChannel channel);
/// The quantity shared by channels of one plot, e.g. "angle", "force"; channels with the same
/// quantity share a plot (and its unit).
std::string channelQuantity(LiveChannel channel);
/// The channel's value in a sample.
double channelValue(LiveChannel channel, const hw::TelemetrySample& sample) noexcept;

/// The last samples of every LiveChannel, oldest first, in a fixed-capacity ring (the oldest
/// sample is overwritten when full). Not thread-safe: the GUI thread owns it.
class LiveChannelBuffer {
 public:
  /// @throws std::invalid_argument when capacity < 2.
  explicit LiveChannelBuffer(std::size_t capacity);

  /// Appends a sample (allocates nothing).
  void append(const hw::TelemetrySample& sample) noexcept;
  /// Removes every sample.
  void clear() noexcept;

  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  /// Time [s] of the i-th stored sample (0: oldest); i < size().
  double time(std::size_t i) const noexcept { return time_[index(i)]; }
  /// Value of a channel in the i-th stored sample; i < size().
  double value(LiveChannel channel, std::size_t i) const noexcept;
  /// Samples appended since construction (including overwritten ones).
  std::size_t appendedTotal() const noexcept { return appended_; }
  /// Index of the first stored sample with time >= t (size() when none).
  std::size_t lowerBound(double t) const noexcept;
  /// A channel's value at time t, linearly interpolated between the stored samples around it;
  /// NaN when t is outside the stored times or the buffer is empty.
  double valueAt(LiveChannel channel, double t) const noexcept;

 private:
  std::size_t index(std::size_t i) const noexcept { return (start_ + i) % capacity_; }

  std::size_t capacity_;
  std::size_t start_ = 0;
  std::size_t size_ = 0;
  std::size_t appended_ = 0;
  std::vector<double> time_;
  std::vector<std::vector<double>> values_;  // [channel][slot]
};

/// Min/max decimation per column of width `bucketWidthS` starting at `originS`: samples fed in
/// time order; for every column that holds samples it emits its first sample, its extreme values
/// and its last sample, in time order (at most 4 points), so a line through the output draws the
/// same vertical extent per pixel column as the raw data. Columns with at most 3 samples are
/// passed through unchanged. Non-finite samples are skipped.
class MinMaxDecimator {
 public:
  struct Point {
    double t;
    double v;
  };

  /// @throws std::invalid_argument unless bucketWidthS > 0 and both are finite.
  MinMaxDecimator(double originS, double bucketWidthS);

  /// Feeds one sample; completed columns are appended to `out`.
  void add(double t, double v, std::vector<Point>& out);
  /// Appends the column still open (if any) to `out` and starts afresh.
  void flush(std::vector<Point>& out);
  /// Number of samples in the open column.
  std::size_t pending() const noexcept { return count_; }

 private:
  double origin_;
  double width_;
  long long column_ = 0;
  std::size_t count_ = 0;
  Point first_{0, 0};
  Point min_{0, 0};
  Point max_{0, 0};
  Point last_{0, 0};
  Point raw_[3] = {{0, 0}, {0, 0}, {0, 0}};
};

/// Value of y(t) linearly interpolated on sorted times `t` (NaN outside [t.front(), t.back()],
/// for empty or differently sized inputs, or when a neighbour is NaN).
double interpolateAt(const std::vector<double>& t, const std::vector<double>& y, double at);

}  // namespace rigbench::widgets
