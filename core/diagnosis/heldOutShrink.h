#pragma once
/// @file heldOutShrink.h
/// How far the held-out gap shrinks once the verdict's effect is added: the NRMSE of the
/// augmented model against the nominal one, over the channels where the gap was localised, and
/// over every compared channel (docs/diagnosis.md, "Quantify").

#include <vector>

namespace rigbench::diagnosis {

/// One channel of one held-out run.
struct ChannelNrmsePair {
  double before = 0.0;     ///< NRMSE of the nominal model (dimensionless, >= 0)
  double after = 0.0;      ///< NRMSE of the augmented model
  bool localised = false;  ///< the nominal residual was significant above the floor (before)
};

/// Mean NRMSE before and after and 1 - after / before, over two sets of channels.
struct HeldOutShrink {
  int compared = 0;   ///< channels with a finite before and after
  int localised = 0;  ///< of those, the ones whose gap was localised
  double nrmseBeforeAll = 0.0, nrmseAfterAll = 0.0, shrinkAll = 0.0;  ///< every channel
  /// Only the localised channels; NaN when none was.
  double nrmseBeforeLocalised = 0.0, nrmseAfterLocalised = 0.0, shrinkLocalised = 0.0;
  /// The headline figure: shrinkLocalised when a channel was localised, else shrinkAll.
  double shrink = 0.0;
  bool shrinkIsLocalised = false;
};

/// Means over the channels with finite before and after (NaN means when there are none; a
/// shrink is NaN when its mean before is not > 0). The localised set is chosen from the nominal
/// residual alone (ChannelNrmsePair::localised), never from the augmented one, so the selection
/// cannot favour the channels the effect happened to improve. Never throws.
HeldOutShrink heldOutShrink(const std::vector<ChannelNrmsePair>& channels);

}  // namespace rigbench::diagnosis
