#include "hw/directCommand.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench::hw {

double DirectCommand::duration() const {
  const double stairs = static_cast<double>(levels.size()) * levelHoldS;
  const double prbs = prbsAmplitude > 0.0 ? prbsStartS + prbsDuration : 0.0;
  return std::max(stairs, prbs);
}

bool DirectCommand::isValid(std::string* error) const {
  Validator v("DirectCommand");
  v.require(mode == CommandMode::Force || mode == CommandMode::ValveCurrent, "mode",
            static_cast<int>(mode), "must be force or valve_current")
      .require(actuator == 0 || actuator == 1, "actuator", actuator, "must be 0 or 1")
      .positive("limit", limit)
      .require(levels.size() <= kMaxDirectLevels, "levels", static_cast<double>(levels.size()),
               "must hold at most 1000 levels")
      .positive("levelHoldS", levelHoldS)
      .nonNegative("prbsAmplitude", prbsAmplitude)
      .nonNegative("prbsStartS", prbsStartS)
      .positive("prbsDuration", prbsDuration)
      .positive("prbsBitPeriod", prbsBitPeriod)
      .inRange("prbsRegister", prbsRegister, 2, 20);
  for (std::size_t i = 0; i < 2; ++i) {
    v.require(std::isfinite(hold[i]) && std::fabs(hold[i]) <= limit, i == 0 ? "hold[0]" : "hold[1]",
              hold[i], "must be finite and within +-limit");
  }
  for (std::size_t i = 0; i < levels.size(); ++i) {
    if (!std::isfinite(levels[i])) {
      v.require(false, "levels", levels[i], "level " + std::to_string(i) + " must be finite");
    }
  }
  if (prbsRegister >= 2 && prbsRegister <= 20) {
    const std::uint32_t mask = (std::uint32_t{1} << prbsRegister) - 1u;
    v.require((prbsSeed & mask) != 0, "prbsSeed", prbsSeed,
              "its low prbsRegister bits must not all be 0");
  }
  return v.report(error);
}

DirectCommandSource::DirectCommandSource(const DirectCommand& command) : spec_(command) {
  std::string error;
  if (!spec_.isValid(&error)) throw std::invalid_argument(error);
  if (spec_.prbsAmplitude > 0.0) {
    prbs_ = std::make_unique<Prbs>(0.0, spec_.prbsAmplitude, spec_.prbsBitPeriod,
                                   spec_.prbsRegister, spec_.prbsSeed, spec_.prbsDuration);
  }
}

void DirectCommandSource::command(double t, CommandFrame* out) const noexcept {
  std::array<double, 2> u = spec_.hold;
  const auto k = static_cast<std::size_t>(spec_.actuator);
  if (!spec_.levels.empty() && t >= 0.0) {
    const double step = std::floor(t / spec_.levelHoldS);
    const std::size_t last = spec_.levels.size() - 1;
    const std::size_t i = step >= static_cast<double>(last) ? last : static_cast<std::size_t>(step);
    u[k] += spec_.levels[i];
  }
  if (prbs_ != nullptr) {
    const double local = t - spec_.prbsStartS;
    if (local >= 0.0 && local < spec_.prbsDuration) u[k] += prbs_->sample(local).position;
  }
  for (double& x : u) x = std::clamp(x, -spec_.limit, spec_.limit);
  out->mode = spec_.mode;
  if (spec_.mode == CommandMode::ValveCurrent) {
    out->valveCurrent = u;
    out->force = {0.0, 0.0};
  } else {
    out->force = u;
    out->valveCurrent = {0.0, 0.0};
  }
}

}  // namespace rigbench::hw
