#pragma once
/// @file nyquist.h
/// Nyquist plot points and the Nyquist stability criterion for unity negative feedback.

#include <complex>
#include <string>
#include <vector>

#include "core/lti/transferFunction.h"

namespace rigbench::lti {

struct NyquistPoint {
  double omega;  ///< [rad/s]
  std::complex<double> value;
};

/// L(jw) (or L(exp(jwT))) at n log-spaced frequencies in [omegaMin, omegaMax].
/// @throws std::invalid_argument unless 0 < omegaMin < omegaMax and n >= 2.
std::vector<NyquistPoint> nyquistCurve(const TransferFunction& loop, double omegaMin,
                                       double omegaMax, int n);

struct NyquistVerdict {
  bool closedLoopStable;
  int openLoopUnstablePoles;    ///< P: open-loop poles in the open RHP / outside the unit circle
  int imaginaryAxisPoles;       ///< open-loop poles on the jw axis / unit circle (multiplicity)
  int encirclements;            ///< N: clockwise encirclements of -1 by L along the contour
  int closedLoopUnstablePoles;  ///< Z = N + P
  std::string explanation;
};

/// The Nyquist criterion: the net winding of 1 + L around 0 along the Nyquist contour (jw axis
/// closed by a large right semicircle; for discrete loops the unit circle), indented by small
/// semicircles into the unstable side around open-loop poles on it. 1 + L = (den + num) / den:
/// the winding of den + num is counted numerically along the contour, that of den follows from
/// the open-loop poles (so a multiple pole on the boundary, e.g. the sampled PID's triple pole at
/// z = 1, is counted right: den is never evaluated where it is below its rounding error).
/// The closed-loop poles are never computed. If 1 + L vanishes on the contour the verdict is
/// "not stable" with closedLoopUnstablePoles = -1 and the reason in the explanation.
NyquistVerdict nyquistStability(const TransferFunction& loop);

}  // namespace rigbench::lti
