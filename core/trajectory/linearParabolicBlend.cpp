#include "core/trajectory/linearParabolicBlend.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace rigbench {

namespace {

double sgn(double x) { return x < 0.0 ? -1.0 : 1.0; }

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("LinearParabolicBlend: " + message);
}

// Line durations shorter than this (s) are rounding of an exact fit, not an overlap.
constexpr double kTimeTolerance = 1e-12;

}  // namespace

LinearParabolicBlend::LinearParabolicBlend(std::vector<double> times, std::vector<double> positions,
                                           double acceleration)
    : times_(std::move(times)), positions_(std::move(positions)), acceleration_(acceleration) {
  const std::size_t n = times_.size();
  if (n < 2) {
    std::ostringstream m;
    m << "needs at least 2 via points, got " << n;
    fail(m.str());
  }
  if (positions_.size() != n) {
    std::ostringstream m;
    m << "times has " << n << " entries but positions has " << positions_.size();
    fail(m.str());
  }
  if (!(std::isfinite(acceleration_) && acceleration_ > 0.0)) {
    std::ostringstream m;
    m << "acceleration = " << acceleration_ << ": must be finite and > 0";
    fail(m.str());
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(times_[k]) || !std::isfinite(positions_[k])) {
      std::ostringstream m;
      m << "via point " << k << " (t = " << times_[k] << " s, position " << positions_[k]
        << "): must be finite";
      fail(m.str());
    }
    if (k > 0 && !(times_[k] > times_[k - 1])) {
      std::ostringstream m;
      m << "times[" << k << "] = " << times_[k] << " s: must be > times[" << k - 1
        << "] = " << times_[k - 1] << " s";
      fail(m.str());
    }
  }

  const double a = acceleration_;
  const std::size_t segments = n - 1;
  std::vector<double> td(segments), delta(segments), v(segments), blend(n, 0.0), acc(n, 0.0);
  for (std::size_t j = 0; j < segments; ++j) {
    td[j] = times_[j + 1] - times_[j];
    delta[j] = positions_[j + 1] - positions_[j];
  }
  // An end segment must cover its displacement with a blend from (or to) rest: it needs
  // td^2 >= 2 |delta| / a when the other end is a via point (Craig eq. 7.28), td^2 >= 4 |delta| / a
  // when both ends are the end points (rest to rest).
  auto requireEndFit = [&](std::size_t j, double factor) {
    const double needed = factor * std::fabs(delta[j]) / (td[j] * td[j]);
    if (a < needed) {
      std::ostringstream m;
      m << "segment " << j << " (t = " << times_[j] << " -> " << times_[j + 1] << " s, "
        << positions_[j] << " -> " << positions_[j + 1] << ") needs acceleration >= " << needed
        << ", got " << a;
      fail(m.str());
    }
  };
  if (n == 2) {
    requireEndFit(0, 4.0);
    blend[0] = blend[1] =
        0.5 * (td[0] - std::sqrt(std::max(0.0, td[0] * td[0] - 4.0 * std::fabs(delta[0]) / a)));
    v[0] = delta[0] / (td[0] - blend[0]);
    acc[0] = sgn(delta[0]) * a;
    acc[1] = -acc[0];
  } else {
    requireEndFit(0, 2.0);
    requireEndFit(segments - 1, 2.0);
    const std::size_t last = segments - 1;
    blend[0] = td[0] - std::sqrt(std::max(0.0, td[0] * td[0] - 2.0 * std::fabs(delta[0]) / a));
    v[0] = delta[0] / (td[0] - 0.5 * blend[0]);
    blend[n - 1] =
        td[last] - std::sqrt(std::max(0.0, td[last] * td[last] - 2.0 * std::fabs(delta[last]) / a));
    v[last] = delta[last] / (td[last] - 0.5 * blend[n - 1]);
    for (std::size_t j = 1; j < last; ++j) v[j] = delta[j] / td[j];
    acc[0] = sgn(delta[0]) * a;
    acc[n - 1] = -sgn(delta[last]) * a;
    for (std::size_t k = 1; k + 1 < n; ++k) {
      acc[k] = sgn(v[k] - v[k - 1]) * a;
      blend[k] = std::fabs(v[k] - v[k - 1]) / a;
    }
  }

  // Line j runs between the blends at its two ends; the end blends are one-sided, interior ones
  // centred on their via times.
  auto blendStart = [&](std::size_t k) {
    if (k == 0) return times_[0];
    if (k == n - 1) return times_[k] - blend[k];
    return times_[k] - 0.5 * blend[k];
  };
  auto blendEnd = [&](std::size_t k) {
    if (k == 0) return times_[0] + blend[0];
    if (k == n - 1) return times_[k];
    return times_[k] + 0.5 * blend[k];
  };
  for (std::size_t j = 0; j < segments; ++j) {
    const double line = blendStart(j + 1) - blendEnd(j);
    if (line < -kTimeTolerance) {
      std::ostringstream m;
      m << "blends overlap on segment " << j << " (t = " << times_[j] << " -> " << times_[j + 1]
        << " s, " << positions_[j] << " -> " << positions_[j + 1] << "): blend lengths " << blend[j]
        << " s and " << blend[j + 1] << " s leave " << line
        << " s for the line; raise the acceleration above " << a << " or lengthen the segment";
      fail(m.str());
    }
  }

  // Integrate piece by piece from the first point at rest, so position and velocity are
  // continuous by construction.
  pieces_.reserve(2 * n - 1);
  double p = positions_[0];
  double vel = 0.0;
  double clock = times_[0];  // end of the previous piece; keeps the pieces in time order
  auto append = [&](double t1, double accel) {
    pieces_.push_back({clock, p, vel, accel});
    const double dt = std::max(0.0, t1 - clock);
    p += vel * dt + 0.5 * accel * dt * dt;
    vel += accel * dt;
    clock += dt;
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) append(blendStart(k), 0.0);  // the line before blend k
    append(blendEnd(k), acc[k]);
    if (k + 1 < n) vel = v[k];  // equal to the integrated value up to rounding
  }
}

LinearParabolicBlend LinearParabolicBlend::withLimits(const std::vector<double>& positions,
                                                      double maxVelocity, double maxAcceleration,
                                                      double startTime) {
  if (!(std::isfinite(maxVelocity) && maxVelocity > 0.0)) {
    std::ostringstream m;
    m << "maxVelocity = " << maxVelocity << ": must be finite and > 0";
    fail(m.str());
  }
  if (!(std::isfinite(maxAcceleration) && maxAcceleration > 0.0)) {
    std::ostringstream m;
    m << "maxAcceleration = " << maxAcceleration << ": must be finite and > 0";
    fail(m.str());
  }
  if (!std::isfinite(startTime)) {
    std::ostringstream m;
    m << "startTime = " << startTime << ": must be finite";
    fail(m.str());
  }
  if (positions.size() < 2) {
    std::ostringstream m;
    m << "needs at least 2 via points, got " << positions.size();
    fail(m.str());
  }
  // |d| / v for the line plus room for a blend of at most 2 v / a (a full velocity reversal)
  // at each end.
  std::vector<double> times;
  times.reserve(positions.size());
  double t = startTime;
  times.push_back(t);
  for (std::size_t j = 1; j < positions.size(); ++j) {
    t += std::fabs(positions[j] - positions[j - 1]) / maxVelocity +
         2.0 * maxVelocity / maxAcceleration;
    times.push_back(t);
  }
  return LinearParabolicBlend(std::move(times), positions, maxAcceleration);
}

TrajectorySample LinearParabolicBlend::sample(double t) const noexcept {
  if (t < times_.front()) return {positions_.front(), 0.0, 0.0};
  if (t >= times_.back()) return {positions_.back(), 0.0, 0.0};
  // Last piece starting at or before t.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t,
                             [](double time, const Piece& piece) { return time < piece.t0; });
  const auto index = static_cast<std::size_t>(it - pieces_.begin());
  const Piece& piece = pieces_[index > 0 ? index - 1 : 0];
  const double dt = t - piece.t0;
  return {piece.p0 + piece.v0 * dt + 0.5 * piece.a * dt * dt, piece.v0 + piece.a * dt, piece.a};
}

double LinearParabolicBlend::duration() const { return times_.back(); }

double LinearParabolicBlend::peakVelocity() const {
  double peak = 0.0;
  for (const Piece& piece : pieces_) {
    if (piece.a == 0.0) peak = std::max(peak, std::fabs(piece.v0));
  }
  return peak;
}

}  // namespace rigbench
