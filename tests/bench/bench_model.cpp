// bench_model: our model algorithms vs orocos KDL on the same 64 random in-limit Panda
// configurations (tip = panda_pad_contact, pad included). Each pair is BM_<Algorithm>/ours and
// BM_<Algorithm>/kdl; both sides compute the same quantity from q (ours includes its FK pass).
//
// BM_StaticTorqueDerivative/kdl: KDL has no analytical d tau_s/dq, so that row measures what one
// would do with KDL: central finite differences of tau_s = G - J_local^T lambda, i.e. 14
// evaluations of ChainDynParam::JntToGravity + ChainJntToJacSolver::JntToJac + ChainFkSolverPos
// (for R_W_F).
//
//   bench_model [--benchmark_format=json]
#include <benchmark/benchmark.h>

#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "kdl_oracle.hpp"
#include "test_paths.hpp"

namespace {

using namespace bimanual;
using Vector7 = Eigen::Matrix<double, 7, 1>;
constexpr int kConfigs = 64;
const char* const kTip = "panda_pad_contact";

struct Fixture {
  model::ArmModel model;
  int frame = -1;
  test::KdlArm kdl;
  std::vector<Vector7> q, dq, ddq;
  std::vector<KDL::JntArray> kq, kdq, kddq;
  Vector6 lambda;
  KDL::Vector gravity{0.0, 0.0, -9.81};

  Fixture() {
    std::ifstream in(test::pandaUrdf());
    std::stringstream ss;
    ss << in.rdbuf();
    bimanual::urdf::ChainSpec spec;
    spec.tip_link = kTip;
    model = bimanual::urdf::loadArmFromString(ss.str(), test::pandaUrdf(), spec);
    frame = model.frameIndex(kTip);
    kdl = test::kdlArmFromUrdf(ss.str(), model.base_link, kTip, SE3::Identity());
    std::mt19937 rng(42);
    auto uni = [&](double lo, double hi) {
      return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    for (int n = 0; n < kConfigs; ++n) {
      Vector7 a, b, c;
      for (int i = 0; i < 7; ++i) {
        a[i] = uni(model.q_min[i], model.q_max[i]);
        b[i] = uni(-model.dq_max[i], model.dq_max[i]);
        c[i] = uni(-10.0, 10.0);
      }
      q.push_back(a);
      dq.push_back(b);
      ddq.push_back(c);
      KDL::JntArray ka(7), kb(7), kc(7);
      ka.data = a;
      kb.data = b;
      kc.data = c;
      kq.push_back(ka);
      kdq.push_back(kb);
      kddq.push_back(kc);
    }
    lambda << 0.5, -0.3, 0.2, 5.0, -8.0, 30.0;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void rneaOurs(benchmark::State& state) {
  const Fixture& f = fixture();
  model::ArmData d;
  Vector7 tau;
  std::size_t n = 0;
  for (auto _ : state) {
    model::rnea(f.model, d, f.q[n], f.dq[n], f.ddq[n], tau);
    benchmark::DoNotOptimize(tau.data());
    n = (n + 1) % kConfigs;
  }
}

void rneaKdl(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainIdSolver_RNE solver(f.kdl.chain, f.gravity);
  const KDL::Wrenches f_ext(f.kdl.chain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray tau(7);
  std::size_t n = 0;
  for (auto _ : state) {
    solver.CartToJnt(f.kq[n], f.kdq[n], f.kddq[n], f_ext, tau);
    benchmark::DoNotOptimize(tau.data.data());
    n = (n + 1) % kConfigs;
  }
}

void gravityOurs(benchmark::State& state) {
  const Fixture& f = fixture();
  model::ArmData d;
  Vector7 G;
  std::size_t n = 0;
  for (auto _ : state) {
    model::gravity(f.model, d, f.q[n], G);
    benchmark::DoNotOptimize(G.data());
    n = (n + 1) % kConfigs;
  }
}

void gravityKdl(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainDynParam dyn(f.kdl.chain, f.gravity);
  KDL::JntArray G(7);
  std::size_t n = 0;
  for (auto _ : state) {
    dyn.JntToGravity(f.kq[n], G);
    benchmark::DoNotOptimize(G.data.data());
    n = (n + 1) % kConfigs;
  }
}

void coriolisOurs(benchmark::State& state) {
  const Fixture& f = fixture();
  model::ArmData d;
  Vector7 C;
  std::size_t n = 0;
  for (auto _ : state) {
    model::coriolis(f.model, d, f.q[n], f.dq[n], C);
    benchmark::DoNotOptimize(C.data());
    n = (n + 1) % kConfigs;
  }
}

void coriolisKdl(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainDynParam dyn(f.kdl.chain, f.gravity);
  KDL::JntArray C(7);
  std::size_t n = 0;
  for (auto _ : state) {
    dyn.JntToCoriolis(f.kq[n], f.kdq[n], C);
    benchmark::DoNotOptimize(C.data.data());
    n = (n + 1) % kConfigs;
  }
}

void jacobianOurs(benchmark::State& state) {
  const Fixture& f = fixture();
  model::ArmData d;
  model::Matrix6N<7> J;
  std::size_t n = 0;
  for (auto _ : state) {
    model::forwardKinematics(f.model, d, f.q[n]);
    model::frameJacobianWorld(f.model, d, f.frame, J);
    benchmark::DoNotOptimize(J.data());
    n = (n + 1) % kConfigs;
  }
}

void jacobianKdl(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainJntToJacSolver solver(f.kdl.chain);
  KDL::Jacobian J(7);
  std::size_t n = 0;
  for (auto _ : state) {
    solver.JntToJac(f.kq[n], J);
    benchmark::DoNotOptimize(J.data.data());
    n = (n + 1) % kConfigs;
  }
}

void massMatrixOurs(benchmark::State& state) {
  const Fixture& f = fixture();
  model::ArmData d;
  model::MatrixNN<7> M;
  std::size_t n = 0;
  for (auto _ : state) {
    model::massMatrix(f.model, d, f.q[n], M);
    benchmark::DoNotOptimize(M.data());
    n = (n + 1) % kConfigs;
  }
}

void massMatrixKdl(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainDynParam dyn(f.kdl.chain, f.gravity);
  KDL::JntSpaceInertiaMatrix M(7);
  std::size_t n = 0;
  for (auto _ : state) {
    dyn.JntToMass(f.kq[n], M);
    benchmark::DoNotOptimize(M.data.data());
    n = (n + 1) % kConfigs;
  }
}

void staticTorqueDerivativeOurs(benchmark::State& state) {
  const Fixture& f = fixture();
  model::ArmData d;
  model::MatrixNN<7> D;
  std::size_t n = 0;
  for (auto _ : state) {
    model::staticTorqueDerivative(f.model, d, f.q[n], f.frame, f.lambda, D);
    benchmark::DoNotOptimize(D.data());
    n = (n + 1) % kConfigs;
  }
}

void staticTorqueDerivativeKdl(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainDynParam dyn(f.kdl.chain, f.gravity);
  KDL::ChainJntToJacSolver jac(f.kdl.chain);
  KDL::ChainFkSolverPos_recursive fk(f.kdl.chain);
  KDL::JntArray G(7), qh(7);
  KDL::Jacobian J(7);
  KDL::Frame X;
  Eigen::Matrix<double, 7, 7> D;
  constexpr double h = 1e-6;
  // tau_s = G - J_local^T lambda = G - J_v^T (R f) - J_w^T (R tau), KDL rows [v; omega].
  auto tauS = [&](const KDL::JntArray& q) {
    dyn.JntToGravity(q, G);
    jac.JntToJac(q, J);
    fk.JntToCart(q, X);
    Matrix3 R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = X.M(r, c);
    }
    const Vector3 torque_W = R * f.lambda.head<3>();
    const Vector3 force_W = R * f.lambda.tail<3>();
    return Vector7(G.data - J.data.topRows<3>().transpose() * force_W -
                   J.data.bottomRows<3>().transpose() * torque_W);
  };
  std::size_t n = 0;
  for (auto _ : state) {
    for (int k = 0; k < 7; ++k) {
      qh = f.kq[n];
      qh(static_cast<unsigned>(k)) += h;
      const Vector7 tp = tauS(qh);
      qh(static_cast<unsigned>(k)) -= 2 * h;
      D.col(k) = (tp - tauS(qh)) / (2 * h);
    }
    benchmark::DoNotOptimize(D.data());
    n = (n + 1) % kConfigs;
  }
  state.SetLabel("central FD of KDL G - J^T lambda (14 evaluations)");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("BM_Rnea/ours", rneaOurs);
  benchmark::RegisterBenchmark("BM_Rnea/kdl", rneaKdl);
  benchmark::RegisterBenchmark("BM_Gravity/ours", gravityOurs);
  benchmark::RegisterBenchmark("BM_Gravity/kdl", gravityKdl);
  benchmark::RegisterBenchmark("BM_Coriolis/ours", coriolisOurs);
  benchmark::RegisterBenchmark("BM_Coriolis/kdl", coriolisKdl);
  benchmark::RegisterBenchmark("BM_Jacobian/ours", jacobianOurs);
  benchmark::RegisterBenchmark("BM_Jacobian/kdl", jacobianKdl);
  benchmark::RegisterBenchmark("BM_MassMatrix/ours", massMatrixOurs);
  benchmark::RegisterBenchmark("BM_MassMatrix/kdl", massMatrixKdl);
  benchmark::RegisterBenchmark("BM_StaticTorqueDerivative/ours", staticTorqueDerivativeOurs);
  benchmark::RegisterBenchmark("BM_StaticTorqueDerivative/kdl", staticTorqueDerivativeKdl);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
