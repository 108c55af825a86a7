// Allocation-free rigid-body algorithms on a ChainModel (free functions, Pinocchio style).
// Jacobians are 6xN with rows [angular; linear] (see spatial.hpp).
//  - "World" Jacobian: the velocity of the frame origin, axes of the world frame
//    (Pinocchio's LOCAL_WORLD_ALIGNED): [omega_W; v_W(origin)] = J_world * dq.
//  - "Local" Jacobian: the same twist expressed in the frame's own axes:
//    J_local = blockdiag(R_W_F^T, R_W_F^T) * J_world.
// Wrench convention of the model: lambda_F is an EXTERNAL wrench acting on the robot at operational
// frame F, [torque; force] in F's axes about F's origin, so that M ddq + C dq + G = tau + J_local^T
// lambda_F. SEIKO's contact wrenches (the wrench a hand applies on the object) enter with a minus
// sign.
#pragma once

#include "bimanual/control/model/model.hpp"

namespace bimanual::model {

template <int N>
using VectorN = Eigen::Matrix<double, N, 1>;
template <int N>
using Matrix6N = Eigen::Matrix<double, 6, N>;
template <int N>
using Matrix3N = Eigen::Matrix<double, 3, N>;
template <int N>
using MatrixNN = Eigen::Matrix<double, N, N>;

// Fills data.X_W_joint and data.axis_W for configuration q. Every function below that takes `q`
// calls it itself unless its name ends in `FromKinematics` or documents otherwise.
template <int N>
void forwardKinematics(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q);

// Pose of operational frame `frame` in the world; requires forwardKinematics on the same q.
template <int N>
SE3 framePose(const ChainModel<N>& model, const ChainData<N>& data, int frame);

// Geometric Jacobians of operational frame `frame`; require forwardKinematics on the same q.
template <int N>
void frameJacobianWorld(const ChainModel<N>& model, const ChainData<N>& data, int frame,
                        Matrix6N<N>& J_world);
template <int N>
void frameJacobianLocal(const ChainModel<N>& model, const ChainData<N>& data, int frame,
                        Matrix6N<N>& J_local);

// Inverse dynamics: tau = M(q) ddq + C(q,dq) dq + G(q).
// rnea and coriolis run in body frames and do NOT refresh data.X_W_joint / axis_W (call
// forwardKinematics before framePose/Jacobians); all other q-taking functions do.
template <int N>
void rnea(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q, const VectorN<N>& dq,
          const VectorN<N>& ddq, VectorN<N>& tau);

// G(q): torques that hold the chain still against gravity.
template <int N>
void gravity(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q, VectorN<N>& G);

// C(q,dq)*dq: Coriolis and centrifugal torques.
template <int N>
void coriolis(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q,
              const VectorN<N>& dq, VectorN<N>& Cdq);

// Joint-space mass matrix (CRBA), symmetric positive definite.
template <int N>
void massMatrix(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q,
                MatrixNN<N>& M);

// Static torque with a wrench lambda_F (frame-local, [torque; force]) at operational frame `frame`:
// tau_s = G(q) - J_local(q)^T lambda_F, and its analytical Jacobian d tau_s / d q (lambda fixed).
template <int N>
void staticTorque(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q, int frame,
                  const Vector6& lambda_F, VectorN<N>& tau_s);
template <int N>
void staticTorqueDerivative(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q,
                            int frame, const Vector6& lambda_F, MatrixNN<N>& dtau_s_dq);

// d/dq of (R_W_F(q)^T v_W) for a fixed world vector v_W: the rate at which a world vector's
// coordinates in frame F change (used for the paper's H(q, f_O), eq. 8). Requires
// forwardKinematics.
template <int N>
void rotatedVectorDerivative(const ChainModel<N>& model, const ChainData<N>& data, int frame,
                             const Vector3& v_W, Matrix3N<N>& d_RT_v_dq);

}  // namespace bimanual::model

#include "bimanual/control/model/algorithms_impl.hpp"
