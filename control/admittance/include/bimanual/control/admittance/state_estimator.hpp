// State estimator of §III-B: the external wrench on the held object.
//
// Inputs: lambda_L_ext, lambda_R_ext = the external wrench the ENVIRONMENT (here: the object)
// exerts on each hand, [torque; force] in that hand's frame about its origin (Franka's
// O_F_ext_hat_K has this sign, but in the base frame and ordered [force; torque]; the firmware
// rotates and reorders it). The hands then push on the object with -lambda_ext, so the object's
// quasi-static balance
//   sum(-^O X_i^* lambda_i_ext) + weight + lambda_O_ext = 0
// gives the paper's  lambda_O_ext = ^O X_L^* lambda_L + ^O X_R^* lambda_R - weight,
// with weight = [0; m R_W_O^T g_W] at the CoM (O's origin). A person pushing the object with force
// h therefore reads lambda_O_ext = [0; h] (in O's axes); a still object with nobody touching it
// reads 0.
#pragma once

#include "bimanual/control/math/lie.hpp"

namespace bimanual::admittance {

struct ObjectWrench {
  Vector6 lambda_O;   // external wrench on the object, O's axes, about the CoM
  Vector6 lambda_OW;  // the same wrench about the CoM with W's axes (for the admittance)
};

inline ObjectWrench estimateObjectWrench(const SE3& X_W_O, const SE3& X_W_L,
                                         const Vector6& lambda_L_ext, const SE3& X_W_R,
                                         const Vector6& lambda_R_ext, double mass,
                                         const Vector3& gravity_W) {
  const SE3 X_O_W = X_W_O.inverse();
  ObjectWrench w;
  w.lambda_O = lie::wrenchTransform(X_O_W * X_W_L) * lambda_L_ext +
               lie::wrenchTransform(X_O_W * X_W_R) * lambda_R_ext;
  w.lambda_O.tail<3>() -= mass * (X_W_O.R.transpose() * gravity_W);
  w.lambda_OW = lie::rotateSpatial(X_W_O.R, w.lambda_O);
  return w;
}

}  // namespace bimanual::admittance
