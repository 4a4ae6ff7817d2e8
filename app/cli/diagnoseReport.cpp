#include "app/cli/diagnoseReport.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>

#include "app/cli/textFormat.h"
#include "core/diagnosis/heldOutShrink.h"
#include "sim/diagnosis/augmentedParameters.h"
#include "widgets/figureRenderer.h"

namespace rigbench::cli {

namespace {

using diagnosis::ChannelMap;
using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json number(double x) { return std::isfinite(x) ? json(x) : json(); }

json numbers(const std::map<std::string, double>& m) {
  json j = json::object();
  for (const auto& [k, v] : m) j[k] = number(v);
  return j;
}

diagnosis::LocalisationInput inputFor(const diagnosis::RecordedRun& run, const ChannelMap& sim,
                                      const std::vector<std::string>& channels,
                                      const ChannelMap& again) {
  diagnosis::LocalisationInput in;
  in.t = run.t;
  for (const auto& ch : channels) {
    if (run.channel(ch) == nullptr || sim.count(ch) == 0) continue;
    in.measured[ch] = *run.channel(ch);
    in.simulated[ch] = sim.at(ch);
    if (again.count(ch) != 0) in.simulatedAgain[ch] = again.at(ch);
  }
  in.gammaDes = run.gammaDes;
  if (run.channel("i1") != nullptr && run.channel("i2") != nullptr) {
    in.i1 = *run.channel("i1");
    in.i2 = *run.channel("i2");
  }
  if (run.channel("contact") != nullptr) in.contact = *run.channel("contact");
  return in;
}

std::vector<double> residual(const diagnosis::RecordedRun& run, const ChannelMap& sim,
                             const std::string& ch) {
  const std::vector<double>& m = *run.channel(ch);
  std::vector<double> r(m.size(), kNaN);
  for (std::size_t k = 0; k < m.size() && k < sim.at(ch).size(); ++k) r[k] = m[k] - sim.at(ch)[k];
  return r;
}

/// RMS of r over [start, end] s.
double rmsBetween(const std::vector<double>& t, const std::vector<double>& r, double start,
                  double end) {
  double s = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= start && t[k] <= end && std::isfinite(r[k])) {
      s += r[k] * r[k];
      ++n;
    }
  }
  return n == 0 ? kNaN : std::sqrt(s / static_cast<double>(n));
}

double meanDensity(const diagnosis::PowerSpectrum& psd, double lo, double hi) {
  double s = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < psd.frequencyHz.size(); ++k) {
    if (psd.frequencyHz[k] >= lo && psd.frequencyHz[k] <= hi) {
      s += psd.density[k];
      ++n;
    }
  }
  return n == 0 ? kNaN : s / static_cast<double>(n);
}

json whitenessJson(const diagnosis::WhitenessResult& w) {
  return {{"ljungBoxQ", number(w.ljungBoxQ)},
          {"pValue", number(w.pValue)},
          {"fractionOutside", number(w.fractionOutside)},
          {"white", w.isWhite()}};
}

std::string stem(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return s;
}

}  // namespace

diagnosis::HeldOutShrink heldOutShrinkOf(const diagnosis::DiagnosisResult& result,
                                         const std::vector<RunLocalisation>& localisation) {
  std::vector<diagnosis::ChannelNrmsePair> pairs;
  for (std::size_t i = 0; i < result.replays.size(); ++i) {
    const diagnosis::RunReplays& r = result.replays[i];
    if (!r.heldOut && result.heldOutMode == "given") continue;
    const bool located = i < localisation.size() && localisation[i].ok;
    for (const auto& s : result.scores) {
      if (s.run != r.run->name || s.heldOut != r.heldOut) continue;
      const auto* b = located ? localisation[i].before.channel(s.channel) : nullptr;
      pairs.push_back({s.nrmseBefore, s.nrmseAfter, b != nullptr && b->significant});
    }
  }
  return diagnosis::heldOutShrink(pairs);
}

std::vector<RunLocalisation> localiseRuns(const diagnosis::DiagnosisResult& result,
                                          double windowSeconds) {
  std::vector<RunLocalisation> out(result.replays.size());
  diagnosis::LocalisationOptions options;
  options.windowSeconds = std::min(0.1, windowSeconds);
  for (std::size_t i = 0; i < result.replays.size(); ++i) {
    const diagnosis::RunReplays& r = result.replays[i];
    try {
      out[i].before =
          localise(inputFor(*r.run, r.nominal, result.channels, r.nominalTwin), options);
      // Each model against its own floor replay (the nominal twin would count the effect the
      // augmented model adds as floor, and the after ratios would fall far below 1).
      out[i].after =
          localise(inputFor(*r.run, r.augmented, result.channels, r.augmentedTwin), options);
      out[i].reinitBefore =
          localise(inputFor(*r.run, r.nominalReinit, result.channels, r.nominalTwin), options);
      out[i].reinitAfter =
          localise(inputFor(*r.run, r.augmentedReinit, result.channels, r.augmentedTwin), options);
      out[i].ok = true;
    } catch (const std::exception& e) {
      out[i].error = e.what();
    }
  }
  return out;
}

json diagnosisJson(const diagnosis::DiagnosisResult& result,
                   const std::vector<RunLocalisation>& localisation,
                   const DiagnoseContext& context) {
  const diagnosis::Verdict& v = result.verdict;
  json j;
  j["schema"] = "rigbench-diagnosis/1";
  j["parameterFile"] = context.parameterFile;
  j["catalogue"] = context.catalogueFile;
  j["verdict"] = {{"kind", v.kind},
                  {"effects", v.effects},
                  {"parameters", numbers(v.parameters)},
                  {"uncertainty", numbers(v.uncertainty)},
                  {"confidence", number(v.confidence)},
                  {"reason", v.reason}};
  json heldRuns = json::array();
  for (const auto& r : result.replays) {
    if (r.heldOut || result.heldOutMode != "given") heldRuns.push_back(r.run->name);
  }
  const diagnosis::HeldOutShrink shrink = heldOutShrinkOf(result, localisation);
  j["heldOut"] = {
      {"mode", result.heldOutMode},
      {"runs", heldRuns},
      {"nrmseBefore", number(result.heldOutNrmseBefore)},
      {"nrmseAfter", number(result.heldOutNrmseAfter)},
      {"shrinkAllChannels", number(result.heldOutShrink)},
      {"comparedChannels", shrink.compared},
      {"localisedChannels", shrink.localised},
      {"nrmseBeforeLocalised", number(shrink.nrmseBeforeLocalised)},
      {"nrmseAfterLocalised", number(shrink.nrmseAfterLocalised)},
      {"shrinkLocalised", number(shrink.shrinkLocalised)},
      {"shrink", number(shrink.shrinkIsLocalised ? shrink.shrinkLocalised : result.heldOutShrink)},
      {"shrinkBasis", shrink.shrinkIsLocalised ? "localised" : "all channels"}};
  j["residualEnergy"] = {{"nominalDiagnosis", number(result.nominalFitEnergy)},
                         {"nominalHeldOut", number(result.nominalHeldOutEnergy)},
                         {"unit", "mean square residual over the floor^2 (1 = at the floor)"}};
  j["lvdtNoiseRatio"] = number(result.lvdtNoiseRatio);
  j["effectiveSamples"] = number(result.effectiveSamples);
  json candidates = json::array();
  for (const auto& c : result.candidates) {
    candidates.push_back({{"name", c.name},
                          {"effects", c.effects},
                          {"components", c.components},
                          {"parameters", numbers(c.parameters)},
                          {"uncertainty", numbers(c.uncertainty)},
                          {"uncertaintyMethod", c.uncertaintyMethod},
                          {"parameterCount", c.parameterCount},
                          {"evaluations", c.evaluations},
                          {"fitEnergy", number(c.fitEnergy)},
                          {"heldOutEnergy", number(c.heldOutEnergy)},
                          {"heldOutNrmse", number(c.heldOutNrmse)},
                          {"heldOutNominalFloorsEnergy", number(c.heldOutNominalFloorsEnergy)},
                          {"criterion", number(c.criterion)},
                          {"explained", number(c.explained)},
                          {"rank", c.rank}});
  }
  j["candidates"] = candidates;
  json runs = json::array();
  for (std::size_t i = 0; i < result.replays.size(); ++i) {
    const diagnosis::RunReplays& r = result.replays[i];
    json run = {{"name", r.run->name},
                {"source", r.run->source},
                {"heldOut", r.heldOut},
                {"duration", r.run->duration()},
                {"excitation", r.run->excitation},
                {"metadataForm", r.run->metadataForm},
                {"assumptions", r.run->assumptions}};
    json channels = json::array();
    for (const auto& s : result.scores) {
      if (s.run != r.run->name || s.heldOut != r.heldOut) continue;
      json c = {{"channel", s.channel},
                {"floor", number(s.floor)},
                {"nrmseBefore", number(s.nrmseBefore)},
                {"nrmseAfter", number(s.nrmseAfter)},
                {"fitPercentBefore", number(s.fitBefore)},
                {"fitPercentAfter", number(s.fitAfter)},
                {"energyBefore", number(s.energyBefore)},
                {"energyAfter", number(s.energyAfter)}};
      if (i < localisation.size() && localisation[i].ok) {
        const auto* b = localisation[i].before.channel(s.channel);
        const auto* a = localisation[i].after.channel(s.channel);
        if (b != nullptr && a != nullptr) {
          c["significantBefore"] = b->significant;
          c["significantAfter"] = a->significant;
          c["ratioToFloorBefore"] = number(b->ratioToFloor);
          c["ratioToFloorAfter"] = number(a->ratioToFloor);
          c["measuredNoiseExceedsSimulated"] = b->measuredNoiseExceedsSimulated;
          c["whitenessBefore"] = whitenessJson(b->whiteness);
          c["whitenessAfter"] = whitenessJson(a->whiteness);
        }
      }
      channels.push_back(c);
    }
    run["channels"] = channels;
    if (i < localisation.size() && localisation[i].ok) {
      const RunLocalisation& L = localisation[i];
      json windows = json::array(), bands = json::array(), regions = json::array();
      for (const auto& ch : L.reinitBefore.channels) {
        const auto afterResidual = residual(*r.run, r.augmentedReinit, ch.channel);
        for (std::size_t w = 0; w < ch.windows.size() && w < 5; ++w) {
          const auto& tw = ch.windows[w];
          const double after = rmsBetween(r.run->t, afterResidual, tw.start, tw.end) /
                               std::max(1e-300, ch.floorSigma);
          windows.push_back({{"channel", ch.channel},
                             {"start", tw.start},
                             {"end", tw.end},
                             {"peakRatio", number(tw.peakRatio)},
                             {"rmsRatioBefore", number(tw.rmsRatio)},
                             {"rmsRatioAfter", number(after)},
                             {"shrink", number(1.0 - after / tw.rmsRatio)},
                             {"score", number(tw.score)}});
        }
      }
      for (const auto& ch : L.before.channels) {
        const auto* a = L.after.channel(ch.channel);
        for (std::size_t b = 0; b < ch.bands.size() && b < 5; ++b) {
          const auto& fb = ch.bands[b];
          const double before = meanDensity(ch.residualSpectrum, fb.fLowHz, fb.fHighHz);
          const double after =
              a != nullptr ? meanDensity(a->residualSpectrum, fb.fLowHz, fb.fHighHz) : kNaN;
          bands.push_back({{"channel", ch.channel},
                           {"fLowHz", fb.fLowHz},
                           {"fHighHz", fb.fHighHz},
                           {"peakHz", fb.peakHz},
                           {"peakRatio", number(fb.peakRatio)},
                           {"score", number(fb.score)},
                           {"powerShrink", number(1.0 - after / before)}});
        }
        if (ch.channel != "gamma" && ch.channel != "fs1" && ch.channel != "fs2") continue;
        for (const auto& bin : ch.regions) {
          if (!bin.aboveFloor) continue;
          double afterRatio = kNaN;
          if (a != nullptr) {
            for (const auto& ab : a->regions) {
              if (ab.variable == bin.variable && ab.low == bin.low && ab.high == bin.high) {
                afterRatio = ab.ratioToFloor;
              }
            }
          }
          regions.push_back({{"channel", ch.channel},
                             {"variable", bin.variable},
                             {"low", bin.low},
                             {"high", bin.high},
                             {"samples", bin.samples},
                             {"ratioToFloorBefore", number(bin.ratioToFloor)},
                             {"ratioToFloorAfter", number(afterRatio)},
                             {"score", number(bin.score)}});
        }
      }
      json frf = json::array();
      for (const auto& m : L.before.responseMismatches) {
        frf.push_back({{"fLowHz", m.fLowHz},
                       {"fHighHz", m.fHighHz},
                       {"worstMagnitudeDb", number(m.worstMagnitudeDb)},
                       {"worstPhaseDeg", number(m.worstPhaseDeg)},
                       {"meanCoherence", number(m.meanCoherence)}});
      }
      run["localisation"] = {{"windows", windows},
                             {"bands", bands},
                             {"regions", regions},
                             {"frequencyResponseMismatchesBefore", frf},
                             {"frequencyResponseMismatchesAfter",
                              static_cast<int>(L.after.responseMismatches.size())}};
    } else if (i < localisation.size()) {
      run["localisation"] = {{"error", localisation[i].error}};
    }
    runs.push_back(run);
  }
  j["runs"] = runs;
  j["timing"] = {
      {"seconds", number(result.seconds)},
      {"cpuSeconds", number(result.cpuSeconds)},
      {"simulationCpuSeconds", number(result.simulationSeconds)},
      {"simulatedSeconds", number(result.simulatedSeconds)},
      {"simulations", result.simulations},
      {"shareSimulating", number(result.simulationSeconds / std::max(1e-9, result.cpuSeconds))},
      {"jobs", context.jobs}};
  return j;
}

void writeDiagnosisReport(const diagnosis::DiagnosisResult& result,
                          const std::vector<RunLocalisation>& localisation,
                          const DiagnoseContext& context, const std::filesystem::path& dir,
                          bool noFigures) {
  std::ofstream md(dir / "report.md");
  if (!md) throw std::runtime_error("cannot write " + (dir / "report.md").string());
  const diagnosis::Verdict& v = result.verdict;
  md << "# RigBench sim-to-real diagnosis\n\n"
     << "Nominal model `" << context.parameterFile << "`, candidates from `"
     << context.catalogueFile << "` (method: `docs/diagnosis.md`).\n\n"
     << "## Verdict: **" << v.kind << "**";
  for (const auto& e : v.effects) md << " `" << e << "`";
  md << " (confidence " << formatNumber(v.confidence, 2) << ")\n\n" << v.reason << ".\n\n";
  if (!v.parameters.empty()) {
    md << "| parameter | value | uncertainty (1 sigma) |\n|---|---|---|\n";
    for (const auto& [k, val] : v.parameters) {
      const auto u = v.uncertainty.find(k);
      md << "| " << k << " | " << formatNumber(val, 4) << " | "
         << (u != v.uncertainty.end() ? formatNumber(u->second, 2) : std::string("-")) << " |\n";
    }
    md << "\n";
  }
  const diagnosis::HeldOutShrink heldShrink = heldOutShrinkOf(result, localisation);
  md << "Held out: " << result.heldOutMode
     << (result.heldOutMode == "given" ? ""
                                       : " (no held-out runs were given: each run was "
                                         "predicted by a fit made without it)")
     << ". Mean NRMSE over the " << heldShrink.localised << " held-out channels where the gap was "
     << "localised (of " << heldShrink.compared << ") "
     << formatNumber(heldShrink.nrmseBeforeLocalised, 3) << " (nominal) -> "
     << formatNumber(heldShrink.nrmseAfterLocalised, 3) << " (augmented): shrink "
     << formatNumber(100.0 * heldShrink.shrinkLocalised, 3) << " %; over every channel "
     << formatNumber(result.heldOutNrmseBefore, 3) << " -> "
     << formatNumber(result.heldOutNrmseAfter, 3) << ": shrink "
     << formatNumber(100.0 * result.heldOutShrink, 3)
     << " %. Residual energy over the floor (1 = at the floor): nominal "
     << formatNumber(result.nominalFitEnergy, 3) << " on the diagnosis runs, "
     << formatNumber(result.nominalHeldOutEnergy, 3) << " held out. LVDT white-noise level "
     << formatNumber(result.lvdtNoiseRatio, 3) << " x the model's.\n\n";
  md << "## Ranked candidates\n\n| rank | candidate | k | fit energy | held-out energy | held-out "
        "NRMSE | gap explained | criterion |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : result.candidates) {
    md << "| " << c.rank << " | " << c.name << " | " << c.parameterCount << " | "
       << formatNumber(c.fitEnergy, 4) << " | " << formatNumber(c.heldOutEnergy, 4) << " | "
       << formatNumber(c.heldOutNrmse, 3) << " | " << formatNumber(100.0 * c.explained, 3)
       << " % | " << formatNumber(c.criterion, 6) << " |\n";
  }
  md << "\n## Per run and channel (free-running replay)\n\n| run | held out | channel | NRMSE "
        "before | after | fit % before | after | energy before | after |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : result.scores) {
    md << "| " << s.run << " | " << (s.heldOut ? "yes" : "no") << " | " << s.channel << " | "
       << formatNumber(s.nrmseBefore, 3) << " | " << formatNumber(s.nrmseAfter, 3) << " | "
       << formatNumber(s.fitBefore, 3) << " | " << formatNumber(s.fitAfter, 3) << " | "
       << formatNumber(s.energyBefore, 3) << " | " << formatNumber(s.energyAfter, 3) << " |\n";
  }
  md << "\n## Where the gap is (re-initialised replay windows, residual bands)\n\n";
  for (std::size_t i = 0; i < result.replays.size() && i < localisation.size(); ++i) {
    if (!localisation[i].ok) continue;
    const auto* g = localisation[i].reinitBefore.channel("gamma");
    const auto* gb = localisation[i].before.channel("gamma");
    md << "- " << result.replays[i].run->name << ": gamma residual "
       << formatNumber(gb != nullptr ? gb->ratioToFloor : kNaN, 3) << " x floor";
    if (g != nullptr && !g->windows.empty()) {
      md << "; windows";
      for (std::size_t w = 0; w < g->windows.size() && w < 3; ++w) {
        md << " [" << formatNumber(g->windows[w].start, 3) << ", "
           << formatNumber(g->windows[w].end, 3) << "] s";
      }
    }
    if (gb != nullptr && !gb->bands.empty()) {
      md << "; bands";
      for (std::size_t b = 0; b < gb->bands.size() && b < 3; ++b) {
        md << " " << formatNumber(gb->bands[b].fLowHz, 3) << "-"
           << formatNumber(gb->bands[b].fHighHz, 3) << " Hz";
      }
    }
    md << "\n";
  }
  md << "\n";

  if (!noFigures) {
    widgets::ensureGuiApplication();
    md << "## Figures\n\n";
    // Ranked candidates.
    {
      widgets::FigureSpec f;
      f.title = "Ranked candidates: held-out residual energy (1 = at the floor)";
      f.xLabel = "rank";
      f.yLabel = "log10 held-out energy";
      widgets::FigureSeries s{"candidates", {}, {}, widgets::FigureSeries::Style::Dots};
      for (const auto& c : result.candidates) {
        if (!std::isfinite(c.heldOutEnergy) || c.heldOutEnergy <= 0.0) continue;
        s.x.push_back(c.rank);
        s.y.push_back(std::log10(c.heldOutEnergy));
      }
      if (s.x.size() >= 1) {
        f.series.push_back(s);
        f.series.push_back(
            {"floor", {0.5, s.x.back() + 0.5}, {0.0, 0.0}, widgets::FigureSeries::Style::Dashed});
        widgets::renderFigure(f, (dir / "candidates.png").string(), 900, 450);
        md << "### Ranked candidates\n\n![candidates](candidates.png)\n\n";
        for (const auto& c : result.candidates) {
          md << (c.rank == 1 ? "" : ", ") << c.rank << ": " << c.name;
        }
        md << "\n\n";
      }
    }
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < result.replays.size() && drawn < 4; ++i) {
      const diagnosis::RunReplays& r = result.replays[i];
      if (i > 2 && !r.heldOut) continue;  // the first three diagnosis runs and held-out runs
      ++drawn;
      const std::string name = stem(r.run->name);
      const std::vector<double>& t = r.run->t;
      auto series = [&](const std::string& label, const std::vector<double>& y,
                        widgets::FigureSeries::Style style) {
        widgets::FigureSeries s{label, {}, {}, style};
        for (std::size_t k = 0; k < t.size() && k < y.size(); ++k) {
          if (std::isfinite(y[k])) {
            s.x.push_back(t[k]);
            s.y.push_back(y[k]);
          }
        }
        return s;
      };
      // Overlay.
      widgets::FigureSpec overlay;
      overlay.title = r.run->name + ": measured, nominal and augmented";
      overlay.xLabel = "time [s]";
      overlay.yLabel = "angle [rad]";
      overlay.series = {
          series("measured", *r.run->channel("gamma"), widgets::FigureSeries::Style::Line),
          series("nominal", r.nominal.at("gamma"), widgets::FigureSeries::Style::Dashed),
          series("augmented", r.augmented.at("gamma"), widgets::FigureSeries::Style::Dots)};
      widgets::FigurePanel force{
          "force fs1 [N]",
          {series("measured", *r.run->channel("fs1"), widgets::FigureSeries::Style::Line),
           series("nominal", r.nominal.at("fs1"), widgets::FigureSeries::Style::Dashed),
           series("augmented", r.augmented.at("fs1"), widgets::FigureSeries::Style::Dots)},
          {}};
      overlay.panels.push_back(force);
      widgets::renderFigure(overlay, (dir / ("overlay_" + name + ".png")).string(), 900, 700);
      // Residuals with the windows marked.
      widgets::FigureSpec res;
      res.title = r.run->name + ": residual (re-initialised replay), windows above the floor";
      res.xLabel = "time [s]";
      res.yLabel = "gamma residual [rad]";
      const auto rb = residual(*r.run, r.nominalReinit, "gamma");
      const auto ra = residual(*r.run, r.augmentedReinit, "gamma");
      res.series = {series("nominal", rb, widgets::FigureSeries::Style::Line),
                    series("augmented", ra, widgets::FigureSeries::Style::Line)};
      double top = 0.0;
      for (double x : rb) {
        if (std::isfinite(x)) top = std::max(top, std::abs(x));
      }
      if (i < localisation.size() && localisation[i].ok) {
        if (const auto* g = localisation[i].reinitBefore.channel("gamma")) {
          bool first = true;
          for (const auto& w : g->windows) {
            res.series.push_back({first ? "window" : "",
                                  {w.start, w.start, w.end, w.end},
                                  {0.0, top, top, 0.0},
                                  widgets::FigureSeries::Style::Dashed});
            first = false;
          }
        }
      }
      widgets::FigurePanel fres{"fs1 residual [N]",
                                {series("nominal", residual(*r.run, r.nominalReinit, "fs1"),
                                        widgets::FigureSeries::Style::Line),
                                 series("augmented", residual(*r.run, r.augmentedReinit, "fs1"),
                                        widgets::FigureSeries::Style::Line)},
                                {}};
      res.panels.push_back(fres);
      widgets::renderFigure(res, (dir / ("residual_" + name + ".png")).string(), 900, 700);
      md << "### " << r.run->name << (r.heldOut ? " (held out)" : "") << "\n\n![overlay](overlay_"
         << name << ".png)\n\n![residual](residual_" << name << ".png)\n\n";
      // Residual spectra and the region map.
      if (i < localisation.size() && localisation[i].ok) {
        const auto* b = localisation[i].before.channel("gamma");
        const auto* a = localisation[i].after.channel("gamma");
        if (b != nullptr && a != nullptr && b->residualSpectrum.frequencyHz.size() > 2) {
          widgets::FigureSpec spec;
          spec.title = r.run->name + ": gamma residual spectrum before and after";
          spec.xLabel = "frequency [Hz]";
          spec.yLabel = "PSD [dB rad^2/Hz]";
          spec.logX = true;
          auto psd = [](const std::string& label, const diagnosis::PowerSpectrum& p,
                        widgets::FigureSeries::Style style) {
            widgets::FigureSeries s{label, {}, {}, style};
            for (std::size_t k = 1; k < p.frequencyHz.size(); ++k) {
              if (p.density[k] > 0.0 && p.frequencyHz[k] > 0.0) {
                s.x.push_back(p.frequencyHz[k]);
                s.y.push_back(10.0 * std::log10(p.density[k]));
              }
            }
            return s;
          };
          spec.series = {psd("nominal", b->residualSpectrum, widgets::FigureSeries::Style::Line),
                         psd("augmented", a->residualSpectrum, widgets::FigureSeries::Style::Line)};
          if (b->floorDensity > 0.0) {
            spec.series.push_back(
                {"floor",
                 {spec.series[0].x.front(), spec.series[0].x.back()},
                 {10.0 * std::log10(b->floorDensity), 10.0 * std::log10(b->floorDensity)},
                 widgets::FigureSeries::Style::Dashed});
          }
          widgets::renderFigure(spec, (dir / ("spectrum_" + name + ".png")).string(), 900, 500);
          md << "![spectrum](spectrum_" << name << ".png)\n\n";
          widgets::FigureSpec regions;
          regions.title = r.run->name + ": gamma residual over the floor by operating region";
          regions.xLabel = "angle [rad]";
          regions.yLabel = "RMS / floor";
          auto bins = [](const std::string& label, const diagnosis::ChannelResidualReport& c,
                         const std::string& variable, widgets::FigureSeries::Style style) {
            widgets::FigureSeries s{label, {}, {}, style};
            for (const auto& bin : c.regions) {
              if (bin.variable != variable || !bin.enoughSamples) continue;
              s.x.push_back(0.5 * (bin.low + bin.high));
              s.y.push_back(bin.ratioToFloor);
            }
            return s;
          };
          auto angleBefore = bins("nominal", *b, "angle", widgets::FigureSeries::Style::Line);
          auto angleAfter = bins("augmented", *a, "angle", widgets::FigureSeries::Style::Line);
          auto velBefore = bins("nominal", *b, "velocity", widgets::FigureSeries::Style::Line);
          auto velAfter = bins("augmented", *a, "velocity", widgets::FigureSeries::Style::Line);
          if (angleBefore.x.size() >= 2 && velBefore.x.size() >= 2) {
            regions.series = {angleBefore, angleAfter};
            // The velocity map goes into its own figure (panels share the x axis).
            widgets::renderFigure(regions, (dir / ("regions_angle_" + name + ".png")).string(), 900,
                                  450);
            widgets::FigureSpec vel = regions;
            vel.xLabel = "velocity [rad/s]";
            vel.series = {velBefore, velAfter};
            widgets::renderFigure(vel, (dir / ("regions_velocity_" + name + ".png")).string(), 900,
                                  450);
            md << "![regions over angle](regions_angle_" << name
               << ".png)\n\n![regions over velocity](regions_velocity_" << name << ".png)\n\n";
          }
        }
      }
    }
  }
  md << "## Timing\n\n"
     << formatNumber(result.seconds, 3) << " s wall, " << formatNumber(result.cpuSeconds, 3)
     << " s CPU with " << context.jobs << " jobs; " << result.simulations << " simulations ("
     << formatNumber(result.simulatedSeconds, 4) << " simulated s) took "
     << formatNumber(result.simulationSeconds, 3) << " CPU s ("
     << formatNumber(100.0 * result.simulationSeconds / std::max(1e-9, result.cpuSeconds), 3)
     << " % of the CPU time).\n";
}

void writeAugmentedModel(const diagnosis::NominalParameterFile& params,
                         const diagnosis::DiagnosisResult& result,
                         const std::vector<diagnosis::RecordedRun>& on,
                         const std::vector<diagnosis::RecordedRun>& held,
                         const std::string& writtenBy, const std::string& path) {
  std::vector<std::string> header = {
      "RigBench augmented model, written by " + writtenBy + " (docs/diagnosis.md).",
      "Nominal parameter file: " + params.path,
      "Verdict: " + result.verdict.kind + " (" + result.verdict.reason + ")"};
  std::vector<std::string> effects = result.verdict.effects;
  std::map<std::string, double> parameters = result.verdict.parameters;
  if (result.verdict.kind == "none" || result.verdict.kind == "unexplained") {
    header.push_back("No effect was switched on: the verdict names none.");
    effects.clear();
    parameters.clear();
  }
  for (const auto& run : on) header.push_back("Diagnosis run: " + run.source);
  for (const auto& run : held) header.push_back("Held-out run: " + run.source);
  diagnosis::writeAugmentedParameterFile(params, effects, parameters, on.front().forceLoop.type,
                                         header, path);
}

}  // namespace rigbench::cli
