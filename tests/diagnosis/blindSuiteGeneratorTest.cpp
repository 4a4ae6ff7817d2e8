// The blind suite's scenario generator (sim/blindSuite): determinism per seed, the truth kept out
// of the rig logs, the excitations, the bounds, replayable metadata and the effect in the data.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "core/params/parameterFile.h"
#include "core/trajectory/standardTrajectory.h"
#include "db/rigLogCsv.h"
#include "hw/experiment.h"
#include "sim/actuatorConfig.h"
#include "sim/blindSuite/blindRig.h"
#include "sim/blindSuite/blindSuiteWriter.h"
#include "sim/jointExperiments.h"

namespace rigbench::diagnosis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Rig {
  sim::JointSimulatorConfig nominal = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  ActuatorLimits limits = loadActuatorLimits(ParameterFile::load(sim::defaultRigFile()));
  BlindBounds bounds = BlindBounds::load(defaultCatalogueFile());
};
const Rig& rig() {
  static const Rig r;
  return r;
}

BlindScenario draw(const std::string& request, std::uint64_t seed, int nominalOff = 0) {
  BlindScenarioRequest q = parseBlindScenarioRequest(request);
  q.nominalOff = nominalOff;
  return drawBlindScenario(q, seed, "s000", rig().nominal, rig().limits, rig().bounds);
}

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("rigbench-blind-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> typesOf(const BlindScenario& s, bool heldOut) {
  std::vector<std::string> t;
  for (const BlindRun& r : s.runs) {
    if (r.heldOut == heldOut) t.push_back(r.excitation);
  }
  return t;
}

TEST(BlindSuiteGenerator, TheSameSeedGivesTheSameScenarioAndAnotherSeedAnotherOne) {
  const BlindScenario a = draw("backlash:large", 42, -1);
  const BlindScenario b = draw("backlash:large", 42, -1);
  const BlindScenario c = draw("backlash:large", 43, -1);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.nominalOffsets, b.nominalOffsets);
  EXPECT_EQ(a.controller, b.controller);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].excitation, b.runs[i].excitation);
    EXPECT_EQ(a.runs[i].duration, b.runs[i].duration);
    EXPECT_EQ(a.runs[i].noiseSeed, b.runs[i].noiseSeed);
  }
  EXPECT_NE(a.parameters, c.parameters);
}

TEST(BlindSuiteGenerator, TheSameSeedWritesByteIdenticalRigLogs) {
  BlindSuiteOptions options;
  options.seed = 7;
  options.detectability = false;
  options.only = {parseBlindScenarioRequest("transport_delay:large")};
  const fs::path one = scratch("same-1");
  const fs::path two = scratch("same-2");
  const auto a = writeBlindSuite(options, one.string());
  const auto b = writeBlindSuite(options, two.string());
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(a[0].diagnosis.size(), 6u);
  ASSERT_EQ(a[0].heldOut.size(), 4u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(slurp(a[0].diagnosis[i]), slurp(b[0].diagnosis[i]));
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(slurp(a[0].heldOut[i]), slurp(b[0].heldOut[i]));
  EXPECT_EQ(slurp(a[0].truth), slurp(b[0].truth));
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST(BlindSuiteGenerator, EveryExcitationTypeIsUsedAndTheHeldOutSetHasOneTheDiagnosisRunsLack) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const BlindScenario s = draw("none", seed);
    const std::vector<std::string> diagnosis = typesOf(s, false);
    const std::vector<std::string> held = typesOf(s, true);
    ASSERT_EQ(diagnosis.size(), 6u);
    ASSERT_EQ(held.size(), 4u);
    std::set<std::string> all(diagnosis.begin(), diagnosis.end());
    all.insert(held.begin(), held.end());
    EXPECT_EQ(all.size(), blindExcitationTypes().size()) << "seed " << seed;
    EXPECT_EQ(std::count(diagnosis.begin(), diagnosis.end(), s.heldOutOnlyExcitation), 0);
    EXPECT_EQ(std::count(held.begin(), held.end(), s.heldOutOnlyExcitation), 1);
    for (const BlindRun& r : s.runs) {
      EXPECT_GE(r.duration, 3.0) << r.excitation;
      EXPECT_LE(r.duration, 5.0) << r.excitation;
      const auto trajectory = hw::makeTrajectory(r.trajectory);
      EXPECT_TRUE(checkFeasibility(*trajectory, rig().nominal.geometry, rig().limits,
                                   rig().nominal.inertia, 1e-3)
                      .feasible)
          << r.excitation;
    }
  }
}

/// Every drawn value of every effect at every magnitude lies in its bounds.
TEST(BlindSuiteGenerator, DrawnParametersLieInsideTheCatalogueBounds) {
  std::vector<std::string> effects = catalogueEffectNames();
  effects.insert(effects.end(), outOfCatalogueEffectNames().begin(),
                 outOfCatalogueEffectNames().end());
  int checked = 0;
  for (const std::string& effect : effects) {
    for (const char* magnitude : {"small", "medium", "large"}) {
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const BlindScenario s = draw(effect + ":" + magnitude, seed);
        ASSERT_FALSE(s.parameters.empty()) << effect;
        for (const auto& [name, value] : s.parameters.items()) {
          const std::string key = name.substr(effect.size() + 1);
          // What the catalogue holds (backlash stiffness, friction shape, ...), the generator
          // draws from its own ranges on purpose: the rig's effect need not have the form the
          // diagnosis assumes. Only the fitted parameters are bounded by the catalogue.
          if (rig().bounds.held(effect, key) != nullptr) continue;
          const std::vector<double> values = value.is_array()
                                                 ? value.get<std::vector<double>>()
                                                 : std::vector<double>{value.get<double>()};
          for (double v : values) {
            EXPECT_TRUE(rig().bounds.contains(effect, key, v))
                << name << " = " << v << " (" << magnitude << ", seed " << seed << ")";
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 150);
}

/// The magnitude classes are ordered thirds of the range: every large draw is stronger than every
/// small one.
TEST(BlindSuiteGenerator, LargeMagnitudesAreStrongerThanSmallOnes) {
  const std::pair<const char*, bool> cases[] = {{"transport_delay.delay", true},
                                                {"backlash.width", true},
                                                {"resonance.frequencyHz", false},
                                                {"mount_compliance.pushStiffness", false},
                                                {"lvdt_noise.noise", true}};
  for (const auto& [key, stronger] : cases) {
    const std::string effect = std::string(key).substr(0, std::string(key).find('.'));
    double smallMost = stronger ? -1e300 : 1e300;
    double largeLeast = stronger ? 1e300 : -1e300;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const double a = draw(effect + ":small", seed).parameters[key].get<double>();
      const double b = draw(effect + ":large", seed).parameters[key].get<double>();
      smallMost = stronger ? std::max(smallMost, a) : std::min(smallMost, a);
      largeLeast = stronger ? std::min(largeLeast, b) : std::max(largeLeast, b);
    }
    if (stronger) {
      EXPECT_LT(smallMost, largeLeast) << key;
    } else {
      EXPECT_GT(smallMost, largeLeast) << key;
    }
  }
}

TEST(BlindSuiteGenerator, ASuiteOfThirtyHasSixNoEffectSixOutsideAndEveryCatalogueEffect) {
  const auto plan = planBlindSuite(30, 1);
  ASSERT_EQ(plan.size(), 30u);
  int none = 0;
  int outside = 0;
  std::map<std::string, int> effects;
  std::map<std::string, std::set<BlindMagnitude>> magnitudes;
  for (const BlindScenarioRequest& q : plan) {
    if (q.kind == BlindTruthKind::None) ++none;
    if (q.kind == BlindTruthKind::OutOfCatalogue) {
      ++outside;
      EXPECT_NE(q.magnitude, BlindMagnitude::Small);
    }
    if (q.kind == BlindTruthKind::Effect) {
      ++effects[q.effect];
      magnitudes[q.effect].insert(q.magnitude);
    }
  }
  EXPECT_EQ(none, 6);
  EXPECT_EQ(outside, 6);
  EXPECT_EQ(effects.size(), catalogueEffectNames().size());
  // Every effect meets more than one magnitude class (not one class per effect).
  for (const auto& [name, count] : effects) {
    EXPECT_GE(count, 2) << name;
    EXPECT_EQ(magnitudes[name].size(), static_cast<std::size_t>(std::min(count, 3))) << name;
  }
}

/// A scenario written to files: the CSV files say nothing of the truth, read back as rig logs
/// with the documented and the experiment-JSON metadata, and the experiment JSON they carry
/// replays on the nominal simulator: close to the log without an effect, far from it with one.
class WrittenScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(scratch("written"));
    BlindSuiteOptions options;
    options.seed = 11;
    options.detectability = false;
    options.only = {parseBlindScenarioRequest("none"),
                    parseBlindScenarioRequest("transport_delay:large@sim"),
                    parseBlindScenarioRequest("gravity_torque:large")};
    for (BlindScenarioRequest& q : options.only) q.nominalOff = 0;
    files_ = new std::vector<BlindScenarioFiles>(writeBlindSuite(options, dir_->string()));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete files_;
  }

  /// RMS of logged minus replayed per channel (lvdt1, lvdt2, fs1, fs2, gamma), the replay being
  /// the nominal simulator running the experiment JSON the log carries.
  static std::map<std::string, double> replayGaps(const std::string& csv) {
    const db::RigLog log = db::readRigLogFile(csv);
    json experiment = json::object();
    for (const char* key : {"schema", "name", "backend", "forceLoop", "duration", "law",
                            "trajectory", "loop", "limits", "checks"}) {
      experiment[key] = log.metadata.at(key);
    }
    const hw::Experiment e = hw::experimentFromJson(experiment.dump());
    std::string error;
    EXPECT_TRUE(e.isValid(&error)) << error;
    const auto trajectory = hw::makeTrajectory(e.trajectory);
    const sim::RigLogSamples replay = sim::runClosedLoop(
        rig().nominal, e.law, *trajectory, log.rowCount(), trajectory->sample(0.0).position);
    std::map<std::string, double> gaps;
    const std::pair<const char*, const std::vector<double>*> channels[] = {
        {"lvdt1", &replay.lvdt1},
        {"lvdt2", &replay.lvdt2},
        {"fs1", &replay.fs1},
        {"fs2", &replay.fs2},
        {"gamma", &replay.gamma}};
    for (const auto& [name, simulated] : channels) {
      const std::vector<double>& measured = *log.column(name);
      double sum = 0.0;
      for (std::size_t k = 0; k < measured.size(); ++k) {
        sum += (measured[k] - (*simulated)[k]) * (measured[k] - (*simulated)[k]);
      }
      gaps[name] = std::sqrt(sum / static_cast<double>(measured.size()));
    }
    return gaps;
  }

  /// Median over the diagnosis runs of a scenario, per channel.
  static std::map<std::string, double> medianGaps(const BlindScenarioFiles& f) {
    std::map<std::string, std::vector<double>> all;
    for (const std::string& csv : f.diagnosis) {
      for (const auto& [k, v] : replayGaps(csv)) all[k].push_back(v);
    }
    std::map<std::string, double> median;
    for (auto& [k, v] : all) {
      std::sort(v.begin(), v.end());
      median[k] = v[v.size() / 2];
    }
    return median;
  }

  static fs::path* dir_;
  static std::vector<BlindScenarioFiles>* files_;
};
fs::path* WrittenScenario::dir_ = nullptr;
std::vector<BlindScenarioFiles>* WrittenScenario::files_ = nullptr;

TEST_F(WrittenScenario, TheRigLogsNameNoEffectAndNoTruthValue) {
  std::vector<std::string> words = catalogueEffectNames();
  words.insert(words.end(), outOfCatalogueEffectNames().begin(), outOfCatalogueEffectNames().end());
  words.insert(words.end(), {"truth", "magnitude", "dead band", "gravity"});
  for (const BlindScenarioFiles& f : *files_) {
    const json truth = json::parse(slurp(f.truth));
    std::vector<std::string> all = f.diagnosis;
    all.insert(all.end(), f.heldOut.begin(), f.heldOut.end());
    for (const std::string& csv : all) {
      const std::string text = slurp(csv);
      for (const std::string& w : words)
        EXPECT_EQ(text.find(w), std::string::npos) << csv << ": " << w;
      for (const auto& [name, value] : truth["truth"]["parameters"].items()) {
        EXPECT_EQ(text.find(value.dump()), std::string::npos) << csv << ": value of " << name;
      }
      // The truth file lives apart from the runs.
      EXPECT_NE(fs::path(csv).parent_path(), fs::path(f.truth).parent_path());
    }
  }
}

TEST_F(WrittenScenario, TheRigLogsCarryTheChannelsAndBothFormsOfReplayMetadata) {
  const db::RigLog log = db::readRigLogFile(files_->at(0).diagnosis.at(0));
  for (const char* column :
       {"t", "gamma_des", "gamma_des_dot", "gamma_des_ddot", "f1_cmd", "f2_cmd", "lvdt1", "lvdt2",
        "fs1", "fs2", "gamma", "tau_cmd", "i1", "i2", "contact"}) {
    EXPECT_NE(log.column(column), nullptr) << column;
  }
  for (const char* key :
       {"controller", "gains", "allocation", "preload_n", "nonlinear_fa_n", "feedforward",
        "inertia_estimate", "kinematics", "force_loop", "law", "trajectory", "loop", "forceLoop"}) {
    EXPECT_EQ(log.metadata.count(key), 1u) << key;
  }
  EXPECT_DOUBLE_EQ(log.sampleRateHz(), 1000.0);
  EXPECT_EQ(log.metadata.at("force_loop").at("type"), "lead_lag");
  EXPECT_DOUBLE_EQ(log.metadata.at("kinematics").at("r").get<double>(), 0.06374);
  EXPECT_EQ(log.timing.offNominal, 0u);
}

TEST_F(WrittenScenario, ReplayingTheLoggedExperimentMatchesWithoutAnEffectAndNotWithOne) {
  const double lvdtStep = rig().nominal.actuator.sensors.lvdtResolution;  // 17.8 um
  ASSERT_EQ(files_->size(), 3u);
  const std::map<std::string, double> none = medianGaps(files_->at(0));
  // No effect: the rig's noise and quantisation only, well under one LVDT step and a few
  // load-cell steps (0.37 N).
  EXPECT_LT(none.at("lvdt1"), lvdtStep);
  EXPECT_LT(none.at("lvdt2"), lvdtStep);
  EXPECT_LT(none.at("fs1"), 3.0);
  for (std::size_t i = 1; i < files_->size(); ++i) {
    const std::map<std::string, double> effect = medianGaps(files_->at(i));
    double largest = 0.0;
    // Some channel well above the floor of a replay without effect (a large transport delay
    // shows 2 to 3 times it on every channel; the gravity torque tens of times).
    for (const auto& [k, v] : effect) largest = std::max(largest, v / none.at(k));
    EXPECT_GT(largest, 2.5) << files_->at(i).id << ": lvdt1 " << effect.at("lvdt1") << " / "
                            << none.at("lvdt1") << ", lvdt2 " << effect.at("lvdt2") << " / "
                            << none.at("lvdt2") << ", fs1 " << effect.at("fs1") << " / "
                            << none.at("fs1") << ", gamma " << effect.at("gamma") << " / "
                            << none.at("gamma");
  }
}

/// The chain with no noise, no quantisation and no effect is the simulator itself; its
/// fractional command delay of exactly one control period equals the simulator's 1 ms delay.
TEST(BlindRigChain, IsTransparentWhenIdleAndItsWholePeriodDelayIsTheSimulators) {
  sim::JointSimulatorConfig plant = rig().nominal;
  plant.sensors.lvdtNoise = 0.0;
  plant.actuator.sensors.lvdtResolution = 0.0;
  plant.actuator.sensors.forceResolution = 0.0;
  const JointControlLawConfig law = sim::standardControlLaw(plant, ControllerKind::Pd);
  const LinearParabolicBlend trajectory = standardTrajectory();
  BlindRigChain idle;
  idle.lvdtNoise = 0.0;
  idle.lvdtResolution = 0.0;
  idle.forceResolution = 0.0;
  const sim::RigLogSamples reference = sim::runClosedLoop(plant, law, trajectory, 1500, 0.0);
  const sim::RigLogSamples chained = runBlindRig(plant, idle, law, trajectory, 1500, 0.0);
  for (std::size_t k = 0; k < reference.size(); k += 50) {
    ASSERT_DOUBLE_EQ(chained.gamma[k], reference.gamma[k]) << k;
    ASSERT_DOUBLE_EQ(chained.f1Cmd[k], reference.f1Cmd[k]) << k;
  }

  sim::JointSimulatorConfig delayed = plant;
  delayed.effects.transportDelay.enabled = true;
  delayed.effects.transportDelay.delay = 1e-3;
  BlindRigChain chainDelay = idle;
  chainDelay.commandDelay = 1e-3;
  const sim::RigLogSamples a = sim::runClosedLoop(delayed, law, trajectory, 1500, 0.0);
  const sim::RigLogSamples b = runBlindRig(plant, chainDelay, law, trajectory, 1500, 0.0);
  double gap = 0.0;
  double effect = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    gap = std::max(gap, std::abs(a.gammaTrue[k] - b.gammaTrue[k]));
    effect = std::max(effect, std::abs(a.gammaTrue[k] - reference.gammaTrue[k]));
  }
  EXPECT_LT(gap, 1e-9);
  EXPECT_GT(effect, 1e-5);  // the delay itself is visible
}

TEST(BlindSuiteGenerator, ABadScenarioRequestIsRefusedNamingIt) {
  EXPECT_THROW(parseBlindScenarioRequest("backlash:huge"), std::invalid_argument);
  try {
    parseBlindScenarioRequest("warp_drive");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("warp_drive"), std::string::npos);
  }
  const BlindScenarioRequest q = parseBlindScenarioRequest("sensor_errors:large@alt");
  EXPECT_EQ(q.kind, BlindTruthKind::Effect);
  EXPECT_EQ(q.magnitude, BlindMagnitude::Large);
  EXPECT_EQ(q.alternative, 1);
}

// The suite reads the rig file once: the simulator's loader and the limits' loader get the same
// text, a bad file is refused with that loader's message before anything is written, and
// DIR/rig.toml is the text that was validated.
TEST(BlindSuiteGenerator, ReadsTheRigFileOnceAndRefusesABadOneWithTheLoadersMessage) {
  const std::string good = slurp(sim::defaultRigFile());
  auto variant = [&](const std::string& from, const std::string& to, const std::string& name) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path path = scratch(name);
    std::ofstream(path) << text;
    return path.string();
  };
  BlindSuiteOptions options;
  options.detectability = false;
  options.only = {parseBlindScenarioRequest("none")};
  const std::vector<std::string> bad = {
      variant("\nsubsteps = 2 ", "\nsubsteps = 2.5 ", "substeps.toml"),
      variant("\nmax_push_force = 900.0", "\nmax_push_force = \"900\"", "limits.toml")};
  const std::vector<std::string> expected = {"substeps", "max_push_force"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    options.rigFile = bad[i];
    std::string loaderMessage;
    try {
      if (i == 0) (void)sim::loadJointSimulatorConfig(bad[i]);
      if (i == 1) (void)loadActuatorLimits(ParameterFile::load(bad[i]));
    } catch (const std::invalid_argument& e) {
      loaderMessage = e.what();
    }
    ASSERT_NE(loaderMessage.find(expected[i]), std::string::npos) << loaderMessage;
    const fs::path dir = scratch("bad-" + std::to_string(i));
    try {
      (void)writeBlindSuite(options, dir.string());
      ADD_FAILURE() << bad[i] << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), loaderMessage);
    }
    EXPECT_FALSE(fs::exists(dir));
    fs::remove(bad[i]);
  }

  const BlindNominalModel model = loadBlindNominalModel("");
  EXPECT_EQ(model.path, sim::defaultRigFile());
  EXPECT_EQ(model.text, good);
  EXPECT_DOUBLE_EQ(model.config.inertia, 0.71);        // rig.toml [joint] inertia
  EXPECT_DOUBLE_EQ(model.limits.maxPushForce, 900.0);  // [actuator_limits] max_push_force
  options.rigFile.clear();
  const fs::path dir = scratch("good");
  (void)writeBlindSuite(options, dir.string());
  EXPECT_EQ(slurp(dir / "rig.toml"), good);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rigbench::diagnosis
