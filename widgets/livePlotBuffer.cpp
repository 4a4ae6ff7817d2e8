#include "widgets/livePlotBuffer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rigbench::widgets {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t slot(LiveChannel c) { return static_cast<std::size_t>(c); }
}  // namespace

std::vector<LiveChannel> allLiveChannels() {
  std::vector<LiveChannel> all;
  for (std::size_t i = 0; i < kLiveChannelCount; ++i) all.push_back(static_cast<LiveChannel>(i));
  return all;
}

std::string channelName(LiveChannel channel) {
  switch (channel) {
    case LiveChannel::DesiredAngle:
      return "gamma_d";
    case LiveChannel::Angle:
      return "gamma";
    case LiveChannel::TrackingError:
      return "gamma_d - gamma";
    case LiveChannel::DesiredVelocity:
      return "gamma_d'";
    case LiveChannel::Velocity:
      return "gamma'";
    case LiveChannel::DesiredAcceleration:
      return "gamma_d''";
    case LiveChannel::Torque:
      return "torque cmd";
    case LiveChannel::ForceCommand1:
      return "f1 cmd";
    case LiveChannel::ForceCommand2:
      return "f2 cmd";
    case LiveChannel::SensedForce1:
      return "f1 sensed";
    case LiveChannel::SensedForce2:
      return "f2 sensed";
    case LiveChannel::ForceError1:
      return "f1 error";
    case LiveChannel::ForceError2:
      return "f2 error";
    case LiveChannel::Length1:
      return "LVDT 1";
    case LiveChannel::Length2:
      return "LVDT 2";
    case LiveChannel::ValveCurrent1:
      return "i1";
    case LiveChannel::ValveCurrent2:
      return "i2";
    case LiveChannel::ValveCurrentCommand1:
      return "i1 cmd";
    case LiveChannel::ValveCurrentCommand2:
      return "i2 cmd";
    case LiveChannel::Contact:
      return "contact";
    case LiveChannel::Saturated:
      return "saturated";
  }
  return "?";
}

std::string channelUnit(LiveChannel channel) {
  const std::string q = channelQuantity(channel);
  if (q == "angle" || q == "tracking error") return "rad";
  if (q == "velocity") return "rad/s";
  if (q == "acceleration") return "rad/s^2";
  if (q == "torque") return "N m";
  if (q == "force" || q == "force error") return "N";
  if (q == "length") return "m";
  if (q == "valve current") return "A";
  return "-";
}

std::string channelQuantity(LiveChannel channel) {
  switch (channel) {
    case LiveChannel::DesiredAngle:
    case LiveChannel::Angle:
      return "angle";
    case LiveChannel::TrackingError:
      return "tracking error";
    case LiveChannel::DesiredVelocity:
    case LiveChannel::Velocity:
      return "velocity";
    case LiveChannel::DesiredAcceleration:
      return "acceleration";
    case LiveChannel::Torque:
      return "torque";
    case LiveChannel::ForceCommand1:
    case LiveChannel::ForceCommand2:
    case LiveChannel::SensedForce1:
    case LiveChannel::SensedForce2:
      return "force";
    case LiveChannel::ForceError1:
    case LiveChannel::ForceError2:
      return "force error";
    case LiveChannel::Length1:
    case LiveChannel::Length2:
      return "length";
    case LiveChannel::ValveCurrent1:
    case LiveChannel::ValveCurrent2:
    case LiveChannel::ValveCurrentCommand1:
    case LiveChannel::ValveCurrentCommand2:
      return "valve current";
    case LiveChannel::Contact:
    case LiveChannel::Saturated:
      return "flag";
  }
  return "?";
}

double channelValue(LiveChannel channel, const hw::TelemetrySample& s) noexcept {
  switch (channel) {
    case LiveChannel::DesiredAngle:
      return s.desiredAngle;
    case LiveChannel::Angle:
      return s.angle;
    case LiveChannel::TrackingError:
      return s.desiredAngle - s.angle;
    case LiveChannel::DesiredVelocity:
      return s.desiredVelocity;
    case LiveChannel::Velocity:
      return s.velocity;
    case LiveChannel::DesiredAcceleration:
      return s.desiredAcceleration;
    case LiveChannel::Torque:
      return s.torque;
    case LiveChannel::ForceCommand1:
      return s.forceCommand[0];
    case LiveChannel::ForceCommand2:
      return s.forceCommand[1];
    case LiveChannel::SensedForce1:
      return s.sensedForce[0];
    case LiveChannel::SensedForce2:
      return s.sensedForce[1];
    case LiveChannel::ForceError1:
      return s.forceCommand[0] - s.sensedForce[0];
    case LiveChannel::ForceError2:
      return s.forceCommand[1] - s.sensedForce[1];
    case LiveChannel::Length1:
      return s.lvdt[0];
    case LiveChannel::Length2:
      return s.lvdt[1];
    case LiveChannel::ValveCurrent1:
      return s.valveCurrent[0];
    case LiveChannel::ValveCurrent2:
      return s.valveCurrent[1];
    case LiveChannel::ValveCurrentCommand1:
      return s.valveCurrentCommand[0];
    case LiveChannel::ValveCurrentCommand2:
      return s.valveCurrentCommand[1];
    case LiveChannel::Contact:
      return s.contact ? 1.0 : 0.0;
    case LiveChannel::Saturated:
      return s.saturated ? 1.0 : 0.0;
  }
  return kNaN;
}

LiveChannelBuffer::LiveChannelBuffer(std::size_t capacity) : capacity_(capacity) {
  if (capacity < 2) {
    throw std::invalid_argument("LiveChannelBuffer.capacity = " + std::to_string(capacity) +
                                ": must be >= 2");
  }
  time_.assign(capacity, 0.0);
  values_.assign(kLiveChannelCount, std::vector<double>(capacity, 0.0));
}

void LiveChannelBuffer::append(const hw::TelemetrySample& sample) noexcept {
  std::size_t at;
  if (size_ < capacity_) {
    at = index(size_);
    ++size_;
  } else {
    at = start_;
    start_ = (start_ + 1) % capacity_;
  }
  time_[at] = sample.time;
  for (std::size_t c = 0; c < kLiveChannelCount; ++c) {
    values_[c][at] = channelValue(static_cast<LiveChannel>(c), sample);
  }
  ++appended_;
}

void LiveChannelBuffer::clear() noexcept {
  start_ = 0;
  size_ = 0;
}

double LiveChannelBuffer::value(LiveChannel channel, std::size_t i) const noexcept {
  return values_[slot(channel)][index(i)];
}

std::size_t LiveChannelBuffer::lowerBound(double t) const noexcept {
  std::size_t lo = 0;
  std::size_t hi = size_;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (time(mid) < t) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

double LiveChannelBuffer::valueAt(LiveChannel channel, double t) const noexcept {
  if (size_ == 0 || !std::isfinite(t) || t < time(0) || t > time(size_ - 1)) return kNaN;
  const std::size_t hi = lowerBound(t);
  if (time(hi) == t || hi == 0) return value(channel, hi);
  const double t0 = time(hi - 1);
  const double t1 = time(hi);
  const double a = (t - t0) / (t1 - t0);
  return value(channel, hi - 1) + a * (value(channel, hi) - value(channel, hi - 1));
}

MinMaxDecimator::MinMaxDecimator(double originS, double bucketWidthS)
    : origin_(originS), width_(bucketWidthS) {
  if (!std::isfinite(originS) || !std::isfinite(bucketWidthS) || !(bucketWidthS > 0.0)) {
    throw std::invalid_argument("MinMaxDecimator: origin " + std::to_string(originS) +
                                " s, bucket width " + std::to_string(bucketWidthS) +
                                " s: need finite values and a width > 0");
  }
}

void MinMaxDecimator::add(double t, double v, std::vector<Point>& out) {
  if (!std::isfinite(t) || !std::isfinite(v)) return;
  const auto column = static_cast<long long>(std::floor((t - origin_) / width_));
  if (count_ > 0 && column != column_) flush(out);
  const Point p{t, v};
  if (count_ == 0) {
    column_ = column;
    first_ = min_ = max_ = p;
  } else {
    if (v < min_.v) min_ = p;
    if (v > max_.v) max_ = p;
  }
  if (count_ < 3) raw_[count_] = p;
  last_ = p;
  ++count_;
}

void MinMaxDecimator::flush(std::vector<Point>& out) {
  if (count_ == 0) return;
  if (count_ <= 3) {
    out.insert(out.end(), raw_, raw_ + count_);
  } else {
    // First, then the extremes in time order, then the last: the line enters and leaves the
    // column where the data do, and spans the column's full range.
    Point pts[4] = {first_, min_, max_, last_};
    if (pts[2].t < pts[1].t) std::swap(pts[1], pts[2]);
    out.push_back(pts[0]);
    for (int i = 1; i < 4; ++i) {
      if (pts[i].t != out.back().t || pts[i].v != out.back().v) out.push_back(pts[i]);
    }
  }
  count_ = 0;
}

double interpolateAt(const std::vector<double>& t, const std::vector<double>& y, double at) {
  if (t.empty() || t.size() != y.size() || !std::isfinite(at) || at < t.front() || at > t.back()) {
    return kNaN;
  }
  const auto it = std::lower_bound(t.begin(), t.end(), at);
  const auto hi = static_cast<std::size_t>(it - t.begin());
  if (t[hi] == at || hi == 0) return y[hi];
  const double a = (at - t[hi - 1]) / (t[hi] - t[hi - 1]);
  return y[hi - 1] + a * (y[hi] - y[hi - 1]);
}

}  // namespace rigbench::widgets
