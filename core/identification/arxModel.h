#pragma once
/// @file arxModel.h
/// ARX models fitted by linear least squares, with order selection on held-out data.
///
/// Model (sample period T): A(q) y(t) = B(q) u(t) + e(t), e white, with
///   A(q) = 1 + a_1 q^-1 + ... + a_na q^-na,
///   B(q) = b_0 q^-nk + b_1 q^-(nk+1) + ... + b_(nb-1) q^-(nk+nb-1),
/// q^-1 the backward shift. The thesis's eq. 2.14 is na = 10, nb = 8, nk = 3 in this notation
/// (B starts at z^-3: two delays beyond the one of the zero-order hold).
///
/// Fit % here is always the simulation (output-error) fit 100 (1 - ||y - y_sim|| / ||y - mean y||)
/// of diagnosis::fitPercent, y_sim the model driven by u alone from rest; never the one-step
/// prediction fit, which is close to 100 % for almost any model of a smooth signal.

#include <complex>
#include <cstddef>
#include <string>
#include <vector>

namespace rigbench::identification {

/// Orders of an ARX model.
struct ArxOrders {
  int na = 2;  ///< A's order, >= 0
  int nb = 2;  ///< number of B coefficients, >= 1
  int nk = 1;  ///< input delay in samples, >= 0

  /// Parameters fitted: na + nb.
  int parameters() const { return na + nb; }
  /// Messages name the field, the value and the rule. Never throws.
  bool isValid(std::string* error) const;
};

/// A fitted (or given) ARX model.
struct ArxModel {
  ArxOrders orders;
  std::vector<double> a;     ///< a_1 .. a_na
  std::vector<double> b;     ///< b_0 .. b_(nb-1), b_i multiplies u(t - nk - i)
  double sampleTime = 1e-3;  ///< T [s], > 0

  /// H(e^{j 2 pi f T}) = B / A at f [Hz].
  std::complex<double> response(double frequencyHz) const;
  /// H(1) = sum b / (1 + sum a) (infinite if A(1) = 0).
  double staticGain() const;
  /// y driven by u alone from rest (u and y zero before the record).
  std::vector<double> simulate(const std::vector<double>& u) const;
  /// Roots of z^na A(z): na poles (in z).
  std::vector<std::complex<double>> poles() const;
  /// Finite zeros of B: the roots of b_0 z^(nb-1) + ... + b_(nb-1) (nb - 1 of them when b_0 != 0).
  std::vector<std::complex<double>> zeros() const;
};

/// A least-squares ARX fit and how good it is.
struct ArxFit {
  ArxModel model;
  std::size_t samples = 0;              ///< N: equations used (record length - max lag)
  double lossFunction = 0.0;            ///< V = sum eps^2 / N, eps the one-step residual
  double finalPredictionError = 0.0;    ///< FPE = V (1 + d/N) / (1 - d/N), d = na + nb
  double aic = 0.0;                     ///< N ln V + 2 d
  double fitPercent = 0.0;              ///< simulation fit % on the estimation record
  std::vector<double> parameterStdDev;  ///< sqrt(diag(V (Phi^T Phi)^-1)), a then b
};

/// Least-squares fit of `orders` to input u and output y (equal lengths, sampled at sampleTime s).
/// The caller removes operating points (means, offsets): the model has no constant term.
/// @throws std::invalid_argument for invalid orders or sampleTime, different lengths, non-finite
///   samples, fewer equations than 2 (na + nb) + 1, or a rank-deficient regression (an input that
///   does not excite the model: the message says so).
ArxFit fitArx(const std::vector<double>& u, const std::vector<double>& y, const ArxOrders& orders,
              double sampleTime);

/// One candidate of an order search.
struct ArxCandidate {
  ArxOrders orders;
  double finalPredictionError = 0.0;  ///< on the estimation part
  double aic = 0.0;                   ///< on the estimation part
  double validationFitPercent = 0.0;  ///< simulation fit % on the held-out part
};

/// How the order search splits the record and picks.
struct ArxSearchOptions {
  double estimationShare = 0.7;  ///< leading share of the record fitted, in [0.3, 0.95]
  /// Parsimony: among the candidates whose held-out fit is within this many percentage points of
  /// the best one, the one with the fewest parameters wins (ties: lower FPE). >= 0.
  double fitTolerancePercent = 0.5;

  bool isValid(std::string* error) const;
};

/// The chosen model and the evidence.
struct ArxOrderSelection {
  ArxFit chosen;                         ///< refitted on the estimation part; fitPercent there
  double validationFitPercent = 0.0;     ///< the chosen model's simulation fit on the held-out part
  std::vector<ArxCandidate> candidates;  ///< in the order given
};

/// Fits every candidate on the leading estimationShare of the record and scores it by its
/// simulation fit on the rest (the model driven by the whole input from rest, scored over the
/// held-out samples only, so that no initial transient is charged to it).
/// @throws std::invalid_argument for no candidates, invalid options, or as fitArx.
ArxOrderSelection selectArxOrders(const std::vector<double>& u, const std::vector<double>& y,
                                  const std::vector<ArxOrders>& candidates, double sampleTime,
                                  const ArxSearchOptions& options = {});

/// Every (na, nb, nk) with na in [naMin, naMax], nb in [nbMin, nbMax], nk in [nkMin, nkMax].
std::vector<ArxOrders> arxOrderGrid(int naMin, int naMax, int nbMin, int nbMax, int nkMin,
                                    int nkMax);

}  // namespace rigbench::identification
