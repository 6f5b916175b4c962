// Body model speed: the fixed-size arm paths against KDL on the same arm built from the same
// RobotModel (data/domo.urdf), plus the whole-model algorithms and self-collision.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "domo/body/arm_model.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/body/self_collision.hpp"
#include "domo/core/random.hpp"

#ifdef DOMO_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#endif

namespace {

using domo::Iso3;
using domo::Mat6;
using domo::VecX;
using domo::body::ArmModel;
using domo::body::RobotModel;
using domo::body::Side;

const RobotModel& model() {
  static const RobotModel m = RobotModel::loadDefault();
  return m;
}

const ArmModel& rightArm() {
  static const ArmModel a(model(), Side::right);
  return a;
}

// 64 reproducible arm postures within the joint limits.
const std::vector<ArmModel::ArmVec>& armPostures() {
  static const std::vector<ArmModel::ArmVec> qs = [] {
    domo::Rng rng(2007);
    std::vector<ArmModel::ArmVec> v(64);
    for (auto& q : v) {
      for (Eigen::Index i = 0; i < 6; ++i) q[i] = rng.uniform(rightArm().lowerLimits()[i], rightArm().upperLimits()[i]);
    }
    return v;
  }();
  return qs;
}

void BM_ArmFk(benchmark::State& state) {
  const ArmModel& arm = rightArm();
  const auto& qs = armPostures();
  std::size_t i = 0;
  for (auto _ : state) {
    Iso3 T = arm.handPose(qs[i++ & 63]);
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_ArmFk);

void BM_ArmFkJacobian(benchmark::State& state) {
  const ArmModel& arm = rightArm();
  const auto& qs = armPostures();
  Iso3 T;
  Mat6 J;
  std::size_t i = 0;
  for (auto _ : state) {
    arm.handPoseAndJacobian(qs[i++ & 63], T, J);
    benchmark::DoNotOptimize(T);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_ArmFkJacobian);

void BM_GravityBothArms(benchmark::State& state) {
  static const ArmModel left(model(), Side::left);
  const ArmModel& right = rightArm();
  const auto& qs = armPostures();
  std::size_t i = 0;
  for (auto _ : state) {
    ArmModel::ArmVec gr = right.gravityTorques(qs[i & 63]);
    ArmModel::ArmVec gl = left.gravityTorques(qs[(i + 7) & 63]);
    ++i;
    benchmark::DoNotOptimize(gr);
    benchmark::DoNotOptimize(gl);
  }
}
BENCHMARK(BM_GravityBothArms);

void BM_ArmInverseDynamics(benchmark::State& state) {
  const ArmModel& arm = rightArm();
  const auto& qs = armPostures();
  std::size_t i = 0;
  for (auto _ : state) {
    ArmModel::ArmVec tau = arm.inverseDynamics(qs[i & 63], qs[(i + 5) & 63]);
    ++i;
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_ArmInverseDynamics);

VecX wholePosture(std::size_t i) {
  VecX q = VecX::Zero(29);
  q.segment<6>(0) = armPostures()[i & 63];
  q.segment<6>(6) = armPostures()[(i + 11) & 63];
  return q;
}

void BM_WholeModelFk(benchmark::State& state) {
  domo::body::RobotData d(model());
  const VecX q = wholePosture(3);
  for (auto _ : state) {
    domo::body::forwardKinematics(model(), d, q);
    benchmark::DoNotOptimize(d.link_poses.data());
  }
}
BENCHMARK(BM_WholeModelFk);

void BM_WholeModelGravity(benchmark::State& state) {
  domo::body::RobotData d(model());
  domo::body::forwardKinematics(model(), d, wholePosture(3));
  for (auto _ : state) benchmark::DoNotOptimize(domo::body::computeGravityTorques(model(), d).data());
}
BENCHMARK(BM_WholeModelGravity);

void BM_WholeModelMassMatrix(benchmark::State& state) {
  domo::body::RobotData d(model());
  domo::body::forwardKinematics(model(), d, wholePosture(3));
  for (auto _ : state) benchmark::DoNotOptimize(domo::body::computeMassMatrix(model(), d).data());
}
BENCHMARK(BM_WholeModelMassMatrix);

void BM_SelfCollision(benchmark::State& state) {
  domo::body::SelfCollision sc(model());
  const VecX q = wholePosture(3);
  for (auto _ : state) {
    auto r = sc.check(q);
    benchmark::DoNotOptimize(r.min_distance);
  }
}
BENCHMARK(BM_SelfCollision);

#ifdef DOMO_HAVE_KDL
KDL::Frame toKdl(const Iso3& T) {
  const auto& R = T.linear();
  const auto& p = T.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

// The KDL chain of the same arm, built from the ArmModel (itself built from data/domo.urdf):
// a fixed segment to the shoulder, then per joint a rotation about its axis followed by the fixed
// offset to the next joint (the last one to {H}).
KDL::Chain kdlChain(const ArmModel& arm) {
  KDL::Chain c;
  c.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), toKdl(arm.base() * arm.jointOffset(0))));
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& a = arm.jointAxis(i);
    const Iso3 next = i + 1 < 6 ? arm.jointOffset(i + 1) : arm.tip();
    c.addSegment(KDL::Segment("link" + std::to_string(i),
                              KDL::Joint("joint" + std::to_string(i), KDL::Vector::Zero(),
                                         KDL::Vector(a.x(), a.y(), a.z()), KDL::Joint::RotAxis),
                              toKdl(next)));
  }
  return c;
}

const KDL::Chain& kdlArm() {
  static const KDL::Chain c = [] {
    KDL::Chain chain = kdlChain(rightArm());
    // Same computation check: KDL's FK and Jacobian equal ours on every benchmark posture.
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    KDL::JntArray q(6);
    KDL::Frame F;
    KDL::Jacobian J(6);
    for (const auto& qa : armPostures()) {
      for (unsigned i = 0; i < 6; ++i) q(i) = qa[static_cast<Eigen::Index>(i)];
      fk.JntToCart(q, F);
      jac.JntToJac(q, J);
      Iso3 T;
      Mat6 Jd;
      rightArm().handPoseAndJacobian(qa, T, Jd);
      double err = 0.0;
      for (int r = 0; r < 3; ++r) {
        err = std::max(err, std::abs(F.p(r) - T.translation()[r]));
        for (int k = 0; k < 3; ++k) err = std::max(err, std::abs(F.M(r, k) - T.linear()(r, k)));
      }
      for (int r = 0; r < 6; ++r) {
        for (int k = 0; k < 6; ++k)
          err = std::max(err, std::abs(J(static_cast<unsigned>(r), static_cast<unsigned>(k)) - Jd(r, k)));
      }
      if (err > 1e-12) {
        std::fprintf(stderr, "KDL and ArmModel disagree by %g: the comparison would not be of the same arm\n", err);
        std::abort();
      }
    }
    return chain;
  }();
  return c;
}

void BM_KdlFk(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(kdlArm());
  std::vector<KDL::JntArray> qs;
  for (const auto& qa : armPostures()) {
    KDL::JntArray q(6);
    for (unsigned i = 0; i < 6; ++i) q(i) = qa[static_cast<Eigen::Index>(i)];
    qs.push_back(q);
  }
  KDL::Frame F;
  std::size_t i = 0;
  for (auto _ : state) {
    fk.JntToCart(qs[i++ & 63], F);
    benchmark::DoNotOptimize(F);
  }
}
BENCHMARK(BM_KdlFk);

void BM_KdlJacobian(benchmark::State& state) {
  KDL::ChainJntToJacSolver jac(kdlArm());
  std::vector<KDL::JntArray> qs;
  for (const auto& qa : armPostures()) {
    KDL::JntArray q(6);
    for (unsigned i = 0; i < 6; ++i) q(i) = qa[static_cast<Eigen::Index>(i)];
    qs.push_back(q);
  }
  KDL::Jacobian J(6);
  std::size_t i = 0;
  for (auto _ : state) {
    jac.JntToJac(qs[i++ & 63], J);
    benchmark::DoNotOptimize(J.data);
  }
}
BENCHMARK(BM_KdlJacobian);

// KDL's FK followed by its Jacobian: what BM_ArmFkJacobian computes in one call.
void BM_KdlFkJacobian(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(kdlArm());
  KDL::ChainJntToJacSolver jac(kdlArm());
  std::vector<KDL::JntArray> qs;
  for (const auto& qa : armPostures()) {
    KDL::JntArray q(6);
    for (unsigned i = 0; i < 6; ++i) q(i) = qa[static_cast<Eigen::Index>(i)];
    qs.push_back(q);
  }
  KDL::Frame F;
  KDL::Jacobian J(6);
  std::size_t i = 0;
  for (auto _ : state) {
    const KDL::JntArray& q = qs[i++ & 63];
    fk.JntToCart(q, F);
    jac.JntToJac(q, J);
    benchmark::DoNotOptimize(F);
    benchmark::DoNotOptimize(J.data);
  }
}
BENCHMARK(BM_KdlFkJacobian);
#endif

}  // namespace

BENCHMARK_MAIN();
