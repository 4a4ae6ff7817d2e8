#include "core/lti/stepResponse.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/lti/stateSpace.h"

namespace rigbench::lti {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Time at which the segment (t0, y0)-(t1, y1) reaches level (linear interpolation).
double crossing(double t0, double y0, double t1, double y1, double level) {
  if (y1 == y0) return t1;
  return t0 + (t1 - t0) * (level - y0) / (y1 - y0);
}
}  // namespace

StepResponse stepResponse(const TransferFunction& tf, double tEnd, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt) || !(tEnd >= 0.0) || !std::isfinite(tEnd)) {
    std::ostringstream msg;
    msg << "stepResponse: tEnd = " << tEnd << ", dt = " << dt
        << ": need dt > 0 and tEnd >= 0, both finite";
    throw std::invalid_argument(msg.str());
  }
  if (tf.isDiscrete() && std::abs(dt - tf.sampleTime()) > 1e-9 * tf.sampleTime()) {
    std::ostringstream msg;
    msg << "stepResponse: dt = " << dt << " must equal the sample time " << tf.sampleTime()
        << " s of a discrete transfer function";
    throw std::invalid_argument(msg.str());
  }
  const auto count = static_cast<std::size_t>(std::floor(tEnd / dt + 1e-9)) + 1;
  StepResponse r;
  r.t.resize(count);
  r.y.resize(count);
  const StateSpace ss = toStateSpace(tf);
  const Eigen::Index n = ss.a.rows();
  Eigen::MatrixXd ad = ss.a;
  Eigen::VectorXd bd = ss.b;
  if (!tf.isDiscrete() && n > 0) {
    // Exact for a step input: the zero-order-hold map over dt.
    Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
    augmented.topLeftCorner(n, n) = ss.a * dt;
    augmented.topRightCorner(n, 1) = ss.b * dt;
    const Eigen::MatrixXd e = augmented.exp();
    ad = e.topLeftCorner(n, n);
    bd = e.topRightCorner(n, 1);
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (std::size_t k = 0; k < count; ++k) {
    r.t[k] = static_cast<double>(k) * dt;
    r.y[k] = (n > 0 ? ss.c.dot(x) : 0.0) + ss.d;
    if (n > 0) x = ad * x + bd;
  }
  return r;
}

StepMetrics stepMetrics(const std::vector<double>& t, const std::vector<double>& y, double target,
                        double settlingBand) {
  std::ostringstream problem;
  if (t.size() != y.size() || t.size() < 2) {
    problem << "t and y need the same size >= 2 (got " << t.size() << " and " << y.size() << ")";
  } else if (!std::isfinite(target) || target == y[0]) {
    problem << "target = " << target << ": must be finite and differ from y[0] = " << y[0];
  } else if (!(settlingBand > 0.0 && settlingBand < 1.0)) {
    problem << "settlingBand = " << settlingBand << ": must lie in (0, 1)";
  } else {
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!std::isfinite(t[k]) || !std::isfinite(y[k])) {
        problem << "sample " << k << " (t = " << t[k] << ", y = " << y[k] << ") is not finite";
        break;
      }
      if (k > 0 && !(t[k] > t[k - 1])) {
        problem << "t must increase: t[" << k - 1 << "] = " << t[k - 1] << ", t[" << k
                << "] = " << t[k];
        break;
      }
    }
  }
  if (!problem.str().empty()) throw std::invalid_argument("stepMetrics: " + problem.str());

  const std::size_t n = y.size();
  const double y0 = y[0];
  const double span = target - y0;
  const double dir = span > 0.0 ? 1.0 : -1.0;
  // Progress along the step, 0 at y0 and 1 at the target.
  auto progress = [&](std::size_t k) { return (y[k] - y0) / span; };

  StepMetrics m{};
  const std::size_t tail = std::max<std::size_t>(1, n / 20);
  double sum = 0.0;
  for (std::size_t k = n - tail; k < n; ++k) sum += y[k];
  m.finalValue = sum / static_cast<double>(tail);
  m.steadyStateError = target - m.finalValue;

  std::size_t peakIndex = 0;
  for (std::size_t k = 1; k < n; ++k) {
    if (dir * y[k] > dir * y[peakIndex]) peakIndex = k;
  }
  m.peak = y[peakIndex];
  m.peakTime = t[peakIndex] - t[0];
  m.overshootPercent = std::max(0.0, 100.0 * (m.peak - target) / span);

  double t10 = kNaN;
  double t90 = kNaN;
  for (std::size_t k = 1; k < n; ++k) {
    if (std::isnan(t10) && progress(k) >= 0.1) {
      t10 = crossing(t[k - 1], progress(k - 1), t[k], progress(k), 0.1);
    }
    if (std::isnan(t90) && progress(k) >= 0.9) {
      t90 = crossing(t[k - 1], progress(k - 1), t[k], progress(k), 0.9);
      break;
    }
  }
  m.riseTime = t90 - t10;

  const double band = settlingBand * std::abs(span);
  if (std::abs(y[n - 1] - target) > band) {
    m.settlingTime = kNaN;
  } else {
    std::size_t last = n;  // last sample outside the band
    for (std::size_t k = n; k-- > 0;) {
      if (std::abs(y[k] - target) > band) {
        last = k;
        break;
      }
    }
    if (last == n) {
      m.settlingTime = 0.0;
    } else {
      const double level = y[last] > target ? target + band : target - band;
      m.settlingTime = crossing(t[last], y[last], t[last + 1], y[last + 1], level) - t[0];
    }
  }
  return m;
}

}  // namespace rigbench::lti
