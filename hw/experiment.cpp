#include "hw/experiment.h"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/common/jsonNesting.h"
#include "core/common/validation.h"
#include "hw/experimentRun.h"

namespace rigbench::hw {

// ordered_json keeps the keys in the order written here (schema first), for readable files.
using json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// Validation

bool Experiment::isValid(std::string* error) const {
  Validator v("Experiment");
  std::string part;
  auto check = [&](bool ok, const char* field) {
    if (!ok) v.require(false, field, 0.0, part);
  };
  v.require(!name.empty(), "name", 0.0, "must not be empty");
  v.require(!backend.empty(), "backend", 0.0, "must not be empty");
  bool knownLoop = false;
  for (const char* n : kForceLoopNames) knownLoop = knownLoop || forceLoop == n;
  v.require(knownLoop, "forceLoop", 0.0,
            "'" + forceLoop + "' must be one of open_loop, proportional, lead_lag");
  check(law.isValid(&part), "law");
  const bool trajectoryOk = trajectory.isValid(&part);
  check(trajectoryOk, "trajectory");
  check(loop.isValid(&part), "loop");
  check(limits.isValid(&part), "limits");
  const bool checksOk = checks.isValid(&part);
  check(checksOk, "checks");
  if (direct.enabled) {
    const bool directOk = direct.isValid(&part);
    check(directOk, "direct");
    if (directOk) {
      const bool current = direct.mode == CommandMode::ValveCurrent;
      const double bound = current ? limits.maxValveCurrent : limits.maxForce;
      v.require(direct.limit <= bound, "direct.limit", direct.limit,
                std::string("must not exceed the supervisor's ") +
                    (current ? "limits.maxValveCurrent = " : "limits.maxForce = ") +
                    std::to_string(bound));
      v.require(
          !(loop.duration < direct.duration()), "duration", loop.duration,
          "must be at least the direct command's " + std::to_string(direct.duration()) + " s");
    }
  }
  // A run shorter than its move would end with the arm in motion.
  if (trajectoryOk && checksOk && std::isfinite(loop.duration)) {
    const double move = makeTrajectory(trajectory)->duration();
    const double needed = move + checks.settleMargin;
    if (loop.duration < needed) {
      std::ostringstream rule;
      rule << "the run is shorter than its move: the trajectory (" << toString(trajectory.kind)
           << ") lasts " << move << " s, and the run must last at least that plus the settle "
           << "margin checks.settleMargin = " << checks.settleMargin << " s, " << needed
           << " s, to end with the arm at rest";
      v.require(false, "duration", loop.duration, rule.str());
    }
  }
  if (loop.rateHz > 0.0) {
    const double period = 1.0 / loop.rateHz;
    auto samePeriod = [&](const char* field, double t) {
      v.require(std::fabs(t - period) <= 1e-9 * period, field, t,
                "must equal the loop period 1 / loop.rateHz = " + std::to_string(period) + " s");
    };
    samePeriod("law.velocity.sampleTime", law.velocity.sampleTime);
    samePeriod("law.pid.sampleTime", law.pid.sampleTime);
    samePeriod("law.hinf.sampleTime", law.hinf.sampleTime);
  }
  return v.report(error);
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {

json number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

json vector2(const Eigen::Vector2d& v) { return json::array({number(v(0)), number(v(1))}); }

json toJsonValue(const TrajectorySpec& s) {
  json j{{"kind", toString(s.kind)}};
  switch (s.kind) {
    case TrajectoryKind::Standard:
      break;
    case TrajectoryKind::ViaPoints: {
      json times = json::array(), positions = json::array();
      for (double t : s.times) times.push_back(number(t));
      for (double p : s.positions) positions.push_back(number(p));
      j["times"] = times;
      j["positions"] = positions;
      j["acceleration"] = number(s.acceleration);
      break;
    }
    case TrajectoryKind::Step:
      j["stepTime"] = number(s.stepTime);
      j["from"] = number(s.from);
      j["to"] = number(s.to);
      j["duration"] = number(s.duration);
      break;
    case TrajectoryKind::Sinusoid:
      j["offset"] = number(s.offset);
      j["amplitude"] = number(s.amplitude);
      j["frequencyHz"] = number(s.frequencyHz);
      j["phase"] = number(s.phase);
      j["duration"] = number(s.duration);
      break;
    case TrajectoryKind::Chirp:
      j["offset"] = number(s.offset);
      j["amplitude"] = number(s.amplitude);
      j["f0Hz"] = number(s.f0Hz);
      j["f1Hz"] = number(s.f1Hz);
      j["logarithmic"] = s.logarithmic;
      j["duration"] = number(s.duration);
      break;
    case TrajectoryKind::Prbs:
      j["offset"] = number(s.offset);
      j["amplitude"] = number(s.amplitude);
      j["bitPeriod"] = number(s.bitPeriod);
      j["registerLength"] = s.registerLength;
      j["seed"] = s.seed;
      j["duration"] = number(s.duration);
      break;
  }
  return j;
}

json toJsonValue(const JointControlLawConfig& c) {
  const JointGeometry& g = c.geometry;
  return json{
      {"controller",
       {{"kind", toString(c.controller)},
        {"pd",
         {{"kp", number(c.pd.gains.kp)},
          {"kd", number(c.pd.gains.kd)},
          {"inertiaEstimate", number(c.pd.inertiaEstimate)},
          {"feedforward", c.pd.feedforward}}},
        {"pid",
         {{"kp", number(c.pid.gains.kp)},
          {"kd", number(c.pid.gains.kd)},
          {"ki", number(c.pid.gains.ki)},
          {"inertiaEstimate", number(c.pid.inertiaEstimate)},
          {"sampleTime", number(c.pid.sampleTime)},
          {"feedforward", c.pid.feedforward},
          {"integralTorqueLimit", number(c.pid.integralTorqueLimit)},
          {"torqueLimit", number(c.pid.torqueLimit)}}},
        {"hinf",
         {{"omegaA", number(c.hinf.spec.omegaA)},
          {"inertiaEstimate", number(c.hinf.inertiaEstimate)},
          {"sampleTime", number(c.hinf.sampleTime)},
          {"feedforward", c.hinf.feedforward}}}}},
      {"allocation",
       {{"kind", toString(c.allocation)},
        {"preloadN", number(c.preloadN)},
        {"variableBandwidthFaN", number(c.variableBandwidthFaN)}}},
      {"contact",
       {{"regulation", c.contactRegulation},
        {"forceStepThreshold", number(c.contact.forceStepThreshold)},
        {"actuator", c.contact.actuator},
        {"torque", number(c.contactTorque)}}},
      {"forceClip",
       {{"maxPushForce", number(c.maxPushForce)}, {"maxPullForce", number(c.maxPullForce)}}},
      {"geometry",
       {{"k1", number(g.k1)},
        {"k2", number(g.k2)},
        {"r", number(g.r)},
        {"rho10", number(g.rho10)},
        {"rho20", number(g.rho20)},
        {"psi", number(g.psi)}}},
      {"velocityEstimator",
       {{"sampleTime", number(c.velocity.sampleTime)},
        {"lowPassPole", number(c.velocity.lowPassPole)},
        {"loadCellStiffness", vector2(c.velocity.loadCellStiffness)}}}};
}

json toJsonValue(const ControlLoopConfig& c) {
  return json{{"rateHz", number(c.rateHz)},
              {"asFastAsPossible", c.asFastAsPossible},
              {"realtimePriority", c.realtimePriority},
              {"priority", c.priority},
              {"lockMemory", c.lockMemory},
              {"cpu", c.cpu},
              {"overrunLogCapacity", c.overrunLogCapacity},
              {"jitterBinWidth", number(c.jitterBinWidth)},
              {"jitterBins", c.jitterBins},
              {"startTolerance", number(c.startTolerance)},
              {"moveToStart", c.moveToStart},
              {"moveToStartVelocity", number(c.moveToStartVelocity)}};
}

json toJsonValue(const SupervisorLimits& l) {
  return json{{"maxForce", number(l.maxForce)},
              {"maxValveCurrent", number(l.maxValveCurrent)},
              {"minLvdt", number(l.minLvdt)},
              {"maxLvdt", number(l.maxLvdt)},
              {"minAngle", number(l.minAngle)},
              {"maxAngle", number(l.maxAngle)},
              {"maxVelocity", number(l.maxVelocity)},
              {"lvdtFullScale", number(l.lvdtFullScale)},
              {"forceFullScale", number(l.forceFullScale)},
              {"frozenSamples", l.frozenSamples},
              {"frozenLvdtMotion", number(l.frozenLvdtMotion)},
              {"frozenForceMotion", number(l.frozenForceMotion)},
              {"frozenCurrentMotion", number(l.frozenCurrentMotion)},
              {"watchdogTimeout", number(l.watchdogTimeout)},
              {"linkStartupGrace", number(l.linkStartupGrace)},
              {"maxSaturationTime", number(l.maxSaturationTime)},
              {"oscillationCornerHz", number(l.oscillationCornerHz)},
              {"oscillationAmplitude", number(l.oscillationAmplitude)},
              {"oscillationSwings", l.oscillationSwings},
              {"oscillationTime", number(l.oscillationTime)},
              {"maxTrackingError", number(l.maxTrackingError)},
              {"trackingErrorTime", number(l.trackingErrorTime)}};
}

json toJsonValue(const DirectCommand& d) {
  json levels = json::array();
  for (double x : d.levels) levels.push_back(number(x));
  return json{{"mode", toString(d.mode)},
              {"hold", {number(d.hold[0]), number(d.hold[1])}},
              {"actuator", d.actuator},
              {"levels", levels},
              {"levelHoldS", number(d.levelHoldS)},
              {"prbsAmplitude", number(d.prbsAmplitude)},
              {"prbsStartS", number(d.prbsStartS)},
              {"prbsDuration", number(d.prbsDuration)},
              {"prbsBitPeriod", number(d.prbsBitPeriod)},
              {"prbsRegister", d.prbsRegister},
              {"prbsSeed", d.prbsSeed},
              {"limit", number(d.limit)}};
}

json toJsonValue(const RunChecks& c) {
  return json{{"plantInertia", number(c.plantInertia)},
              {"maxCrossoverFraction", number(c.maxCrossoverFraction)},
              {"settleMargin", number(c.settleMargin)}};
}

json toJsonValue(const Trip& t) {
  return json{{"what", t.name()},        {"signal", t.signal}, {"actuator", t.actuator},
              {"time", number(t.time)},  {"tick", t.tick},     {"value", number(t.value)},
              {"limit", number(t.limit)}};
}

}  // namespace

std::string toJson(const Experiment& e) {
  json j{{"schema", kExperimentSchema},
         {"name", e.name},
         {"backend", e.backend},
         {"forceLoop", e.forceLoop},
         {"duration", number(e.loop.duration)},
         {"law", toJsonValue(e.law)},
         {"trajectory", toJsonValue(e.trajectory)},
         {"loop", toJsonValue(e.loop)},
         {"limits", toJsonValue(e.limits)},
         {"checks", toJsonValue(e.checks)},
         {"overrideDesignCheck", e.overrideDesignCheck}};
  // Only a direct-command run carries the key, so every other experiment's JSON is unchanged.
  if (e.direct.enabled) j["direct"] = toJsonValue(e.direct);
  return j.dump(2);
}

std::string toJson(const ExperimentResult& r) {
  json drops = json::array();
  for (const ConsumerDrops& d : r.drops)
    drops.push_back({{"consumer", d.name}, {"drops", d.drops}});
  json overruns = json::array();
  for (const OverrunRecord& o : r.overrunLog) {
    overruns.push_back({{"time", number(o.time)},
                        {"tick", o.tick},
                        {"missedPeriods", o.missedPeriods},
                        {"lateness", number(o.lateness)}});
  }
  const JitterStats& s = r.jitter;
  json j{{"outcome", toString(r.outcome)},
         {"trip", r.trip.tripped() ? toJsonValue(r.trip) : json(nullptr)},
         {"ticks", r.ticks},
         {"skippedPeriods", r.skippedPeriods},
         {"overruns", r.overruns},
         {"pausedTicks", r.pausedTicks},
         {"pausedPeriods", r.pausedPeriods},
         {"staleFrames", r.staleFrames},
         {"runTime", number(r.runTime)},
         {"rateHz", number(r.rateHz)},
         {"asFastAsPossible", r.asFastAsPossible},
         {"realtimeScheduling", r.realtimeScheduling},
         {"memoryLocked", r.memoryLocked},
         {"pinned", r.pinned},
         {"warning", r.warning},
         {"jitter",
          {{"samples", s.samples},
           {"p50", number(s.p50)},
           {"p99", number(s.p99)},
           {"p999", number(s.p999)},
           {"max", number(s.max)},
           {"mean", number(s.mean)},
           {"beyondRange", s.beyondRange},
           {"binWidth", number(s.binWidth)}}},
         {"overrunLog", overruns},
         {"drops", drops}};
  return j.dump(2);
}

// ---------------------------------------------------------------------------------------------
// Reading

namespace {

const char* typeName(const json& j) { return j.type_name(); }

/// One JSON object being read: remembers its path for messages and which keys were used, so
/// unknown keys can be reported.
class Reader {
 public:
  Reader(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_, std::string("expected an object, got ") + typeName(j_));
  }

  [[noreturn]] static void fail(const std::string& path, const std::string& what) {
    throw std::invalid_argument(path + ": " + what);
  }

  const json* find(const char* key) {
    used_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  std::string at(const char* key) const { return path_ + "." + key; }

  static double toNumber(const json& v, const std::string& path) {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      // No field of an experiment has a meaning for NaN; a NaN would pass comparisons unseen.
      if (s == "nan") fail(path, "\"nan\" is not a number an experiment accepts");
      fail(path, "expected a number (or \"inf\", \"-inf\"), got \"" + s + "\"");
    }
    fail(path, std::string("expected a number, got ") + typeName(v));
  }

  void number(const char* key, double* out) {
    if (const json* v = find(key)) *out = toNumber(*v, at(key));
  }
  void boolean(const char* key, bool* out) {
    if (const json* v = find(key)) {
      if (!v->is_boolean())
        fail(at(key), std::string("expected true or false, got ") + typeName(*v));
      *out = v->get<bool>();
    }
  }
  void text(const char* key, std::string* out) {
    if (const json* v = find(key)) {
      if (!v->is_string()) fail(at(key), std::string("expected a string, got ") + typeName(*v));
      *out = v->get<std::string>();
    }
  }
  template <typename Int>
  void integer(const char* key, Int* out) {
    if (const json* v = find(key)) {
      if (!v->is_number_integer()) {
        fail(at(key), std::string("expected an integer, got ") + typeName(*v));
      }
      if (v->is_number_unsigned() &&
          v->get<unsigned long long>() >
              static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
        fail(at(key), "integer " + v->dump() + " out of range");
      }
      const auto x = v->get<long long>();
      if (x < static_cast<long long>(std::numeric_limits<Int>::min()) ||
          (x > 0 && static_cast<unsigned long long>(x) >
                        static_cast<unsigned long long>(std::numeric_limits<Int>::max()))) {
        fail(at(key), "integer " + std::to_string(x) + " out of range");
      }
      *out = static_cast<Int>(x);
    }
  }
  void numbers(const char* key, std::vector<double>* out) {
    if (const json* v = find(key)) {
      if (!v->is_array()) fail(at(key), std::string("expected an array, got ") + typeName(*v));
      out->clear();
      for (std::size_t i = 0; i < v->size(); ++i) {
        out->push_back(toNumber((*v)[i], at(key) + "[" + std::to_string(i) + "]"));
      }
    }
  }
  void vector2(const char* key, Eigen::Vector2d* out) {
    std::vector<double> values;
    if (find(key) == nullptr) return;
    numbers(key, &values);
    if (values.size() != 2) {
      fail(at(key), "expected 2 numbers, got " + std::to_string(values.size()));
    }
    *out = Eigen::Vector2d(values[0], values[1]);
  }
  /// Reads a nested object with `read(Reader&)` when the key is present.
  template <typename F>
  void object(const char* key, F read) {
    if (const json* v = find(key)) {
      Reader nested(*v, at(key));
      read(nested);
      nested.finish();
    }
  }
  /// Every key must have been asked for.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (used_.count(it.key()) == 0) fail(path_, "unknown key '" + it.key() + "'");
    }
  }

 private:
  const json& j_;
  std::string path_;
  std::set<std::string> used_;
};

template <typename Enum, std::size_t N>
void enumeration(Reader& r, const char* key, const Enum (&values)[N], Enum* out) {
  std::string name;
  if (r.find(key) == nullptr) return;
  r.text(key, &name);
  std::string known;
  for (Enum e : values) {
    if (name == toString(e)) {
      *out = e;
      return;
    }
    known += std::string(known.empty() ? "" : ", ") + toString(e);
  }
  Reader::fail(r.at(key), "unknown name '" + name + "' (one of " + known + ")");
}

void readLaw(Reader& r, JointControlLawConfig* c) {
  r.object("controller", [c](Reader& k) {
    const ControllerKind kinds[] = {ControllerKind::Pd, ControllerKind::RobustPid,
                                    ControllerKind::HInfLead};
    enumeration(k, "kind", kinds, &c->controller);
    k.object("pd", [c](Reader& p) {
      p.number("kp", &c->pd.gains.kp);
      p.number("kd", &c->pd.gains.kd);
      p.number("inertiaEstimate", &c->pd.inertiaEstimate);
      p.boolean("feedforward", &c->pd.feedforward);
    });
    k.object("pid", [c](Reader& p) {
      p.number("kp", &c->pid.gains.kp);
      p.number("kd", &c->pid.gains.kd);
      p.number("ki", &c->pid.gains.ki);
      p.number("inertiaEstimate", &c->pid.inertiaEstimate);
      p.number("sampleTime", &c->pid.sampleTime);
      p.boolean("feedforward", &c->pid.feedforward);
      p.number("integralTorqueLimit", &c->pid.integralTorqueLimit);
      p.number("torqueLimit", &c->pid.torqueLimit);
    });
    k.object("hinf", [c](Reader& p) {
      p.number("omegaA", &c->hinf.spec.omegaA);
      p.number("inertiaEstimate", &c->hinf.inertiaEstimate);
      p.number("sampleTime", &c->hinf.sampleTime);
      p.boolean("feedforward", &c->hinf.feedforward);
    });
  });
  r.object("allocation", [c](Reader& a) {
    const AllocationKind kinds[] = {AllocationKind::MinimumTwoNorm,
                                    AllocationKind::MinimumInfinityNorm};
    enumeration(a, "kind", kinds, &c->allocation);
    a.number("preloadN", &c->preloadN);
    a.number("variableBandwidthFaN", &c->variableBandwidthFaN);
  });
  r.object("contact", [c](Reader& k) {
    k.boolean("regulation", &c->contactRegulation);
    k.number("forceStepThreshold", &c->contact.forceStepThreshold);
    k.integer("actuator", &c->contact.actuator);
    k.number("torque", &c->contactTorque);
  });
  r.object("forceClip", [c](Reader& f) {
    f.number("maxPushForce", &c->maxPushForce);
    f.number("maxPullForce", &c->maxPullForce);
  });
  r.object("geometry", [c](Reader& g) {
    g.number("k1", &c->geometry.k1);
    g.number("k2", &c->geometry.k2);
    g.number("r", &c->geometry.r);
    g.number("rho10", &c->geometry.rho10);
    g.number("rho20", &c->geometry.rho20);
    g.number("psi", &c->geometry.psi);
  });
  r.object("velocityEstimator", [c](Reader& v) {
    v.number("sampleTime", &c->velocity.sampleTime);
    v.number("lowPassPole", &c->velocity.lowPassPole);
    v.vector2("loadCellStiffness", &c->velocity.loadCellStiffness);
  });
}

void readTrajectory(Reader& r, TrajectorySpec* s) {
  enumeration(r, "kind",
              {TrajectoryKind::Standard, TrajectoryKind::ViaPoints, TrajectoryKind::Step,
               TrajectoryKind::Sinusoid, TrajectoryKind::Chirp, TrajectoryKind::Prbs},
              &s->kind);
  // Only the kind's own fields are accepted, so a misspelt or misplaced parameter is an error.
  switch (s->kind) {
    case TrajectoryKind::Standard:
      break;
    case TrajectoryKind::ViaPoints:
      r.numbers("times", &s->times);
      r.numbers("positions", &s->positions);
      r.number("acceleration", &s->acceleration);
      break;
    case TrajectoryKind::Step:
      r.number("stepTime", &s->stepTime);
      r.number("from", &s->from);
      r.number("to", &s->to);
      r.number("duration", &s->duration);
      break;
    case TrajectoryKind::Sinusoid:
      r.number("offset", &s->offset);
      r.number("amplitude", &s->amplitude);
      r.number("frequencyHz", &s->frequencyHz);
      r.number("phase", &s->phase);
      r.number("duration", &s->duration);
      break;
    case TrajectoryKind::Chirp:
      r.number("offset", &s->offset);
      r.number("amplitude", &s->amplitude);
      r.number("f0Hz", &s->f0Hz);
      r.number("f1Hz", &s->f1Hz);
      r.boolean("logarithmic", &s->logarithmic);
      r.number("duration", &s->duration);
      break;
    case TrajectoryKind::Prbs:
      r.number("offset", &s->offset);
      r.number("amplitude", &s->amplitude);
      r.number("bitPeriod", &s->bitPeriod);
      r.integer("registerLength", &s->registerLength);
      r.integer("seed", &s->seed);
      r.number("duration", &s->duration);
      break;
  }
}

void readLoop(Reader& r, ControlLoopConfig* c) {
  r.number("rateHz", &c->rateHz);
  r.boolean("asFastAsPossible", &c->asFastAsPossible);
  r.boolean("realtimePriority", &c->realtimePriority);
  r.integer("priority", &c->priority);
  r.boolean("lockMemory", &c->lockMemory);
  r.integer("cpu", &c->cpu);
  r.integer("overrunLogCapacity", &c->overrunLogCapacity);
  r.number("jitterBinWidth", &c->jitterBinWidth);
  r.integer("jitterBins", &c->jitterBins);
  r.number("startTolerance", &c->startTolerance);
  r.boolean("moveToStart", &c->moveToStart);
  r.number("moveToStartVelocity", &c->moveToStartVelocity);
}

void readLimits(Reader& r, SupervisorLimits* l) {
  r.number("maxForce", &l->maxForce);
  r.number("maxValveCurrent", &l->maxValveCurrent);
  r.number("minLvdt", &l->minLvdt);
  r.number("maxLvdt", &l->maxLvdt);
  r.number("minAngle", &l->minAngle);
  r.number("maxAngle", &l->maxAngle);
  r.number("maxVelocity", &l->maxVelocity);
  r.number("lvdtFullScale", &l->lvdtFullScale);
  r.number("forceFullScale", &l->forceFullScale);
  r.integer("frozenSamples", &l->frozenSamples);
  r.number("frozenLvdtMotion", &l->frozenLvdtMotion);
  r.number("frozenForceMotion", &l->frozenForceMotion);
  r.number("frozenCurrentMotion", &l->frozenCurrentMotion);
  r.number("watchdogTimeout", &l->watchdogTimeout);
  r.number("linkStartupGrace", &l->linkStartupGrace);
  r.number("maxSaturationTime", &l->maxSaturationTime);
  r.number("oscillationCornerHz", &l->oscillationCornerHz);
  r.number("oscillationAmplitude", &l->oscillationAmplitude);
  r.integer("oscillationSwings", &l->oscillationSwings);
  r.number("oscillationTime", &l->oscillationTime);
  r.number("maxTrackingError", &l->maxTrackingError);
  r.number("trackingErrorTime", &l->trackingErrorTime);
}

void readDirect(Reader& r, DirectCommand* d) {
  d->enabled = true;
  enumeration(r, "mode", {CommandMode::Force, CommandMode::ValveCurrent}, &d->mode);
  Eigen::Vector2d hold(d->hold[0], d->hold[1]);
  r.vector2("hold", &hold);
  d->hold = {hold(0), hold(1)};
  r.integer("actuator", &d->actuator);
  r.numbers("levels", &d->levels);
  r.number("levelHoldS", &d->levelHoldS);
  r.number("prbsAmplitude", &d->prbsAmplitude);
  r.number("prbsStartS", &d->prbsStartS);
  r.number("prbsDuration", &d->prbsDuration);
  r.number("prbsBitPeriod", &d->prbsBitPeriod);
  r.integer("prbsRegister", &d->prbsRegister);
  r.integer("prbsSeed", &d->prbsSeed);
  r.number("limit", &d->limit);
}

void readChecks(Reader& r, RunChecks* c) {
  r.number("plantInertia", &c->plantInertia);
  r.number("maxCrossoverFraction", &c->maxCrossoverFraction);
  r.number("settleMargin", &c->settleMargin);
}

}  // namespace

Experiment experimentFromJson(const std::string& text, const Experiment& base) {
  if (text.size() > kMaxExperimentJsonBytes) {
    throw std::invalid_argument(
        "experiment: " + std::to_string(text.size()) + " bytes, larger than the " +
        std::to_string(kMaxExperimentJsonBytes) + " bytes an experiment file may have");
  }
  if (const std::size_t at = firstDeeperThan(text, kMaxExperimentJsonDepth);
      at != std::string::npos) {
    throw std::invalid_argument("experiment: JSON nested deeper than " +
                                std::to_string(kMaxExperimentJsonDepth) + " levels at byte " +
                                std::to_string(at + 1));
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (1e3080)
    throw std::invalid_argument(std::string("experiment: malformed JSON: ") + e.what());
  }
  Experiment e = base;
  Reader r(j, "experiment");
  std::string schema;
  r.text("schema", &schema);
  if (schema != kExperimentSchema) {
    Reader::fail("experiment.schema",
                 "'" + schema + "' is not supported (expected '" + kExperimentSchema + "')");
  }
  r.text("name", &e.name);
  r.text("backend", &e.backend);
  r.text("forceLoop", &e.forceLoop);
  r.number("duration", &e.loop.duration);
  r.object("law", [&e](Reader& law) { readLaw(law, &e.law); });
  r.object("trajectory", [&e](Reader& t) { readTrajectory(t, &e.trajectory); });
  r.object("loop", [&e](Reader& l) { readLoop(l, &e.loop); });
  r.object("limits", [&e](Reader& l) { readLimits(l, &e.limits); });
  r.object("checks", [&e](Reader& c) { readChecks(c, &e.checks); });
  r.object("direct", [&e](Reader& d) { readDirect(d, &e.direct); });
  r.boolean("overrideDesignCheck", &e.overrideDesignCheck);
  r.finish();
  return e;
}

// ---------------------------------------------------------------------------------------------
// Running

PreRunVerdict preRunCheck(const Experiment& e) {
  PreRunVerdict v;
  v.design = checkDesign(e.law, e.loop.rateHz, e.checks);
  if (v.design.passed()) {
    v.reason = v.design.reason;
  } else if (e.overrideDesignCheck) {
    v.overridden = true;
    v.reason = "design check overridden by the operator: " + v.design.reason;
  } else {
    v.refused = true;
    std::string why = v.design.reason;
    if (!why.empty() && why.back() == '.') why.pop_back();
    v.reason = "the design check failed: " + why +
               "; to run it anyway: --override-design-check (recorded with the run)";
  }
  return v;
}

ExperimentResult runExperiment(const Experiment& experiment, RigInterface& rig,
                               Telemetry& telemetry) {
  ExperimentRun run(experiment, rig, telemetry);
  if (!run.arm()) {
    ExperimentResult refused;
    refused.outcome = RunOutcome::Refused;
    refused.rateHz = experiment.loop.rateHz;
    refused.asFastAsPossible = experiment.loop.asFastAsPossible;
    refused.warning = run.refusal();
    return refused;
  }
  run.start();
  return run.wait();
}

}  // namespace rigbench::hw
