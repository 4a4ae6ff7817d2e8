#include "core/diagnosis/heldOutShrink.h"

#include <cmath>
#include <limits>

namespace rigbench::diagnosis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double shrinkOf(double before, double after) {
  return before > 0.0 && std::isfinite(after) ? 1.0 - after / before : kNaN;
}
}  // namespace

HeldOutShrink heldOutShrink(const std::vector<ChannelNrmsePair>& channels) {
  HeldOutShrink r;
  double beforeAll = 0.0, afterAll = 0.0, beforeLocalised = 0.0, afterLocalised = 0.0;
  for (const ChannelNrmsePair& c : channels) {
    if (!std::isfinite(c.before) || !std::isfinite(c.after)) continue;
    ++r.compared;
    beforeAll += c.before;
    afterAll += c.after;
    if (c.localised) {
      ++r.localised;
      beforeLocalised += c.before;
      afterLocalised += c.after;
    }
  }
  const auto mean = [](double sum, int n) { return n > 0 ? sum / static_cast<double>(n) : kNaN; };
  r.nrmseBeforeAll = mean(beforeAll, r.compared);
  r.nrmseAfterAll = mean(afterAll, r.compared);
  r.shrinkAll = shrinkOf(r.nrmseBeforeAll, r.nrmseAfterAll);
  r.nrmseBeforeLocalised = mean(beforeLocalised, r.localised);
  r.nrmseAfterLocalised = mean(afterLocalised, r.localised);
  r.shrinkLocalised = shrinkOf(r.nrmseBeforeLocalised, r.nrmseAfterLocalised);
  r.shrinkIsLocalised = r.localised > 0 && std::isfinite(r.shrinkLocalised);
  r.shrink = r.shrinkIsLocalised ? r.shrinkLocalised : r.shrinkAll;
  return r;
}

}  // namespace rigbench::diagnosis
