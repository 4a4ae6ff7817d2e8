#include "core/diagnosis/whiteness.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <boost/math/distributions/chi_squared.hpp>

namespace rigbench::diagnosis {

int defaultWhitenessLag(std::size_t samples) {
  return std::max(1, static_cast<int>(std::min<std::size_t>(20, samples / 5)));
}

double chiSquareUpperTail(double x, double dof) {
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    std::ostringstream out;
    out << "chiSquareUpperTail: dof = " << dof << ": must be finite and > 0";
    throw std::invalid_argument(out.str());
  }
  if (std::isnan(x)) throw std::invalid_argument("chiSquareUpperTail: x is NaN");
  if (x <= 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  const boost::math::chi_squared_distribution<double> distribution(dof);
  return boost::math::cdf(boost::math::complement(distribution, x));
}

WhitenessResult whiteness(const std::vector<double>& residual, int maxLag, int fittedParameters) {
  std::ostringstream problem;
  if (maxLag < 1) problem << "maxLag = " << maxLag << ": must be >= 1";
  if (fittedParameters < 0)
    problem << (problem.str().empty() ? "" : "; ") << "fittedParameters = " << fittedParameters
            << ": must be >= 0";
  if (maxLag >= 1 && fittedParameters >= 0 && maxLag - fittedParameters < 1) {
    problem << "maxLag - fittedParameters = " << maxLag - fittedParameters
            << ": must be >= 1 (degrees of freedom of the Ljung-Box test)";
  }
  if (!problem.str().empty()) throw std::invalid_argument("whiteness: " + problem.str());

  std::size_t count = 0;
  double sum = 0.0;
  for (double v : residual) {
    if (std::isfinite(v)) {
      sum += v;
      ++count;
    }
  }
  if (count < static_cast<std::size_t>(maxLag) + 2) {
    std::ostringstream out;
    out << "whiteness: " << count << " finite samples: needs at least maxLag + 2 = " << maxLag + 2;
    throw std::invalid_argument(out.str());
  }
  const double mean = sum / static_cast<double>(count);
  std::vector<double> e(residual.size());
  double r0 = 0.0;
  for (std::size_t i = 0; i < residual.size(); ++i) {
    e[i] = std::isfinite(residual[i]) ? residual[i] - mean : 0.0;
    r0 += e[i] * e[i];
  }
  const auto [low, high] = std::minmax_element(e.begin(), e.end());
  if (!(r0 > 0.0) || *low == *high) {
    std::ostringstream out;
    out << "whiteness: the residual is constant (" << mean << "): its autocorrelation is undefined";
    throw std::invalid_argument(out.str());
  }

  WhitenessResult result;
  result.maxLag = maxLag;
  result.samples = count;
  const double n = static_cast<double>(count);
  result.band = 1.96 / std::sqrt(n);
  result.autocorrelation.assign(static_cast<std::size_t>(maxLag) + 1, 0.0);
  result.autocorrelation[0] = 1.0;
  int outside = 0;
  double q = 0.0;
  for (int k = 1; k <= maxLag; ++k) {
    double rk = 0.0;
    const auto lag = static_cast<std::size_t>(k);
    // e is 0 where the sample is missing, so a pair with a missing sample adds nothing.
    for (std::size_t i = 0; i + lag < e.size(); ++i) rk += e[i] * e[i + lag];
    rk /= r0;
    result.autocorrelation[lag] = rk;
    if (std::abs(rk) > result.band) ++outside;
    q += rk * rk / (n - static_cast<double>(k));
  }
  result.fractionOutside = static_cast<double>(outside) / static_cast<double>(maxLag);
  result.ljungBoxQ = n * (n + 2.0) * q;
  result.degreesOfFreedom = maxLag - fittedParameters;
  result.pValue = chiSquareUpperTail(result.ljungBoxQ, result.degreesOfFreedom);
  return result;
}

}  // namespace rigbench::diagnosis
