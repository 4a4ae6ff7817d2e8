#include "core/calibration/sensorCorrection.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/common/validation.h"

namespace rigbench {

namespace {

RigInterface& notNull(RigInterface* rig) {
  if (rig == nullptr) throw std::invalid_argument("CorrectedRig: no backend to wrap");
  return *rig;
}

}  // namespace

bool SensorCorrection::isValid(std::string* error) const {
  Validator v("SensorCorrection");
  v.inRange("lvdtGain[0]", lvdtGain[0], 0.5, 2.0)
      .inRange("lvdtGain[1]", lvdtGain[1], 0.5, 2.0)
      .inRange("lvdtOffset[0]", lvdtOffset[0], -0.05, 0.05)
      .inRange("lvdtOffset[1]", lvdtOffset[1], -0.05, 0.05)
      .inRange("forceOffset[0]", forceOffset[0], -200.0, 200.0)
      .inRange("forceOffset[1]", forceOffset[1], -200.0, 200.0);
  return v.report(error);
}

bool SensorCorrection::identity() const {
  for (std::size_t i = 0; i < 2; ++i) {
    if (lvdtGain[i] != 1.0 || lvdtOffset[i] != 0.0 || forceOffset[i] != 0.0) return false;
  }
  return true;
}

void SensorCorrection::apply(SensorFrame* frame) const noexcept {
  if (frame == nullptr) return;
  for (std::size_t i = 0; i < 2; ++i) {
    // NaN stays NaN through the arithmetic: "not measured" is kept.
    frame->lvdt[i] = (frame->lvdt[i] - lvdtOffset[i]) / lvdtGain[i];
    frame->lvdtVelocity[i] = frame->lvdtVelocity[i] / lvdtGain[i];
    frame->force[i] = frame->force[i] - forceOffset[i];
  }
}

CorrectedRig::CorrectedRig(RigInterface& rig, const SensorCorrection& correction)
    : rig_(rig), correction_(correction) {
  std::string error;
  if (!correction_.isValid(&error)) throw std::invalid_argument(error);
}

CorrectedRig::CorrectedRig(std::unique_ptr<RigInterface> rig, const SensorCorrection& correction)
    : owned_(std::move(rig)), rig_(notNull(owned_.get())), correction_(correction) {
  std::string error;
  if (!correction_.isValid(&error)) throw std::invalid_argument(error);
}

Status CorrectedRig::read(SensorFrame* out) noexcept {
  const Status s = rig_.read(out);
  if (s == Status::Ok) correction_.apply(out);
  return s;
}

}  // namespace rigbench
