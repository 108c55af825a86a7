// Implementation of algorithms.hpp (templates; included at its end).
//
// Two formulations, each where it is cheapest:
//  - Kinematics, gravity, mass matrix and the static-torque derivative work in the world frame with
//    3D vectors: joint i is a line (axis a_i through p_i), so its world motion subspace is
//    S_i = [a_i; p_i x a_i] and all the 6D algebra reduces to cross products.
//  - RNEA (and C(q,dq) dq) is the classic body-frame Newton-Euler recursion (Luh-Walker-Paul),
//    which needs only one 3x3 rotation per joint and no 6x6 products.
#pragma once

#include <cassert>
#include <cmath>

namespace bimanual::model {
namespace detail {

// Rotation by angle q about the unit axis a (Rodrigues): R = c I + s [a]x + (1 - c) a a^T.
inline Matrix3 axisRotation(const Vector3& a, double q) {
  const double c = std::cos(q);
  const double s = std::sin(q);
  const double t = 1.0 - c;
  Matrix3 R;
  R(0, 0) = c + t * a.x() * a.x();
  R(1, 1) = c + t * a.y() * a.y();
  R(2, 2) = c + t * a.z() * a.z();
  const double txy = t * a.x() * a.y();
  const double txz = t * a.x() * a.z();
  const double tyz = t * a.y() * a.z();
  R(0, 1) = txy - s * a.z();
  R(1, 0) = txy + s * a.z();
  R(0, 2) = txz + s * a.y();
  R(2, 0) = txz - s * a.y();
  R(1, 2) = tyz - s * a.x();
  R(2, 1) = tyz + s * a.x();
  return R;
}

// Explicit 3x3 kernels: at -O2 GCC does not inline Eigen's small generic products, and the
// call overhead dominates these short loops.
inline Vector3 mul(const Matrix3& R, const Vector3& v) {
  return Vector3(R(0, 0) * v.x() + R(0, 1) * v.y() + R(0, 2) * v.z(),
                 R(1, 0) * v.x() + R(1, 1) * v.y() + R(1, 2) * v.z(),
                 R(2, 0) * v.x() + R(2, 1) * v.y() + R(2, 2) * v.z());
}
inline Vector3 mulT(const Matrix3& R, const Vector3& v) {
  return Vector3(R(0, 0) * v.x() + R(1, 0) * v.y() + R(2, 0) * v.z(),
                 R(0, 1) * v.x() + R(1, 1) * v.y() + R(2, 1) * v.z(),
                 R(0, 2) * v.x() + R(1, 2) * v.y() + R(2, 2) * v.z());
}
inline void mul(const Matrix3& A, const Matrix3& B, Matrix3& out) {
  for (int c = 0; c < 3; ++c) out.col(c) = mul(A, Vector3(B.col(c)));
}

// True for the unit axes +z and -z (exact test: the loader stores axes as given).
inline bool isZAxis(const Vector3& a) { return a.x() == 0.0 && a.y() == 0.0; }

// Body-frame Newton-Euler inverse dynamics with the base accelerating at base_acc_base (in base
// axes; -g for gravity, zero for the velocity-product terms only).
template <int N>
void rneaBody(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& dq,
              const VectorN<N>* ddq, const Vector3& base_acc_base, VectorN<N>& tau) {
  Vector3 w_prev = Vector3::Zero();
  Vector3 wd_prev = Vector3::Zero();
  Vector3 a_prev = base_acc_base;
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const SE3& X = data.X_parent_joint_q[ui];
    const Vector3& axis = model.axis[ui];
    const BodyInertia& body = model.body[ui];
    // Acceleration of this joint's origin, still in parent axes (p = 0 is common: skip it).
    Vector3 a_origin = a_prev;
    if (!X.p.isZero(0.0)) a_origin += wd_prev.cross(X.p) + w_prev.cross(w_prev.cross(X.p));
    Vector3 w = mulT(X.R, w_prev);
    Vector3 wd = mulT(X.R, wd_prev);
    const Vector3 a = mulT(X.R, a_origin);
    const double qdd = ddq != nullptr ? (*ddq)[i] : 0.0;
    if (isZAxis(axis)) {
      const double qd = axis.z() * dq[i];
      wd.x() += w.y() * qd;  // (w_in x z qd)
      wd.y() -= w.x() * qd;
      wd.z() += axis.z() * qdd;
      w.z() += qd;
    } else {
      const Vector3 w_joint = axis * dq[i];
      wd += w.cross(w_joint) + axis * qdd;
      w += w_joint;
    }
    const Vector3 F = body.mass * (a + wd.cross(body.com) + w.cross(w.cross(body.com)));
    data.force[ui] = F;
    data.moment[ui] = mul(body.I_com, wd) + w.cross(mul(body.I_com, w)) + body.com.cross(F);
    w_prev = w;
    wd_prev = wd;
    a_prev = a;
  }
  for (int i = N - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    tau[i] = model.axis[ui].dot(data.moment[ui]);
    if (i > 0) {
      const SE3& X = data.X_parent_joint_q[ui];
      const Vector3 f_parent = mul(X.R, data.force[ui]);
      data.force[ui - 1] += f_parent;
      data.moment[ui - 1] += mul(X.R, data.moment[ui]) + X.p.cross(f_parent);
    }
  }
}

// World position of body i's centre of mass; requires forwardKinematics.
template <int N>
Vector3 comWorld(const ChainModel<N>& model, const ChainData<N>& data, std::size_t i) {
  return mul(data.X_W_joint[i].R, model.body[i].com) + data.X_W_joint[i].p;
}

// Joint-to-parent transforms at q only (what the body-frame recursions need).
template <int N>
void localKinematics(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q) {
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const SE3& X0 = model.X_parent_joint[ui];
    const Vector3& a = model.axis[ui];
    SE3& Xq = data.X_parent_joint_q[ui];
    if (isZAxis(a)) {
      // Most URDF arms turn about +-z: X0.R * Rz(q) mixes two columns only.
      const double c = std::cos(q[i]);
      const double s = a.z() * std::sin(q[i]);
      Xq.R.col(0) = c * X0.R.col(0) + s * X0.R.col(1);
      Xq.R.col(1) = c * X0.R.col(1) - s * X0.R.col(0);
      Xq.R.col(2) = X0.R.col(2);
    } else {
      mul(X0.R, axisRotation(a, q[i]), Xq.R);
    }
    Xq.p = X0.p;
  }
}

}  // namespace detail

template <int N>
void forwardKinematics(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q) {
  detail::localKinematics(model, data, q);
  const SE3* X_W_prev = &model.X_W_base;
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const SE3& Xq = data.X_parent_joint_q[ui];
    SE3& X_W = data.X_W_joint[ui];
    detail::mul(X_W_prev->R, Xq.R, X_W.R);
    X_W.p = detail::mul(X_W_prev->R, Xq.p) + X_W_prev->p;
    if (detail::isZAxis(model.axis[ui])) {
      data.axis_W[ui] = model.axis[ui].z() * X_W.R.col(2);
    } else {
      data.axis_W[ui] = detail::mul(X_W.R, model.axis[ui]);
    }
    X_W_prev = &X_W;
  }
}

template <int N>
SE3 framePose(const ChainModel<N>& model, const ChainData<N>& data, int frame) {
  assert(frame >= 0 && frame < model.num_frames);
  const Frame& f = model.frames[static_cast<std::size_t>(frame)];
  const SE3& X_W_J = data.X_W_joint[static_cast<std::size_t>(f.parent_joint)];
  SE3 X_W_F;
  detail::mul(X_W_J.R, f.X_joint_frame.R, X_W_F.R);
  X_W_F.p = detail::mul(X_W_J.R, f.X_joint_frame.p) + X_W_J.p;
  return X_W_F;
}

template <int N>
void frameJacobianWorld(const ChainModel<N>& model, const ChainData<N>& data, int frame,
                        Matrix6N<N>& J_world) {
  const SE3 X_W_F = framePose(model, data, frame);
  const int last = model.frames[static_cast<std::size_t>(frame)].parent_joint;
  J_world.setZero();
  for (int i = 0; i <= last; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Vector3& a = data.axis_W[ui];
    J_world.template block<3, 1>(0, i) = a;
    J_world.template block<3, 1>(3, i) = a.cross(X_W_F.p - data.X_W_joint[ui].p);
  }
}

template <int N>
void frameJacobianLocal(const ChainModel<N>& model, const ChainData<N>& data, int frame,
                        Matrix6N<N>& J_local) {
  frameJacobianWorld(model, data, frame, J_local);
  const Matrix3 R_W_F = framePose(model, data, frame).R;
  for (int i = 0; i < N; ++i) {
    J_local.template block<3, 1>(0, i) = detail::mulT(R_W_F, J_local.template block<3, 1>(0, i));
    J_local.template block<3, 1>(3, i) = detail::mulT(R_W_F, J_local.template block<3, 1>(3, i));
  }
}

template <int N>
void rnea(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q, const VectorN<N>& dq,
          const VectorN<N>& ddq, VectorN<N>& tau) {
  // Body-frame recursion: only the local transforms are needed (data.X_W_joint is not updated).
  detail::localKinematics(model, data, q);
  const Vector3 base_acc = -detail::mulT(model.X_W_base.R, model.gravity_W);
  detail::rneaBody(model, data, dq, &ddq, base_acc, tau);
}

template <int N>
void gravity(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q, VectorN<N>& G) {
  forwardKinematics(model, data, q);
  // Torque about axis i that holds bodies i..N-1 against gravity: a_i . (u_i x -g), with
  // u_i = sum_j m_j (c_j - p_i) accumulated tip to base.
  const Vector3 gamma = -model.gravity_W;
  double mass = 0.0;
  Vector3 moment = Vector3::Zero();
  for (int i = N - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const double m = model.body[ui].mass;
    mass += m;
    moment += m * detail::comWorld(model, data, ui);
    data.subtree_mass[ui] = mass;
    data.subtree_moment[ui] = moment;
    const Vector3 u = moment - mass * data.X_W_joint[ui].p;
    G[i] = data.axis_W[ui].dot(u.cross(gamma));
  }
}

template <int N>
void coriolis(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q,
              const VectorN<N>& dq, VectorN<N>& Cdq) {
  detail::localKinematics(model, data, q);
  detail::rneaBody(model, data, dq, static_cast<const VectorN<N>*>(nullptr), Vector3::Zero(), Cdq);
}

template <int N>
void massMatrix(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q,
                MatrixNN<N>& M) {
  forwardKinematics(model, data, q);
  // World-frame motion subspaces S_i = [a_i; p_i x a_i] (Pluecker coordinates at the origin).
  Matrix6N<N>& S = data.J_scratch;
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    S.template block<3, 1>(0, i) = data.axis_W[ui];
    S.template block<3, 1>(3, i) = data.X_W_joint[ui].p.cross(data.axis_W[ui]);
  }
  // Composite rigid body j (bodies j..N-1) about the world origin: mass m, first moment h,
  // rotational inertia I_O. Its momentum for the unit twist S_j is F = [I_O w + h x v; m v - h x
  // w], and M(i, j) = S_i^T F for every ancestor i <= j.
  double m = 0.0;
  Vector3 h = Vector3::Zero();
  Matrix3 I_O = Matrix3::Zero();
  for (int j = N - 1; j >= 0; --j) {
    const auto uj = static_cast<std::size_t>(j);
    const BodyInertia& body = model.body[uj];
    const Matrix3& R = data.X_W_joint[uj].R;
    const Vector3 c = detail::comWorld(model, data, uj);
    m += body.mass;
    h += body.mass * c;
    Matrix3 RI, RIRt;
    detail::mul(R, body.I_com, RI);
    detail::mul(RI, R.transpose(), RIRt);
    I_O += RIRt;
    I_O.diagonal().array() += body.mass * c.squaredNorm();
    I_O.noalias() -= body.mass * c * c.transpose();
    data.subtree_mass[uj] = m;
    data.subtree_moment[uj] = h;
    data.subtree_inertia_O[uj] = I_O;
    const Vector3 w = S.template block<3, 1>(0, j);
    const Vector3 v = S.template block<3, 1>(3, j);
    Vector6 F;
    F.template head<3>() = detail::mul(I_O, w) + h.cross(v);
    F.template tail<3>() = m * v - h.cross(w);
    for (int i = 0; i <= j; ++i) {
      const double Mij = S.col(i).dot(F);
      M(i, j) = Mij;
      M(j, i) = Mij;
    }
  }
}

template <int N>
void staticTorque(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q, int frame,
                  const Vector6& lambda_F, VectorN<N>& tau_s) {
  gravity(model, data, q, tau_s);
  const SE3 X_W_F = framePose(model, data, frame);
  const Vector3 torque_W = detail::mul(X_W_F.R, lambda_F.template head<3>());
  const Vector3 force_W = detail::mul(X_W_F.R, lambda_F.template tail<3>());
  const int last = model.frames[static_cast<std::size_t>(frame)].parent_joint;
  for (int i = 0; i <= last; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Vector3 moment_i = torque_W + (X_W_F.p - data.X_W_joint[ui].p).cross(force_W);
    tau_s[i] -= data.axis_W[ui].dot(moment_i);
  }
}

template <int N>
void staticTorqueDerivative(const ChainModel<N>& model, ChainData<N>& data, const VectorN<N>& q,
                            int frame, const Vector6& lambda_F, MatrixNN<N>& dtau_s_dq) {
  gravity(model, data, q, data.tau_scratch);
  const Vector3 gamma = -model.gravity_W;
  // u_i = sum_{j>=i} m_j (c_j - p_i). Rotating joint k moves bodies k..N-1 rigidly about a_k, so
  // d a_i/dq_k = a_k x a_i and d u_i/dq_k = a_k x u_i for k <= i, and d u_i/dq_k = a_k x u_k for k
  // > i.
  std::array<Vector3, N> u;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    u[i] = data.subtree_moment[i] - data.subtree_mass[i] * data.X_W_joint[i].p;
  }
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Vector3& a_i = data.axis_W[ui];
    for (int k = 0; k < N; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const Vector3& a_k = data.axis_W[uk];
      if (k <= i) {
        dtau_s_dq(i, k) =
            a_k.cross(a_i).dot(u[ui].cross(gamma)) + a_i.dot(a_k.cross(u[ui]).cross(gamma));
      } else {
        dtau_s_dq(i, k) = a_i.dot(a_k.cross(u[uk]).cross(gamma));
      }
    }
  }
  // Wrench term w_i = a_i . (tau_W + (p_F - p_i) x f_W). It is a rotation invariant of vectors
  // all moved by joints k <= i, so only joints i < k <= last contribute.
  const SE3 X_W_F = framePose(model, data, frame);
  const Vector3 torque_W = detail::mul(X_W_F.R, lambda_F.template head<3>());
  const Vector3 force_W = detail::mul(X_W_F.R, lambda_F.template tail<3>());
  const int last = model.frames[static_cast<std::size_t>(frame)].parent_joint;
  for (int k = 1; k <= last; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const Vector3& a_k = data.axis_W[uk];
    const Vector3 dtorque = a_k.cross(torque_W);
    const Vector3 dforce = a_k.cross(force_W);
    const Vector3 dp_F = a_k.cross(X_W_F.p - data.X_W_joint[uk].p);
    const Vector3 common = dtorque + dp_F.cross(force_W);
    for (int i = 0; i < k; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const Vector3 r = X_W_F.p - data.X_W_joint[ui].p;
      dtau_s_dq(i, k) -= data.axis_W[ui].dot(common + r.cross(dforce));
    }
  }
}

template <int N>
void rotatedVectorDerivative(const ChainModel<N>& model, const ChainData<N>& data, int frame,
                             const Vector3& v_W, Matrix3N<N>& d_RT_v_dq) {
  const Matrix3 R_W_F = framePose(model, data, frame).R;
  const int last = model.frames[static_cast<std::size_t>(frame)].parent_joint;
  d_RT_v_dq.setZero();
  // d R_W_F / dq_k = [a_k]x R_W_F, hence d (R^T v) / dq_k = R^T (v x a_k).
  for (int k = 0; k <= last; ++k) {
    d_RT_v_dq.col(k) = detail::mulT(R_W_F, v_W.cross(data.axis_W[static_cast<std::size_t>(k)]));
  }
}

}  // namespace bimanual::model
