#pragma once
/// @file trajectoryDesigner.h
/// The trajectory designer: a move chosen as via points (linear segments with parabolic blends,
/// edited in a table), the standard trajectory, a step, a sinusoid, a chirp or a PRBS; plots of
/// gamma, gamma', gamma'' and of what the move asks of each actuator (velocity rho' = J gamma' and
/// the minimum 2-norm forces of tau = I gamma'') against the actuator limits. The move is checked
/// by core's checkFeasibility: an infeasible move is refused (feasible() false) and the time and
/// reason of the first violation are marked on the plots and shown in red. Every edit is undoable
/// (QUndoStack); moves are saved and loaded as JSON files.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <QByteArray>
#include <QPoint>
#include <QString>
#include <QWidget>

#include "core/kinematics/jointGeometry.h"
#include "core/trajectory/feasibility.h"
#include "hw/trajectorySpec.h"

class QUndoStack;

namespace rigbench::widgets {

class ViaPointModel;

/// Version tag of trajectory files.
inline constexpr const char* kTrajectorySchema = "rigbench-trajectory/1";

/// The trajectory as JSON (schema kTrajectorySchema, kind by name, every field of the spec).
QByteArray trajectoryToJson(const hw::TrajectorySpec& spec);
/// Inverse of trajectoryToJson(); missing fields keep their defaults.
/// @throws std::invalid_argument naming the key for malformed JSON, a wrong schema, an unknown
///   kind or a value of the wrong type. The result is not validated (TrajectorySpec::isValid).
hw::TrajectorySpec trajectoryFromJson(const QByteArray& json);

/// What the designer computed for the shown move, sampled for the plots.
struct TrajectoryPreview {
  std::vector<double> time;          ///< [s]
  std::vector<double> position;      ///< gamma [rad]
  std::vector<double> velocity;      ///< gamma' [rad/s]
  std::vector<double> acceleration;  ///< gamma'' [rad/s^2]
  // std::array, not C arrays: their implicit copy names a reserved loop index (__i0), which
  // clang-tidy's bugprone-reserved-identifier reports against this struct.
  std::array<std::vector<double>, 2> actuatorVelocity;  ///< rho_i' [m/s]
  std::array<std::vector<double>, 2> actuatorForce;     ///< minimum 2-norm forces [N]
};

class TrajectoryDesigner : public QWidget {
  Q_OBJECT
 public:
  explicit TrajectoryDesigner(QWidget* parent = nullptr);
  ~TrajectoryDesigner() override;

  /// The rig the move is checked against: geometry, actuator limits and the joint inertia
  /// [kg m^2]. @throws std::invalid_argument for invalid geometry or limits or inertia <= 0.
  /// The only way the designer learns the rig: it reads no file (the application parses the rig
  /// once and hands it here).
  void setRig(const JointGeometry& geometry, const ActuatorLimits& limits, double inertia);
  /// No rig can be given (e.g. the parameter file cannot be used): every move is refused,
  /// the status saying "no rig to check the move against: <reason>".
  void setRigUnavailable(const std::string& reason);

  /// Shows `spec` as an undoable edit.
  void setSpec(const hw::TrajectorySpec& spec);
  const hw::TrajectorySpec& spec() const { return spec_; }

  /// True when the move can be built and passes checkFeasibility against a known rig; only then
  /// may it be run. Without a rig (setRig() not called, or setRigUnavailable()) every move is
  /// refused, the status saying why: limits are never made up.
  bool feasible() const { return feasible_; }
  /// The feasibility report of the shown move (reason also holds a construction error).
  const FeasibilityReport& report() const { return report_; }
  /// The status line under the plots ("Feasible ..." or "Refused: t = ... s: reason").
  QString statusText() const;
  const TrajectoryPreview& preview() const { return preview_; }

  /// Smallest time between neighbouring via points that a drag leaves [s].
  static constexpr double kMinViaPointGap = 0.01;
  /// Half the size of the square around a via point's marker that picks it with the mouse [px].
  static constexpr int kPickRadiusPx = 6;

  /// Moves via point `index` of a via-points move to (timeS [s], angleRad [rad]) as one step of a
  /// drag, as the mouse does on the gamma plot: the time is clamped to
  /// [previous time + kMinViaPointGap, next time - kMinViaPointGap] (the first point to >= 0 s,
  /// the last one open above); the angle is not clamped (a stroke beyond the actuators' limits is
  /// refused and marked like any infeasible move). The table, the curves and the feasibility
  /// update at once; the first call opens a drag, finishViaPointDrag() makes the whole drag one
  /// undo step. @return false (nothing changes) when the move is not of kind ViaPoints, `index`
  /// is out of range, a value is not finite or another point is being dragged.
  bool dragViaPoint(int index, double timeS, double angleRad);
  /// Closes the open drag: pushes one undo command from the spec before the drag to the current
  /// one (none when nothing moved). Does nothing without an open drag. Any other edit, undo or
  /// redo while a drag is open ends the drag without an undo step of its own.
  void finishViaPointDrag();
  /// The via point being dragged, -1 when none.
  int draggedViaPoint() const { return dragIndex_; }

  QUndoStack* undoStack() const { return undo_; }
  ViaPointModel* viaPointModel() const { return model_; }

  /// @throws std::runtime_error naming the file when it cannot be written.
  void saveToFile(const QString& path) const;
  /// Loads a move as an undoable edit.
  /// @throws std::runtime_error naming the file when it cannot be read; std::invalid_argument as
  ///   trajectoryFromJson().
  void loadFromFile(const QString& path);

 signals:
  /// The shown move changed (feasible or not).
  void trajectoryChanged();

 protected:
  /// Mouse handling of the gamma plot's canvas: press near a via point, drag, release.
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  friend class SetTrajectoryCommand;
  /// The via point whose marker is within kPickRadiusPx of `canvasPos` (the nearest), else -1.
  int viaPointAt(const QPoint& canvasPos) const;
  void applySpec(const hw::TrajectorySpec& spec);  // without the undo stack
  void editedFromWidgets();
  void showSpecInWidgets();
  void recompute();
  void redraw();

  struct Ui;
  std::unique_ptr<Ui> ui_;
  ViaPointModel* model_ = nullptr;
  QUndoStack* undo_ = nullptr;
  hw::TrajectorySpec spec_;
  JointGeometry geometry_ = JointGeometry::thesisTable31();
  ActuatorLimits limits_;
  double inertia_ = 0.71;
  // Why the rig (geometry, limits, inertia) is unknown: setRig() was not called (or the rig is
  // unavailable). Non-empty: every move is refused with it.
  std::string rigError_;
  bool feasible_ = false;
  FeasibilityReport report_;
  TrajectoryPreview preview_;
  bool updating_ = false;
  int dragIndex_ = -1;            // via point being dragged, -1 when none
  bool mouseDragging_ = false;    // the drag is driven by the mouse on the canvas
  hw::TrajectorySpec dragStart_;  // the spec when the drag began (the undo command's before)
};

}  // namespace rigbench::widgets
