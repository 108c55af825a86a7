// Two serial arms placed in one world frame. As in the paper (Fig. 2), the world frame W is at
// the left arm's base; the right arm's base is offset along y (configurable, see BimanualLayout).
#pragma once

#include "bimanual/control/model/model.hpp"

namespace bimanual::model {

enum class Side : int { kLeft = 0, kRight = 1 };

struct BimanualLayout {
  SE3 X_W_base_left = SE3::Identity();  // W is the left base
  // Default: right base 0.6 m along -y (to the right when x points forward), axes parallel to W.
  SE3 X_W_base_right{Matrix3::Identity(), Vector3(0.0, -0.6, 0.0)};

  // Layout with the right base translated by `y` metres along W's y axis, axes parallel to W.
  static BimanualLayout rightOffsetY(double y) {
    BimanualLayout layout{SE3::Identity(), SE3::Identity()};
    layout.X_W_base_right.p = Vector3(0.0, y, 0.0);
    return layout;
  }
};

struct BimanualSystem {
  ArmModel left;
  ArmModel right;

  const ArmModel& arm(Side side) const { return side == Side::kLeft ? left : right; }
};

struct BimanualData {
  ArmData left;
  ArmData right;

  ArmData& arm(Side side) { return side == Side::kLeft ? left : right; }
};

// Places copies of two loaded arm models at the layout's bases (init time).
inline BimanualSystem placeArms(const ArmModel& left, const ArmModel& right,
                                const BimanualLayout& layout) {
  BimanualSystem sys{left, right};
  sys.left.X_W_base = layout.X_W_base_left;
  sys.right.X_W_base = layout.X_W_base_right;
  return sys;
}

}  // namespace bimanual::model
