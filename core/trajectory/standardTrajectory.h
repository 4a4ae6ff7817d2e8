#pragma once
/// @file standardTrajectory.h
/// The one trajectory used for every joint experiment (targets J1-J7), after thesis Fig. 5.15.

#include "core/trajectory/linearParabolicBlend.h"

namespace rigbench {

/// The standard trajectory: linear segments with parabolic blends (Craig's via-point LSPB)
/// through the via points
///
///   t (s)      0.0   1.0   1.25   2.25
///   gamma (rad) 0.0   0.5   0.5    0.0
///
/// with blend acceleration 10 rad/s^2 at every via point. It rises 0 -> 0.5 rad in 1 s, dwells,
/// returns to 0 by 2.25 s and holds 0 afterwards (Fig. 5.15 runs 2.5 s). Derived numbers: blends
/// last 0.0513 s, the line speed is 0.513 rad/s, the peak acceleration 10 rad/s^2; with the
/// thesis geometry the actuators move at most about 2.3 cm/s (actuator 2 leaving 0 rad; the rig's
/// limit is taken as 3.5 cm/s) and the minimum 2-norm forces stay below about 180 N for
/// I = 0.71 kg m^2. The thesis gives no via points or timing; these were
/// read off Fig. 5.15 (0 to about 0.5 rad and back within 2.5 s) and the acceleration chosen of
/// the order the text implies for its sharp feedforward force peaks.
LinearParabolicBlend standardTrajectory();

}  // namespace rigbench
