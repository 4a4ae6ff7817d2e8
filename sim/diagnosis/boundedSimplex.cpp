#include "sim/diagnosis/boundedSimplex.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace rigbench::diagnosis {

namespace {

/// Projects a coordinate onto [0, 1] (the vertex is moved onto the face it crossed).
double fold(double u) { return std::clamp(u, 0.0, 1.0); }

struct Evaluator {
  const std::function<double(const std::vector<double>&)>& cost;
  int budget;
  SimplexResult* best;
  bool stop = false;

  double operator()(std::vector<double>& u) {
    for (double& v : u) v = fold(v);
    if (stop || best->evaluations >= budget) {
      stop = true;
      return std::numeric_limits<double>::infinity();
    }
    const double c = cost(u);
    ++best->evaluations;
    if (std::isnan(c)) {
      stop = true;
      best->stopped = true;
      return std::numeric_limits<double>::infinity();
    }
    if (best->x.empty() || c < best->cost) {
      best->x = u;
      best->cost = c;
    }
    return c;
  }
};

void golden1d(Evaluator& f, double start, const SimplexOptions& o) {
  double a = 0.0;
  double b = 1.0;
  if (o.localRadius > 0.0) {
    a = std::max(0.0, start - o.localRadius);
    b = std::min(1.0, start + o.localRadius);
    std::vector<double> u{start};
    f(u);
  } else {
    const int n = std::max(3, o.gridPoints);
    std::vector<double> grid(static_cast<std::size_t>(n));
    std::vector<double> costs(grid.size());
    for (int i = 0; i < n; ++i) {
      std::vector<double> u{(i + 0.5) / n};
      costs[static_cast<std::size_t>(i)] = f(u);
      grid[static_cast<std::size_t>(i)] = u[0];
      if (f.stop) return;
    }
    const auto k =
        static_cast<std::size_t>(std::min_element(costs.begin(), costs.end()) - costs.begin());
    a = k == 0 ? 0.0 : grid[k - 1];
    b = k + 1 == grid.size() ? 1.0 : grid[k + 1];
  }
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  std::vector<double> c{b - r * (b - a)}, d{a + r * (b - a)};
  double fc = f(c), fd = f(d);
  while (!f.stop && b - a > o.tolerance) {
    if (fc < fd) {
      b = d[0];
      d = c;
      fd = fc;
      c = {b - r * (b - a)};
      fc = f(c);
    } else {
      a = c[0];
      c = d;
      fc = fd;
      d = {a + r * (b - a)};
      fd = f(d);
    }
  }
}

void nelderMead(Evaluator& f, std::vector<double> start, const SimplexOptions& o) {
  const std::size_t n = start.size();
  std::vector<std::vector<double>> p(n + 1, start);
  std::vector<double> y(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    p[i + 1][i] += (start[i] + o.initialStep <= 1.0 ? 1.0 : -1.0) * o.initialStep;
  }
  for (std::size_t i = 0; i <= n; ++i) {
    y[i] = f(p[i]);
    if (f.stop) return;
  }
  std::vector<std::size_t> order(n + 1);
  while (!f.stop) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return y[a] < y[b]; });
    const std::size_t best = order.front(), worst = order.back(), second = order[n - 1];
    double size = 0.0;
    for (std::size_t i = 0; i <= n; ++i) {
      for (std::size_t j = 0; j < n; ++j) size = std::max(size, std::abs(p[i][j] - p[best][j]));
    }
    const double spread = std::abs(y[worst] - y[best]) / std::max(1e-12, std::abs(y[best]));
    if (size < o.tolerance && spread < o.costTolerance) return;
    std::vector<double> centroid(n, 0.0);
    for (std::size_t i = 0; i <= n; ++i) {
      if (i == worst) continue;
      for (std::size_t j = 0; j < n; ++j) centroid[j] += p[i][j] / static_cast<double>(n);
    }
    auto along = [&](double t) {
      std::vector<double> q(n);
      for (std::size_t j = 0; j < n; ++j) q[j] = centroid[j] + t * (p[worst][j] - centroid[j]);
      return q;
    };
    std::vector<double> xr = along(-1.0);
    const double yr = f(xr);
    if (yr < y[best]) {
      std::vector<double> xe = along(-2.0);
      const double ye = f(xe);
      if (ye < yr) {
        p[worst] = xe;
        y[worst] = ye;
      } else {
        p[worst] = xr;
        y[worst] = yr;
      }
    } else if (yr < y[second]) {
      p[worst] = xr;
      y[worst] = yr;
    } else {
      std::vector<double> xc = yr < y[worst] ? along(-0.5) : along(0.5);
      const double yc = f(xc);
      if (yc < std::min(yr, y[worst])) {
        p[worst] = xc;
        y[worst] = yc;
      } else {
        for (std::size_t i = 0; i <= n && !f.stop; ++i) {
          if (i == best) continue;
          for (std::size_t j = 0; j < n; ++j) p[i][j] = p[best][j] + 0.5 * (p[i][j] - p[best][j]);
          y[i] = f(p[i]);
        }
      }
    }
  }
}

/// The scan of SimplexOptions::scanStart; returns the best point scanned (start if none).
std::vector<double> scan(Evaluator& f, const std::vector<double>& start) {
  const std::size_t n = start.size();
  std::vector<std::vector<double>> points;
  if (n == 2) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) points.push_back({(2 * i + 1) / 6.0, (2 * j + 1) / 6.0});
    }
  } else {
    points.push_back(start);
    for (std::size_t i = 0; i < n; ++i) {
      for (double step : {-1.0 / 3.0, 1.0 / 3.0}) {
        std::vector<double> u = start;
        u[i] += step;
        points.push_back(u);
      }
    }
  }
  std::vector<double> best = start;
  double bestCost = std::numeric_limits<double>::infinity();
  for (auto& u : points) {
    const double c = f(u);
    if (f.stop) break;
    if (c < bestCost) {
      bestCost = c;
      best = u;
    }
  }
  return best;
}

}  // namespace

int scanEvaluations(int dimensions) {
  if (dimensions < 2) return 0;
  return dimensions == 2 ? 9 : 2 * dimensions + 1;
}

SimplexResult minimiseInUnitBox(const std::function<double(const std::vector<double>&)>& cost,
                                std::vector<double> start, const SimplexOptions& options) {
  SimplexResult result;
  result.cost = std::numeric_limits<double>::infinity();
  Evaluator f{cost, std::max(2, options.maxEvaluations), &result};
  for (double& u : start) u = fold(u);
  if (start.size() == 1) {
    golden1d(f, start[0], options);
  } else if (!start.empty()) {
    if (options.scanStart && options.localRadius <= 0.0) start = scan(f, start);
    if (!f.stop) nelderMead(f, start, options);
  }
  if (result.x.empty()) result.x = start;
  return result;
}

}  // namespace rigbench::diagnosis
