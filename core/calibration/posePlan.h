#pragma once
/// @file posePlan.h
/// The pose procedure of the autonomous kinematic calibration (thesis section 3.3.2): a slow
/// staircase of joint angles spanning the workspace with a dwell at each pose, and the averaging
/// of both measured actuator lengths over the last samples of each dwell (100 in the thesis).

#include <string>
#include <vector>

#include "core/calibration/loopClosure.h"

namespace rigbench {

/// Settings of the pose procedure.
struct PoseProcedureSettings {
  int poses = 50;                ///< M, number of poses (>= 6)
  double lowAngle = 0.05;        ///< rad, first pose (> 0: F_B needs gamma > 0; clear of gamma = 0)
  double highAngle = 0.80;       ///< rad, last pose (> lowAngle, < pi)
  double startAngle = 0.0;       ///< rad, where the arm rests when the procedure starts
  double moveTime = 0.4;         ///< s, from one pose to the next (> 0)
  double dwellTime = 0.6;        ///< s, held at each pose (room for settling and the averaging)
  int samplesPerPose = 100;      ///< samples averaged at the end of each dwell (>= 1)
  double sampleRateHz = 1000.0;  ///< Hz, the control loop's rate (> 0)
  double blendAcceleration = 4.0;  ///< rad/s^2, of the LSPB between via points (> 0)
  /// s, the averaging window ends this long before the dwell does (clear of the next blend)
  double windowMargin = 0.05;

  /// Checks every field and that the dwell holds the averaging window with at least as much
  /// time again for settling; messages name the field, the value and the rule.
  bool isValid(std::string* error) const;
};

/// The planned procedure: LSPB via points (each pose twice: arrive, leave) and the averaging
/// window of each pose.
struct PosePlan {
  std::vector<double> angles;       ///< rad, the M poses
  std::vector<double> viaTimes;     ///< s, strictly increasing, from 0
  std::vector<double> viaAngles;    ///< rad, one per via time
  std::vector<double> windowStart;  ///< s, per pose
  std::vector<double> windowEnd;    ///< s, per pose
  double acceleration = 0.0;        ///< rad/s^2, blend acceleration
  double duration = 0.0;            ///< s, the last via time
};

/// Plans the procedure. @throws std::invalid_argument for invalid settings (the message of
/// isValid()).
PosePlan planPoses(const PoseProcedureSettings& settings);

/// The dwell averages of one recorded procedure.
struct DwellAverages {
  std::vector<MeasuredPose> poses;  ///< per pose, the mean of each measured length, m
  std::vector<double> spread1;      ///< per pose, standard deviation of rho1m in the window, m
  std::vector<double> spread2;      ///< per pose, the same for rho2m, m
};

/// Averages the last `samplesPerPose` samples inside each window of the plan.
/// @param time sample times, s, increasing; @param rho1m, rho2m measured lengths (LVDT_i -
///   F_s,i / k_s,i), m, one per time.
/// @throws std::invalid_argument when the sizes differ, a window holds fewer samples than asked
///   (the run ended early: the message names the pose and its window), or a sample in a window is
///   not finite.
DwellAverages averageDwells(const PosePlan& plan, const std::vector<double>& time,
                            const std::vector<double>& rho1m, const std::vector<double>& rho2m,
                            int samplesPerPose);

}  // namespace rigbench
