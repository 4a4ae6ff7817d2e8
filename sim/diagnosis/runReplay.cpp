#include "sim/diagnosis/runReplay.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rigbench::diagnosis {

namespace {

sim::SampledTrajectory referenceFrom(const RecordedRun& run, std::size_t first, std::size_t last,
                                     double period) {
  std::vector<TrajectorySample> reference;
  reference.reserve(last - first);
  for (std::size_t k = first; k < last; ++k) {
    reference.push_back({run.gammaDes[k], run.gammaDesDot[k], run.gammaDesDdot[k]});
  }
  return sim::SampledTrajectory(std::move(reference), 0.0, period);
}

}  // namespace

ChannelMap rigLogChannels(const sim::RigLogSamples& s) {
  return {{"gamma", s.gamma}, {"lvdt1", s.lvdt1},  {"lvdt2", s.lvdt2},    {"fs1", s.fs1},
          {"fs2", s.fs2},     {"f1_cmd", s.f1Cmd}, {"f2_cmd", s.f2Cmd},   {"tau_cmd", s.tauCmd},
          {"i1", s.i1},       {"i2", s.i2},        {"contact", s.contact}};
}

ChannelMap replayRun(const sim::JointSimulatorConfig& config, const RecordedRun& run,
                     std::size_t samples) {
  const std::size_t n = samples == 0 ? run.size() : std::min(samples, run.size());
  const sim::SampledTrajectory trajectory = referenceFrom(run, 0, n, config.controlPeriod);
  JointControlLawConfig law = run.law;
  return rigLogChannels(sim::runClosedLoop(config, law, trajectory, n, run.initialAngle));
}

ChannelMap reinitialisedReplay(const sim::JointSimulatorConfig& config, const RecordedRun& run,
                               double windowSeconds, double leadInSeconds) {
  if (!(windowSeconds >= 0.05 && windowSeconds <= 5.0)) {
    throw std::invalid_argument("re-initialised replay: window " + std::to_string(windowSeconds) +
                                " s must be in [0.05, 5] s");
  }
  if (!(leadInSeconds >= 0.0)) {
    throw std::invalid_argument("re-initialised replay: lead-in " + std::to_string(leadInSeconds) +
                                " s must be >= 0");
  }
  const auto window = static_cast<std::size_t>(std::lround(windowSeconds / config.controlPeriod));
  const auto lead = static_cast<std::size_t>(std::lround(leadInSeconds / config.controlPeriod));
  const std::vector<double>& gamma = run.measured.at("gamma");
  ChannelMap out;
  for (std::size_t start = 0; start < run.size(); start += window) {
    const std::size_t end = std::min(run.size(), start + window);
    const std::size_t from = start > lead ? start - lead : 0;
    double angle = gamma[from];
    if (!std::isfinite(angle)) angle = run.initialAngle;
    const sim::SampledTrajectory trajectory = referenceFrom(run, from, end, config.controlPeriod);
    const ChannelMap piece =
        rigLogChannels(sim::runClosedLoop(config, run.law, trajectory, end - from, angle));
    for (const auto& [name, values] : piece) {
      auto& into = out[name];
      into.insert(into.end(), values.begin() + static_cast<std::ptrdiff_t>(start - from),
                  values.end());
    }
  }
  return out;
}

}  // namespace rigbench::diagnosis
