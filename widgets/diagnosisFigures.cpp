#include "widgets/diagnosisFigures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rigbench::widgets {

namespace {

using nlohmann::json;

const json* field(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

const json* runEntry(const json& report, const std::string& run) {
  if (!report.contains("runs") || !report.at("runs").is_array()) return nullptr;
  for (const json& r : report.at("runs")) {
    if (reportText(r, "name") == run) return &r;
  }
  return nullptr;
}

std::vector<std::pair<double, double>> spans(const json& report, const std::string& run,
                                             const std::string& channel, const char* list,
                                             const char* low, const char* high) {
  std::vector<std::pair<double, double>> out;
  const json* r = runEntry(report, run);
  if (r == nullptr || !r->contains("localisation")) return out;
  const json& loc = (*r).at("localisation");
  if (!loc.contains(list)) return out;
  for (const json& s : loc.at(list)) {
    if (reportText(s, "channel") != channel) continue;
    if (!s.contains(low) || !s.contains(high) || !s.at(low).is_number() ||
        !s.at(high).is_number()) {
      continue;
    }
    out.emplace_back(s.at(low).get<double>(), s.at(high).get<double>());
  }
  return out;
}

std::string withUnit(const std::string& what, const std::string& unit) {
  return unit.empty() ? what : what + " [" + unit + "]";
}

double decibel(double density) { return 10.0 * std::log10(density); }

/// A closed rectangle outline from x0 to x1 between y0 and y1.
FigureSeries rectangle(double x0, double x1, double y0, double y1, const std::string& name) {
  FigureSeries s;
  s.name = name;
  s.style = FigureSeries::Style::Dashed;
  s.x = {x0, x0, x1, x1, x0};
  s.y = {y0, y1, y1, y0, y0};
  return s;
}

}  // namespace

std::string reportText(const json& j, const char* key) {
  const json* f = field(j, key);
  return f != nullptr && f->is_string() ? f->get<std::string>() : std::string();
}

double reportNumber(const json& j, const char* key) {
  const json* f = field(j, key);
  return f != nullptr && f->is_number() ? f->get<double>()
                                        : std::numeric_limits<double>::quiet_NaN();
}

bool reportFlag(const json& j, const char* key) {
  const json* f = field(j, key);
  return f != nullptr && f->is_boolean() && f->get<bool>();
}

json reportObject(const json& j, const char* key) {
  const json* f = field(j, key);
  return f != nullptr && f->is_object() ? *f : json::object();
}

std::string diagnosisChannelUnit(const std::string& channel) {
  if (channel == "gamma") return "rad";
  if (channel == "lvdt1" || channel == "lvdt2") return "m";
  if (channel == "fs1" || channel == "fs2" || channel == "f1_cmd" || channel == "f2_cmd") {
    return "N";
  }
  if (channel == "tau_cmd") return "N m";
  if (channel == "i1" || channel == "i2") return "A";
  if (channel == "contact") return "-";
  return "";
}

std::vector<std::pair<double, double>> reportWindows(const json& report, const std::string& run,
                                                     const std::string& channel) {
  return spans(report, run, channel, "windows", "start", "end");
}

std::vector<std::pair<double, double>> reportBands(const json& report, const std::string& run,
                                                   const std::string& channel) {
  return spans(report, run, channel, "bands", "fLowHz", "fHighHz");
}

FigureSpec residualFigure(const DiagnosisChannelCurves& curves,
                          const std::vector<std::pair<double, double>>& windows) {
  const std::string unit = diagnosisChannelUnit(curves.channel);
  FigureSpec f;
  f.title = "Residual of " + curves.channel + ", run " + curves.run + " (re-initialised replay)";
  f.xLabel = "time [s]";
  f.yLabel = withUnit("residual " + curves.channel, unit);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  const auto add = [&](const std::vector<double>& r, const std::string& name,
                       FigureSeries::Style style) {
    FigureSeries s;
    s.name = name;
    s.style = style;
    for (std::size_t k = 0; k < r.size() && k < curves.t.size(); ++k) {
      if (!std::isfinite(r[k]) || !std::isfinite(curves.t[k])) continue;
      s.x.push_back(curves.t[k]);
      s.y.push_back(r[k]);
      lo = std::min(lo, r[k]);
      hi = std::max(hi, r[k]);
    }
    if (!s.x.empty()) f.series.push_back(std::move(s));
  };
  add(curves.residualBefore, "nominal", FigureSeries::Style::Line);
  add(curves.residualAfter, "augmented", FigureSeries::Style::Line);
  if (f.series.empty()) {
    throw std::invalid_argument("residualFigure: run " + curves.run + ", channel " +
                                curves.channel + ": no finite residual sample");
  }
  const double t0 = f.series.front().x.front();
  const double t1 = f.series.front().x.back();
  if (curves.floorSigma > 0.0 && std::isfinite(curves.floorSigma)) {
    FigureSeries up;
    up.name = "floor (+-1 sigma)";
    up.style = FigureSeries::Style::Dashed;
    up.x = {t0, t1};
    up.y = {curves.floorSigma, curves.floorSigma};
    FigureSeries down = up;
    down.name.clear();
    down.y = {-curves.floorSigma, -curves.floorSigma};
    f.series.push_back(std::move(up));
    f.series.push_back(std::move(down));
    lo = std::min(lo, -curves.floorSigma);
    hi = std::max(hi, curves.floorSigma);
  }
  if (!(hi > lo)) {
    hi = lo + 1.0;
  }
  bool named = false;
  for (const auto& [start, end] : windows) {
    f.series.push_back(rectangle(start, end, lo, hi, named ? "" : "windows above the floor"));
    named = true;
  }
  return f;
}

FigureSpec spectrumFigure(const DiagnosisChannelCurves& curves,
                          const std::vector<std::pair<double, double>>& bands) {
  const std::string unit = diagnosisChannelUnit(curves.channel);
  FigureSpec f;
  f.title = "Residual spectrum of " + curves.channel + ", run " + curves.run;
  f.xLabel = "frequency [Hz]";
  f.yLabel =
      "residual PSD [dB re 1 " + (unit.empty() || unit == "-" ? std::string("1") : unit) + "^2/Hz]";
  f.logX = true;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  const auto add = [&](const std::vector<double>& d, const std::string& name,
                       FigureSeries::Style style) {
    FigureSeries s;
    s.name = name;
    s.style = style;
    for (std::size_t k = 0; k < d.size() && k < curves.frequencyHz.size(); ++k) {
      if (!(curves.frequencyHz[k] > 0.0) || !(d[k] > 0.0) || !std::isfinite(d[k])) continue;
      s.x.push_back(curves.frequencyHz[k]);
      s.y.push_back(decibel(d[k]));
      lo = std::min(lo, s.y.back());
      hi = std::max(hi, s.y.back());
    }
    if (!s.x.empty()) f.series.push_back(std::move(s));
  };
  add(curves.spectrumBefore, "nominal", FigureSeries::Style::Line);
  add(curves.spectrumAfter, "augmented", FigureSeries::Style::Line);
  add(curves.floorSpectrum, "floor", FigureSeries::Style::Dashed);
  if (f.series.empty()) {
    throw std::invalid_argument("spectrumFigure: run " + curves.run + ", channel " +
                                curves.channel + ": no positive spectral density");
  }
  if (!(hi > lo)) hi = lo + 1.0;
  bool named = false;
  for (const auto& [fl, fh] : bands) {
    const double a = std::max(fl, f.series.front().x.front());
    if (!(fh > a)) continue;
    f.series.push_back(rectangle(a, fh, lo, hi, named ? "" : "bands above the floor"));
    named = true;
  }
  return f;
}

FigureSpec candidatesFigure(const json& report) {
  FigureSpec f;
  f.title = "Ranked candidates: held-out residual energy";
  f.xLabel = "rank";
  f.yLabel = "held-out residual energy [floor^2]";
  FigureSeries s;
  s.name = "candidates (1 = at the floor)";
  s.style = FigureSeries::Style::Dots;
  if (report.contains("candidates")) {
    for (const json& c : report.at("candidates")) {
      const double rank = reportNumber(c, "rank");
      const double energy = reportNumber(c, "heldOutEnergy");
      if (!std::isfinite(rank) || !std::isfinite(energy)) continue;
      s.x.push_back(rank);
      s.y.push_back(energy);
    }
  }
  if (s.x.empty()) {
    throw std::invalid_argument(
        "candidatesFigure: the report has no candidate with a held-out "
        "energy");
  }
  f.series.push_back(std::move(s));
  return f;
}

}  // namespace rigbench::widgets
