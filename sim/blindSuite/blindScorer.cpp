#include "sim/blindSuite/blindScorer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rigbench::diagnosis {

namespace {
using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::optional<double> median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::optional<double> numberAt(const json& j, const char* key) {
  if (!j.is_object()) return std::nullopt;
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The verdict of a diagnosis.json, checked. @return empty on success, else the problem.
std::string readVerdict(const json& d, BlindScenarioScore* s) {
  if (!d.is_object()) return "diagnosis.json is not a JSON object";
  const auto schema = d.find("schema");
  if (schema == d.end() || *schema != kDiagnosisSchema) {
    return "diagnosis.json: schema is not " + std::string(kDiagnosisSchema);
  }
  const auto v = d.find("verdict");
  if (v == d.end() || !v->is_object()) return "diagnosis.json: verdict is missing";
  const auto kind = v->find("kind");
  if (kind == v->end() || !kind->is_string()) return "diagnosis.json: verdict.kind is missing";
  s->verdictKind = kind->get<std::string>();
  static const char* kinds[] = {"none", "nominal", "effect", "pair", "unexplained"};
  if (std::find(std::begin(kinds), std::end(kinds), s->verdictKind) == std::end(kinds)) {
    return "diagnosis.json: verdict.kind '" + s->verdictKind +
           "' is not none, nominal, effect, pair or unexplained";
  }
  if (const auto e = v->find("effects"); e != v->end()) {
    if (!e->is_array()) return "diagnosis.json: verdict.effects is not an array";
    for (const json& x : *e) {
      if (!x.is_string()) return "diagnosis.json: verdict.effects holds a non-string";
      s->verdictEffects.push_back(x.get<std::string>());
    }
  }
  if ((s->verdictKind == "effect" || s->verdictKind == "pair") && s->verdictEffects.empty()) {
    return "diagnosis.json: verdict.kind is '" + s->verdictKind + "' but verdict.effects is empty";
  }
  s->confidence = numberAt(*v, "confidence");
  if (const auto h = d.find("heldOut"); h != d.end()) {
    s->nrmseBefore = numberAt(*h, "nrmseBefore");
    s->nrmseAfter = numberAt(*h, "nrmseAfter");
    s->shrink = numberAt(*h, "shrink");
    s->shrinkAllChannels = numberAt(*h, "shrinkAllChannels");
    if (!s->shrinkAllChannels && s->nrmseBefore && s->nrmseAfter && *s->nrmseBefore > 0.0) {
      s->shrinkAllChannels = 1.0 - *s->nrmseAfter / *s->nrmseBefore;
    }
    if (!s->shrink) s->shrink = s->shrinkAllChannels;
  }
  return "";
}

void scoreParameters(const json& truth, const json& verdict, BlindScenarioScore* s) {
  const json& truthParameters = truth.at("parameters");
  const json fitted = verdict.is_object() && verdict.contains("parameters")
                          ? verdict.at("parameters")
                          : json::object();
  std::vector<double> errors;
  for (const json& k : truth.at("scoredParameters")) {
    const std::string key = k.get<std::string>();
    const json& t = truthParameters.at(key);
    const double ideal = endsWith(key, "Gain") ? 1.0 : 0.0;
    const auto f = fitted.find(key);
    auto one = [&](const std::string& name, double trueValue, const json* fit) {
      if (fit == nullptr || !fit->is_number()) {
        s->missingParameters.push_back(name);
        return;
      }
      const double scale = std::abs(trueValue - ideal);
      const double e = std::abs(fit->get<double>() - trueValue) / (scale > 0.0 ? scale : 1.0);
      s->parameterErrors.emplace_back(name, e);
      errors.push_back(e);
    };
    if (t.is_array()) {
      for (std::size_t i = 0; i < t.size(); ++i) {
        const std::string name = key + "[" + std::to_string(i) + "]";
        const json* fit = f != fitted.end() && f->is_array() && i < f->size() ? &(*f)[i] : nullptr;
        if (t[i].get<double>() != ideal) one(name, t[i].get<double>(), fit);
      }
    } else {
      one(key, t.get<double>(), f != fitted.end() ? &*f : nullptr);
    }
  }
  s->parameterError = median(errors);
}

}  // namespace

BlindScenarioScore scoreBlindScenario(const json& truthFile, const json* diagnosis,
                                      std::optional<double> seconds, const std::string& problem) {
  BlindScenarioScore s;
  s.seconds = seconds;
  s.problem = problem;
  json truth;
  try {
    s.id = truthFile.at("scenario").get<std::string>();
    truth = truthFile.at("truth");
    s.truthKind = truth.at("kind").get<std::string>();
    const json& effects = truth.at("effects");
    if (!effects.empty()) s.truthEffect = effects.at(0).get<std::string>();
    if (truth.at("magnitude").is_string()) s.magnitude = truth.at("magnitude").get<std::string>();
    if (truth.at("mechanism").is_string()) s.mechanism = truth.at("mechanism").get<std::string>();
    truth.at("parameters");
    truth.at("scoredParameters");
  } catch (const json::exception& e) {
    throw std::invalid_argument("truth.json " + s.id + ": " + e.what());
  }
  if (s.truthKind != "none" && s.truthKind != "effect" && s.truthKind != "out_of_catalogue") {
    throw std::invalid_argument("truth.json " + s.id + ": truth.kind '" + s.truthKind +
                                "' is not none, effect or out_of_catalogue");
  }
  if (truthFile.contains("detectability")) {
    s.detectability = numberAt(truthFile.at("detectability"), "medianEffect");
  }
  if (diagnosis == nullptr) {
    if (s.problem.empty()) s.problem = "no diagnosis";
    return s;
  }
  const std::string bad = readVerdict(*diagnosis, &s);
  if (!bad.empty()) {
    s.problem = bad;
    s.verdictKind.clear();
    s.verdictEffects.clear();
    return s;
  }
  s.diagnosed = true;
  s.namedAnEffect = s.verdictKind == "effect" || s.verdictKind == "pair";
  if (s.truthKind == "none") {
    s.correct = s.verdictKind == "none" || s.verdictKind == "nominal";
  } else if (s.truthKind == "out_of_catalogue") {
    s.correct = s.verdictKind == "unexplained";
  } else {
    s.correct = s.namedAnEffect && s.verdictEffects.front() == s.truthEffect;
    if (s.correct) {
      const json& verdict = diagnosis->at("verdict");
      scoreParameters(truth, verdict, &s);
      if (s.truthEffect == "lvdt_noise") {
        const auto t = numberAt(truth.at("parameters"), "lvdt_noise.noise");
        const auto f = verdict.contains("parameters")
                           ? numberAt(verdict.at("parameters"), "lvdt_noise.noise")
                           : std::nullopt;
        s.noiseLevelMatches = t && f && std::abs(*f / *t - 1.0) <= 0.3;
      }
    }
  }
  return s;
}

BlindScenarioScore scoreBlindScenarioFiles(const std::string& truthFile,
                                           const std::string& diagnosisFile,
                                           std::optional<double> seconds) {
  json truth;
  {
    std::ifstream in(truthFile);
    if (!in) throw std::runtime_error(truthFile + ": cannot open the truth");
    try {
      truth = json::parse(in);
    } catch (const json::exception& e) {
      throw std::runtime_error(truthFile + ": not valid JSON: " + e.what());
    }
  }
  std::ifstream in(diagnosisFile);
  if (!in) return scoreBlindScenario(truth, nullptr, seconds, diagnosisFile + ": missing");
  json diagnosis;
  try {
    diagnosis = json::parse(in);
  } catch (const json::exception& e) {
    return scoreBlindScenario(truth, nullptr, seconds,
                              diagnosisFile + ": not valid JSON: " + e.what());
  }
  return scoreBlindScenario(truth, &diagnosis, seconds);
}

double BlindRate::value() const {
  return total == 0 ? kNaN : static_cast<double>(hits) / static_cast<double>(total);
}

const char* toString(TargetStatus status) {
  switch (status) {
    case TargetStatus::Met:
      return "met";
    case TargetStatus::NotMet:
      return "NOT met";
    case TargetStatus::NotApplicable:
      break;
  }
  return "n/a";
}

namespace {
TargetStatus statusOf(bool applicable, bool met) {
  if (!applicable) return TargetStatus::NotApplicable;
  return met ? TargetStatus::Met : TargetStatus::NotMet;
}
}  // namespace

TargetStatus BlindSuiteScore::top1Status() const {
  return statusOf(top1MediumLarge.total > 0, top1MediumLarge.value() >= targets.top1);
}
TargetStatus BlindSuiteScore::falseAttributionStatus() const {
  return statusOf(falseAttribution.total > 0, falseAttribution.value() <= targets.falseAttribution);
}
TargetStatus BlindSuiteScore::unexplainedStatus() const {
  return statusOf(unexplained.total > 0, unexplained.value() >= targets.unexplained);
}
TargetStatus BlindSuiteScore::shrinkStatus() const {
  return statusOf(medianShrink.has_value(), medianShrink.value_or(0.0) >= targets.shrink);
}
bool BlindSuiteScore::allMet() const {
  const TargetStatus all[] = {top1Status(), falseAttributionStatus(), unexplainedStatus(),
                              shrinkStatus()};
  bool any = false;
  for (TargetStatus s : all) {
    if (s == TargetStatus::NotMet) return false;
    any = any || s == TargetStatus::Met;
  }
  return any;
}

BlindSuiteScore aggregateBlindScores(std::vector<BlindScenarioScore> scenarios,
                                     const BlindTargets& targets) {
  BlindSuiteScore r;
  r.targets = targets;
  std::vector<double> shrink;
  std::vector<double> shrinkAll;
  std::vector<double> shrinkAllChannels;
  std::vector<double> parameter;
  std::vector<double> seconds;
  for (const BlindScenarioScore& s : scenarios) {
    if (s.diagnosed) ++r.diagnosed;
    if (s.seconds) seconds.push_back(*s.seconds);
    if (s.truthKind == "none") {
      ++r.falseAttribution.total;
      ++r.noEffectCorrect.total;
      if (s.namedAnEffect) ++r.falseAttribution.hits;
      if (s.correct) ++r.noEffectCorrect.hits;
    } else if (s.truthKind == "out_of_catalogue") {
      ++r.unexplained.total;
      if (s.correct) ++r.unexplained.hits;
    } else {
      BlindRate& rate = s.magnitude == "small" ? r.top1Small : r.top1MediumLarge;
      ++rate.total;
      if (s.correct) ++rate.hits;
      if (s.truthEffect == "lvdt_noise") {
        ++r.noiseLevel.total;
        if (s.noiseLevelMatches.value_or(false)) ++r.noiseLevel.hits;
      } else if (s.shrink) {
        shrinkAll.push_back(*s.shrink);
        if (s.magnitude != "small") shrink.push_back(*s.shrink);
      }
      if (s.truthEffect != "lvdt_noise" && s.shrinkAllChannels && s.magnitude != "small") {
        shrinkAllChannels.push_back(*s.shrinkAllChannels);
      }
      if (s.parameterError) parameter.push_back(*s.parameterError);
    }
  }
  r.medianShrink = median(shrink);
  r.shrinkCount = static_cast<int>(shrink.size());
  r.medianShrinkAllEffects = median(shrinkAll);
  r.medianShrinkAllChannels = median(shrinkAllChannels);
  r.medianParameterError = median(parameter);
  r.parameterErrorCount = static_cast<int>(parameter.size());
  if (!seconds.empty()) {
    r.medianSeconds = median(seconds);
    double sum = 0.0;
    for (double x : seconds) sum += x;
    r.meanSeconds = sum / static_cast<double>(seconds.size());
    r.maxSeconds = *std::max_element(seconds.begin(), seconds.end());
  }
  r.scenarios = std::move(scenarios);
  return r;
}

namespace {
std::string percent(const BlindRate& rate) {
  char buffer[64];
  if (rate.total == 0) return "n/a (no scenario)";
  std::snprintf(buffer, sizeof buffer, "%5.1f %% (%d/%d)", 100.0 * rate.value(), rate.hits,
                rate.total);
  return buffer;
}
std::string optionalPercent(const std::optional<double>& x) {
  if (!x) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%5.1f %%", 100.0 * *x);
  return buffer;
}
std::string optionalNumber(const std::optional<double>& x, int digits, const char* unit = "") {
  if (!x) return "-";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f%s", digits, *x, unit);
  return buffer;
}
}  // namespace

std::string formatBlindSuiteScore(const BlindSuiteScore& r) {
  std::ostringstream o;
  o << "scenario  truth                         magnitude  mechanism    verdict                  "
       "ok  shrink  sh.all  par.err  detect  time\n";
  for (const BlindScenarioScore& s : r.scenarios) {
    std::string truth = s.truthKind == "none" ? "none" : s.truthEffect;
    if (s.truthKind == "out_of_catalogue") truth += " (outside)";
    std::string verdict = s.diagnosed ? s.verdictKind : "-";
    for (std::size_t i = 0; i < s.verdictEffects.size(); ++i) {
      verdict += (i == 0 ? " " : "+") + s.verdictEffects[i];
    }
    char line[320];
    std::snprintf(
        line, sizeof line, "%-9s %-29s %-10s %-12s %-24s %-3s %7s %7s %8s %7s %6s\n", s.id.c_str(),
        truth.c_str(), s.magnitude.empty() ? "-" : s.magnitude.c_str(),
        s.mechanism.empty() ? "-" : s.mechanism.c_str(), verdict.c_str(), s.correct ? "yes" : "no",
        optionalNumber(s.shrink, 2).c_str(), optionalNumber(s.shrinkAllChannels, 2).c_str(),
        optionalNumber(s.parameterError, 2).c_str(), optionalNumber(s.detectability, 1).c_str(),
        optionalNumber(s.seconds, 1, "s").c_str());
    o << line;
    if (!s.problem.empty()) o << "          problem: " << s.problem << "\n";
  }
  o << "\n";
  o << "diagnosed: " << r.diagnosed << " of " << r.scenarios.size() << " scenarios\n";
  o << "top-1 attribution, medium/large effects: " << percent(r.top1MediumLarge)
    << "  target >= " << 100.0 * r.targets.top1 << " %: " << toString(r.top1Status()) << "\n";
  o << "top-1 attribution, small effects:        " << percent(r.top1Small) << "  (no target)\n";
  o << "false attribution, no-effect scenarios:  " << percent(r.falseAttribution)
    << "  target <= " << 100.0 * r.targets.falseAttribution
    << " %: " << toString(r.falseAttributionStatus()) << "\n";
  o << "none/nominal on no-effect scenarios:     " << percent(r.noEffectCorrect) << "\n";
  o << "unexplained, out-of-catalogue effects:   " << percent(r.unexplained)
    << "  target >= " << 100.0 * r.targets.unexplained << " %: " << toString(r.unexplainedStatus())
    << "\n";
  o << "median held-out NRMSE shrink, localised channels (medium/large, " << r.shrinkCount
    << " scenarios): " << optionalPercent(r.medianShrink)
    << "  target >= " << 100.0 * r.targets.shrink << " %: " << toString(r.shrinkStatus()) << "\n";
  o << "median held-out NRMSE shrink, localised channels, every magnitude: "
    << optionalPercent(r.medianShrinkAllEffects) << "\n";
  o << "median held-out NRMSE shrink, every channel (medium/large): "
    << optionalPercent(r.medianShrinkAllChannels) << "  (no target: channels the effect "
    << "never touched dilute it)\n";
  o << "lvdt_noise named with its level within 30 %: " << percent(r.noiseLevel) << "\n";
  o << "median relative parameter error (" << r.parameterErrorCount
    << " correct attributions): " << optionalPercent(r.medianParameterError) << "\n";
  o << "time per scenario: median " << optionalNumber(r.medianSeconds, 1, " s") << ", mean "
    << optionalNumber(r.meanSeconds, 1, " s") << ", max " << optionalNumber(r.maxSeconds, 1, " s")
    << "\n";
  return o.str();
}

json toJson(const BlindSuiteScore& r) {
  auto rate = [](const BlindRate& x) {
    return json{{"hits", x.hits},
                {"total", x.total},
                {"value", x.total == 0 ? json(nullptr) : json(x.value())}};
  };
  auto opt = [](const std::optional<double>& x) { return x ? json(*x) : json(nullptr); };
  // null: not applicable (no scenario in the subset), neither met nor missed.
  auto met = [](TargetStatus status) {
    return status == TargetStatus::NotApplicable ? json(nullptr)
                                                 : json(status == TargetStatus::Met);
  };
  json scenarios = json::array();
  for (const BlindScenarioScore& s : r.scenarios) {
    json errors = json::object();
    for (const auto& [k, v] : s.parameterErrors) errors[k] = v;
    scenarios.push_back(
        {{"id", s.id},
         {"truthKind", s.truthKind},
         {"truthEffect", s.truthEffect},
         {"magnitude", s.magnitude},
         {"mechanism", s.mechanism},
         {"diagnosed", s.diagnosed},
         {"problem", s.problem},
         {"verdictKind", s.verdictKind},
         {"verdictEffects", s.verdictEffects},
         {"confidence", opt(s.confidence)},
         {"correct", s.correct},
         {"shrink", opt(s.shrink)},
         {"shrinkAllChannels", opt(s.shrinkAllChannels)},
         {"parameterErrors", errors},
         {"missingParameters", s.missingParameters},
         {"parameterError", opt(s.parameterError)},
         {"noiseLevelMatches", s.noiseLevelMatches ? json(*s.noiseLevelMatches) : json(nullptr)},
         {"seconds", opt(s.seconds)},
         {"detectability", opt(s.detectability)}});
  }
  return {{"diagnosed", r.diagnosed},
          {"top1MediumLarge", rate(r.top1MediumLarge)},
          {"top1Small", rate(r.top1Small)},
          {"falseAttribution", rate(r.falseAttribution)},
          {"noEffectCorrect", rate(r.noEffectCorrect)},
          {"unexplained", rate(r.unexplained)},
          {"noiseLevel", rate(r.noiseLevel)},
          {"medianShrink", opt(r.medianShrink)},
          {"medianShrinkAllEffects", opt(r.medianShrinkAllEffects)},
          {"medianShrinkAllChannels", opt(r.medianShrinkAllChannels)},
          {"medianParameterError", opt(r.medianParameterError)},
          {"medianSeconds", opt(r.medianSeconds)},
          {"meanSeconds", opt(r.meanSeconds)},
          {"maxSeconds", opt(r.maxSeconds)},
          {"targetsMet",
           {{"top1", met(r.top1Status())},
            {"falseAttribution", met(r.falseAttributionStatus())},
            {"unexplained", met(r.unexplainedStatus())},
            {"shrink", met(r.shrinkStatus())}}},
          {"scenarios", scenarios}};
}

}  // namespace rigbench::diagnosis
