#include "core/identification/arxModel.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "core/common/validation.h"
#include "core/diagnosis/fitMetrics.h"
#include "core/lti/polynomial.h"

namespace rigbench::identification {

namespace {
constexpr double kTwoPi = 6.283185307179586;

std::string describe(const ArxOrders& o) {
  std::ostringstream s;
  s << "ARX(na = " << o.na << ", nb = " << o.nb << ", nk = " << o.nk << ")";
  return s.str();
}

void checkSignals(const std::vector<double>& u, const std::vector<double>& y) {
  if (u.size() != y.size()) {
    throw std::invalid_argument("ARX fit: input has " + std::to_string(u.size()) +
                                " samples, output " + std::to_string(y.size()) +
                                ": they must be equal");
  }
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (!std::isfinite(u[k]) || !std::isfinite(y[k])) {
      throw std::invalid_argument("ARX fit: sample " + std::to_string(k) +
                                  " is not finite (the record must be complete)");
    }
  }
}

// Simulation fit % of `model` over samples [from, y.size()) when driven by the whole u.
double simulationFit(const ArxModel& model, const std::vector<double>& u,
                     const std::vector<double>& y, std::size_t from) {
  const std::vector<double> ySim = model.simulate(u);
  const std::vector<double> measured(y.begin() + static_cast<std::ptrdiff_t>(from), y.end());
  const std::vector<double> simulated(ySim.begin() + static_cast<std::ptrdiff_t>(from), ySim.end());
  return diagnosis::fitPercent(measured, simulated);
}
}  // namespace

bool ArxOrders::isValid(std::string* error) const {
  Validator v("ArxOrders");
  v.require(na >= 0, "na", na, "must be >= 0");
  v.require(nb >= 1, "nb", nb, "must be >= 1");
  v.require(nk >= 0, "nk", nk, "must be >= 0");
  return v.report(error);
}

bool ArxSearchOptions::isValid(std::string* error) const {
  Validator v("ArxSearchOptions");
  v.inRange("estimationShare", estimationShare, 0.3, 0.95);
  v.nonNegative("fitTolerancePercent", fitTolerancePercent);
  return v.report(error);
}

std::complex<double> ArxModel::response(double frequencyHz) const {
  const std::complex<double> zInv = std::polar(1.0, -kTwoPi * frequencyHz * sampleTime);
  std::complex<double> den = 1.0;
  std::complex<double> power = 1.0;
  for (double ai : a) {
    power *= zInv;
    den += ai * power;
  }
  std::complex<double> num = 0.0;
  power = std::pow(zInv, orders.nk);
  for (double bi : b) {
    num += bi * power;
    power *= zInv;
  }
  return num / den;
}

double ArxModel::staticGain() const {
  double den = 1.0;
  for (double ai : a) den += ai;
  double num = 0.0;
  for (double bi : b) num += bi;
  return num / den;
}

std::vector<double> ArxModel::simulate(const std::vector<double>& u) const {
  std::vector<double> y(u.size(), 0.0);
  const auto na = static_cast<std::ptrdiff_t>(a.size());
  const auto nb = static_cast<std::ptrdiff_t>(b.size());
  const std::ptrdiff_t nk = orders.nk;
  for (std::ptrdiff_t t = 0; t < static_cast<std::ptrdiff_t>(u.size()); ++t) {
    double v = 0.0;
    for (std::ptrdiff_t i = 1; i <= na && t - i >= 0; ++i) {
      v -= a[static_cast<std::size_t>(i - 1)] * y[static_cast<std::size_t>(t - i)];
    }
    for (std::ptrdiff_t i = 0; i < nb && t - nk - i >= 0; ++i) {
      v += b[static_cast<std::size_t>(i)] * u[static_cast<std::size_t>(t - nk - i)];
    }
    y[static_cast<std::size_t>(t)] = v;
  }
  return y;
}

std::vector<std::complex<double>> ArxModel::poles() const {
  if (a.empty()) return {};
  // z^na A(z^-1) = z^na + a_1 z^(na-1) + ... + a_na, ascending: a_na .. a_1, 1.
  std::vector<double> ascending(a.rbegin(), a.rend());
  ascending.push_back(1.0);
  return lti::Polynomial(ascending).roots();
}

std::vector<std::complex<double>> ArxModel::zeros() const {
  const lti::Polynomial p(std::vector<double>(b.rbegin(), b.rend()));
  if (p.isZero() || p.degree() == 0) return {};
  return p.roots();
}

ArxFit fitArx(const std::vector<double>& u, const std::vector<double>& y, const ArxOrders& orders,
              double sampleTime) {
  std::string error;
  if (!orders.isValid(&error)) throw std::invalid_argument(error);
  if (!(sampleTime > 0.0) || !std::isfinite(sampleTime)) {
    throw std::invalid_argument("ARX fit: sampleTime = " + std::to_string(sampleTime) +
                                ": must be finite and > 0");
  }
  checkSignals(u, y);
  const int d = orders.parameters();
  const std::size_t lag = static_cast<std::size_t>(std::max(orders.na, orders.nk + orders.nb - 1));
  if (u.size() <= lag || u.size() - lag < 2 * static_cast<std::size_t>(d) + 1) {
    throw std::invalid_argument("ARX fit of " + describe(orders) + ": " + std::to_string(u.size()) +
                                " samples give too few equations (" + "need at least " +
                                std::to_string(lag + 2 * static_cast<std::size_t>(d) + 1) + ")");
  }
  const auto n = static_cast<Eigen::Index>(u.size() - lag);
  Eigen::MatrixXd phi(n, d);
  Eigen::VectorXd target(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const std::size_t t = lag + static_cast<std::size_t>(r);
    for (int i = 1; i <= orders.na; ++i) phi(r, i - 1) = -y[t - static_cast<std::size_t>(i)];
    for (int i = 0; i < orders.nb; ++i) {
      phi(r, orders.na + i) = u[t - static_cast<std::size_t>(orders.nk + i)];
    }
    target(r) = y[t];
  }
  // Column scaling keeps the QR's rank decision independent of the signals' units.
  Eigen::VectorXd scale = phi.colwise().norm().transpose();
  for (Eigen::Index c = 0; c < d; ++c) {
    if (!(scale(c) > 0.0)) {
      throw std::invalid_argument("ARX fit of " + describe(orders) +
                                  ": a regressor is identically zero (the input or output is "
                                  "zero over the record: nothing to identify)");
    }
  }
  const Eigen::MatrixXd scaled = phi * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(scaled);
  qr.setThreshold(1e-10);
  if (qr.rank() < d) {
    throw std::invalid_argument(
        "ARX fit of " + describe(orders) + ": the regression has rank " +
        std::to_string(qr.rank()) + " < " + std::to_string(d) +
        " parameters (the input does not excite the model enough, or the orders are too high "
        "for a noise-free record)");
  }
  const Eigen::VectorXd theta = qr.solve(target).cwiseQuotient(scale);
  const Eigen::VectorXd residual = target - phi * theta;

  ArxFit fit;
  fit.model.orders = orders;
  fit.model.sampleTime = sampleTime;
  fit.model.a.assign(theta.data(), theta.data() + orders.na);
  fit.model.b.assign(theta.data() + orders.na, theta.data() + d);
  fit.samples = static_cast<std::size_t>(n);
  const double nd = static_cast<double>(n);
  fit.lossFunction = residual.squaredNorm() / nd;
  fit.finalPredictionError = fit.lossFunction * (1.0 + d / nd) / (1.0 - d / nd);
  // ln of an exactly-zero loss (a noise-free record) would be -inf; the floor keeps AIC finite.
  fit.aic = nd * std::log(std::max(fit.lossFunction, 1e-300)) + 2.0 * d;
  // Parameter covariance V (Phi^T Phi)^-1, through R of the scaled QR: (R^T R)^-1 in scaled terms.
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(d, d).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd rInv =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(d, d));
  const Eigen::MatrixXd covScaled = rInv * rInv.transpose();
  fit.parameterStdDev.resize(static_cast<std::size_t>(d));
  for (Eigen::Index c = 0; c < d; ++c) {
    // Undo the pivoting: column c of the scaled problem is column perm(c) of phi.
    const Eigen::Index original = qr.colsPermutation().indices()(c);
    fit.parameterStdDev[static_cast<std::size_t>(original)] =
        std::sqrt(fit.lossFunction * covScaled(c, c)) / scale(original);
  }
  fit.fitPercent = simulationFit(fit.model, u, y, 0);
  return fit;
}

ArxOrderSelection selectArxOrders(const std::vector<double>& u, const std::vector<double>& y,
                                  const std::vector<ArxOrders>& candidates, double sampleTime,
                                  const ArxSearchOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  if (candidates.empty()) throw std::invalid_argument("ARX order search: no candidate orders");
  checkSignals(u, y);
  const auto split =
      static_cast<std::size_t>(std::floor(options.estimationShare * static_cast<double>(u.size())));
  const std::vector<double> uEst(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(split));
  const std::vector<double> yEst(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(split));

  ArxOrderSelection selection;
  std::vector<ArxFit> fits;
  for (const ArxOrders& orders : candidates) {
    ArxFit fit = fitArx(uEst, yEst, orders, sampleTime);
    ArxCandidate c;
    c.orders = orders;
    c.finalPredictionError = fit.finalPredictionError;
    c.aic = fit.aic;
    c.validationFitPercent = simulationFit(fit.model, u, y, split);
    selection.candidates.push_back(c);
    fits.push_back(std::move(fit));
  }
  double best = -1e300;
  for (const ArxCandidate& c : selection.candidates) best = std::max(best, c.validationFitPercent);
  std::size_t chosen = 0;
  bool found = false;
  for (std::size_t i = 0; i < selection.candidates.size(); ++i) {
    const ArxCandidate& c = selection.candidates[i];
    if (!(c.validationFitPercent >= best - options.fitTolerancePercent)) continue;
    if (!found) {
      chosen = i;
      found = true;
      continue;
    }
    const ArxCandidate& k = selection.candidates[chosen];
    const int pc = c.orders.parameters();
    const int pk = k.orders.parameters();
    if (pc < pk || (pc == pk && c.finalPredictionError < k.finalPredictionError)) chosen = i;
  }
  selection.chosen = fits[chosen];
  selection.validationFitPercent = selection.candidates[chosen].validationFitPercent;
  return selection;
}

std::vector<ArxOrders> arxOrderGrid(int naMin, int naMax, int nbMin, int nbMax, int nkMin,
                                    int nkMax) {
  std::vector<ArxOrders> grid;
  for (int na = naMin; na <= naMax; ++na) {
    for (int nb = nbMin; nb <= nbMax; ++nb) {
      for (int nk = nkMin; nk <= nkMax; ++nk) grid.push_back({na, nb, nk});
    }
  }
  return grid;
}

}  // namespace rigbench::identification
