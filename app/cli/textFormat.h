#pragma once
/// @file textFormat.h
/// Human-readable forms of polynomials, transfer functions and numbers for the command line.

#include <complex>
#include <string>

#include "core/lti/transferFunction.h"

namespace rigbench::cli {

/// "0.71 (35.7 s + 632)" style: descending powers of `variable` with 7 significant digits.
std::string formatPolynomial(const lti::Polynomial& p, const std::string& variable);

/// "(num) / (den)" in s for continuous, in z^-1 for discrete transfer functions.
std::string formatTransferFunction(const lti::TransferFunction& tf);

/// A number with `digits` significant digits; "inf", "-inf" or "none" (NaN) spelled out.
std::string formatNumber(double value, int digits = 10);

/// "a + bj" / "a - bj".
std::string formatComplex(std::complex<double> value, int digits = 10);

}  // namespace rigbench::cli
