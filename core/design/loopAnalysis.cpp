#include "core/design/loopAnalysis.h"

#include <stdexcept>
#include <string>

namespace rigbench {

LoopAnalysis analyseLoop(const lti::TransferFunction& loop,
                         const std::vector<double>& sensitivityFrequencies) {
  LoopAnalysis a;
  a.margins = lti::margins(loop);
  a.closedLoopBandwidthRadPerS = lti::closedLoopBandwidth(loop);
  a.sensitivityBandwidthRadPerS = lti::sensitivityBandwidth(loop);
  a.sensitivityPeak = lti::sensitivityPeak(loop);
  a.complementaryPeak = lti::complementaryPeak(loop);
  for (double w : sensitivityFrequencies) {
    if (!(w > 0.0)) {
      throw std::invalid_argument("analyseLoop: sensitivity frequency " + std::to_string(w) +
                                  " rad/s must be > 0");
    }
    a.sensitivity.push_back({w, std::abs(lti::sensitivity(loop, w))});
  }
  a.closedLoopPoles = lti::unityFeedback(loop).poles();
  a.nyquist = lti::nyquistStability(loop);
  return a;
}

}  // namespace rigbench
