#pragma once
/// @file stateSpace.h
/// State-space realisation of a SISO transfer function.

#include <Eigen/Dense>

#include "core/lti/transferFunction.h"

namespace rigbench::lti {

/// x' = A x + B u, y = C x + D u (continuous) or x[k+1] = A x[k] + B u[k] (discrete).
struct StateSpace {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 0.0;
};

/// Controllable canonical realisation (order = deg den; empty matrices for a static gain).
StateSpace toStateSpace(const TransferFunction& tf);

}  // namespace rigbench::lti
