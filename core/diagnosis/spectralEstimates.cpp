#include "core/diagnosis/spectralEstimates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <fftw3.h>

#include "core/common/validation.h"

namespace rigbench::diagnosis {
namespace {

constexpr double kPi = 3.14159265358979323846;

// FFTW's planner is not thread-safe (only fftw_execute is); the engine fits on all cores.
std::mutex& plannerMutex() {
  static std::mutex mutex;
  return mutex;
}

// A real-to-complex transform of one length with its own aligned buffers.
class RealFft {
 public:
  explicit RealFft(std::size_t length) {
    in_ = static_cast<double*>(fftw_malloc(sizeof(double) * length));
    out_ = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * (length / 2 + 1)));
    if (in_ == nullptr || out_ == nullptr) {
      release();
      throw std::bad_alloc();
    }
    std::lock_guard<std::mutex> lock(plannerMutex());
    plan_ = fftw_plan_dft_r2c_1d(static_cast<int>(length), in_, out_, FFTW_ESTIMATE);
  }
  ~RealFft() { release(); }
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  double* input() { return in_; }
  void execute() { fftw_execute(plan_); }
  std::complex<double> output(std::size_t k) const { return {out_[k][0], out_[k][1]}; }

 private:
  void release() {
    if (plan_ != nullptr) {
      std::lock_guard<std::mutex> lock(plannerMutex());
      fftw_destroy_plan(plan_);
      plan_ = nullptr;
    }
    fftw_free(in_);
    fftw_free(out_);
    in_ = nullptr;
    out_ = nullptr;
  }

  double* in_ = nullptr;
  fftw_complex* out_ = nullptr;
  fftw_plan plan_ = nullptr;
};

std::vector<double> makeWindow(std::size_t m, SpectralWindow shape) {
  std::vector<double> w(m, 1.0);
  if (shape == SpectralWindow::Rectangular) return w;
  for (std::size_t n = 0; n < m; ++n) {
    w[n] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(n) / static_cast<double>(m));
  }
  return w;
}

void checkOptions(const WelchOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
}

bool segmentFinite(const std::vector<double>& x, std::size_t start, std::size_t m) {
  for (std::size_t i = start; i < start + m; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

// Windowed, mean-removed segment of x at `start` into fft.input(), then transformed.
void transformSegment(const std::vector<double>& x, std::size_t start,
                      const std::vector<double>& window, RealFft& fft) {
  const std::size_t m = window.size();
  double mean = 0.0;
  for (std::size_t i = 0; i < m; ++i) mean += x[start + i];
  mean /= static_cast<double>(m);
  double* in = fft.input();
  for (std::size_t i = 0; i < m; ++i) in[i] = window[i] * (x[start + i] - mean);
  fft.execute();
}

// Averaged one-sided cross periodogram conj(X) Y of x and y (y == nullptr: x with itself), with
// the density scaling; the workhorse of the three estimates.
CrossSpectrum crossPeriodogram(const std::vector<double>& x, const std::vector<double>* y,
                               const WelchOptions& options, const char* caller) {
  checkOptions(options);
  if (y != nullptr && y->size() != x.size()) {
    std::ostringstream out;
    out << caller << ": the signals have " << x.size() << " and " << y->size()
        << " samples: they must be the same length";
    throw std::invalid_argument(out.str());
  }
  const std::size_t m = options.segmentLength;
  const auto step = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(static_cast<double>(m) * (1.0 - options.overlap))));
  const std::vector<double> window = makeWindow(m, options.window);
  double windowPower = 0.0;
  for (double w : window) windowPower += w * w;

  const std::size_t bins = m / 2 + 1;
  CrossSpectrum result;
  result.density.assign(bins, {0.0, 0.0});
  RealFft fftX(m);
  std::unique_ptr<RealFft> fftY = y != nullptr ? std::make_unique<RealFft>(m) : nullptr;
  for (std::size_t start = 0; start + m <= x.size(); start += step) {
    if (!segmentFinite(x, start, m) || (y != nullptr && !segmentFinite(*y, start, m))) continue;
    transformSegment(x, start, window, fftX);
    if (fftY) transformSegment(*y, start, window, *fftY);
    for (std::size_t k = 0; k < bins; ++k) {
      const std::complex<double> xk = fftX.output(k);
      result.density[k] += std::conj(xk) * (fftY ? fftY->output(k) : xk);
    }
    ++result.segments;
  }
  if (result.segments == 0) {
    std::ostringstream out;
    out << caller << ": no segment of " << m << " finite samples in " << x.size()
        << " samples: give a longer signal or a shorter segmentLength";
    throw std::invalid_argument(out.str());
  }
  const double fs = options.sampleRateHz;
  const double scale = 1.0 / (fs * windowPower * static_cast<double>(result.segments));
  result.resolutionHz = fs / static_cast<double>(m);
  result.frequencyHz.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    result.frequencyHz[k] = static_cast<double>(k) * result.resolutionHz;
    const double oneSided = (k == 0 || k == bins - 1) ? 1.0 : 2.0;
    result.density[k] *= oneSided * scale;
  }
  return result;
}

}  // namespace

bool WelchOptions::isValid(std::string* error) const {
  Validator v("WelchOptions");
  v.positive("sampleRateHz", sampleRateHz);
  v.require(segmentLength >= 8 && segmentLength % 2 == 0, "segmentLength",
            static_cast<double>(segmentLength), "must be even and >= 8");
  v.inRange("overlap", overlap, 0.0, 0.95);
  return v.report(error);
}

std::size_t defaultSegmentLength(std::size_t samples) {
  if (samples < 16) {
    std::ostringstream out;
    out << "defaultSegmentLength: " << samples << " samples: a spectrum needs at least 16";
    throw std::invalid_argument(out.str());
  }
  std::size_t m = 16;
  while (m * 2 <= 4096 && static_cast<double>(m * 2) <= static_cast<double>(samples) / 4.5) m *= 2;
  return m;
}

PowerSpectrum welchPowerSpectrum(const std::vector<double>& x, const WelchOptions& options) {
  CrossSpectrum s = crossPeriodogram(x, nullptr, options, "welchPowerSpectrum");
  PowerSpectrum result;
  result.frequencyHz = std::move(s.frequencyHz);
  result.resolutionHz = s.resolutionHz;
  result.segments = s.segments;
  result.density.resize(s.density.size());
  for (std::size_t k = 0; k < s.density.size(); ++k) result.density[k] = s.density[k].real();
  return result;
}

CrossSpectrum welchCrossSpectrum(const std::vector<double>& x, const std::vector<double>& y,
                                 const WelchOptions& options) {
  return crossPeriodogram(x, &y, options, "welchCrossSpectrum");
}

FrequencyResponseEstimate estimateFrequencyResponse(const std::vector<double>& u,
                                                    const std::vector<double>& y,
                                                    const WelchOptions& options) {
  // The three spectra over the same segments: a segment is used only where u and y are finite.
  std::vector<double> uMasked = u;
  std::vector<double> yMasked = y;
  if (u.size() == y.size()) {
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (!std::isfinite(u[i]) || !std::isfinite(y[i])) {
        uMasked[i] = std::numeric_limits<double>::quiet_NaN();
        yMasked[i] = uMasked[i];
      }
    }
  }
  const CrossSpectrum suy =
      crossPeriodogram(uMasked, &yMasked, options, "estimateFrequencyResponse");
  const CrossSpectrum suu =
      crossPeriodogram(uMasked, nullptr, options, "estimateFrequencyResponse");
  const CrossSpectrum syy =
      crossPeriodogram(yMasked, nullptr, options, "estimateFrequencyResponse");
  FrequencyResponseEstimate result;
  result.frequencyHz = suy.frequencyHz;
  result.resolutionHz = suy.resolutionHz;
  result.segments = suy.segments;
  const std::size_t bins = suy.density.size();
  result.response.assign(bins, {0.0, 0.0});
  result.coherence.assign(bins, 0.0);
  result.inputDensity.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double uu = suu.density[k].real();
    const double yy = syy.density[k].real();
    result.inputDensity[k] = uu;
    if (!(uu > 0.0)) continue;
    result.response[k] = suy.density[k] / uu;
    if (yy > 0.0) result.coherence[k] = std::min(1.0, std::norm(suy.density[k]) / (uu * yy));
  }
  return result;
}

}  // namespace rigbench::diagnosis
