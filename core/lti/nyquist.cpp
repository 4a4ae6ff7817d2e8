#include "core/lti/nyquist.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rigbench::lti {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Complex = std::complex<double>;

struct Cluster {
  Complex centre;
  int multiplicity;
};

// Groups numerically split multiple roots (a root of multiplicity m moves by ~eps^(1/m)); the
// mean of a cluster is accurate to about eps.
std::vector<Cluster> clusterRoots(const std::vector<Complex>& roots) {
  std::vector<Cluster> out;
  std::vector<bool> used(roots.size(), false);
  for (std::size_t i = 0; i < roots.size(); ++i) {
    if (used[i]) continue;
    std::vector<std::size_t> members{i};
    used[i] = true;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const Complex r = roots[members[k]];
      for (std::size_t j = 0; j < roots.size(); ++j) {
        if (!used[j] && std::abs(roots[j] - r) <= 1e-4 * std::max(1.0, std::abs(r))) {
          used[j] = true;
          members.push_back(j);
        }
      }
    }
    Complex sum = 0.0;
    for (std::size_t m : members) sum += roots[m];
    out.push_back({sum / static_cast<double>(members.size()), static_cast<int>(members.size())});
  }
  return out;
}

// Accumulates the change of arg c along a path, refining where c turns quickly; c = den + num is
// the numerator of 1 + L = (den + num) / den, the characteristic polynomial of the closed loop.
// The winding of 1 + L is that of c less that of den, and den's is known from the open-loop
// poles (the contour avoids them), so den is never evaluated on the contour: near a multiple
// pole on the boundary (the sampled PID's triple pole at z = 1) den is below its own rounding
// error on the indentation, and its argument there is noise.
class WindingCounter {
 public:
  WindingCounter(const Polynomial& num, const Polynomial& den) : num_(num), den_(den) {}

  /// Adds the change of arg c(path(t)) over the sorted parameters ts.
  void along(const std::function<Complex(double)>& path, const std::vector<double>& ts) {
    Complex prev = evaluate(path(ts[0]));
    for (std::size_t i = 1; i < ts.size(); ++i) {
      const Complex cur = evaluate(path(ts[i]));
      total_ += refine(path, ts[i - 1], prev, ts[i], cur, 0);
      prev = cur;
    }
  }

  double turns() const { return total_ / (2.0 * kPi); }
  bool touchedZero() const { return touchedZero_; }

 private:
  // 1 + L vanishes when den + num is tiny relative to its two terms.
  Complex evaluate(Complex s) {
    const Complex d = den_.evaluate(s);
    const Complex n = num_.evaluate(s);
    if (!(std::abs(d + n) > 1e-10 * (std::abs(d) + std::abs(n)))) touchedZero_ = true;
    return d + n;
  }

  double refine(const std::function<Complex(double)>& path, double ta, Complex fa, double tb,
                Complex fb, int depth) {
    const double step = std::arg(fb / fa);
    if (std::abs(step) <= kPi / 8.0 || depth >= 40) return step;
    const double tm = 0.5 * (ta + tb);
    const Complex fm = evaluate(path(tm));
    return refine(path, ta, fa, tm, fm, depth + 1) + refine(path, tm, fm, tb, fb, depth + 1);
  }

  const Polynomial& num_;
  const Polynomial& den_;
  double total_ = 0.0;
  bool touchedZero_ = false;
};

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = a + (b - a) * i / (n - 1);
  return t;
}

}  // namespace

std::vector<NyquistPoint> nyquistCurve(const TransferFunction& loop, double omegaMin,
                                       double omegaMax, int n) {
  if (!(omegaMin > 0.0 && omegaMax > omegaMin && std::isfinite(omegaMax) && n >= 2)) {
    std::ostringstream msg;
    msg << "nyquistCurve: need 0 < omegaMin (" << omegaMin << ") < omegaMax (" << omegaMax
        << ") and n (" << n << ") >= 2";
    throw std::invalid_argument(msg.str());
  }
  std::vector<NyquistPoint> out(static_cast<std::size_t>(n));
  const double ratio = std::log(omegaMax / omegaMin);
  for (int i = 0; i < n; ++i) {
    const double w = omegaMin * std::exp(ratio * i / (n - 1));
    out[static_cast<std::size_t>(i)] = {w, loop.frequencyResponse(w)};
  }
  return out;
}

NyquistVerdict nyquistStability(const TransferFunction& loop) {
  const bool discrete = loop.isDiscrete();
  const Polynomial& num = loop.numerator();
  const Polynomial& den = loop.denominator();
  WindingCounter counter(num, den);

  NyquistVerdict v{};
  std::vector<Complex> boundary;  // distinct open-loop poles on the boundary
  double scale = 1.0;
  double minSeparation = std::numeric_limits<double>::infinity();
  std::vector<Complex> all = loop.poles();
  for (const auto& z : loop.zeros()) all.push_back(z);
  const auto clusters = clusterRoots(all);
  for (const auto& c : clusters) scale = std::max(scale, std::abs(c.centre));
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    for (std::size_t j = i + 1; j < clusters.size(); ++j) {
      minSeparation = std::min(minSeparation, std::abs(clusters[i].centre - clusters[j].centre));
    }
  }
  for (const auto& c : clusterRoots(loop.poles())) {
    const double distance = discrete ? std::abs(c.centre) - 1.0 : c.centre.real();
    if (std::abs(distance) <= 1e-8 * std::max(1.0, std::abs(c.centre))) {
      v.imaginaryAxisPoles += c.multiplicity;
      boundary.push_back(c.centre);
    } else if (distance > 0.0) {
      v.openLoopUnstablePoles += c.multiplicity;
    }
  }
  // Indentation radius: far smaller than the root pattern, yet well above rounding.
  double eps = (discrete ? 1e-6 : 1e-6 * scale);
  if (std::isfinite(minSeparation)) eps = std::min(eps, 1e-3 * minSeparation);

  if (!discrete) {
    // Clockwise D contour: up the jw axis (indented to the right of axis poles), then the large
    // right semicircle from +jR back to -jR.
    const double radius = 1e6 * scale;
    std::vector<double> axisPoles;
    for (const auto& p : boundary) axisPoles.push_back(p.imag());
    std::sort(axisPoles.begin(), axisPoles.end());
    // Frequencies where L may turn quickly: near the imaginary parts of its roots.
    std::vector<double> special;
    for (const auto& c : clusters) {
      for (int k = -4; k <= 4; ++k)
        special.push_back(c.centre.imag() + k * std::abs(c.centre.real()) / 2.0);
    }
    auto axisSegment = [&](double a, double b) {
      // Samples uniform in asinh(w/eps): logarithmic in |w|, dense near w = 0.
      const double ua = std::asinh(a / eps);
      const double ub = std::asinh(b / eps);
      std::vector<double> ts = linspace(a, b, 2);
      for (double u : linspace(ua, ub, std::max(64, static_cast<int>(60.0 * (ub - ua))))) {
        ts.push_back(eps * std::sinh(u));
      }
      for (double w : special) {
        if (w > a && w < b) ts.push_back(w);
      }
      std::sort(ts.begin(), ts.end());
      ts.front() = a;
      ts.back() = b;
      counter.along([](double w) { return Complex(0.0, w); }, ts);
    };
    double from = -radius;
    for (double wp : axisPoles) {
      axisSegment(from, wp - eps);
      counter.along([&](double phi) { return Complex(0.0, wp) + std::polar(eps, phi); },
                    linspace(-kPi / 2.0, kPi / 2.0, 33));
      from = wp + eps;
    }
    axisSegment(from, radius);
    counter.along([&](double phi) { return std::polar(radius, phi); },
                  linspace(kPi / 2.0, -kPi / 2.0, 257));
    if (num.coefficient(den.degree()) + den.leadingCoefficient() == 0.0) {
      v.explanation = "1 + L vanishes at infinity: the closed loop is not proper";
      v.closedLoopUnstablePoles = -1;
      return v;
    }
  } else {
    if (num.coefficient(den.degree()) + den.leadingCoefficient() == 0.0) {
      v.explanation = "1 + L vanishes at z = infinity: the closed loop is not causal";
      v.closedLoopUnstablePoles = -1;
      return v;
    }
    // Counter-clockwise unit circle, indented outwards around poles on it, started in the
    // middle of the widest gap between those poles.
    std::vector<double> angles;
    for (const auto& p : boundary) angles.push_back(std::arg(p));
    std::sort(angles.begin(), angles.end());
    double start = -kPi;
    if (!angles.empty()) {
      double widest = -1.0;
      for (std::size_t i = 0; i < angles.size(); ++i) {
        const double next = i + 1 < angles.size() ? angles[i + 1] : angles[0] + 2.0 * kPi;
        if (next - angles[i] > widest) {
          widest = next - angles[i];
          start = angles[i] + widest / 2.0;
        }
      }
      for (auto& a : angles) {
        while (a < start) a += 2.0 * kPi;
      }
      std::sort(angles.begin(), angles.end());
    }
    const double delta = eps;
    auto arc = [&](double a, double b) {
      std::vector<double> ts =
          linspace(a, b, std::max(64, static_cast<int>(2000.0 * (b - a) / kPi)));
      counter.along([](double theta) { return std::polar(1.0, theta); }, ts);
    };
    double from = start;
    for (double ap : angles) {
      arc(from, ap - delta);
      const Complex zp = std::polar(1.0, ap);
      const double radius = 2.0 * std::sin(delta / 2.0);
      const double half = kPi / 2.0 + delta / 2.0;
      counter.along([&](double phi) { return zp + std::polar(radius, ap + phi); },
                    linspace(-half, half, 33));
      from = ap + delta;
    }
    arc(from, start + 2.0 * kPi);
  }

  // Turns of 1 + L = turns of c - turns of den. The clockwise D contour encloses den's
  // right-half-plane roots (axis poles are indented around, outside it): -P turns. The
  // counter-clockwise unit circle, indented outwards, encloses every root of den but those
  // outside the circle: (number of poles - P) turns.
  const int poleCount = static_cast<int>(loop.poles().size());
  const int denTurns = discrete ? poleCount - v.openLoopUnstablePoles : -v.openLoopUnstablePoles;
  const double turns = counter.turns() - denTurns;
  const int winding = static_cast<int>(std::lround(turns));
  if (counter.touchedZero() || std::abs(turns - winding) > 0.05) {
    v.closedLoopStable = false;
    v.closedLoopUnstablePoles = -1;
    v.encirclements = -winding;
    v.explanation =
        "1 + L passes through 0 on the contour: a closed-loop pole lies on the stability "
        "boundary";
    return v;
  }
  // Clockwise encirclements of -1 by L = clockwise turns of 1 + L around 0. The continuous
  // contour is traversed clockwise, the discrete one counter-clockwise.
  v.encirclements = -winding;
  v.closedLoopUnstablePoles = v.encirclements + v.openLoopUnstablePoles;
  v.closedLoopStable = v.closedLoopUnstablePoles == 0;
  std::ostringstream msg;
  msg << "P = " << v.openLoopUnstablePoles << " open-loop pole(s) "
      << (discrete ? "outside the unit circle" : "in the right half plane") << ", "
      << v.imaginaryAxisPoles << " on the " << (discrete ? "unit circle" : "imaginary axis")
      << " (contour indented around them); N = " << v.encirclements
      << " clockwise encirclement(s) of -1; Z = N + P = " << v.closedLoopUnstablePoles
      << " closed-loop pole(s) "
      << (discrete ? "outside the unit circle" : "in the right half plane") << ": "
      << (v.closedLoopStable ? "stable" : "unstable");
  v.explanation = msg.str();
  return v;
}

}  // namespace rigbench::lti
