#pragma once
/// @file tripText.h
/// A trip in the operator's words, for the window and the run's recorded reason: what tripped,
/// on which signal, the value against its limit where there is one, when. Unlike
/// hw::describe, a trip without a measured value (the emergency stop, a lost link) shows none,
/// never "= nan".

#include <string>

#include "hw/safetySupervisor.h"

namespace rigbench::app {

/// e.g. "emergency_stop: operator at t = 1.204 s, tick 1204", "force_limit: load-cell force 2 =
/// 951.2 (limit 900) at t = 0.612 s, tick 612"; "not tripped" for no trip.
std::string tripText(const hw::Trip& trip);

}  // namespace rigbench::app
